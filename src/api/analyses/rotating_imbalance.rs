//! `POST /v1/rotating-imbalance`: steady state of a machine with a rotating unbalance.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::{Spacing, Sweep, SweepInput, SweepPlot};
use crate::api::inputs::system::{self, Properties, SystemInput, natural_frequency_of};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Curves, Figure, Values, system_caption};
use crate::solver::Param;
use crate::solver::Sdof;
use crate::solver::harmonic::{imbalance_curves, imbalance_resonance, phase_lag, steady_state};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The unbalance U = m_e·e: give `mass` and `eccentricity`, or `unbalance`.
#[request(into = Unbalance)]
#[derive(ToSchema)]
pub struct ImbalanceInput {
    /// The unbalance U = m_e·e, kg·m; or "120 g*mm", "0.5 oz*in". Instead of mass and
    /// eccentricity.
    /// Example: `"120 g*mm"`.
    #[field(quantity = UNBALANCE, above = 0, one_of = "unbalance")]
    pub unbalance: Option<f64>,
    /// Unbalanced mass m_e, kg; or "20 g". With `eccentricity`.
    /// Example: `"20 g"`.
    #[field(quantity = MASS, above = 0, one_of = "unbalance")]
    pub mass: Option<f64>,
    /// Its eccentricity e (distance from the axis), m; or "5 mm". With `mass`.
    /// Example: `"5 mm"`.
    #[field(quantity = LENGTH, above = 0)]
    pub eccentricity: Option<f64>,
}

/// The unbalance as the answer takes it.
pub struct Unbalance {
    /// U as given, or m_e·e, kg·m.
    u: f64,
    /// The unbalanced mass m_e, kg, when given.
    mass: Option<f64>,
}

impl ImbalanceInput {
    /// The eccentricity goes with the mass, not with the unbalance; U.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<Unbalance> {
        let here = pointer(at, Self::KEYS.eccentricity);
        let u = match (self.unbalance, self.mass, self.eccentricity) {
            (Some(u), _, None) => u,
            (Some(_), _, Some(_)) => {
                r.error(here, "give unbalance alone, or mass with eccentricity");
                return None;
            }
            (None, Some(m), Some(e)) => m * e,
            (None, _, None) => {
                r.error(here, "required: its eccentricity");
                return None;
            }
            // No unbalance and no mass: the group has said so.
            (None, None, Some(_)) => return None,
        };
        Some(Unbalance { u, mass: self.mass })
    }
}

/// Request of `POST /v1/rotating-imbalance`.
#[request(into = RotatingImbalanceInput, check(within_total: system, imbalance))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "50 kg", "stiffness": "2e6 N/m", "damping_ratio": 0.05},
    "imbalance": {"unbalance": "500 g*mm"},
    "frequency": "3000 rpm"
}))]
pub struct RotatingImbalanceRequest {
    /// The system; `mass` is the total mass M, rotor included (required).
    #[field(with = system::translational(RotatingImbalance::NAME, true))]
    pub system: SystemInput,
    /// The unbalance.
    #[field(required = "{\"unbalance\": \"120 g*mm\"} or {\"mass\", \"eccentricity\"}")]
    pub imbalance: Unbalance,
    /// A sweep over rotor speed (optional).
    pub sweep: Option<SweepInput>,
    /// Rotor speed Ω; a number is in Hz (or "3600 rpm"). Optional when a `sweep` is given.
    /// Example: `"3600 rpm"`.
    #[field(quantity = FREQUENCY, above = 0, required_unless = sweep,
            required = "a frequency (a number is in Hz; or \"3600 rpm\")")]
    pub frequency: Option<f64>,
}

/// A rotating-imbalance request as its answer takes it: the request, ωn (rad/s, > 0) and the
/// total mass M (kg).
pub struct RotatingImbalanceInput {
    request: RotatingImbalanceRequest,
    wn_and_mass: (f64, f64),
}

