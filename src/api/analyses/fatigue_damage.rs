//! `POST /v1/fatigue-damage`: damage and life from a stress PSD or a stress record.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::record;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, Named, named_field, path, request};
use crate::api::request::input::{Qty, Reader, pointer};
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::plot::short;
use crate::api::spec::names::name_set;
use crate::solver::fatigue::{self, SnCurve, Spectral};
use crate::solver::spectral;
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

/// What an S–N curve's stress is, as `stress` names it.
pub const STRESSES: [&str; 2] = ["amplitude", "range"];

/// The spectral methods, in the answer's order.
pub const METHODS: [&str; 5] = [
    "narrowband",
    "wirsching_light",
    "tovo_benasciutti",
    "dirlik",
    "zhao_baker",
];

name_set!(
    /// What an S–N curve's stress is.
    StressName,
    "What S of the S–N curve is: a cycle's `amplitude` (half its range), or its `range`.",
    crate::api::spec::names::strings(STRESSES)
);
name_set!(
    /// The spectral method the answer recommends.
    MethodName,
    "A spectral method of fatigue damage.",
    crate::api::spec::names::strings(METHODS)
);

/// What S is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StressKind {
    /// A cycle's amplitude.
    Amplitude,
    /// A cycle's range (twice its amplitude).
    Range,
}

impl Named for StressKind {
    const ALL: &'static [StressKind] = &[StressKind::Amplitude, StressKind::Range];
    fn name(self) -> &'static str {
        STRESSES[self as usize]
    }
}
named_field!(StressKind);

/// A Basquin S–N curve: N·S^k = C, C = reference_cycles·reference_stress^k.
#[request]
#[derive(ToSchema)]
pub struct SnCurveInput {
    /// k, the inverse slope of the curve (3 for welds, 5–12 for machined parts).
    /// Example: `5`.
    #[field(quantity = DIMENSIONLESS, above = 0, max = 50)]
    pub exponent: f64,
    /// A stress S_ref on the curve, Pa (or "200 MPa", "30 ksi").
    /// Example: `"200 MPa"`.
    #[field(quantity = PRESSURE, above = 0)]
    pub reference_stress: f64,
    /// The cycles N_ref it lasts.
    /// Example: `1e6`.
    #[field(quantity = DIMENSIONLESS, above = 0)]
    pub reference_cycles: f64,
    /// What S is: `amplitude` or `range`.
    #[field(default = "amplitude")]
    #[schema(example = "amplitude", value_type = Option<StressName>)]
    pub stress: StressKind,
}

impl SnCurveInput {
    /// The curve in the amplitude basis.
    fn curve(&self) -> SnCurve {
        SnCurve {
            exponent: self.exponent,
            reference_amplitude: match self.stress {
                StressKind::Amplitude => self.reference_stress,
                StressKind::Range => self.reference_stress / 2.0,
            },
            reference_cycles: self.reference_cycles,
        }
    }
}

/// A one-sided stress PSD by breakpoints, linear between them.
#[request(validate)]
#[derive(ToSchema)]
pub struct StressPsdInput {
    /// Breakpoint frequencies, Hz (numbers, or strings with a unit): at least two, ≥ 0,
    /// increasing; up to 100,000.
    #[field(quantity = FREQUENCY, limit = max_table_pairs)]
    #[schema(example = json!([10, 100, 300, 500]), value_type = Vec<Qty>)]
    pub frequencies: Column,
    /// The PSD at each, ≥ 0: Pa²/Hz as numbers, or strings such as "10 MPa^2/Hz".
    #[field(quantity = STRESS_PSD, limit = max_table_pairs)]
    #[schema(example = json!(["1 MPa^2/Hz", "10 MPa^2/Hz", "10 MPa^2/Hz", "1 MPa^2/Hz"]), value_type = Vec<Qty>)]
    pub values: Column,
}

