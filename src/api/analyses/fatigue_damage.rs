//! `POST /v1/fatigue-damage`: damage and life from a stress PSD or a stress record.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::record;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, Named, Names, path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::solver::cancel::Stopped;
use crate::solver::cycles::{self, Correction};
use crate::solver::fatigue::{self, SnCurve, Spectral, SpectralError};
use crate::solver::{Param, spectral};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

/// What S is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "StressName",
    description = "What S of the S–N curve is: a cycle's `amplitude` (half its range), or its `range`."
)]
pub enum StressKind {
    /// A cycle's amplitude.
    Amplitude,
    /// A cycle's range (twice its amplitude).
    Range,
}

/// The spectral methods, in the answer's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "MethodName",
    description = "A spectral method of fatigue damage."
)]
pub enum Method {
    /// The narrow-band (Rayleigh) approximation.
    Narrowband,
    /// Wirsching–Light's correction of it.
    WirschingLight,
    /// Tovo–Benasciutti's.
    TovoBenasciutti,
    /// Dirlik's.
    Dirlik,
    /// Zhao–Baker's.
    ZhaoBaker,
}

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
    #[schema(example = "amplitude", value_type = Option<StressKind>)]
    pub stress: StressKind,
}

impl SnCurveInput {
    /// The curve in the amplitude basis, or its refusal recorded at the field it names.
    fn curve(&self, r: &mut Reader, at: &str) -> Option<SnCurve> {
        let amplitude = match self.stress {
            StressKind::Amplitude => self.reference_stress,
            StressKind::Range => self.reference_stress / 2.0,
        };
        SnCurve::new(self.exponent, amplitude, self.reference_cycles)
            .map_err(|e| {
                let k = Self::KEYS;
                let key = match e.param() {
                    Param::FatigueExponent => k.exponent,
                    Param::ReferenceCycles => k.reference_cycles,
                    _ => k.reference_stress,
                };
                r.error(pointer(at, key), e.to_string());
            })
            .ok()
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
            r.error(
                item(k.values, i),
                format!("must not be negative (a density), got {}", num(g[i])),
            );
        }
    }
}

/// A stress history, evenly sampled (its clock as a sample rate or as its times).
#[request(into = StressRecord)]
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
    /// The stresses, Pa (numbers, or strings such as "120 MPa"): at least 2 (a block sequence
    /// typed in is counted too; the spectral comparison needs 16), up to the service's
    /// `MAX_SERIES_POINTS`.
    #[field(quantity = PRESSURE, limit = max_series_points, required = "the stresses", record)]
    #[schema(example = json!(["10 MPa", "-40 MPa", "25 MPa"]), value_type = Vec<Qty>)]
    pub values: Column,
}

/// A stress record as the count takes it: its stresses (Pa, at least 2) and its sample rate.
pub struct StressRecord {
    /// The stresses, Pa.
    pub values: Vec<f64>,
    /// fs, Hz (> 0).
    pub rate: f64,
}

impl StressRecordInput {
    /// Enough samples, as many times, evenly spaced: the record and its clock.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<StressRecord> {
        let (k, n) = (Self::KEYS, self.values.0.len());
        if n < 2 {
            r.error(
                pointer(at, k.values),
                format!("needs at least 2 stresses to count, got {n}"),
            );
            return None;
        }
        let times = self.times.as_ref().map(|t| t.0.as_slice());
        let rate = record::clock(r, (at, k.times), self.sample_rate, times, n)?;
        Some(StressRecord {
            values: self.values.0,
            rate,
        })
    }
}

/// The mean-stress corrections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "MeanStressCorrection",
    description = "How a cycle's mean is taken into account: `goodman` S_a/(1 − S_m/S_u), `gerber` S_a/(1 − (S_m/S_u)²), `soderberg` S_a/(1 − S_m/S_y), `swt` √(S_max·S_a), `morrow` S_a/(1 − S_m/σ_f')."
)]
pub enum CorrectionKind {
    Goodman,
    Gerber,
    Soderberg,
    Swt,
    Morrow,
}