impl RotatingImbalanceRequest {
    /// The total mass more than the unbalanced mass.
    fn within_total(r: &mut Reader, _: &str, system: &SystemInput, imbalance: &Unbalance) {
        if let (Some(m), Some(me)) = (system.sdof.mass(), imbalance.mass)
            && me >= m
        {
            r.error(
                path(&[Self::KEYS.imbalance, ImbalanceInput::KEYS.mass]),
                "must be less than the total mass system.mass (which includes it)",
            );
        }
    }

    /// ωn and the total mass.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<RotatingImbalanceInput> {
        let sys = &self.system.sdof;
        let wn = natural_frequency_of(r, &self.system);
        let Some(m) = sys.mass() else {
            r.error(
                path(&[Self::KEYS.system]),
                "required: the system's mass, the total mass M (rotor included)",
            );
            return None;
        };
        Some(RotatingImbalanceInput {
            wn_and_mass: (wn?, m),
            request: self,
        })
    }
}

/// The steady state at the rotor speed: x = amplitude·cos(Ωt − phase_lag) for a centrifugal
/// force U·Ω²·cos(Ωt).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ImbalanceOutput {
    /// Rotor speed, Hz.
    #[schema(example = 60.0)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Rotor speed Ω, rad/s.
    #[schema(example = 376.99)]
    #[unit("rad/s")]
    pub frequency_rad_s: f64,
    /// Rotor speed, rpm.
    #[schema(example = 3600.0)]
    #[unit("rpm")]
    pub frequency_rpm: f64,
    /// r = Ω/ωn.
    #[schema(example = 1.88)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// r²·H(r): the amplitude over U/M.
    #[schema(example = 1.39)]
    #[unit("1")]
    pub amplification: f64,
    /// X = (U/M)·r²·H, m.
    #[schema(example = 1.39e-5)]
    #[unit("m")]
    pub amplitude: f64,
    /// Lag behind the unbalance, atan2(2ζr, 1−r²), degrees, 0..180.
    #[schema(example = 176.0)]
    #[unit("deg")]
    pub phase_lag_deg: f64,
    /// Ω·X, m/s.
    #[schema(example = 0.0052)]
    #[unit("m/s")]
    pub velocity_amplitude: f64,
    /// Ω²·X, m/s².
    #[schema(example = 1.97)]
    #[unit("m/s^2")]
    pub acceleration_amplitude: f64,
    /// U·Ω², N: the rotating force the unbalance exerts.
    #[schema(example = 71.1)]
    #[unit("N")]
    pub centrifugal_force: f64,
    /// Force through spring and damper to the ground, U·Ω²·H·√(1+(2ζr)²), N.
    #[schema(example = 28.0)]
    #[unit("N")]
    pub transmitted_force: f64,
}

/// The peak of r²·H.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ImbalanceResonance {
    /// r = 1/√(1 − 2ζ²).
    #[schema(example = 1.0025)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// Speed of the peak, Hz.
    #[schema(example = 31.9)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Speed of the peak, rpm.
    #[schema(example = 1914.0)]
    #[unit("rpm")]
    pub frequency_rpm: f64,
    /// Peak r²·H = 1/(2ζ√(1−ζ²)); `null` when undamped (unbounded).
    #[schema(example = 10.01)]
    #[unit("1")]
    pub amplification: Option<f64>,
    /// Peak amplitude (U/M)·r²·H, m; `null` when unbounded.
    #[schema(example = 1.0e-4)]
    #[unit("m")]
    pub amplitude: Option<f64>,
}

/// The response over the speed sweep; `null` where unbounded.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ImbalanceSweep {
    /// Speeds, Hz.
    #[schema(example = json!([10.0, 30.0, 60.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// Speeds, rpm.
    #[schema(example = json!([600.0, 1800.0, 3600.0]))]
    #[unit("rpm")]
    pub frequency_rpm: Vec<f64>,
    /// r.
    #[schema(example = json!([0.31, 0.94, 1.88]))]
    #[unit("1")]
    pub frequency_ratio: Vec<f64>,
    /// r²·H.
    #[schema(example = json!([0.1, 6.6, 1.39]))]
    #[unit("1")]
    pub amplification: Vec<Option<f64>>,
    /// X, m.
    #[schema(example = json!([1e-6, 6.6e-5, 1.39e-5]))]
    #[unit("m")]
    pub amplitude: Vec<Option<f64>>,
    /// Phase lag, degrees.
    #[schema(example = json!([1.9, 43.0, 176.0]))]
    #[unit("deg")]
    pub phase_lag_deg: Vec<f64>,
}

