//! `POST /v1/base-excitation`: steady state under harmonic base motion y = Y·cos(Ωt).

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::{Spacing, Sweep, SweepInput, SweepPlot};
use crate::api::inputs::system::{self, Properties, SystemInput, natural_frequency_of};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Curves, Figure, Values, system_caption};
use crate::solver::Param;
use crate::solver::Sdof;
use crate::solver::harmonic::{
    base_curves, base_phase_lag, base_resonance, damping_range_for_transmissibility,
    least_damping_for_relative, relative_ratios, steady_state,
};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::{SQRT_2, TAU};
use utoipa::ToSchema;

/// Harmonic base motion, by displacement or by acceleration amplitude.
#[request(one_of(given = BaseAmplitude))]
#[derive(ToSchema)]
pub struct BaseInput {
    /// Base displacement amplitude Y, m; or "1 mm", "0.05 in". Give this or `acceleration`.
    /// Example: `"1 mm"`.
    #[field(quantity = LENGTH, above = 0, one_of = "given")]
    pub amplitude: Option<f64>,
    /// Base acceleration amplitude Ω²·Y, m/s²; or "0.25 g", "100 in/s^2".
    /// Example: `"0.25 g"`.
    #[field(quantity = ACCELERATION, above = 0, one_of = "given")]
    pub acceleration: Option<f64>,
    /// Frequency of the motion; a number is in Hz (or "3600 rpm").
    /// Example: `"3600 rpm"`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub frequency: f64,
}

/// A sinusoidal road profile driven over at constant speed: frequency = speed / wavelength.
#[request]
#[derive(ToSchema)]
pub struct RoadInput {
    /// Amplitude of the profile Y, m; or "30 mm".
    /// Example: `"30 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "the profile amplitude")]
    pub amplitude: f64,
    /// Wavelength of the profile, m; or "6 m", "20 ft".
    /// Example: `"6 m"`.
    #[field(quantity = LENGTH, above = 0, required = "the wavelength")]
    pub wavelength: f64,
    /// Vehicle speed, m/s; or "60 km/h", "40 mph".
    /// Example: `"60 km/h"`.
    #[field(quantity = VELOCITY, above = 0, required = "the speed")]
    pub speed: f64,
}

/// A limit on the mass's motion at the driving frequency: give exactly one.
#[request(one_of(limit = MassLimit))]
#[derive(ToSchema)]
pub struct BaseLimitInput {
    /// Largest absolute acceleration amplitude of the mass, m/s²; or "0.5 g".
    /// Example: `"0.5 g"`.
    #[field(quantity = ACCELERATION, above = 0, one_of = "limit")]
    pub acceleration: Option<f64>,
    /// Largest absolute displacement amplitude of the mass, m; or "2 mm".
    /// Example: `"2 mm"`.
    #[field(quantity = LENGTH, above = 0, one_of = "limit")]
    pub displacement: Option<f64>,
    /// Largest relative deflection amplitude |x − y| (across spring and damper), m.
    /// Example: `"5 mm"`.
    #[field(quantity = LENGTH, above = 0, one_of = "limit")]
    pub relative_displacement: Option<f64>,
}

/// Request of `POST /v1/base-excitation`: give `base` or `road`.
#[request(into = BaseExcitationInput, one_of(motion = Motion))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "0.5 kg", "stiffness": "1e5 N/m"},
    "base": {"acceleration": "0.25 g", "frequency": "3600 rpm"},
    "limit": {"acceleration": "0.5 g"}
}))]
pub struct BaseExcitationRequest {
    /// The system (k > 0, c ≥ 0).
    #[field(with = system::translational(BaseExcitation::NAME, false))]
    pub system: SystemInput,
    /// Base motion by amplitude or acceleration, and frequency.
    #[field(one_of = "motion")]
    pub base: Option<BaseInput>,
    /// Or a road profile.
    #[field(one_of = "motion")]
    pub road: Option<RoadInput>,
    /// A sweep; it holds the base displacement amplitude Y constant.
    pub sweep: Option<SweepInput>,
    /// A limit on the mass's motion (optional).
    pub limit: Option<BaseLimitInput>,
}