impl StressPsdInput {
    /// Increasing frequencies from 0 up, values ≥ 0, some power.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (k, f, g) = (Self::KEYS, &self.frequencies.0, &self.values.0);
        let item = |key: &str, i: usize| pointer(&pointer(at, key), &i.to_string());
        if !crate::api::inputs::psd::breakpoints(r, at, (k.frequencies, f), (k.values, g)) {
            return;
        }
        if f[0] < 0.0 {
            return r.error(
                item(k.frequencies, 0),
                format!("must not be negative, got {}", num(f[0])),
            );
        }
        if let Some(i) = g.iter().position(|v| *v < 0.0) {
            return r.error(
                item(k.values, i),
                format!("must not be negative (a density), got {}", num(g[i])),
            );
        }
        // The moments m₀, m₂, m₄ must be finite and positive for the rates.
        let m = fatigue::moments_linear(f, g);
        if m.iter().any(|x| !x.is_finite()) {
            r.error(
                pointer(at, k.frequencies),
                format!(
                    "the PSD's moments (up to ∫f⁴·G df) are beyond doubles for frequencies up to \
                     {} Hz: give the band in Hz of the stress's own frequencies",
                    num(f[f.len() - 1])
                ),
            );
        } else if m[0] <= 0.0 {
            r.error(
                pointer(at, k.values),
                "holds no power: a stress PSD needs a band where it is greater than 0",
            );
        } else if !(m[2] > 0.0 && m[3] > 0.0) {
            r.error(
                pointer(at, k.frequencies),
                format!(
                    "the PSD's power lies at frequencies too low for its rates (∫f²·G df and \
                     ∫f⁴·G df are 0 in doubles) up to {} Hz: a stress PSD needs power above 0 Hz",
                    num(f[f.len() - 1])
                ),
            );
        }
    }
}

/// A stress history, evenly sampled (its clock as a sample rate or as its times).
#[request(validate)]
#[derive(ToSchema)]
pub struct StressRecordInput {
    /// The sample rate fs; a number is in Hz. Give it or `times`.
    /// Example: `1000`.
    #[field(quantity = FREQUENCY, above = 0, one_of = "clock")]
    pub sample_rate: Option<f64>,
    /// The sample times, s: evenly spaced (within 1e-9 of a step). Give them or
    /// `sample_rate`.
    #[field(quantity = TIME, limit = max_series_points, one_of = "clock")]
    #[schema(example = json!([0, 0.001, 0.002]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// The stresses, Pa (numbers, or strings such as "120 MPa"): at least 16, up to the
    /// service's `MAX_SERIES_POINTS`.
    #[field(quantity = PRESSURE, limit = max_series_points, required = "the stresses")]
    #[schema(example = json!(["10 MPa", "-40 MPa", "25 MPa"]), value_type = Vec<Qty>)]
    pub values: Column,
    /// fs, Hz; found by `validate`.
    #[field(skip)]
    pub rate: f64,
}

impl StressRecordInput {
    /// Enough samples, as many times, evenly spaced.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (k, n) = (Self::KEYS, self.values.0.len());
        if n < 16 {
            return r.error(
                pointer(at, k.values),
                format!("needs at least 16 samples (a spectrum is compared), got {n}"),
            );
        }
        let times = self.times.as_ref().map(|t| t.0.as_slice());
        if let Some(fs) = record::clock(r, (at, k.times), self.sample_rate, times, n) {
            self.rate = fs;
        }
    }
}

/// Request of `POST /v1/fatigue-damage`.
#[request(validate)]
#[derive(ToSchema)]
#[schema(example = json!({
    "sn_curve": {"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6},
    "psd": {"frequencies": [10, 100, 300, 500],
            "values": ["1 MPa^2/Hz", "10 MPa^2/Hz", "10 MPa^2/Hz", "1 MPa^2/Hz"]},
    "duration": "1 h"
}))]
pub struct FatigueDamageRequest {
    /// The S–N curve.
    #[field(required = "{\"exponent\": …, \"reference_stress\": …, \"reference_cycles\": …}")]
    pub sn_curve: SnCurveInput,
    /// A stress PSD (give it or `record`).
    #[field(one_of = "input")]
    pub psd: Option<StressPsdInput>,
    /// A stress record (give it or `psd`).
    #[field(one_of = "input")]
    pub record: Option<StressRecordInput>,
    /// The exposure, s (or "10 h"): required with a PSD; with a record, the damage is scaled
    /// from the record's own length (n/fs) to it.
    /// Example: `"1 h"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
}