/// A mean-stress correction of each counted cycle (a record's), and the strength it takes.
#[request(into = MeanStress)]
#[derive(ToSchema)]
pub struct MeanStressInput {
    /// `goodman` (S_u), `gerber` (S_u), `soderberg` (S_y), `swt` (none) or `morrow` (σ_f').
    #[field(required = "goodman, gerber, soderberg, swt or morrow")]
    #[schema(example = "goodman", value_type = CorrectionKind)]
    pub correction: CorrectionKind,
    /// S_u, Pa (or "600 MPa"): for `goodman` and `gerber`.
    /// Example: `"600 MPa"`.
    #[field(quantity = PRESSURE, above = 0)]
    pub ultimate_strength: Option<f64>,
    /// S_y, Pa: for `soderberg`.
    /// Example: `"400 MPa"`.
    #[field(quantity = PRESSURE, above = 0)]
    pub yield_strength: Option<f64>,
    /// σ_f', the fatigue strength coefficient, Pa: for `morrow`.
    /// Example: `"900 MPa"`.
    #[field(quantity = PRESSURE, above = 0)]
    pub fatigue_strength_coefficient: Option<f64>,
}

/// A mean-stress correction as the count takes it.
pub struct MeanStress(Correction);

impl MeanStressInput {
    /// The strength the correction takes, and none it does not.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<MeanStress> {
        let k = Self::KEYS;
        let given = [
            (k.ultimate_strength, self.ultimate_strength),
            (k.yield_strength, self.yield_strength),
            (
                k.fatigue_strength_coefficient,
                self.fatigue_strength_coefficient,
            ),
        ];
        let (takes, name) = match self.correction {
            CorrectionKind::Goodman | CorrectionKind::Gerber => (Some(k.ultimate_strength), "S_u"),
            CorrectionKind::Soderberg => (Some(k.yield_strength), "S_y"),
            CorrectionKind::Morrow => (Some(k.fatigue_strength_coefficient), "σ_f'"),
            CorrectionKind::Swt => (None, ""),
        };
        let correction = self.correction.name();
        for (key, value) in given {
            if value.is_some() && Some(key) != takes {
                r.error(
                    pointer(at, key),
                    format!(
                        "{correction} does not take it{}",
                        takes.map_or(String::new(), |t| format!(": it takes {t}"))
                    ),
                );
            }
        }
        let strength = match takes {
            Some(key) => {
                let value = given.iter().find(|(k, _)| *k == key).and_then(|(_, v)| *v);
                let Some(v) = value else {
                    r.error(
                        pointer(at, key),
                        format!("required with {correction}: {name}, Pa (or \"600 MPa\")"),
                    );
                    return None;
                };
                v
            }
            None => 0.0,
        };
        Some(MeanStress(match self.correction {
            CorrectionKind::Goodman => Correction::Goodman { ultimate: strength },
            CorrectionKind::Gerber => Correction::Gerber { ultimate: strength },
            CorrectionKind::Soderberg => Correction::Soderberg {
                yield_strength: strength,
            },
            CorrectionKind::Morrow => Correction::Morrow {
                coefficient: strength,
            },
            CorrectionKind::Swt => Correction::Swt,
        }))
    }
}

/// The bins of a rainflow matrix.
#[request]
#[derive(ToSchema)]
pub struct MatrixInput {
    /// Range bins, equal, from 0 to the largest range counted.
    #[field(min = 1, max = 1000, default = 32)]
    #[schema(example = 32, value_type = Option<u64>)]
    pub range_bins: u64,
    /// Mean bins, equal, from the least mean counted to the largest.
    #[field(min = 1, max = 1000, default = 32)]
    #[schema(example = 32, value_type = Option<u64>)]
    pub mean_bins: u64,
}

/// Request of `POST /v1/fatigue-damage`.
#[request(into = FatigueDamageInput, one_of(input = StressInput))]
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
    pub record: Option<StressRecord>,
    /// The exposure, s (or "10 h"): required with a PSD; with a record, the damage is scaled
    /// from the record's own length (n/fs) to it.
    /// Example: `"1 h"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// With a record: each counted cycle's amplitude replaced by the fully reversed one that
    /// does the same damage, before Miner's sum.
    pub mean_stress: Option<MeanStress>,
    /// With a record: its cycles binned by range and mean (`rainflow_matrix`).
    pub matrix: Option<MatrixInput>,
}

