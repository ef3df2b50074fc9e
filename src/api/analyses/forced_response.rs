//! `POST /v1/forced-response`: steady state under a harmonic force F0·cos(Ωt).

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
use crate::api::response::plot::Figure;
use crate::api::response::plot::{Curves, Values, system_caption};
use crate::solver::Param;
use crate::solver::Sdof;
use crate::solver::harmonic::HarmonicForce;
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The harmonic force F0·cos(Ωt).
#[request]
#[derive(ToSchema)]
pub struct ForceInput {
    /// Force amplitude F0, N; or "2 kN", "50 lbf" (a torque, N·m, for a torsional system).
    /// Example: `"10 N"`.
    #[field(quantity = FORCE, torsional = TORQUE, above = 0, required = "the force amplitude")]
    amplitude: f64,
    /// Driving frequency Ω; a number is in Hz (or "1500 rpm", "9.4 rad/s"). Optional when a
    /// `sweep` is given.
    /// Example: `1.5`.
    #[field(quantity = FREQUENCY, above = 0)]
    frequency: Option<f64>,
}

/// A limit on the steady-state displacement amplitude.
#[request]
#[derive(ToSchema)]
pub struct AmplitudeLimitInput {
    /// Largest acceptable displacement amplitude, m; or "76 mm", "3 in" (an angle for a
    /// torsional system).
    /// Example: `"20 mm"`.
    #[field(quantity = LENGTH, torsional = ANGLE, above = 0, required = "the amplitude limit")]
    amplitude: f64,
}

/// Request of `POST /v1/forced-response`.
#[request(into = ForcedResponseInput, check(frequency_unless_swept: force, sweep), check(limit_needs_stiffness: system, limit))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "10 kg", "stiffness": "1000 N/m", "damping_ratio": 0.05},
    "force": {"amplitude": "10 N", "frequency": 1.5},
    "limit": {"amplitude": "50 mm"}
}))]
pub struct ForcedResponseRequest {
    /// The system (k > 0, c ≥ 0). Without mass and stiffness (modal form), amplitudes are `null`.
    #[field(with = system::stable)]
    pub system: SystemInput,
    /// A frequency sweep (optional).
    sweep: Option<SweepInput>,
    /// The force.
    #[field(required = "the force {amplitude, frequency}")]
    force: ForceInput,
    /// A limit on the amplitude (optional; needs the stiffness).
    limit: Option<AmplitudeLimitInput>,
}

/// A forced-response request as its answer takes it: the request and ωn (rad/s, > 0).
pub struct ForcedResponseInput {
    request: ForcedResponseRequest,
    wn: f64,
}

impl ForcedResponseRequest {
    /// A driving frequency unless swept.
    fn frequency_unless_swept(
        r: &mut Reader,
        _: &str,
        force: &ForceInput,
        sweep: &Option<SweepInput>,
    ) {
        if force.frequency.is_none() && sweep.is_none() {
            r.error(
                path(&[Self::KEYS.force, ForceInput::KEYS.frequency]),
                "required: a frequency (a number is in Hz; or \"3600 rpm\")",
            );
        }
    }

    /// A limit needs the stiffness.
    fn limit_needs_stiffness(
        r: &mut Reader,
        _: &str,
        system: &SystemInput,
        limit: &Option<AmplitudeLimitInput>,
    ) {
        if limit.is_some() && system.sdof.stiffness().is_none() {
            r.error(
                path(&[Self::KEYS.system]),
                "a limit on the amplitude needs the stiffness: give mass with natural_frequency, or stiffness",
            );
        }
    }

    /// ωn.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<ForcedResponseInput> {
        let wn = natural_frequency_of(r, &self.system)?;
        Some(ForcedResponseInput { request: self, wn })
    }
}