/// Response of `POST /v1/rotating-imbalance`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RotatingImbalanceResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// The unbalance U, kg·m.
    #[schema(example = 5.0e-4)]
    #[unit("kg*m")]
    pub unbalance: f64,
    /// The steady state at the rotor speed; `null` when only a sweep was asked for.
    pub response: Option<ImbalanceOutput>,
    /// The peak of the amplitude over speed; `null` for ζ ≥ 1/√2 (the amplitude rises to U/M).
    pub resonance: Option<ImbalanceResonance>,
    /// U/M, m: the amplitude at speeds far above resonance.
    #[schema(example = 1.0e-5)]
    #[unit("m")]
    pub high_speed_amplitude: f64,
    /// The sweep; `null` when none was asked for.
    pub sweep: Option<ImbalanceSweep>,
    /// What the figure needs besides the answer: the system and the sweep's spacing.
    #[serde(skip)]
    #[schema(ignore)]
    pub plot: SweepPlot,
}

/// Steady-state response to a rotating unbalance.
///
/// Amplitude (U/M)·r²·H(r), phase, velocity, acceleration, centrifugal and transmitted force at
/// a rotor speed; the resonance at r = 1/√(1−2ζ²); the high-speed limit U/M; speed sweeps
/// (Childs, Lecture 12).
#[utoipa::path(
    post,
    path = "/v1/rotating-imbalance",
    tag = "analyses",
    request_body(content = RotatingImbalanceRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The steady state, resonance, high-speed limit and sweep. With `Accept: text/csv` (or `format=csv`): the sweep as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): amplitude and phase against rotor speed as an SVG plot, the resonance marked and U/M drawn.",
         content((RotatingImbalanceResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn rotating_imbalance(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<RotatingImbalance>(body).await
}

/// `/v1/rotating-imbalance`.
pub struct RotatingImbalance;

impl Analysis for RotatingImbalance {
    const NAME: &'static str = "rotating-imbalance";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/response/amplitude", "amplitude [m]"),
        ("/response/transmitted_force", "transmitted force [N]"),
        ("/resonance/frequency_rpm", "resonance [rpm]"),
    ];
    const TABLES: bool = true;
    const NO_TABLE: &'static str = "this request has no sweep";
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[
        (
            &[RotatingImbalanceRequest::KEYS.sweep, SweepInput::KEYS.from],
            "300 rpm",
        ),
        (
            &[RotatingImbalanceRequest::KEYS.sweep, SweepInput::KEYS.to],
            "6000 rpm",
        ),
        (
            &[
                RotatingImbalanceRequest::KEYS.sweep,
                SweepInput::KEYS.points,
            ],
            "400",
        ),
    ];
    type Request = RotatingImbalanceRequest;

    fn cost(input: &RotatingImbalanceInput) -> u64 {
        input.request.sweep.as_ref().map_or(1, |s| s.points)
    }

    type Answer = RotatingImbalanceResponse;

    fn solve(input: RotatingImbalanceInput) -> Result<RotatingImbalanceResponse, ApiError> {
        let RotatingImbalanceInput {
            request,
            wn_and_mass,
        } = input;
        // A log sweep is drawn on log axes.
        let log = request.sweep.is_some_and(|s| s.spacing == Spacing::Log);
        let RotatingImbalanceRequest {
            system: SystemInput { sdof: sys, .. },
            imbalance,
            frequency: hz,
            sweep,
        } = request;
        solve(
            SweepPlot { sys, log },
            wn_and_mass,
            imbalance.u,
            hz,
            sweep.map(|s| s.sweep()),
        )
    }

    fn table(answer: RotatingImbalanceResponse) -> Option<Table> {
        let torsional = answer.plot.sys.is_torsional();
        let _ = torsional;
        let sw = answer.sweep?;
        Some(Table {
            header: vec![
                "frequency_hz",
                "frequency_rpm",
                "frequency_ratio",
                "amplification",
                "amplitude_m",
                "phase_lag_deg",
            ],
            columns: vec![
                Cells::Numbers(sw.frequency_hz),
                Cells::Numbers(sw.frequency_rpm),
                Cells::Numbers(sw.frequency_ratio),
                Cells::Optional(sw.amplification),
                Cells::Optional(sw.amplitude),
                Cells::Numbers(sw.phase_lag_deg),
            ],
        })
    }

    fn figure(answer: &RotatingImbalanceResponse) -> Option<Figure<'_>> {
        let sw = answer.sweep.as_ref()?;
        Some(figure(&answer.plot.sys, answer, sw, answer.plot.log))
    }
}