/// A fatigue-damage request as its answer takes it: the curve, and the stress with its
/// exposure.
pub struct FatigueDamageInput {
    sn: SnCurve,
    stress: Stress,
    mean_stress: Option<Correction>,
    /// (range bins, mean bins).
    matrix: Option<(usize, usize)>,
}

/// The stress, and the exposure its damage is over.
enum Stress {
    /// A PSD, over `duration` seconds.
    Psd { psd: StressPsdInput, duration: f64 },
    /// A record, its damage scaled to `duration` seconds when given (else over its own length).
    Record {
        record: StressRecord,
        duration: Option<f64>,
    },
}

impl FatigueDamageRequest {
    /// The curve, and a PSD with its exposure (which it needs) or a record.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<FatigueDamageInput> {
        let sn = self.sn_curve.curve(r, &path(&[Self::KEYS.sn_curve]));
        let stress = match self.input {
            StressInput::Psd(_) if self.mean_stress.is_some() || self.matrix.is_some() => {
                let key = if self.mean_stress.is_some() {
                    Self::KEYS.mean_stress
                } else {
                    Self::KEYS.matrix
                };
                r.error(
                    path(&[key]),
                    "takes counted cycles: give a stress record, not a PSD (a PSD has no mean \
                     and no cycles to count)",
                );
                return None;
            }
            StressInput::Psd(psd) => {
                let Some(duration) = self.duration else {
                    r.error(
                        path(&[Self::KEYS.duration]),
                        "required with a psd: the exposure, s (or \"10 h\")",
                    );
                    return None;
                };
                Stress::Psd { psd, duration }
            }
            StressInput::Record(record) => Stress::Record {
                record,
                duration: self.duration,
            },
        };
        Some(FatigueDamageInput {
            sn: sn?,
            stress,
            mean_stress: self.mean_stress.map(|m| m.0),
            matrix: self
                .matrix
                .map(|m| (m.range_bins as usize, m.mean_bins as usize)),
        })
    }
}

/// m₀, m₁, m₂, m₄ (f in Hz).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Moments {
    /// m₀ = ∫G df, Pa² (the variance).
    #[schema(example = 2.5e15)]
    #[unit("Pa^2")]
    pub m0: f64,
    /// m₁ = ∫f·G df, Hz·Pa².
    #[schema(example = 6.8e17)]
    #[unit("Hz*Pa^2")]
    pub m1: f64,
    /// m₂ = ∫f²·G df, Hz²·Pa².
    #[schema(example = 2.1e20)]
    #[unit("Hz^2*Pa^2")]
    pub m2: f64,
    /// m₄ = ∫f⁴·G df, Hz⁴·Pa².
    #[schema(example = 2.7e25)]
    #[unit("Hz^4*Pa^2")]
    pub m4: f64,
}

/// One method's estimate.
#[answer]
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Estimate {
    /// Palmgren–Miner damage over the duration (1 is failure).
    #[schema(example = 0.012)]
    #[unit("1")]
    pub damage: f64,
    /// Damage per second.
    #[schema(example = 3.3e-6)]
    #[unit("1/s")]
    pub damage_rate_per_s: f64,
    /// 1/damage rate, s; `null` when there is no damage.
    #[schema(example = 3.0e5)]
    #[unit("s")]
    pub life_s: Option<f64>,
}

/// The five spectral methods: each `null` where its formula leaves the range it was made for
/// (then `warnings` says why).
#[derive(Debug, Serialize, ToSchema)]
pub struct Methods {
    /// Rayleigh amplitudes at ν₀ (Miles; Bendat): conservative for a wide band.
    pub narrowband: Option<Estimate>,
    /// Wirsching & Light (1980), an empirical reduction ρ of the narrow band; `null` for an
    /// exponent outside 1.464 < k < 28.06, where ρ is no reduction factor (a_k = 0.926 −
    /// 0.033k ≤ 0 or b_k = 1.587k − 2.323 ≤ 0: past k ≈ 28 it gives a negative damage).
    pub wirsching_light: Option<Estimate>,
    /// Tovo (2002), Benasciutti & Tovo (2005), second method; `null` where its λ is not
    /// positive.
    pub tovo_benasciutti: Option<Estimate>,
    /// Dirlik (1985): the closest to rainflow counting in most comparisons; `null` where its
    /// amplitude density gives no positive damage.
    pub dirlik: Option<Estimate>,
    /// Zhao & Baker (1992), first method; `null` where its Weibull weight gives no positive
    /// damage (a very wide band).
    pub zhao_baker: Option<Estimate>,
}