/// The steady state at the driving frequency: x = amplitude·cos(Ωt − phase_lag).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcedOutput {
    /// Driving frequency, Hz.
    #[schema(example = 1.5)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Driving frequency Ω, rad/s.
    #[schema(example = 9.4248)]
    #[unit("rad/s")]
    pub frequency_rad_s: f64,
    /// r = Ω/ωn.
    #[schema(example = 0.9425)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// H(r) = 1/√((1−r²)² + (2ζr)²): amplitude over the static deflection F0/k.
    #[schema(example = 7.634)]
    #[unit("1")]
    pub amplification: f64,
    /// X = (F0/k)·H, m; `null` without the stiffness.
    #[schema(example = 0.076_34)]
    #[unit("m", torsional = "rad")]
    pub amplitude: Option<f64>,
    /// ψ = atan2(2ζr, 1−r²), rad, 0..π: the lag of x behind the force.
    #[schema(example = 0.7571)]
    #[unit("rad")]
    pub phase_lag_rad: f64,
    /// ψ in degrees, 0..180.
    #[schema(example = 43.38)]
    #[unit("deg")]
    pub phase_lag_deg: f64,
    /// Amplitude of the force through spring and damper to the ground, F0·H·√(1+(2ζr)²), N.
    #[schema(example = 77.0)]
    #[unit("N", torsional = "N*m")]
    pub transmitted_force: f64,
}

/// The peak of the amplitude curve.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcedResonance {
    /// r = √(1 − 2ζ²).
    #[schema(example = 0.9975)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// Frequency of the peak, Hz.
    #[schema(example = 1.5876)]
    #[unit("Hz")]
    pub frequency_hz: f64,
    /// Frequency of the peak, rad/s.
    #[schema(example = 9.975)]
    #[unit("rad/s")]
    pub frequency_rad_s: f64,
    /// H_max = 1/(2ζ√(1−ζ²)); `null` when undamped (unbounded).
    #[schema(example = 10.0125)]
    #[unit("1")]
    pub amplification: Option<f64>,
    /// X_max = (F0/k)·H_max, m; `null` when unbounded or without the stiffness.
    #[schema(example = 0.100_125)]
    #[unit("m", torsional = "rad")]
    pub amplitude: Option<f64>,
}

/// The response over the sweep (arrays of the sweep's length). `null` entries: unbounded
/// (undamped, exactly at r = 1) or, for amplitudes, no stiffness.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcedSweep {
    /// Frequencies, Hz.
    #[schema(example = json!([0.5, 1.0, 1.5]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// r = Ω/ωn.
    #[schema(example = json!([0.314, 0.628, 0.942]))]
    #[unit("1")]
    pub frequency_ratio: Vec<f64>,
    /// H(r).
    #[schema(example = json!([1.11, 1.65, 7.63]))]
    #[unit("1")]
    pub amplification: Vec<Option<f64>>,
    /// X, m.
    #[schema(example = json!([0.0111, 0.0165, 0.0763]))]
    #[unit("m", torsional = "rad")]
    pub amplitude: Vec<Option<f64>>,
    /// ψ, degrees.
    #[schema(example = json!([2.0, 5.9, 43.4]))]
    #[unit("deg")]
    pub phase_lag_deg: Vec<f64>,
}

/// Frequencies between `from` and `to`, Hz.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Band {
    /// Lower edge, Hz (0 when the limit is below the static deflection).
    #[schema(example = 1.45)]
    #[unit("Hz")]
    pub from: f64,
    /// Upper edge, Hz.
    #[schema(example = 1.72)]
    #[unit("Hz")]
    pub to: f64,
}

/// The amplitude limit, checked.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcedLimit {
    /// The limit, m.
    #[schema(example = 0.05)]
    #[unit("m", torsional = "rad")]
    pub amplitude: f64,
    /// Whether the amplitude at the driving frequency exceeds it (`null` without a frequency).
    #[schema(example = true)]
    pub exceeded: Option<bool>,
    /// The band of frequencies where the amplitude exceeds the limit (exact edges, from the
    /// quadratic in r²); `null` when it never does.
    pub exceeded_band_hz: Option<Band>,
    /// Whether some damping keeps the amplitude under the limit at every frequency: `false`
    /// when the limit is below the static deflection F0/k (reached at Ω → 0 whatever ζ).
    #[schema(example = true)]
    pub achievable: bool,
    /// The least ζ that keeps the peak amplitude at or under the limit at every frequency;
    /// `null` when not achievable.
    #[schema(example = 0.1005)]
    #[unit("1")]
    pub min_damping_ratio: Option<f64>,
    /// The least damping coefficient c = ζ_min·c_c, N·s/m; `null` when not achievable or
    /// without the mass.
    #[schema(example = 20.1)]
    #[unit("N*s/m", torsional = "N*m*s/rad")]
    pub min_damping: Option<f64>,
}

