//! `POST /v1/free-response`: the motion from initial conditions, exact in every regime.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::samples::{InitialInput, PeakOutput, SamplesInput, series_header};
use crate::api::inputs::system::{self, Properties, SystemInput};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{exactly_one, path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::format::Format;
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, system_caption, time_history};
use crate::api::{
    ctx::Slot, response::body::json_error, response::body::json_response_sized,
    response::body::stream_json, response::json,
};
use crate::solver::Sdof;
use crate::solver::free::{FreeMotion, Series};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use std::io::Write;
use utoipa::ToSchema;

/// Request of `POST /v1/free-response`.
#[request(into = FreeResponseInput, check(friction_needs: system, ?friction))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "10 kg", "stiffness": "1000 N/m", "damping_ratio": 0.05},
    "initial": {"displacement": "5 mm", "velocity": 0},
    "samples": {"duration": "2 s", "points": 5}
}))]
pub struct FreeResponseRequest {
    /// The system. Negative stiffness or damping is accepted here (unstable systems).
    #[field(with = system::any_sign)]
    pub system: SystemInput,
    /// Initial conditions (default: x₀ = 0, v₀ = 0).
    #[field(default = json!({}))]
    #[schema(value_type = Option<InitialInput>)]
    pub initial: InitialInput,
    /// Sampling of the series (optional).
    #[field(default = json!({}))]
    #[schema(value_type = Option<SamplesInput>)]
    pub samples: SamplesInput,
    /// Dry (Coulomb) friction, optional: needs k > 0 and c ≥ 0 (and the mass, for F/k).
    pub friction: Option<Friction>,
}

/// A free-response request as its answer takes it, with how the answer is sent.
pub struct FreeResponseInput {
    request: FreeResponseRequest,
    /// From how many points the answer is streamed.
    stream_from: usize,
    /// Whether the answer is wanted as Arrow (a long series is then sampled as it is sent).
    as_arrow: bool,
}

impl FreeResponseRequest {
    /// Dry friction needs a positive stiffness, and no negative damping.
    fn friction_needs(r: &mut Reader, _: &str, system: &SystemInput, friction: &bool) {
        let s = &system.sdof;
        if !friction {
            return;
        }
        let here = path(&[Self::KEYS.system]);
        if s.stiffness().is_none_or(|k| k <= 0.0) {
            r.error(
                here.clone(),
                "dry friction needs a positive stiffness and the mass (F/k)",
            );
        }
        if s.damping().is_some_and(|c| c < 0.0) {
            r.error(
                here,
                "dry friction with negative viscous damping is not supported",
            );
        }
    }

    /// How the answer is sent.
    fn validate(self, _: &mut Reader, _: &str, ctx: &Ctx) -> Option<FreeResponseInput> {
        Some(FreeResponseInput {
            request: self,
            stream_from: ctx.limits.heavy_threshold as usize,
            as_arrow: ctx.format == Format::Arrow,
        })
    }
}

/// Dry friction: give `force`, or `coefficient` with `normal_force` (F = μ·N); for a torsional
/// system, `torque`.
#[request(into = Friction)]
#[derive(ToSchema)]
pub struct FrictionInput {
    /// Friction force F, N; or "2 lbf".
    /// Example: `"5 N"`.
    #[field(quantity = FORCE, above = 0, note = "leave friction out for none: a zero friction force never stops the mass, so it has no half cycles to count")]
    pub force: Option<f64>,
    /// Coefficient of friction μ (with `normal_force`); μ·N must be > 0.
    /// Example: `0.1`.
    #[field(quantity = DIMENSIONLESS, above = 0)]
    pub coefficient: Option<f64>,
    /// Normal force N, N (with `coefficient`); or "98.1 N", "22 lbf".
    /// Example: `"98.0665 N"`.
    #[field(quantity = FORCE, min = 0)]
    pub normal_force: Option<f64>,
    /// Friction torque of a torsional system, N·m; or "400 N*m", "300 lbf*ft".
    /// Example: `"400 N*m"`.
    #[field(quantity = TORQUE, above = 0, note = "leave friction out for none: a zero friction force never stops the mass, so it has no half cycles to count")]
    pub torque: Option<f64>,
}

/// The friction force F (N, or N·m for torsion; > 0): as given, or μ·N.
#[derive(Debug, Clone, Copy)]
pub struct Friction(f64);