/// The counted cycles of a record, one row per cycle or half cycle, in the order they close.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct CycleTable {
    /// Its range, Pa.
    #[schema(example = json!([3e7, 4e7, 4e7]))]
    #[unit("Pa")]
    pub range: Vec<f64>,
    /// Its mean, Pa.
    #[schema(example = json!([-5e6, -1e6, 1e6]))]
    #[unit("Pa")]
    pub mean: Vec<f64>,
    /// 1 (a cycle) or 0.5 (a half cycle of the residue).
    #[schema(example = json!([0.5, 0.5, 1.0]))]
    #[unit("1")]
    pub count: Vec<f64>,
    /// With `mean_stress`: the fully reversed amplitude each cycle is counted as, Pa; else
    /// `null`.
    #[schema(example = json!([1.6e7, 2.0e7, 2.1e7]))]
    #[unit("Pa")]
    pub equivalent_amplitude: Option<Vec<f64>>,
}

/// A record's counted cycles by range (rows) and mean (columns).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RainflowMatrix {
    /// The range bins' edges, Pa: equal bins from 0 to the largest range counted; a range on
    /// an inner edge is in the bin above it, the largest in the last (numpy's `histogram`
    /// rule).
    #[schema(example = json!([0.0, 2e7, 4e7]))]
    #[unit("Pa")]
    pub range_edges: Vec<f64>,
    /// The mean bins' edges, Pa: equal bins from the least mean counted to the largest.
    #[schema(example = json!([-5e6, -2e6, 1e6]))]
    #[unit("Pa")]
    pub mean_edges: Vec<f64>,
    /// `counts[i][j]`: the cycles with range in bin i and mean in bin j, half cycles as 0.5.
    #[schema(example = json!([[0.5, 0.0], [0.5, 1.0]]))]
    #[unit("1")]
    pub counts: Vec<Vec<f64>>,
}

/// Response of `POST /v1/fatigue-damage`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FatigueDamageResponse {
    /// The exposure the damages are over, s.
    #[schema(example = 3600.0)]
    #[unit("s")]
    pub duration_s: f64,
    /// The damage over the duration: a record's rainflow count (Miner), a PSD's recommended
    /// method (Dirlik; the narrow band where Dirlik gives none). 0 where it is below the
    /// doubles (under about 1e-308: `warnings` says so).
    #[schema(example = 0.012)]
    #[unit("1")]
    pub damage: f64,
    /// Damage per second.
    #[schema(example = 3.3e-6)]
    #[unit("1/s")]
    pub damage_rate_per_s: f64,
    /// 1/damage rate, s; `null` without damage, or where it is beyond the doubles.
    #[schema(example = 3.0e5)]
    #[unit("s")]
    pub life_s: Option<f64>,
    /// Where `damage` comes from: `rainflow` (a record), `dirlik` or `narrowband` (a PSD).
    #[schema(example = "dirlik")]
    pub damage_from: &'static str,
    /// The moments of the PSD (for a record: of its Welch PSD, the spectral-density
    /// defaults), linear between its points; `null` for a record that has no spectrum to
    /// compare (shorter than 16 samples, constant, or with moments beyond the doubles:
    /// `warnings` says which).
    pub moments: Option<Moments>,
    /// √m₀, Pa; `null` with the moments.
    #[schema(example = 5.0e7)]
    #[unit("Pa")]
    pub rms: Option<f64>,
    /// ν₀ = √(m₂/m₀), Hz; `null` with the moments.
    #[schema(example = 290.0)]
    #[unit("Hz")]
    pub zero_crossing_rate_hz: Option<f64>,
    /// ν_p = √(m₄/m₂), Hz; `null` with the moments.
    #[schema(example = 360.0)]
    #[unit("Hz")]
    pub peak_rate_hz: Option<f64>,
    /// α₂ = m₂/√(m₀m₄) = ν₀/ν_p; `null` with the moments.
    #[schema(example = 0.8)]
    #[unit("1")]
    pub irregularity_factor: Option<f64>,
    /// The spectral methods' estimates; `null` with the moments.
    pub methods: Option<Methods>,
    /// The method to use: `dirlik`.
    #[schema(example = "dirlik", value_type = Method)]
    pub recommended: &'static str,
    /// A record's counted cycles; `null` for a PSD.
    pub cycles: Option<CycleTable>,
    /// The mean-stress correction applied to the count: `goodman`, `gerber`, `soderberg`,
    /// `swt`, `morrow`; `null` without one.
    #[schema(example = json!(null))]
    pub mean_stress_correction: Option<&'static str>,
    /// With `matrix`, the rainflow matrix of the count; else `null`.
    pub rainflow_matrix: Option<RainflowMatrix>,
    /// The record's own length n/fs, s; `null` for a PSD.
    #[schema(example = 10.0)]
    #[unit("s")]
    pub record_duration_s: Option<f64>,
    /// What the numbers cannot say: a method left out and why, a damage or life beyond the
    /// doubles, a record too short for its spectrum.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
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

