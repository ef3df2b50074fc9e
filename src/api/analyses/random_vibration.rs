//! `POST /v1/random-vibration`: the rms response of a base-driven system to a PSD.

use crate::api::analysis::{self, Analysis};
use crate::api::inputs::frequencies::Frequencies;
use crate::api::inputs::psd::PsdInput;
use crate::api::inputs::system::{self, SystemInput, natural_frequency_of};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values, system_caption};
use crate::api::{ctx::Ctx, response::body::json_response_sized};
use crate::solver::Param;
use crate::solver::grid::{self, Spacing};
use crate::solver::random;
use crate::units::STANDARD_GRAVITY;
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// Evaluations of the integrand one request may take (a few seconds of CPU).
pub const MAX_EVALUATIONS: f64 = 4e8;

/// Request of `POST /v1/random-vibration`.
#[request(into = RandomVibrationInput, check(damped: system))]
#[derive(ToSchema)]
#[schema(example = json!({
    "psd": {"frequencies": [20, 80, 350, 2000],
            "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]},
    "system": {"natural_frequency": "200 Hz", "q_factor": 10},
    "duration": "60 s"
}))]
pub struct RandomVibrationRequest {
    /// The base-acceleration PSD.
    #[field(required = "{\"frequencies\": [...], \"values\": [...]}, the PSD's breakpoints")]
    pub psd: PsdInput,
    /// The system on the vibrating base, translational, with damping (ζ > 0): the modal form
    /// `natural_frequency` + `damping_ratio` suffices, and here `q_factor` (Q = 1/(2ζ)) may
    /// replace `damping_ratio`; mass, stiffness and damping are accepted as everywhere.
    #[field(with = system::with_q_factor(RandomVibration::NAME))]
    #[schema(schema_with = system::schema_with_q_factor)]
    pub system: SystemInput,
    /// How long the vibration lasts, for the expected largest peak (Davenport); s, or
    /// "60 s", "2 h".
    /// Example: `"60 s"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// Natural frequencies for a vibration response spectrum (VRS): the rms response of an
    /// oscillator of the system's damping at each; within the PSD's band.
    pub natural_frequencies: Option<Frequencies>,
    /// Points of the response PSD, log-spaced over the PSD's band, up to the service's
    /// `MAX_SERIES_POINTS` if lower.
    #[field(min = 2, max = 100_000, default = 401)]
    #[schema(example = 401, value_type = Option<u64>)]
    pub response_psd_points: u64,
}

/// A random-vibration request as its answer takes it: the request, ωn (rad/s), ζ and the
/// cost.
pub struct RandomVibrationInput {
    request: RandomVibrationRequest,
    found: (f64, f64, u64),
}

impl RandomVibrationRequest {
    /// The system is damped: an undamped one's rms response to a broadband PSD is infinite.
    fn damped(r: &mut Reader, _: &str, system: &SystemInput) {
        let s = &system.sdof;
        let stiff = s.natural_frequency().is_some_and(|w| w > 0.0);
        if stiff && s.damping_ratio().unwrap_or(0.0) <= 0.0 {
            r.error(
                system.pointer_of(Param::DampingRatio),
                "required, > 0: the rms response of an undamped system to a broadband \
                 PSD is infinite (give damping_ratio, q_factor or damping)",
            );
        }
    }

    /// The response spectrum within the band, the work within one request's; ωn, ζ, cost.
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<RandomVibrationInput> {
        let k = Self::KEYS;
        let points = self.response_psd_points;
        let most = ctx.limits.max_series_points.min(100_000);
        if points > most {
            return r.refused(
                path(&[k.response_psd_points]),
                format!("must be from 2 to {most}, got {points}"),
            );
        }
        let psd = self.psd.psd();
        let (lo, hi) = psd.band();
        if let Some(f) = &self.natural_frequencies
            && (f.from < lo * (1.0 - 1e-12) || f.to > hi * (1.0 + 1e-12))
        {
            return r.refused(
                path(&[k.natural_frequencies]),
                format!(
                    "must lie within the PSD's band, {} to {} Hz, got {} to {} Hz",
                    num(lo),
                    num(hi),
                    num(f.from),
                    num(f.to)
                ),
            );
        }
        // Some 21 evaluations per subinterval, a few dozen subintervals per segment.
        let per_system = 21.0 * 40.0 * (psd.segments() as f64 + 12.0);
        let systems = 1 + self
            .natural_frequencies
            .as_ref()
            .map_or(0, |f| f.values.len());
        let evaluations = per_system * systems as f64 + points as f64;
        if evaluations > MAX_EVALUATIONS {
            return r.refused(
                path(&[k.natural_frequencies]),
                format!(
                    "{systems} systems over {} segments would take about {evaluations:.3e} \
                     evaluations, more than the {MAX_EVALUATIONS:.0e} one request may take: \
                     fewer natural frequencies or breakpoints",
                    psd.segments()
                ),
            );
        }
        let sys = &self.system.sdof;
        let wn = natural_frequency_of(r, &self.system)?;
        let zeta = sys.damping_ratio().unwrap_or(0.0);
        Some(RandomVibrationInput {
            request: self,
            found: (wn, zeta, evaluations as u64),
        })
    }
}