/// The sweep's plot: amplitude and phase against rotor speed, the resonance marked and the
/// high-speed amplitude U/M drawn.
fn figure<'a>(
    sys: &Sdof,
    answer: &RotatingImbalanceResponse,
    sw: &'a ImbalanceSweep,
    x_log: bool,
) -> Figure<'a> {
    let mut figure = Curves {
        title: format!(
            "Rotating imbalance ({})",
            system_caption(
                sys.damping_ratio(),
                sys.natural_frequency().map(|w| w / TAU)
            )
        ),
        frequency_hz: &sw.frequency_hz,
        x_log,
        magnitude: (
            "amplitude [m]",
            "amplitude",
            Values::Optional(&sw.amplitude),
        ),
        phase_deg: &sw.phase_lag_deg,
        resonance_hz: answer.resonance.as_ref().map(|r| r.frequency_hz),
        limit: None,
    }
    .figure();
    figure.x_label = "rotor speed [Hz]";
    figure.panels[0].horizontals.push((
        answer.high_speed_amplitude,
        format!("U/M = {} m", short(answer.high_speed_amplitude)),
    ));
    figure
}

fn solve(
    plot: SweepPlot,
    (wn, mass): (f64, f64),
    u: f64,
    hz: Option<f64>,
    sweep: Option<Sweep>,
) -> Result<RotatingImbalanceResponse, ApiError> {
    let sys = &plot.sys;
    let zeta = sys.damping_ratio().unwrap_or(0.0);
    let e = u / mass;
    let response = hz
        .map(|hz| {
            let w = TAU * hz;
            let r = w / wn;
            let state = steady_state(r, zeta, Param::DrivingFrequency)?;
            let h = state.amplification;
            let x = e * r * r * h;
            Ok::<_, ApiError>(ImbalanceOutput {
                frequency_hz: hz,
                frequency_rad_s: w,
                frequency_rpm: 60.0 * hz,
                frequency_ratio: r,
                amplification: r * r * h,
                amplitude: x,
                phase_lag_deg: phase_lag(r, zeta).to_degrees(),
                velocity_amplitude: w * x,
                acceleration_amplitude: w * w * x,
                centrifugal_force: u * w * w,
                // U·Ω²·H·√(1 + (2ζr)²) = U·Ω²·T(r), in the solver's overflow-safe form.
                transmitted_force: u * w * w * state.transmissibility,
            })
        })
        .transpose()?;
    let resonance = imbalance_resonance(zeta).map(|(r, h)| ImbalanceResonance {
        frequency_ratio: r,
        frequency_hz: r * wn / TAU,
        frequency_rpm: 60.0 * r * wn / TAU,
        amplification: h,
        amplitude: h.map(|h| h * e),
    });
    let sweep = sweep.map(|s| {
        let c = imbalance_curves(&s.values, wn, zeta);
        ImbalanceSweep {
            frequency_rpm: s.values.iter().map(|f| 60.0 * f).collect(),
            amplitude: c.magnitude.iter().map(|a| a.map(|a| a * e)).collect(),
            amplification: c.magnitude,
            phase_lag_deg: c.phase_lag_deg,
            frequency_ratio: c.ratio,
            frequency_hz: s.values,
        }
    });
    let properties = Properties::from(sys);
    Ok(RotatingImbalanceResponse {
        properties,
        unbalance: u,
        response,
        resonance,
        high_speed_amplitude: e,
        sweep,
        plot,
    })
}