/// Each cycle's S_eq under `correction`, or a 422 at the strength naming the first cycle
/// beyond the material.
fn corrected(correction: Correction, counted: &[fatigue::Cycle]) -> Result<Vec<f64>, ApiError> {
    cycles::equivalent(correction, counted.iter().map(|c| (c.range, c.mean))).map_err(|b| {
        let k = MeanStressInput::KEYS;
        let key = match correction {
            Correction::Soderberg { .. } => k.yield_strength,
            Correction::Morrow { .. } => k.fatigue_strength_coefficient,
            _ => k.ultimate_strength,
        };
        ApiError::field(
            path(&[FatigueDamageRequest::KEYS.mean_stress, key]),
            format!(
                "counted cycle {} (mean {} Pa, amplitude {} Pa) has its mean at or beyond {} Pa: \
                 it fails statically, and {} has no fatigue amplitude for it",
                b.index,
                short(b.mean),
                short(b.amplitude),
                short(b.strength),
                correction.name()
            ),
        )
    })
}

/// The fewest samples of a record whose spectrum is compared (the spectral density's least).
pub const MIN_SPECTRUM_SAMPLES: usize = 16;

/// ln of the largest double: past it a damage, a rate or a life is no double.
const LN_MAX: f64 = 709.782_712_893_384;

/// A method's estimate over `duration`, from the logarithm of its damage rate: `None` (with
/// the reason in `warnings`) where the method has none; a life beyond the doubles is `null`,
/// a rate or damage below them 0 (said in `warnings`); a rate or damage above them is refused.
fn estimate(
    name: &str,
    ln_rate: Result<f64, String>,
    duration: f64,
    warnings: &mut Vec<String>,
) -> Result<Option<Estimate>, ApiError> {
    match ln_rate {
        Ok(ln_rate) => Ok(Some(estimated(name, ln_rate, duration, warnings)?)),
        Err(why) => {
            warnings.push(format!("{name}: null: {why}"));
            Ok(None)
        }
    }
}

fn estimated(
    name: &str,
    ln_rate: f64,
    duration: f64,
    warnings: &mut Vec<String>,
) -> Result<Estimate, ApiError> {
    let k = FatigueDamageRequest::KEYS;
    let ln_damage = ln_rate + duration.ln();
    if ln_rate > LN_MAX {
        return Err(ApiError::field(
            path(&[k.sn_curve, SnCurveInput::KEYS.reference_stress]),
            format!(
                "the damage rate ({name}) is e^{} per second, beyond the doubles: the stresses are \
                 too far above the reference stress for this exponent",
                short(ln_rate)
            ),
        ));
    }
    if ln_damage > LN_MAX {
        return Err(ApiError::field(
            path(&[k.duration]),
            format!(
                "the damage over it ({name}) is e^{}, beyond the doubles: a shorter exposure",
                short(ln_damage)
            ),
        ));
    }
    // Below the doubles: 0, and said (exp underflows to 0 there, or to a subnormal that has
    // lost its digits).
    let tiny = -708.0;
    if ln_damage < tiny || ln_rate < tiny {
        warnings.push(format!(
            "{name}: the damage is e^{} (about 1e{}), below the doubles: given as 0",
            short(ln_damage),
            short((ln_damage / std::f64::consts::LN_10).floor())
        ));
    }
    let of = |ln: f64| if ln < tiny { 0.0 } else { ln.exp() };
    let life = (-ln_rate <= LN_MAX).then(|| (-ln_rate).exp());
    if life.is_none() && ln_rate.is_finite() {
        warnings.push(format!(
            "{name}: the life is e^{} s, beyond the doubles: null",
            short(-ln_rate)
        ));
    }
    Ok(Estimate {
        damage: of(ln_damage),
        damage_rate_per_s: of(ln_rate),
        life_s: life,
    })
}