impl FrictionInput {
    /// A torsional system takes a torque, a translational one a force or μ with N; F > 0.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<Friction> {
        let k = Self::KEYS;
        let torsional = r.torsional();
        let (kind, wrong): (&str, &[(&str, bool)]) = if torsional {
            (
                "a torsional system takes torque",
                &[
                    (k.force, self.force.is_some()),
                    (k.normal_force, self.normal_force.is_some()),
                ],
            )
        } else {
            (
                "a translational system takes force or coefficient with normal_force",
                &[(k.torque, self.torque.is_some())],
            )
        };
        let one = if torsional {
            exactly_one(r, at, &[(k.torque, self.torque.is_some())])
        } else {
            exactly_one(
                r,
                at,
                &[
                    (k.force, self.force.is_some()),
                    (k.coefficient, self.coefficient.is_some()),
                ],
            )
        };
        if !one {
            return None;
        }
        for (key, _) in wrong.iter().filter(|(_, given)| *given) {
            r.error(pointer(at, key), kind);
        }
        let f = match (self.torque, self.force, self.coefficient, self.normal_force) {
            (Some(t), ..) if torsional => t,
            (_, Some(f), ..) => f,
            (_, _, Some(mu), Some(n)) => {
                let f = mu * n;
                if f <= 0.0 {
                    return r.refused(
                        pointer(at, k.coefficient),
                        format!(
                            "must be greater than 0 (leave friction out for none: a zero \
                             friction force never stops the mass, so it has no half cycles to \
                             count), got {}",
                            crate::units::num(f)
                        ),
                    );
                }
                f
            }
            _ => {
                return r.refused(
                    pointer(at, k.normal_force),
                    "required with coefficient: F = μ·N",
                );
            }
        };
        Some(Friction(f))
    }
}

/// How the dry friction stops the motion.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FrictionOutput {
    /// The friction force, N; for a torsional system the friction torque, N·m (also in
    /// `torque`; kept here for the clients that read it).
    #[schema(example = 400.0)]
    #[unit("N", torsional = "N*m")]
    pub force: f64,
    /// The friction torque of a torsional system, N·m; `null` for a translational one.
    #[schema(example = 400.0)]
    #[unit("N*m")]
    pub torque: Option<f64>,
    /// Amplitude lost per cycle without viscous damping, 4F/k, m (rad for torsion).
    #[schema(example = 0.032_595)]
    #[unit("m", torsional = "rad")]
    pub amplitude_loss_per_cycle: f64,
    /// Half cycles (motion between two stops of the velocity) before the mass sticks; with
    /// viscous damping too heavy to oscillate, those before it creeps to rest.
    #[schema(example = 6)]
    #[unit("1")]
    pub half_cycles: u64,
    /// Whether the mass sticks in finite time (|k·x| ≤ F at a stop of the velocity).
    #[schema(example = true)]
    pub stops: bool,
    /// When it sticks, s; `null` if it never does in finite time.
    #[schema(example = 0.4485)]
    #[unit("s")]
    pub stop_time_s: Option<f64>,
    /// Where it comes to rest, m (rad for torsion): where it sticks; or, with viscous damping
    /// too heavy to oscillate, the edge ±F/k of the sticking band that it creeps towards,
    /// reached only as t → ∞ (`stops` false, `stop_time_s` null); `null` when it was not
    /// followed to rest.
    #[schema(example = 0.006_935)]
    #[unit("m", torsional = "rad")]
    pub rest_position: Option<f64>,
}

/// The motion in closed form.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FreeResponseSummary {
    /// A in x(t) = A·e^(−ζωn·t)·cos(ωd·t − φ), m; `null` when the motion does not oscillate.
    #[schema(example = 0.005_006)]
    #[unit("m", torsional = "rad")]
    pub amplitude: Option<f64>,
    /// φ in that formula, rad (−π..π); `null` when the motion does not oscillate.
    #[schema(example = 0.050_063)]
    #[unit("rad")]
    pub phase_rad: Option<f64>,
    /// The largest |x| on [0, duration].
    pub peak: PeakOutput,
    /// Time constant of the first-order part when there is no spring (k = 0, c ≠ 0): the
    /// velocity decays as e^(−t·c/m) (a rotor in viscous bearings, J·ω̇ + ct·ω = 0: J/ct), s;
    /// `null` otherwise.
    #[schema(example = json!(null))]
    #[unit("s")]
    pub first_order_time_constant_s: Option<f64>,
    /// Dry friction: half cycles, stop and rest position; `null` without friction.
    pub friction: Option<FrictionOutput>,
}