/// The input's overall levels.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct InputLevels {
    /// rms base acceleration √∫G df, m/s².
    #[schema(example = 59.4)]
    #[unit("m/s^2")]
    pub rms_acceleration: f64,
    /// The same in g (9.80665 m/s²): the overall Grms.
    #[schema(example = 6.06)]
    #[unit("gn")]
    pub grms: f64,
    /// rms base velocity √∫G/(2πf)² df, m/s.
    #[schema(example = 0.11)]
    #[unit("m/s")]
    pub rms_velocity: f64,
    /// rms base displacement √∫G/(2πf)⁴ df, m.
    #[schema(example = 0.00035)]
    #[unit("m")]
    pub rms_displacement: f64,
    /// The slope of each segment between breakpoints, dB/octave (10·log₁₀2 ≈ 3.01 dB/octave
    /// per unit of the log-log slope).
    #[schema(example = json!([3.01, 0.0, -3.0]))]
    #[unit("1")]
    pub slopes_db_per_octave: Vec<f64>,
}

/// The system's response.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RandomResponse {
    /// rms absolute acceleration of the mass, m/s², by the integral of |T|²·G over the band
    /// (to 1e-9 relative).
    #[schema(example = 131.4)]
    #[unit("m/s^2")]
    pub rms_acceleration: f64,
    /// The same in g.
    #[schema(example = 13.4)]
    #[unit("gn")]
    pub grms: f64,
    /// rms displacement of the mass relative to the base, m.
    #[schema(example = 8.3e-5)]
    #[unit("m")]
    pub rms_relative_displacement: f64,
    /// rms velocity relative to the base, m/s.
    #[schema(example = 0.104)]
    #[unit("m/s")]
    pub rms_relative_velocity: f64,
    /// 3 × rms_acceleration, m/s² (exceeded 0.27 % of the time by a Gaussian response).
    #[schema(example = 394.2)]
    #[unit("m/s^2")]
    pub three_sigma_acceleration: f64,
    /// 3 × rms_relative_displacement, m.
    #[schema(example = 0.00025)]
    #[unit("m")]
    pub three_sigma_relative_displacement: f64,
    /// Miles' equation √(π/2·fn·Q·G(fn)) in g, for comparison (flat PSD, light damping);
    /// `null` when fn is outside the PSD's band.
    #[schema(example = 13.3)]
    #[unit("gn")]
    pub miles_grms: Option<f64>,
    /// ν₀⁺ = √(m₂/m₀) of the response acceleration's PSD, Hz: the rate of zero up-crossings.
    #[schema(example = 215.0)]
    #[unit("Hz")]
    pub zero_crossing_rate_hz: f64,
    /// Davenport's expected peak factor √(2 ln ν₀T) + 0.5772/√(2 ln ν₀T) over `duration` T;
    /// `null` without `duration`.
    #[schema(example = 4.63)]
    #[unit("1")]
    pub expected_peak_factor: Option<f64>,
    /// expected_peak_factor × rms_acceleration, m/s²; `null` without `duration`.
    #[schema(example = 608.0)]
    #[unit("m/s^2")]
    pub expected_peak_acceleration: Option<f64>,
}

/// The response acceleration's PSD.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ResponsePsd {
    /// Frequencies, Hz, log-spaced over the PSD's band.
    #[schema(example = json!([20.0, 200.0, 2000.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// |T(f)|²·G(f), (m/s²)²/Hz.
    #[schema(example = json!([0.96, 385.0, 0.0066]))]
    #[unit("m^2/s^4/Hz")]
    pub acceleration: Vec<f64>,
    /// The base's PSD G(f) at the same frequencies, (m/s²)²/Hz.
    #[schema(example = json!([0.96, 3.85, 0.67]))]
    #[unit("m^2/s^4/Hz")]
    pub input: Vec<f64>,
}