/// A base-excitation request as its answer takes it.
pub struct BaseExcitationInput {
    request: BaseExcitationRequest,
    /// ωn, rad/s (> 0).
    wn: f64,
    /// The base displacement amplitude Y, m.
    y: f64,
    /// The driving frequency, Hz.
    hz: f64,
    /// The limit as the solver takes it.
    limit: Option<Limit>,
}

impl BaseExcitationRequest {
    /// Y and the frequency from the base or the road; the limit; ωn.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<BaseExcitationInput> {
        let (y, hz) = match &self.motion {
            Motion::Base(b) => {
                let w = TAU * b.frequency;
                let y = match b.given {
                    BaseAmplitude::Amplitude(y) => y,
                    BaseAmplitude::Acceleration(a) => a / (w * w),
                };
                (y, b.frequency)
            }
            Motion::Road(road) => (road.amplitude, road.speed / road.wavelength),
        };
        let w = TAU * hz;
        let limit = self.limit.as_ref().map(|l| match l.limit {
            MassLimit::Acceleration(a) => Limit::Absolute(a / (w * w)),
            MassLimit::Displacement(x) => Limit::Absolute(x),
            MassLimit::RelativeDisplacement(z) => Limit::Relative(z),
        });
        let wn = natural_frequency_of(r, &self.system)?;
        Some(BaseExcitationInput {
            request: self,
            wn,
            y,
            hz,
            limit,
        })
    }
}

/// The steady state at the driving frequency.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseOutput {
    /// Frequency, Hz.
    #[schema(example = 60.0)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Frequency Ω, rad/s.
    #[schema(example = 376.99)]
    #[unit("rad/s")]
    pub frequency_rad_s: f64,
    /// r = Ω/ωn.
    #[schema(example = 0.843)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// T = X/Y = √((1+(2ζr)²)/((1−r²)²+(2ζr)²)).
    #[schema(example = 2.0)]
    #[unit("1")]
    pub transmissibility: f64,
    /// Lag of the mass behind the base, atan2(2ζr³, 1−r²+(2ζr)²), degrees, 0..180.
    #[schema(example = 21.4)]
    #[unit("deg")]
    pub phase_lag_deg: f64,
    /// Y, m.
    #[schema(example = 1.725e-5)]
    #[unit("m")]
    pub base_amplitude: f64,
    /// Ω²·Y, m/s².
    #[schema(example = 2.4517)]
    #[unit("m/s^2")]
    pub base_acceleration: f64,
    /// X = T·Y, m.
    #[schema(example = 3.45e-5)]
    #[unit("m")]
    pub absolute_amplitude: f64,
    /// Ω²·X, m/s².
    #[schema(example = 4.903)]
    #[unit("m/s^2")]
    pub absolute_acceleration: f64,
    /// Z = |x − y| amplitude = Y·r²·H, m.
    #[schema(example = 2.6e-5)]
    #[unit("m")]
    pub relative_amplitude: f64,
    /// Z/Y = r²·H.
    #[schema(example = 1.5)]
    #[unit("1")]
    pub relative_ratio: f64,
    /// Force through spring and damper, k·Z·√(1+(2ζr)²) = m·Ω²·X, N; `null` without the mass.
    #[schema(example = 2.45)]
    #[unit("N")]
    pub transmitted_force: Option<f64>,
}

/// The peak of the transmissibility.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseResonance {
    /// r = √(√(1+8ζ²) − 1)/(2ζ) (→ 1 as ζ → 0).
    #[schema(example = 0.95)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// Frequency of the peak, Hz.
    #[schema(example = 67.6)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// T at the peak; `null` when undamped (unbounded).
    #[schema(example = 2.1)]
    #[unit("1")]
    pub transmissibility: Option<f64>,
}