/// Sampled motion; all arrays have `points` elements.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SeriesOutput {
    /// t, s.
    #[schema(example = json!([0.0, 0.5, 1.0]))]
    #[unit("s")]
    pub time_s: Vec<f64>,
    /// x(t), m.
    #[schema(example = json!([0.005, 0.0004, -0.003]))]
    #[unit("m", torsional = "rad")]
    pub displacement: Vec<f64>,
    /// ẋ(t), m/s.
    #[schema(example = json!([0.0, -0.03, 0.01]))]
    #[unit("m/s", torsional = "rad/s")]
    pub velocity: Vec<f64>,
    /// ẍ(t), m/s².
    #[schema(example = json!([-0.5, -0.01, 0.3]))]
    #[unit("m/s^2", torsional = "rad/s^2")]
    pub acceleration: Vec<f64>,
}

impl From<Series> for SeriesOutput {
    fn from(s: Series) -> Self {
        SeriesOutput {
            time_s: s.time,
            displacement: s.displacement,
            velocity: s.velocity,
            acceleration: s.acceleration,
        }
    }
}

/// What the figure, the table and a streamed JSON need besides the answer.
#[derive(Debug, Clone)]
pub struct FreePlot {
    /// The system (its caption, its units).
    pub sys: Sdof,
    /// The friction force or torque, if any.
    pub friction: Option<f64>,
    /// From how many samples the JSON and the CSV are streamed.
    pub stream_from: usize,
    /// A long series asked for as Arrow, not sampled yet: sampled batch by batch as it is
    /// sent ([`crate::api::response::arrow::sampled_response`]). Only then; any other answer is sampled
    /// before it is written (the series empty until then).
    pub later: Option<Later>,
}

/// A series to be sampled as it is sent: the motion, bounded beforehand on its window.
#[derive(Debug, Clone)]
pub struct Later {
    motion: FreeMotion,
    duration: f64,
    points: usize,
}

impl FreeResponseResponse {
    /// The answer with its series sampled, if it was left for later (never, but for Arrow).
    fn sampled(mut self) -> Result<FreeResponseResponse, ApiError> {
        if let Some(Later {
            motion,
            duration,
            points,
        }) = self.plot.later.take()
        {
            self.series = motion.sample(duration, points)?.into();
        }
        Ok(self)
    }
}

/// Response of `POST /v1/free-response`.
#[derive(Debug, Serialize, ToSchema)]
pub struct FreeResponseResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// Amplitude, phase and exact peak.
    pub response: FreeResponseSummary,
    /// The sampled series.
    pub series: SeriesOutput,
    /// For the figure, the table and the JSON: the system, the friction, and from how many
    /// samples the answer is streamed.
    #[serde(skip)]
    #[schema(ignore)]
    pub plot: FreePlot,
}