/// A vibration response spectrum: the rms response at each natural frequency.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Vrs {
    /// Natural frequencies, Hz.
    #[schema(example = json!([20.0, 40.0, 80.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// rms absolute acceleration, g.
    #[schema(example = json!([0.8, 1.6, 3.2]))]
    #[unit("gn")]
    pub grms: Vec<f64>,
    /// rms relative displacement, m.
    #[schema(example = json!([0.0005, 0.00025, 0.00012]))]
    #[unit("m")]
    pub rms_relative_displacement: Vec<f64>,
}

/// Response of `POST /v1/random-vibration`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RandomVibrationResponse {
    /// The system's natural frequency, Hz.
    #[schema(example = 200.0)]
    #[unit("Hz")]
    pub natural_frequency_hz: f64,
    /// ζ.
    #[schema(example = 0.05)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// Q = 1/(2ζ).
    #[schema(example = 10.0)]
    #[unit("1")]
    pub q_factor: f64,
    /// The input PSD's levels.
    pub input: InputLevels,
    /// The system's rms response.
    pub response: RandomResponse,
    /// The response acceleration's PSD.
    pub response_psd: ResponsePsd,
    /// The vibration response spectrum, when `natural_frequencies` is given; else `null`.
    pub vrs: Option<Vrs>,
    /// For the figure: the input PSD's breakpoints.
    #[serde(skip)]
    #[schema(ignore)]
    pub breakpoints: (Vec<f64>, Vec<f64>),
    /// For the figure: one of the unit the PSD was given in ((m/s²)²/Hz), and its name, when
    /// every breakpoint named the same one (`"0.04 g^2/Hz"`).
    #[serde(skip)]
    #[schema(ignore)]
    pub shown_in: (f64, Option<String>),
}