/// The spectral side of an answer: the moments, the rates, the five methods; `Err` with the
/// reason when the PSD has none.
struct SpectralSide {
    moments: Moments,
    rms: f64,
    spectral: Spectral,
    /// The narrow band's estimate, which every spectrum has (`methods.narrowband` too).
    narrowband: Estimate,
    methods: Methods,
}

/// What [`spectral_side`] could not give, and the field to blame for a PSD.
enum NoSpectrum {
    /// The PSD holds no power.
    NoPower,
    /// Its power lies at 0 Hz only.
    NoRates,
    /// The moment m_i (0, 1, 2, 4) leaves the doubles: about 10^`exponent`.
    Beyond { moment: u32, exponent: f64 },
}

impl NoSpectrum {
    fn said(&self) -> String {
        match self {
            NoSpectrum::NoPower => "holds no power (a PSD needs a band where it is greater \
                                    than 0)"
                .into(),
            NoSpectrum::NoRates => "has its power at 0 Hz only: no rate of zero crossings or \
                                    peaks"
                .into(),
            NoSpectrum::Beyond { moment, exponent } => format!(
                "has m{moment} = ∫f^{moment}·G df of about 1e{exponent} Hz^{moment}·Pa², beyond \
                 the doubles the answer carries it in (frequencies in Hz of the stress's own \
                 band keep it within them)"
            ),
        }
    }
}

fn spectral_side(
    f: &[f64],
    g: &[f64],
    sn: &SnCurve,
    duration: f64,
    warnings: &mut Vec<String>,
) -> Result<Result<SpectralSide, NoSpectrum>, ApiError> {
    let m = fatigue::Moments::linear(f, g);
    let spectral = match Spectral::new(m) {
        Ok(s) => s,
        Err(SpectralError::NoPower) => return Ok(Err(NoSpectrum::NoPower)),
        Err(SpectralError::NoRates) => return Ok(Err(NoSpectrum::NoRates)),
    };
    let mut values = [0.0; 4];
    for (j, (i, v)) in [0, 1, 2, 4].into_iter().zip(values.iter_mut()).enumerate() {
        match m.value(j).filter(|x| *x > 0.0) {
            Some(x) => *v = x,
            None => {
                let exponent = (m.0[j].ln() / std::f64::consts::LN_10).round();
                return Ok(Err(NoSpectrum::Beyond {
                    moment: i,
                    exponent,
                }));
            }
        }
    }
    // Why a method gives nothing, in the words of its range.
    let none = || {
        format!(
            "its formula gives no positive damage for this spectrum (α₁ = {}, α₂ = {})",
            short(spectral.alpha1),
            short(spectral.alpha2)
        )
    };
    let wl = spectral.wirsching_light(sn).ok_or_else(|| {
        format!(
            "its correction ρ is a reduction factor only for exponents 1.464 < k < 28.06, \
             and k is {}",
            short(sn.exponent())
        )
    });
    let narrowband = estimated(
        Method::Narrowband.name(),
        spectral.narrowband(sn),
        duration,
        warnings,
    )?;
    let methods = Methods {
        narrowband: Some(narrowband.clone()),
        wirsching_light: estimate(Method::WirschingLight.name(), wl, duration, warnings)?,
        tovo_benasciutti: estimate(
            Method::TovoBenasciutti.name(),
            spectral.tovo_benasciutti(sn).ok_or_else(none),
            duration,
            warnings,
        )?,
        dirlik: estimate(
            Method::Dirlik.name(),
            spectral.dirlik(sn).ok_or_else(none),
            duration,
            warnings,
        )?,
        zhao_baker: estimate(
            Method::ZhaoBaker.name(),
            spectral.zhao_baker(sn).ok_or_else(none),
            duration,
            warnings,
        )?,
    };
    Ok(Ok(SpectralSide {
        moments: Moments {
            m0: values[0],
            m1: values[1],
            m2: values[2],
            m4: values[3],
        },
        rms: spectral.rms().unwrap_or(values[0].sqrt()),
        spectral,
        narrowband,
        methods,
    }))
}