/// Free vibration from initial conditions.
///
/// The exact solution of m·ẍ + c·ẋ + k·x = 0 in every regime (undamped, under-, critically and
/// overdamped, negative damping, negative stiffness), by one closed form that is continuous
/// across ζ = 1; accurate to 1e-9 of the response's scale (1e-13 measured).
#[utoipa::path(
    post,
    path = "/v1/free-response",
    tag = "analyses",
    request_body(content = FreeResponseRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The motion: properties, closed form, exact peak, series. With `Accept: text/csv` (or `format=csv`): the series as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): displacement and velocity against time as an SVG plot.",
         content((FreeResponseResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn free_response(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<FreeResponse>(body).await
}

/// `/v1/free-response`.
pub struct FreeResponse;

impl Analysis for FreeResponse {
    const NAME: &'static str = "free-response";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/properties/damping_ratio", "damping ratio ζ"),
        ("/properties/regime", "regime"),
        ("/response/peak/displacement", "peak [m]"),
        ("/response/peak/time_s", "at [s]"),
    ];
    const TABLES: bool = true;
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[(
        &[FreeResponseRequest::KEYS.samples, SamplesInput::KEYS.points],
        "500",
    )];
    type Request = FreeResponseRequest;

    /// The samples, and with friction the half cycles until the mass sticks.
    fn cost(input: &FreeResponseInput) -> u64 {
        let request = &input.request;
        let (x0, v0) = (request.initial.displacement, request.initial.velocity);
        let friction = request.friction.map(|f| f.0);
        request
            .samples
            .points
            .saturating_add(friction.map_or(0, |f| {
                4 * friction_half_cycles(&request.system.sdof, x0, v0, f)
            }))
    }

    type Answer = FreeResponseResponse;

    fn solve(input: FreeResponseInput) -> Result<FreeResponseResponse, ApiError> {
        let FreeResponseInput {
            request:
                FreeResponseRequest {
                    system: SystemInput { sdof: sys, .. },
                    initial,
                    samples,
                    friction,
                },
            stream_from,
            as_arrow,
        } = input;
        let (x0, v0) = (initial.displacement, initial.velocity);
        let (duration, points) = (samples.duration, samples.points as usize);
        let friction = friction.map(|f| f.0);
        let mut plot = FreePlot {
            sys: sys.clone(),
            friction,
            stream_from,
            later: None,
        };
        let first_order =
            (sys.wn2() == 0.0 && sys.decay_rate() != 0.0).then(|| 0.5 / sys.decay_rate());
        let motion = sys.free_motion(x0, v0)?;
        if let Some(f) = friction {
            return with_friction(plot, x0, v0, f, duration, points);
        }
        let duration = duration.unwrap_or_else(|| motion.default_duration());
        let series = if as_arrow && points >= stream_from && motion.bounded_on(duration) {
            // Finite throughout, as bounded beforehand: sampled as it is sent.
            motion.check_window(duration)?;
            plot.later = Some(Later {
                motion: motion.clone(),
                duration,
                points,
            });
            Series::default()
        } else {
            // Sampled in full first: an overflow is a 422 before a byte of the answer is sent.
            motion.sample(duration, points)?
        };
        let peak = motion.peak(duration);
        let (amplitude, phase) = motion.amplitude_phase().unzip();
        Ok(FreeResponseResponse {
            properties: Properties::from(&sys),
            response: FreeResponseSummary {
                amplitude,
                phase_rad: phase,
                peak: PeakOutput {
                    displacement: peak.displacement,
                    time_s: peak.time,
                },
                first_order_time_constant_s: first_order,
                friction: None,
            },
            series: series.into(),
            plot,
        })
    }

    fn json(answer: FreeResponseResponse, slot: Slot) -> Result<Response, ApiError> {
        let answer = answer.sampled()?;
        let points = answer.series.time_s.len();
        if points < answer.plot.stream_from {
            return json_response_sized(&answer, 4 * points);
        }
        stream_series(slot, &answer.properties, &answer.response, answer.series)
    }

    fn figure(answer: &FreeResponseResponse) -> Option<Figure<'_>> {
        Some(series_figure(
            &answer.plot.sys,
            &answer.series,
            answer.plot.friction,
        ))
    }

    fn arrow(
        mut answer: FreeResponseResponse,
        slot: Slot,
        stream_from: usize,
    ) -> Result<Response, ApiError> {
        let Some(later) = answer.plot.later.take() else {
            return analysis::arrow_of_table::<Self>(answer, slot, stream_from);
        };
        let header = series_header(&answer.plot.sys);
        let scalars = crate::api::response::arrow::scalars(&answer);
        let Later {
            motion,
            duration,
            points,
        } = later;
        let sample = move |from, len| {
            let s = motion.sample_part(duration, points, from, len).ok()?;
            Some(vec![s.time, s.displacement, s.velocity, s.acceleration])
        };
        Ok(crate::api::response::arrow::sampled_response(
            &header, scalars, points, sample, slot,
        ))
    }

    fn table(answer: FreeResponseResponse) -> Option<Table> {
        // An Arrow answer's series is the only one left for later, and it is not tabled.
        let answer = answer.sampled().ok()?;
        let s = answer.series;
        Some(Table {
            header: series_header(&answer.plot.sys),
            columns: vec![
                Cells::Numbers(s.time_s),
                Cells::Numbers(s.displacement),
                Cells::Numbers(s.velocity),
                Cells::Numbers(s.acceleration),
            ],
        })
    }
}