/// Response of `POST /v1/forced-response`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcedResponseResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// F0/k, m; `null` without the stiffness.
    #[schema(example = 0.01)]
    #[unit("m", torsional = "rad")]
    pub static_deflection: Option<f64>,
    /// The steady state at `force.frequency`; `null` when only a sweep was asked for.
    pub response: Option<ForcedOutput>,
    /// The peak of the amplitude curve; `null` for ζ ≥ 1/√2 (no peak: H falls from 1).
    pub resonance: Option<ForcedResonance>,
    /// The sweep; `null` when none was asked for.
    pub sweep: Option<ForcedSweep>,
    /// The limit check; `null` when none was given.
    pub limit: Option<ForcedLimit>,
    /// What the figure needs besides the answer: the system and the sweep's spacing.
    #[serde(skip)]
    #[schema(ignore)]
    pub plot: SweepPlot,
}

/// Steady-state response to a harmonic force.
///
/// Amplification, amplitude, phase lag and transmitted force at a frequency; the resonance;
/// a sweep; and against an amplitude limit, the exact band of frequencies over it and the least
/// damping that keeps the peak under it.
#[utoipa::path(
    post,
    path = "/v1/forced-response",
    tag = "analyses",
    request_body(content = ForcedResponseRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The steady state, resonance, sweep and limit check. With `Accept: text/csv` (or `format=csv`): the sweep as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): amplitude and phase against frequency as an SVG plot, the resonance marked and the limit drawn.",
         content((ForcedResponseResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn forced_response(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<ForcedResponse>(body).await
}

/// `/v1/forced-response`.
pub struct ForcedResponse;

impl Analysis for ForcedResponse {
    const NAME: &'static str = "forced-response";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/properties/regime", "regime"),
        ("/response/amplitude", "amplitude [m]"),
        ("/response/phase_lag_deg", "phase lag [deg]"),
        ("/resonance/frequency_hz", "resonance [Hz]"),
        ("/resonance/amplitude", "peak amplitude [m]"),
    ];
    const TABLES: bool = true;
    const NO_TABLE: &'static str = "this request has no sweep";
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[
        (
            &[ForcedResponseRequest::KEYS.sweep, SweepInput::KEYS.from],
            "0.1 Hz",
        ),
        (
            &[ForcedResponseRequest::KEYS.sweep, SweepInput::KEYS.to],
            "10 Hz",
        ),
        (
            &[ForcedResponseRequest::KEYS.sweep, SweepInput::KEYS.spacing],
            "log",
        ),
        (
            &[ForcedResponseRequest::KEYS.sweep, SweepInput::KEYS.points],
            "400",
        ),
    ];
    type Request = ForcedResponseRequest;

    fn cost(input: &ForcedResponseInput) -> u64 {
        input.request.sweep.as_ref().map_or(1, |s| s.points)
    }

    type Answer = ForcedResponseResponse;

    fn solve(input: ForcedResponseInput) -> Result<ForcedResponseResponse, ApiError> {
        let ForcedResponseInput { request, wn } = input;
        // A log sweep is drawn on log axes.
        let log = request.sweep.is_some_and(|s| s.spacing == Spacing::Log);
        let ForcedResponseRequest {
            system: SystemInput { sdof: sys, .. },
            force,
            sweep,
            limit,
        } = request;
        let limit = limit.map(|l| l.amplitude);
        solve(
            SweepPlot { sys, log },
            wn,
            force.amplitude,
            force.frequency,
            sweep.map(|s| s.sweep()),
            limit,
        )
    }

    fn table(answer: ForcedResponseResponse) -> Option<Table> {
        let torsional = answer.plot.sys.is_torsional();
        let sw = answer.sweep?;
        Some(Table {
            header: vec![
                "frequency_hz",
                "frequency_ratio",
                "amplification",
                if torsional {
                    "amplitude_rad"
                } else {
                    "amplitude_m"
                },
                "phase_lag_deg",
            ],
            columns: vec![
                Cells::Numbers(sw.frequency_hz),
                Cells::Numbers(sw.frequency_ratio),
                Cells::Optional(sw.amplification),
                Cells::Optional(sw.amplitude),
                Cells::Numbers(sw.phase_lag_deg),
            ],
        })
    }

    fn figure(answer: &ForcedResponseResponse) -> Option<Figure<'_>> {
        let sw = answer.sweep.as_ref()?;
        Some(curves(&answer.plot.sys, answer, sw, answer.plot.log).figure())
    }
}