/// The spectral methods on a record's own Welch PSD, for comparison, where the record has
/// one: rainflow counts without it. A comparison, not the answer: what it cannot give is left
/// out and said in `warnings`, never a refusal of the count.
fn record_side(
    record: &StressRecord,
    sn: &SnCurve,
    duration: f64,
    warnings: &mut Vec<String>,
) -> Result<Option<SpectralSide>, ApiError> {
    let x = &record.values;
    if x.len() < MIN_SPECTRUM_SAMPLES {
        warnings.push(format!(
            "the record's {} samples are too few for the spectral comparison (it needs \
             {MIN_SPECTRUM_SAMPLES}): the methods and moments are null",
            x.len()
        ));
        return Ok(None);
    }
    let psd = match spectral::welch(x, record.rate, &record::welch_defaults(x.len())) {
        Ok(psd) => psd,
        Err(spectral::RecordError::Stopped) => return Err(Stopped.into()),
        Err(e) => {
            warnings.push(format!("the record has no Welch PSD: {e}"));
            return Ok(None);
        }
    };
    let mut said = Vec::new();
    let compared = match spectral_side(&psd.frequency_hz, &psd.density, sn, duration, &mut said) {
        Ok(Ok(side)) => {
            warnings.append(&mut said);
            Some(side)
        }
        Ok(Err(why)) => {
            warnings.push(format!("the record's Welch PSD {}", why.said()));
            None
        }
        Err(e) => {
            warnings.push(e.problem().detail.clone());
            None
        }
    };
    if compared.is_none() {
        warnings
            .push("the spectral comparison is left out: its methods and moments are null".into());
    }
    Ok(compared)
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
    const NO_FIGURE: &'static str = "fatigue-damage draws no figure: a record's counted cycles \
                                     are its table (format=csv or format=arrow)";
    const MIN_BODY_BYTES: usize = crate::api::config::RECORD_MAX_BODY_BYTES;
    type Request = FatigueDamageRequest;

    fn cost(request: &FatigueDamageInput) -> u64 {
        match &request.stress {
            Stress::Psd { psd, .. } => psd.frequencies.0.len() as u64,
            // The count, and the Welch PSD (its segments pass over the record about twice).
            Stress::Record { record, .. } => {
                let bins = request.matrix.map_or(0, |(r, m)| r * m) as u64;
                4 * record.values.len() as u64 + bins
            }
        }
    }

    type Answer = FatigueDamageResponse;

    fn solve(request: FatigueDamageInput) -> Result<FatigueDamageResponse, ApiError> {
        let FatigueDamageInput {
            sn,
            stress,
            mean_stress,
            matrix: bins,
        } = request;
        let keys = FatigueDamageRequest::KEYS;
        let mut warnings = Vec::new();
        let mut matrix = None;
        // A record's damage is its count; a PSD's Dirlik's, or the narrow band's where Dirlik
        // gives none.
        let (duration, side, chosen, from, table, record_duration) = match stress {
            Stress::Psd { psd, duration } => {
                let side = match spectral_side(
                    &psd.frequencies.0,
                    &psd.values.0,
                    &sn,
                    duration,
                    &mut warnings,
                )? {
                    Ok(side) => side,
                    Err(why) => {
                        let at = match why {
                            NoSpectrum::NoPower => StressPsdInput::KEYS.values,
                            _ => StressPsdInput::KEYS.frequencies,
                        };
                        return Err(ApiError::field(path(&[keys.psd, at]), why.said()));
                    }
                };
                let (chosen, from) = match &side.methods.dirlik {
                    Some(d) => (d.clone(), Method::Dirlik.name()),
                    None => (side.narrowband.clone(), Method::Narrowband.name()),
                };
                (duration, Some(side), chosen, from, None, None)
            }
            Stress::Record {
                record,
                duration: exposure,
            } => {
                let x = &record.values;
                let own = x.len() as f64 / record.rate;
                let duration = exposure.unwrap_or(own);
                let cycles = fatigue::rainflow(x)?;
                let equivalent = match mean_stress {
                    Some(c) => Some(corrected(c, &cycles)?),
                    None => None,
                };
                // The count's damage over the record, then per second and over the exposure:
                // over the record's own length exactly the count's (the rate cancels).
                let ln_counted = match &equivalent {
                    Some(amplitudes) => {
                        let as_counted: Vec<fatigue::Cycle> = cycles
                            .iter()
                            .zip(amplitudes)
                            .map(|(c, a)| fatigue::Cycle {
                                range: 2.0 * a,
                                ..*c
                            })
                            .collect();
                        sn.ln_damage(&as_counted)
                    }
                    None => sn.ln_damage(&cycles),
                };
                let mut counted =
                    estimated("rainflow", ln_counted - own.ln(), duration, &mut warnings)?;
                if exposure.is_none() && ln_counted.is_finite() {
                    counted.damage = if ln_counted < -708.0 {
                        0.0
                    } else {
                        ln_counted.exp()
                    };
                }
                let side = record_side(&record, &sn, duration, &mut warnings)?;
                if let (Some(c), Some(_)) = (mean_stress, &side) {
                    warnings.push(format!(
                        "the spectral methods see the record's PSD, which has no mean: their \
                         estimates are not corrected ({}); compare them with the uncorrected \
                         count",
                        c.name()
                    ));
                }
                matrix = bins.map(|(rows, columns)| {
                    let counted: Vec<(f64, f64, f64)> =
                        cycles.iter().map(|c| (c.range, c.mean, c.count)).collect();
                    let m = cycles::matrix(&counted, rows, columns);
                    RainflowMatrix {
                        range_edges: m.range_edges,
                        mean_edges: m.mean_edges,
                        counts: m.counts,
                    }
                });
                let table = CycleTable {
                    range: cycles.iter().map(|c| c.range).collect(),
                    mean: cycles.iter().map(|c| c.mean).collect(),
                    count: cycles.iter().map(|c| c.count).collect(),
                    equivalent_amplitude: equivalent,
                };
                (duration, side, counted, "rainflow", Some(table), Some(own))
            }
        };
        let rates = side.as_ref().map(|s| {
            (
                s.rms,
                s.spectral.zero_crossing_rate,
                s.spectral.peak_rate,
                s.spectral.alpha2,
            )
        });
        let (moments, methods) = side.map(|s| (s.moments, s.methods)).unzip();
        Ok(FatigueDamageResponse {
            duration_s: duration,
            damage: chosen.damage,
            damage_rate_per_s: chosen.damage_rate_per_s,
            life_s: chosen.life_s,
            damage_from: from,
            rms: rates.map(|r| r.0),
            zero_crossing_rate_hz: rates.map(|r| r.1),
            peak_rate_hz: rates.map(|r| r.2),
            irregularity_factor: rates.map(|r| r.3),
            moments,
            methods,
            recommended: Method::Dirlik.name(),
            cycles: table,
            mean_stress_correction: mean_stress.map(Correction::name),
            rainflow_matrix: matrix,
            record_duration_s: record_duration,
            warnings,
        })
    }

    fn json(answer: FatigueDamageResponse, _: crate::api::ctx::Slot) -> Result<Response, ApiError> {
        let floats = 3 * answer.cycles.as_ref().map_or(0, |c| c.range.len());
        json_response_sized(&answer, floats)
    }

    fn table(answer: FatigueDamageResponse) -> Option<Table> {
        let c = answer.cycles?;
        let mut header = vec!["range_pa", "mean_pa", "count"];
        let mut columns = vec![
            Cells::Numbers(c.range),
            Cells::Numbers(c.mean),
            Cells::Numbers(c.count),
        ];
        if let Some(a) = c.equivalent_amplitude {
            header.push("equivalent_amplitude_pa");
            columns.push(Cells::Numbers(a));
        }
        Some(Table { header, columns })
    }
}