/// About how many half cycles the motion with dry friction `f` takes to stop, at most: the
/// amplitude (x0² + (v0/ωn)²)^½ falls by 2F/k each half cycle without viscous damping, faster
/// with it. Capped at [`crate::solver::coulomb::MAX_HALF_CYCLES`], where the solver stops.
fn friction_half_cycles(sys: &Sdof, x0: f64, v0: f64, f: f64) -> u64 {
    let cap = crate::solver::coulomb::MAX_HALF_CYCLES as f64;
    let (Some(k), Some(wn)) = (sys.stiffness(), sys.natural_frequency()) else {
        return cap as u64;
    };
    let amplitude = x0.hypot(v0 / wn);
    let n = amplitude * k / (2.0 * f.abs()) + 2.0;
    if n.is_finite() {
        n.min(cap) as u64
    } else {
        cap as u64
    }
}

/// The series' plot: displacement and velocity against time.
fn series_figure<'a>(sys: &Sdof, s: &'a SeriesOutput, friction: Option<f64>) -> Figure<'a> {
    let (x, v) = if sys.is_torsional() {
        ("angle [rad]", "angular velocity [rad/s]")
    } else {
        ("displacement [m]", "velocity [m/s]")
    };
    let mut caption = system_caption(
        sys.damping_ratio(),
        sys.natural_frequency().map(|w| w / TAU),
    );
    if let Some(f) = friction {
        let unit = if sys.is_torsional() { "N·m" } else { "N" };
        caption = format!("{caption}, friction {} {unit}", short(f));
    }
    let title = if caption.is_empty() {
        "Free response".to_string()
    } else {
        format!("Free response ({caption})")
    };
    time_history(
        title,
        &s.time_s,
        vec![
            (x, "displacement", &s.displacement),
            (v, "velocity", &s.velocity),
        ],
    )
}

/// A large answer, streamed: the head (properties, response) is checked and serialized as
/// usual; the series (finite by construction) is written in chunks as it is formatted.
fn stream_series(
    slot: Slot,
    properties: &Properties,
    response: &FreeResponseSummary,
    series: SeriesOutput,
) -> Result<Response, ApiError> {
    let head = (
        json::to_vec(properties, 16).map_err(json_error)?,
        json::to_vec(response, 16).map_err(json_error)?,
    );
    Ok(stream_json(slot, move |out| {
        out.write_all(b"{\"properties\":")?;
        out.write_all(&head.0)?;
        out.write_all(b",\"response\":")?;
        out.write_all(&head.1)?;
        out.write_all(b",\"series\":{\"time_s\":")?;
        out.floats(&series.time_s)?;
        out.write_all(b",\"displacement\":")?;
        out.floats(&series.displacement)?;
        out.write_all(b",\"velocity\":")?;
        out.floats(&series.velocity)?;
        out.write_all(b",\"acceleration\":")?;
        out.floats(&series.acceleration)?;
        out.write_all(b"}}")
    }))
}

fn with_friction(
    plot: FreePlot,
    x0: f64,
    v0: f64,
    friction: f64,
    duration: Option<f64>,
    points: usize,
) -> Result<FreeResponseResponse, ApiError> {
    let sys = &plot.sys;
    let motion = sys
        .coulomb_motion(x0, v0, friction)
        .map_err(|e| ApiError::field(path(&[FreeResponseRequest::KEYS.friction]), e.to_string()))?;
    let free_window = sys.free_motion(x0, v0)?.default_duration();
    let duration = duration.unwrap_or_else(|| match motion.stop() {
        Some((t, _)) if t > 0.0 => t * 1.1,
        _ => free_window,
    });
    let mut series = Series::default();
    for i in 0..points {
        let t = crate::solver::grid::time(duration, i, points);
        let (x, v, a) = motion.state(t);
        series.time.push(t);
        series.displacement.push(x);
        series.velocity.push(v);
        series.acceleration.push(a);
    }
    let (peak, t_peak) = motion.peak(duration);
    let properties = Properties::from(sys);
    let torque = Some(friction).filter(|_| sys.is_torsional());
    Ok(FreeResponseResponse {
        properties,
        response: FreeResponseSummary {
            amplitude: None,
            phase_rad: None,
            peak: PeakOutput {
                displacement: peak,
                time_s: t_peak,
            },
            first_order_time_constant_s: None,
            friction: Some(FrictionOutput {
                force: friction,
                torque,
                amplitude_loss_per_cycle: motion.loss_per_cycle(),
                half_cycles: motion.half_cycle_count() as u64,
                stops: motion.stop().is_some(),
                stop_time_s: motion.stop().map(|(t, _)| t),
                rest_position: motion.rest_position(),
            }),
        },
        series: series.into(),
        plot,
    })
}