/// The response over the sweep, at constant base displacement Y.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseSweep {
    /// Frequencies, Hz.
    #[schema(example = json!([10.0, 50.0, 100.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// r.
    #[schema(example = json!([0.14, 0.7, 1.4]))]
    #[unit("1")]
    pub frequency_ratio: Vec<f64>,
    /// T; `null` where unbounded.
    #[schema(example = json!([1.02, 1.96, 1.0]))]
    #[unit("1")]
    pub transmissibility: Vec<Option<f64>>,
    /// X = T·Y, m; `null` where unbounded.
    #[schema(example = json!([1e-5, 2e-5, 1e-5]))]
    #[unit("m")]
    pub absolute_amplitude: Vec<Option<f64>>,
    /// Z = Y·r²·H, m; `null` where unbounded.
    #[schema(example = json!([2e-7, 1e-5, 2e-5]))]
    #[unit("m")]
    pub relative_amplitude: Vec<Option<f64>>,
    /// Lag of the mass behind the base, degrees.
    #[schema(example = json!([0.5, 10.0, 120.0]))]
    #[unit("deg")]
    pub phase_lag_deg: Vec<f64>,
}

/// The damping that meets the limit at the driving frequency.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseLimit {
    /// Whether some damping meets the limit at this frequency.
    #[schema(example = true)]
    pub achievable: bool,
    /// Whether the system as given meets it.
    #[schema(example = false)]
    pub met: bool,
    /// Least ζ that meets it (0 when any ζ up to the maximum does); `null` if not achievable.
    #[schema(example = 0.2793)]
    #[unit("1")]
    pub damping_ratio_min: Option<f64>,
    /// Greatest ζ that meets it; `null` if unbounded (below r = √2) or not achievable.
    #[schema(example = json!(null))]
    #[unit("1")]
    pub damping_ratio_max: Option<f64>,
    /// ζ_min·c_c, N·s/m; `null` without the mass.
    #[schema(example = 124.9)]
    #[unit("N*s/m")]
    pub damping_min: Option<f64>,
    /// ζ_max·c_c, N·s/m; `null` if unbounded or without the mass.
    #[schema(example = json!(null))]
    #[unit("N*s/m")]
    pub damping_max: Option<f64>,
}

/// Response of `POST /v1/base-excitation`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseExcitationResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// The steady state at the driving frequency.
    pub response: BaseOutput,
    /// The peak of the transmissibility.
    pub resonance: BaseResonance,
    /// √2: above it, T < 1 (isolation) for every ζ, and damping raises T.
    #[schema(example = json!(std::f64::consts::SQRT_2))]
    #[unit("1")]
    pub isolation_frequency_ratio: f64,
    /// The sweep; `null` when none was asked for.
    pub sweep: Option<BaseSweep>,
    /// The damping range for the limit; `null` when none was given.
    pub limit: Option<BaseLimit>,
    /// What the figure needs besides the answer: the system and the sweep's spacing.
    #[serde(skip)]
    #[schema(ignore)]
    pub plot: SweepPlot,
}

/// A limit on the mass's motion as the solution takes it.
#[derive(Debug, Clone, Copy)]
pub enum Limit {
    /// On its absolute displacement amplitude, m (an acceleration limit divided by Ω²).
    Absolute(f64),
    /// On the relative deflection amplitude |x − y|, m.
    Relative(f64),
}