impl FatigueDamageRequest {
    /// A PSD needs its exposure.
    fn validate(&mut self, r: &mut Reader, _: &str, _: &Ctx) {
        if self.psd.is_some() && self.duration.is_none() {
            r.error(
                path(&[Self::KEYS.duration]),
                "required with a psd: the exposure, s (or \"10 h\")",
            );
        }
    }
}

/// m₀, m₁, m₂, m₄ (f in Hz).
#[derive(Debug, Serialize, ToSchema)]
pub struct Moments {
    /// m₀ = ∫G df, Pa² (the variance).
    #[schema(example = 2.5e15)]
    pub m0: f64,
    /// m₁ = ∫f·G df, Hz·Pa².
    #[schema(example = 6.8e17)]
    pub m1: f64,
    /// m₂ = ∫f²·G df, Hz²·Pa².
    #[schema(example = 2.1e20)]
    pub m2: f64,
    /// m₄ = ∫f⁴·G df, Hz⁴·Pa².
    #[schema(example = 2.7e25)]
    pub m4: f64,
}

/// One method's estimate.
#[derive(Debug, Serialize, ToSchema)]
pub struct Estimate {
    /// Palmgren–Miner damage over the duration (1 is failure).
    #[schema(example = 0.012)]
    pub damage: f64,
    /// Damage per second.
    #[schema(example = 3.3e-6)]
    pub damage_rate_per_s: f64,
    /// 1/damage rate, s; `null` when there is no damage.
    #[schema(example = 3.0e5)]
    pub life_s: Option<f64>,
}

/// The five spectral methods.
#[derive(Debug, Serialize, ToSchema)]
pub struct Methods {
    /// Rayleigh amplitudes at ν₀ (Miles; Bendat): conservative for a wide band.
    pub narrowband: Estimate,
    /// Wirsching & Light (1980).
    pub wirsching_light: Estimate,
    /// Tovo (2002), Benasciutti & Tovo (2005), second method.
    pub tovo_benasciutti: Estimate,
    /// Dirlik (1985): the closest to rainflow counting in most comparisons.
    pub dirlik: Estimate,
    /// Zhao & Baker (1992), first method.
    pub zhao_baker: Estimate,
}

/// The counted cycles of a record, one row per cycle or half cycle, in the order they close.
#[derive(Debug, Serialize, ToSchema)]
pub struct CycleTable {
    /// Its range, Pa.
    #[schema(example = json!([3e7, 4e7, 4e7]))]
    pub range: Vec<f64>,
    /// Its mean, Pa.
    #[schema(example = json!([-5e6, -1e6, 1e6]))]
    pub mean: Vec<f64>,
    /// 1 (a cycle) or 0.5 (a half cycle of the residue).
    #[schema(example = json!([0.5, 0.5, 1.0]))]
    pub count: Vec<f64>,
}