/// Random vibration of a base-driven system.
///
/// A base-acceleration PSD given by breakpoints (log-log between them): its Grms, rms velocity
/// and displacement; the system's rms absolute acceleration, relative displacement and
/// velocity by exact integration of |T|²·PSD (adaptive Gauss–Kronrod over the band, split at
/// every breakpoint, the resonance resolved however sharp), Miles' equation beside it, 3σ values, the
/// zero-crossing rate and, over a duration, Davenport's expected peak; the response PSD, and a
/// vibration response spectrum on request.
#[utoipa::path(
    post,
    path = "/v1/random-vibration",
    tag = "analyses",
    request_body(content = RandomVibrationRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Input levels, rms response, response PSD, VRS. With `Accept: text/csv` (or `format=csv`): the response PSD (with the input PSD beside it) as CSV; with `Accept: image/svg+xml` (or `format=svg`): input and response PSD on log-log axes, the resonance and the breakpoints marked.",
         content((RandomVibrationResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn random_vibration(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<RandomVibration>(body).await
}

/// `/v1/random-vibration`.
pub struct RandomVibration;

impl Analysis for RandomVibration {
    const NAME: &'static str = "random-vibration";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/input/grms", "input [grms]"),
        ("/response/grms", "response [grms]"),
        ("/response/miles_grms", "Miles [grms]"),
        (
            "/response/three_sigma_acceleration",
            "3σ acceleration [m/s²]",
        ),
        (
            "/response/rms_relative_displacement",
            "rms relative displacement [m]",
        ),
    ];
    const TABLES: bool = true;
    type Request = RandomVibrationRequest;

    fn cost(input: &RandomVibrationInput) -> u64 {
        input.found.2
    }

    type Answer = RandomVibrationResponse;

    fn solve(input: RandomVibrationInput) -> Result<RandomVibrationResponse, ApiError> {
        let (request, (wn, zeta, _)) = (input.request, input.found);
        let fn_hz = wn / TAU;
        let psd = &request.psd.psd();
        let g0 = STANDARD_GRAVITY;
        let r = random::response(psd, fn_hz, zeta);
        let rms = r.acceleration_ms.sqrt();
        let z = r.displacement_rms();
        let nu = r.zero_crossing_rate();
        let factor = match request.duration {
            Some(t) => Some(random::peak_factor(nu, t).ok_or_else(|| {
                ApiError::field(
                    path(&[RandomVibrationRequest::KEYS.duration]),
                    format!(
                        "too short for an expected peak: {} s at {} zero up-crossings per \
                         second is {} crossings, and Davenport's formula needs more than one",
                        num(t),
                        short(nu),
                        short(nu * t)
                    ),
                )
            })?),
            None => None,
        };
        let (lo, hi) = psd.band();
        let n = request.response_psd_points as usize;
        let frequency_hz = grid::Sweep::new(lo, hi, n, Spacing::Log).values;
        let input: Vec<f64> = frequency_hz.iter().map(|&f| psd.at(f)).collect();
        let acceleration = frequency_hz
            .iter()
            .zip(&input)
            .map(|(&f, g)| random::transmissibility(f, fn_hz, zeta).0 * g)
            .collect();
        let vrs = match request.natural_frequencies {
            Some(f) => {
                let mut out = Vrs {
                    frequency_hz: Vec::with_capacity(f.values.len()),
                    grms: Vec::with_capacity(f.values.len()),
                    rms_relative_displacement: Vec::with_capacity(f.values.len()),
                };
                for (i, &fk) in f.values.iter().enumerate() {
                    if crate::solver::cancel::requested_at(i) {
                        break;
                    }
                    let rk = random::response(psd, fk, zeta);
                    out.frequency_hz.push(fk);
                    out.grms.push(rk.acceleration_ms.sqrt() / g0);
                    out.rms_relative_displacement.push(rk.displacement_rms());
                }
                Some(out)
            }
            None => None,
        };
        Ok(RandomVibrationResponse {
            natural_frequency_hz: fn_hz,
            damping_ratio: zeta,
            q_factor: 1.0 / (2.0 * zeta),
            input: InputLevels {
                rms_acceleration: psd.moment(0).sqrt(),
                grms: psd.moment(0).sqrt() / g0,
                rms_velocity: psd.moment(-2).sqrt(),
                rms_displacement: psd.moment(-4).sqrt(),
                slopes_db_per_octave: psd.slopes_db_per_octave(),
            },
            response: RandomResponse {
                rms_acceleration: rms,
                grms: rms / g0,
                rms_relative_displacement: z,
                rms_relative_velocity: r.velocity_rms(),
                three_sigma_acceleration: 3.0 * rms,
                three_sigma_relative_displacement: 3.0 * z,
                miles_grms: random::miles(psd, fn_hz, zeta).map(|m| m / g0),
                zero_crossing_rate_hz: nu,
                expected_peak_factor: factor,
                expected_peak_acceleration: factor.map(|k| k * rms),
            },
            response_psd: ResponsePsd {
                frequency_hz,
                acceleration,
                input,
            },
            vrs,
            shown_in: request.psd.values.as_given(),
            breakpoints: (request.psd.frequencies.0, request.psd.values.0),
        })
    }

    fn json(
        answer: RandomVibrationResponse,
        _: crate::api::ctx::Slot,
    ) -> Result<Response, ApiError> {
        let floats = 2 * answer.response_psd.frequency_hz.len()
            + 3 * answer.vrs.as_ref().map_or(0, |v| v.frequency_hz.len());
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &RandomVibrationResponse) -> Option<Figure<'_>> {
        let (f, g) = &answer.breakpoints;
        let (by, unit) = &answer.shown_in;
        let caption = system_caption(
            Some(answer.damping_ratio),
            Some(answer.natural_frequency_hz),
        );
        let mut verticals = vec![(
            answer.natural_frequency_hz,
            format!("fn {} Hz", short(answer.natural_frequency_hz)),
        )];
        // The breakpoints inside the band (the ends are the axis' ends), when few enough to
        // name in a legend; more show as the input line's corners.
        let inner = &f[1..f.len() - 1];
        if inner.len() <= 6 {
            for &x in inner {
                verticals.push((x, format!("breakpoint {} Hz", short(x))));
            }
        }
        Some(Figure {
            title: format!(
                "Random vibration: {} grms in, {} grms out ({caption})",
                short(answer.input.grms),
                short(answer.response.grms)
            ),
            x_label: "frequency [Hz]",
            x_log: true,
            panels: vec![Panel {
                y_label: format!(
                    "acceleration PSD [{}]",
                    unit.as_deref().unwrap_or("(m/s²)²/Hz")
                )
                .into(),
                y_log: true,
                lines: vec![
                    Line {
                        name: "input (base)",
                        x: f,
                        y: Values::Divided {
                            values: g,
                            by: *by,
                            points: false,
                        },
                    },
                    Line {
                        name: "response (mass)",
                        x: &answer.response_psd.frequency_hz,
                        y: Values::Divided {
                            values: &answer.response_psd.acceleration,
                            by: *by,
                            points: false,
                        },
                    },
                ],
                verticals,
                horizontals: Vec::new(),
            }],
        })
    }

    fn table(answer: RandomVibrationResponse) -> Option<Table> {
        let input = answer.response_psd.input;
        Some(Table {
            header: vec![
                "frequency_hz",
                "input_psd_m2_s4_hz",
                "response_psd_m2_s4_hz",
            ],
            columns: vec![
                Cells::Numbers(answer.response_psd.frequency_hz),
                Cells::Numbers(input),
                Cells::Numbers(answer.response_psd.acceleration),
            ],
        })
    }
}