/// Steady-state response to harmonic base motion.
///
/// Transmissibility, phase, absolute and relative motion and the force transmitted, with the
/// base given by displacement, by acceleration (`"0.25 g"`) or as a road profile; the peak; the
/// isolation ratio √2; and for a limit on the mass's motion, the range of damping that meets it
/// (Childs, Lecture 11, Example 3.10).
#[utoipa::path(
    post,
    path = "/v1/base-excitation",
    tag = "analyses",
    request_body(content = BaseExcitationRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The steady state, resonance, sweep and damping range. With `Accept: text/csv` (or `format=csv`): the sweep as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): transmissibility and phase against frequency as an SVG plot, the resonance and the start of isolation marked.",
         content((BaseExcitationResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn base_excitation(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<BaseExcitation>(body).await
}

/// `/v1/base-excitation`.
pub struct BaseExcitation;

impl Analysis for BaseExcitation {
    const NAME: &'static str = "base-excitation";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/properties/regime", "regime"),
        ("/response/transmissibility", "transmissibility"),
        ("/response/absolute_amplitude", "mass amplitude [m]"),
        ("/resonance/frequency_hz", "resonance [Hz]"),
    ];
    const TABLES: bool = true;
    const NO_TABLE: &'static str = "this request has no sweep";
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[
        (
            &[BaseExcitationRequest::KEYS.sweep, SweepInput::KEYS.from],
            "1 Hz",
        ),
        (
            &[BaseExcitationRequest::KEYS.sweep, SweepInput::KEYS.to],
            "200 Hz",
        ),
        (
            &[BaseExcitationRequest::KEYS.sweep, SweepInput::KEYS.spacing],
            "log",
        ),
        (
            &[BaseExcitationRequest::KEYS.sweep, SweepInput::KEYS.points],
            "400",
        ),
    ];
    type Request = BaseExcitationRequest;

    /// One evaluation and one row per frequency.
    fn cost(input: &BaseExcitationInput) -> u64 {
        input.request.sweep.as_ref().map_or(1, |s| s.points)
    }

    type Answer = BaseExcitationResponse;

    fn solve(input: BaseExcitationInput) -> Result<BaseExcitationResponse, ApiError> {
        let BaseExcitationInput {
            request,
            wn,
            y,
            hz,
            limit: solver_limit,
        } = input;
        // A log sweep is drawn on log axes.
        let log = request.sweep.is_some_and(|s| s.spacing == Spacing::Log);
        let BaseExcitationRequest {
            system: SystemInput { sdof: sys, .. },
            motion,
            sweep,
            ..
        } = request;
        // Where a refusal about the driving frequency points: what set it.
        let k = BaseExcitationRequest::KEYS;
        let frequency_field = match motion {
            Motion::Road(_) => path(&[k.road, RoadInput::KEYS.speed]),
            Motion::Base(_) => path(&[k.base, BaseInput::KEYS.frequency]),
        };
        solve(
            SweepPlot { sys, log },
            wn,
            y,
            hz,
            frequency_field,
            sweep.map(|s| s.sweep()),
            solver_limit,
        )
    }

    fn table(answer: BaseExcitationResponse) -> Option<Table> {
        let torsional = answer.plot.sys.is_torsional();
        let _ = torsional;
        let sw = answer.sweep?;
        Some(Table {
            header: vec![
                "frequency_hz",
                "frequency_ratio",
                "transmissibility",
                "absolute_amplitude_m",
                "relative_amplitude_m",
                "phase_lag_deg",
            ],
            columns: vec![
                Cells::Numbers(sw.frequency_hz),
                Cells::Numbers(sw.frequency_ratio),
                Cells::Optional(sw.transmissibility),
                Cells::Optional(sw.absolute_amplitude),
                Cells::Optional(sw.relative_amplitude),
                Cells::Numbers(sw.phase_lag_deg),
            ],
        })
    }

    fn figure(answer: &BaseExcitationResponse) -> Option<Figure<'_>> {
        let sw = answer.sweep.as_ref()?;
        Some(figure(&answer.plot.sys, answer, sw, answer.plot.log))
    }
}