/// Response of `POST /v1/fatigue-damage`.
#[derive(Debug, Serialize, ToSchema)]
pub struct FatigueDamageResponse {
    /// The exposure the damages are over, s.
    #[schema(example = 3600.0)]
    pub duration_s: f64,
    /// The damage over the duration: a record's rainflow count (Miner), a PSD's recommended
    /// method (Dirlik).
    #[schema(example = 0.012)]
    pub damage: f64,
    /// Damage per second.
    #[schema(example = 3.3e-6)]
    pub damage_rate_per_s: f64,
    /// 1/damage rate, s; `null` without damage.
    #[schema(example = 3.0e5)]
    pub life_s: Option<f64>,
    /// Where `damage` comes from: `rainflow` (a record) or `dirlik` (a PSD).
    #[schema(example = "dirlik")]
    pub damage_from: &'static str,
    /// The moments of the PSD (for a record: of its Welch PSD, the spectral-density
    /// defaults), linear between its points.
    pub moments: Moments,
    /// √m₀, Pa.
    #[schema(example = 5.0e7)]
    pub rms: f64,
    /// ν₀ = √(m₂/m₀), Hz.
    #[schema(example = 290.0)]
    pub zero_crossing_rate_hz: f64,
    /// ν_p = √(m₄/m₂), Hz.
    #[schema(example = 360.0)]
    pub peak_rate_hz: f64,
    /// α₂ = m₂/√(m₀m₄) = ν₀/ν_p.
    #[schema(example = 0.8)]
    pub irregularity_factor: f64,
    /// The spectral methods' estimates.
    pub methods: Methods,
    /// The method to use: `dirlik`.
    #[schema(example = "dirlik", value_type = MethodName)]
    pub recommended: &'static str,
    /// A record's counted cycles; `null` for a PSD.
    pub cycles: Option<CycleTable>,
    /// The record's own length n/fs, s; `null` for a PSD.
    #[schema(example = 10.0)]
    pub record_duration_s: Option<f64>,
}

/// Fatigue damage and life from a stress PSD or a stress record.
///
/// A Basquin S–N curve (N·S^k = C, S an amplitude or a range) and either a one-sided stress
/// PSD (linear between its points, its moments integrated exactly) with an exposure, judged by
/// five spectral methods (narrow band, Wirsching–Light, Tovo–Benasciutti, Dirlik, Zhao–Baker, as
/// FLife 2.3 computes them), or a stress record, rainflow-counted per ASTM E1049-85 (as the
/// `rainflow` package counts) and summed by Palmgren–Miner, beside the spectral methods on its
/// own Welch PSD.
#[utoipa::path(
    post,
    path = "/v1/fatigue-damage",
    tag = "analyses",
    request_body(content = FatigueDamageRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The damage, its rate and the life, by each spectral method, and for a record by rainflow counting. With `Accept: text/csv` (or `format=csv`): a record's counted cycles.",
         content((FatigueDamageResponse = "application/json"), (String = "text/csv"))),
        ErrorResponses
    )
)]
pub async fn fatigue_damage(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<FatigueDamage>(body).await
}

/// `/v1/fatigue-damage`.
pub struct FatigueDamage;

/// A method's estimate over `duration`.
fn estimate(rate: f64, duration: f64) -> Estimate {
    Estimate {
        damage: rate * duration,
        damage_rate_per_s: rate,
        life_s: (rate > 0.0).then(|| 1.0 / rate),
    }
}