/// The sweep's plot: the amplitude (the amplification without a stiffness) and the phase.
fn curves<'a>(
    sys: &Sdof,
    answer: &ForcedResponseResponse,
    sw: &'a ForcedSweep,
    x_log: bool,
) -> Curves<'a> {
    let torsional = sys.is_torsional();
    let magnitude = if answer.static_deflection.is_some() {
        (
            if torsional {
                "amplitude [rad]"
            } else {
                "amplitude [m]"
            },
            "amplitude",
            Values::Optional(&sw.amplitude),
        )
    } else {
        (
            "amplification X/(F0/k)",
            "amplification",
            Values::Optional(&sw.amplification),
        )
    };
    Curves {
        title: format!(
            "Forced response ({})",
            system_caption(
                sys.damping_ratio(),
                sys.natural_frequency().map(|w| w / TAU)
            )
        ),
        frequency_hz: &sw.frequency_hz,
        x_log,
        magnitude,
        phase_deg: &sw.phase_lag_deg,
        resonance_hz: answer.resonance.as_ref().map(|r| r.frequency_hz),
        limit: answer
            .limit
            .as_ref()
            .filter(|_| answer.static_deflection.is_some())
            .map(|l| {
                (
                    l.amplitude,
                    format!(
                        "limit {} {}",
                        short(l.amplitude),
                        if torsional { "rad" } else { "m" }
                    ),
                )
            }),
    }
}

/// The answer from the solver's [`HarmonicForce`]: SI values named as the answer names them.
fn solve(
    plot: SweepPlot,
    wn: f64,
    f0: f64,
    freq_hz: Option<f64>,
    sweep: Option<Sweep>,
    limit: Option<f64>,
) -> Result<ForcedResponseResponse, ApiError> {
    let sys = &plot.sys;
    let force = HarmonicForce {
        f0,
        wn,
        zeta: sys.damping_ratio().unwrap_or(0.0),
        stiffness: sys.stiffness(),
        critical_damping: sys.critical_damping(),
    };
    let point = freq_hz
        .map(|hz| {
            force.at(TAU * hz, Param::DrivingFrequency).map_err(|e| {
                ApiError::from_solver(
                    &e,
                    path(&[
                        ForcedResponseRequest::KEYS.force,
                        ForceInput::KEYS.frequency,
                    ]),
                )
            })
        })
        .transpose()?;
    let response = point.zip(freq_hz).map(|(p, hz)| ForcedOutput {
        frequency_hz: hz,
        frequency_rad_s: p.omega,
        frequency_ratio: p.ratio,
        amplification: p.state.amplification,
        amplitude: p.amplitude,
        phase_lag_rad: p.state.phase_lag,
        phase_lag_deg: p.state.phase_lag.to_degrees(),
        transmitted_force: p.transmitted_force,
    });
    let resonance = force.peak().map(|p| ForcedResonance {
        frequency_ratio: p.ratio,
        frequency_hz: p.omega / TAU,
        frequency_rad_s: p.omega,
        amplification: p.amplification,
        amplitude: p.amplitude,
    });
    let sweep = sweep.map(|s| {
        let (c, amplitude) = force.sweep(&s.values);
        ForcedSweep {
            amplitude,
            amplification: c.magnitude,
            phase_lag_deg: c.phase_lag_deg,
            frequency_ratio: c.ratio,
            frequency_hz: s.values,
        }
    });
    let limit = limit.and_then(|x_lim| {
        let check = force.limit(x_lim, point.as_ref())?;
        Some(ForcedLimit {
            amplitude: x_lim,
            exceeded: check.exceeded,
            exceeded_band_hz: check.band.map(|(lo, hi)| Band {
                from: lo / TAU,
                to: hi / TAU,
            }),
            achievable: check.min_damping_ratio.is_some(),
            min_damping_ratio: check.min_damping_ratio,
            min_damping: check.min_damping,
        })
    });
    Ok(ForcedResponseResponse {
        properties: Properties::from(sys),
        static_deflection: force.static_deflection(),
        response,
        resonance,
        sweep,
        limit,
        plot,
    })
}