/// The sweep's plot: transmissibility and phase, with the resonance and the frequency above
/// which the mount isolates (r = √2) marked.
fn figure<'a>(
    sys: &Sdof,
    answer: &BaseExcitationResponse,
    sw: &'a BaseSweep,
    x_log: bool,
) -> Figure<'a> {
    let fn_hz = sys.natural_frequency().map(|w| w / TAU);
    let mut figure = Curves {
        title: format!(
            "Base excitation ({})",
            system_caption(sys.damping_ratio(), fn_hz)
        ),
        frequency_hz: &sw.frequency_hz,
        x_log,
        magnitude: (
            "transmissibility X/Y",
            "transmissibility",
            Values::Optional(&sw.transmissibility),
        ),
        phase_deg: &sw.phase_lag_deg,
        resonance_hz: Some(answer.resonance.frequency_hz),
        limit: None,
    }
    .figure();
    if let Some(f) = fn_hz {
        let isolation = answer.isolation_frequency_ratio * f;
        figure.panels[0].verticals.push((
            isolation,
            format!("isolation above {} Hz", short(isolation)),
        ));
    }
    figure
}

fn solve(
    plot: SweepPlot,
    wn: f64,
    y: f64,
    hz: f64,
    frequency_field: String,
    sweep: Option<Sweep>,
    limit: Option<Limit>,
) -> Result<BaseExcitationResponse, ApiError> {
    let sys = &plot.sys;
    let zeta = sys.damping_ratio().unwrap_or(0.0);
    let w = TAU * hz;
    let r = w / wn;
    let state = steady_state(r, zeta, Param::DrivingFrequency)
        .map_err(|e| ApiError::from_solver(&e, frequency_field))?;
    let t = state.transmissibility;
    let rel = r * r * state.amplification;
    let x = t * y;
    let response = BaseOutput {
        frequency_hz: hz,
        frequency_rad_s: w,
        frequency_ratio: r,
        transmissibility: t,
        phase_lag_deg: base_phase_lag(r, zeta).to_degrees(),
        base_amplitude: y,
        base_acceleration: w * w * y,
        absolute_amplitude: x,
        absolute_acceleration: w * w * x,
        relative_amplitude: rel * y,
        relative_ratio: rel,
        transmitted_force: sys.mass().map(|m| m * w * w * x),
    };
    let (rr, tr) = base_resonance(zeta);
    let sweep = sweep.map(|s| {
        let c = base_curves(&s.values, wn, zeta);
        BaseSweep {
            absolute_amplitude: c.magnitude.iter().map(|t| t.map(|t| t * y)).collect(),
            relative_amplitude: relative_ratios(&c.ratio, zeta)
                .into_iter()
                .map(|q| q.map(|q| q * y))
                .collect(),
            transmissibility: c.magnitude,
            phase_lag_deg: c.phase_lag_deg,
            frequency_ratio: c.ratio,
            frequency_hz: s.values,
        }
    });
    let limit = limit.map(|l| {
        let (range, met) = match l {
            Limit::Absolute(x_lim) => {
                (damping_range_for_transmissibility(r, x_lim / y), x <= x_lim)
            }
            Limit::Relative(z_lim) => (
                Some((least_damping_for_relative(r, z_lim / y), None)),
                rel * y <= z_lim,
            ),
        };
        let cc = sys.critical_damping();
        BaseLimit {
            achievable: range.is_some(),
            met,
            damping_ratio_min: range.map(|(lo, _)| lo),
            damping_ratio_max: range.and_then(|(_, hi)| hi),
            damping_min: range.zip(cc).map(|((lo, _), cc)| lo * cc),
            damping_max: range.and_then(|(_, hi)| hi).zip(cc).map(|(hi, cc)| hi * cc),
        }
    });
    let properties = Properties::from(sys);
    Ok(BaseExcitationResponse {
        properties,
        response,
        resonance: BaseResonance {
            frequency_ratio: rr,
            frequency_hz: rr * wn / TAU,
            transmissibility: tr,
        },
        isolation_frequency_ratio: SQRT_2,
        sweep,
        limit,
        plot,
    })
}