impl Analysis for FatigueDamage {
    const NAME: &'static str = "fatigue-damage";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/damage", "damage"),
        ("/life_s", "life [s]"),
        ("/damage_from", "from"),
        ("/rms", "rms stress [Pa]"),
        ("/irregularity_factor", "irregularity factor α₂"),
    ];
    const TABLES: bool = true;
    const NO_TABLE: &'static str = "a PSD's answer has no table: a record's has its cycles";
    const MIN_BODY_BYTES: usize = crate::api::config::RECORD_MAX_BODY_BYTES;
    type Request = FatigueDamageRequest;

    fn cost(request: &FatigueDamageRequest) -> u64 {
        match (&request.psd, &request.record) {
            (Some(p), _) => p.frequencies.0.len() as u64,
            // The count, and the Welch PSD (its segments pass over the record about twice).
            (None, Some(rec)) => 4 * rec.values.0.len() as u64,
            (None, None) => 1,
        }
    }

    type Answer = FatigueDamageResponse;

    fn solve(request: FatigueDamageRequest) -> Result<FatigueDamageResponse, ApiError> {
        let sn = request.sn_curve.curve();
        let (moments, duration, counted, record_duration) = match (&request.psd, &request.record) {
            (Some(p), _) => (
                fatigue::moments_linear(&p.frequencies.0, &p.values.0),
                request.duration.unwrap_or(0.0),
                None,
                None,
            ),
            (None, Some(rec)) => {
                let x = &rec.values.0;
                let own = x.len() as f64 / rec.rate;
                let cycles = fatigue::rainflow(x).ok_or_else(ApiError::internal)?;
                let psd = spectral::welch(x, rec.rate, &record::welch_defaults(x.len()))
                    .ok_or_else(ApiError::internal)?;
                (
                    fatigue::moments_linear(&psd.frequency_hz, &psd.density),
                    request.duration.unwrap_or(own),
                    Some(cycles),
                    Some(own),
                )
            }
            (None, None) => return Err(ApiError::internal()),
        };
        let s = Spectral::new(moments);
        let rates = [
            s.narrowband(&sn),
            s.wirsching_light(&sn),
            s.tovo_benasciutti(&sn),
            s.dirlik(&sn),
            s.zhao_baker(&sn),
        ];
        let (rainflow_rate, table) = match (&counted, record_duration) {
            (Some(cycles), Some(own)) => {
                let damage: f64 = cycles
                    .iter()
                    .map(|c| sn.damage(c.range / 2.0, c.count))
                    .sum();
                let table = CycleTable {
                    range: cycles.iter().map(|c| c.range).collect(),
                    mean: cycles.iter().map(|c| c.mean).collect(),
                    count: cycles.iter().map(|c| c.count).collect(),
                };
                (Some(damage / own), Some(table))
            }
            _ => (None, None),
        };
        let refuse = |what: &str| {
            ApiError::field(
                path(&[
                    FatigueDamageRequest::KEYS.sn_curve,
                    SnCurveInput::KEYS.reference_stress,
                ]),
                format!(
                    "the {what} is beyond doubles: the stresses (rms {} Pa) are too far from the \
                     reference stress for an exponent of {}",
                    short(moments[0].sqrt()),
                    short(sn.exponent)
                ),
            )
        };
        if !s.zero_crossing_rate.is_finite() || !s.peak_rate.is_finite() {
            return Err(ApiError::field(
                path(&[FatigueDamageRequest::KEYS.record]),
                "is constant: it has no cycles (no damage) and no power above 0 Hz for the \
                 spectral methods to compare",
            ));
        }
        if rates
            .iter()
            .chain(rainflow_rate.iter())
            .any(|r| !(r.is_finite() && (r * duration).is_finite()))
        {
            return Err(refuse("damage"));
        }
        let rate = rainflow_rate.unwrap_or(rates[3]);
        Ok(FatigueDamageResponse {
            duration_s: duration,
            damage: rate * duration,
            damage_rate_per_s: rate,
            life_s: (rate > 0.0).then(|| 1.0 / rate),
            damage_from: if rainflow_rate.is_some() {
                "rainflow"
            } else {
                METHODS[3]
            },
            moments: Moments {
                m0: moments[0],
                m1: moments[1],
                m2: moments[2],
                m4: moments[3],
            },
            rms: moments[0].sqrt(),
            zero_crossing_rate_hz: s.zero_crossing_rate,
            peak_rate_hz: s.peak_rate,
            irregularity_factor: s.alpha2,
            methods: Methods {
                narrowband: estimate(rates[0], duration),
                wirsching_light: estimate(rates[1], duration),
                tovo_benasciutti: estimate(rates[2], duration),
                dirlik: estimate(rates[3], duration),
                zhao_baker: estimate(rates[4], duration),
            },
            recommended: METHODS[3],
            cycles: table,
            record_duration_s: record_duration,
        })
    }

    fn json(answer: FatigueDamageResponse, _: crate::api::ctx::Slot) -> Result<Response, ApiError> {
        let floats = 3 * answer.cycles.as_ref().map_or(0, |c| c.range.len());
        json_response_sized(&answer, floats)
    }

    fn table(answer: FatigueDamageResponse) -> Option<Table> {
        let c = answer.cycles?;
        Some(Table {
            header: vec!["range_pa", "mean_pa", "count"],
            columns: vec![
                Cells::Numbers(c.range),
                Cells::Numbers(c.mean),
                Cells::Numbers(c.count),
            ],
        })
    }
}
