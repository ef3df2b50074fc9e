//! `POST /v1/transient-response`: the response to a force history, exact in every regime.

use crate::api::analysis::{self, Analysis};
use crate::api::inputs::samples::{InitialInput, PeakOutput, SamplesInput, series_header};
use crate::api::inputs::system::{self, Properties, SystemInput};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{
    Column, Named, Names, check_pairs, exactly_one, path, request, takes_only,
};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, system_caption, time_history};
use crate::api::{ctx::Ctx, ctx::Slot};
use crate::solver::transient::{self, Loading, Named as Excitation, Sample, Transient};
use crate::solver::{Param, Sdof};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The excitation: `type` and the fields that type takes.
///
/// | type | fields | force |
/// | --- | --- | --- |
/// | `step` | `force` | F0 from t = 0 (e.g. the weight) |
/// | `ramp` | `rate` | rate·t |
/// | `ramp_hold` | `force`, `rise_time` | F0·t/t1 until t1, then F0 |
/// | `rectangular_pulse` | `force`, `duration` | F0 until td, then 0 |
/// | `half_sine_pulse` | `force`, `duration` | F0·sin(πt/td) until td, then 0 |
/// | `harmonic` | `force`, `frequency` | F0·cos(Ωt), transient included |
/// | `base_acceleration` | `acceleration` | base moving with ÿ = a0 |
/// | `base_velocity` | `velocity` | base moving at ẏ = v0 from t = 0 (a tow line that snags) |
/// | `base_harmonic` | `amplitude` or `acceleration`, `frequency` | base moving as y = Y·sin(Ωt) from t = 0 (`acceleration`: the amplitude Y·Ω² of ÿ), transient included |
/// | `base_table` | `times`, `accelerations` | base acceleration piecewise linear, held after the last time |
/// | `table` | `times`, `forces` | piecewise linear, held after the last time |
#[request(validate)]
#[derive(ToSchema)]
pub struct ExcitationInput {
    /// One of `step`, `ramp`, `ramp_hold`, `rectangular_pulse`, `half_sine_pulse`, `harmonic`,
    /// `base_acceleration`, `base_velocity`, `base_harmonic`, `base_table`, `table`.
    #[schema(example = "half_sine_pulse", value_type = Kind)]
    pub r#type: Kind,
    /// Force level or amplitude F0, N; or "2 kN", "50 lbf" (a torque, N·m, for a torsional
    /// system).
    /// Example: `"100 N"`.
    #[field(quantity = FORCE, torsional = TORQUE)]
    pub force: Option<f64>,
    /// Rate of a ramp, N/s; or "5 kN/s" (N·m/s for a torsional system).
    /// Example: `"500 N/s"`.
    #[field(quantity = FORCE_RATE, torsional = TORQUE_RATE)]
    pub rate: Option<f64>,
    /// Rise time t1 of a ramp then hold, s; or "50 ms".
    /// Example: `"50 ms"`.
    #[field(quantity = TIME, above = 0)]
    pub rise_time: Option<f64>,
    /// Duration td of a pulse, s; or "10 ms".
    /// Example: `"10 ms"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// Frequency of a harmonic force or base motion (> 0 for base motion); a number is in Hz.
    /// Example: `"5 Hz"`.
    #[field(quantity = FREQUENCY, min = 0)]
    pub frequency: Option<f64>,
    /// Constant acceleration a0 of the base (base_acceleration), or the amplitude Y·Ω² of the
    /// base's acceleration (base_harmonic), m/s²; or "0.5 g".
    /// Example: `"0.5 g"`.
    #[field(quantity = ACCELERATION)]
    pub acceleration: Option<f64>,
    /// Displacement amplitude Y of harmonic base motion, m; or "2 mm".
    /// Example: `"2 mm"`.
    #[field(quantity = LENGTH)]
    pub amplitude: Option<f64>,
    /// Constant velocity v0 of the base from t = 0, m/s; or "5 km/h".
    /// Example: `"2 m/s"`.
    #[field(quantity = VELOCITY)]
    pub velocity: Option<f64>,
    /// Times of a tabulated force, s (numbers, or strings with a unit); from 0, not decreasing
    /// (a repeated time is a jump); up to 100,000.
    #[field(quantity = TIME, limit = max_table_pairs)]
    #[schema(example = json!([0, "10 ms", 0.02]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// Forces at those times, N (numbers, or strings with a unit).
    #[field(quantity = FORCE, torsional = TORQUE, limit = max_table_pairs)]
    #[schema(example = json!([0, "100 N", 0]), value_type = Option<Vec<Qty>>, inline)]
    pub forces: Option<Column>,
    /// Base accelerations at those times (base_table), m/s² (numbers, or strings with a unit
    /// such as "2 g").
    #[field(quantity = ACCELERATION, limit = max_table_pairs)]
    #[schema(example = json!([0, "5 g", 0]), value_type = Option<Vec<Qty>>, inline)]
    pub accelerations: Option<Column>,
}

/// The coordinate of a transient's displacement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(description = "The coordinate x: `absolute`, or `relative_to_base` for base motion.")]
pub enum Coordinate {
    /// The mass's own displacement.
    Absolute,
    /// The mass's displacement relative to the moving base.
    RelativeToBase,
}

/// The kinds of excitation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "ExcitationType",
    description = "The kind of excitation; each takes the fields the excitation's table names."
)]
pub enum Kind {
    Step,
    Ramp,
    RampHold,
    RectangularPulse,
    HalfSinePulse,
    Harmonic,
    BaseAcceleration,
    BaseVelocity,
    BaseHarmonic,
    BaseTable,
    Table,
}

/// The fields of each kind, for the spec (`x-variants` on `ExcitationInput`).
pub fn variants() -> serde_json::Value {
    crate::api::request::declare::variants(Kind::takes)
}

impl Kind {
    /// The fields this kind takes.
    pub(crate) fn takes(self) -> &'static [&'static str] {
        const K: ExcitationInputKeys = ExcitationInput::KEYS;
        match self {
            Kind::Step => &[K.force],
            Kind::Ramp => &[K.rate],
            Kind::RampHold => &[K.force, K.rise_time],
            Kind::RectangularPulse | Kind::HalfSinePulse => &[K.force, K.duration],
            Kind::Harmonic => &[K.force, K.frequency],
            Kind::BaseAcceleration => &[K.acceleration],
            Kind::BaseVelocity => &[K.velocity],
            Kind::BaseHarmonic => &[K.amplitude, K.acceleration, K.frequency],
            Kind::BaseTable => &[K.times, K.accelerations],
            Kind::Table => &[K.times, K.forces],
        }
    }

    /// Whether it moves a base (along a line: translational systems only).
    fn moves_base(self) -> bool {
        matches!(
            self,
            Kind::BaseAcceleration | Kind::BaseVelocity | Kind::BaseHarmonic | Kind::BaseTable
        )
    }
}

impl ExcitationInput {
    /// Exactly the fields its type takes (base motion: of a translational system); a table
    /// from t = 0.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (kind, k) = (self.r#type, Self::KEYS);
        let harmonic = kind == Kind::BaseHarmonic;
        // A harmonic base motion takes its amplitude or its acceleration: one of the two.
        let either: &[&str] = if harmonic {
            &[k.amplitude, k.acceleration]
        } else {
            &[]
        };
        takes_only(
            r,
            at,
            (kind.name(), kind.takes(), either),
            &self.given(),
            |key| {
                if harmonic && key == k.frequency {
                    "required: a frequency (a number is in Hz; or \"3600 rpm\")".to_string()
                } else {
                    format!("required for type {}", kind.name())
                }
            },
        );
        if harmonic {
            exactly_one(
                r,
                at,
                &[
                    (k.amplitude, self.amplitude.is_some()),
                    (k.acceleration, self.acceleration.is_some()),
                ],
            );
        }
        if kind == Kind::BaseHarmonic
            && let Some(f) = self.frequency.filter(|f| *f <= 0.0)
        {
            r.error(
                pointer(at, k.frequency),
                format!("must be greater than 0, got {}", num(f)),
            );
        }
        if kind.moves_base() && r.torsional() {
            r.error(
                pointer(at, k.r#type),
                format!(
                    "{} moves a base along a line: it applies to translational systems",
                    kind.name()
                ),
            );
        }
        let column = if kind == Kind::BaseTable {
            (k.accelerations, &self.accelerations)
        } else {
            (k.forces, &self.forces)
        };
        if let (Some(times), (name, Some(values))) = (&self.times, column)
            && check_pairs(r, at, (k.times, &times.0), (name, &values.0))
            && let Some(t0) = times.0.first().filter(|t| **t != 0.0)
        {
            r.error(
                pointer(&pointer(at, k.times), "0"),
                format!("the table starts at t = 0, got {}", num(*t0)),
            );
        }
    }

    /// The excitation as the solution takes it, of a system of mass `mass` (validated: each
    /// field its type takes is given).
    fn loading(&self, mass: f64) -> Loading {
        let (f, t) = (
            self.force.unwrap_or_default(),
            self.duration.unwrap_or_default(),
        );
        let column = |c: &Option<Column>| c.as_ref().map(|c| c.0.clone()).unwrap_or_default();
        let omega = TAU * self.frequency.unwrap_or_default();
        let named = match self.r#type {
            Kind::Step => Excitation::Step { force: f },
            Kind::Ramp => Excitation::Ramp {
                rate: self.rate.unwrap_or_default(),
            },
            Kind::RampHold => Excitation::RampHold {
                force: f,
                rise_time: self.rise_time.unwrap_or_default(),
            },
            Kind::RectangularPulse => Excitation::RectangularPulse {
                force: f,
                duration: t,
            },
            Kind::HalfSinePulse => Excitation::HalfSinePulse {
                force: f,
                duration: t,
            },
            Kind::Harmonic => Excitation::Harmonic { force: f, omega },
            Kind::BaseAcceleration => Excitation::BaseAcceleration {
                acceleration: self.acceleration.unwrap_or_default(),
                mass,
            },
            Kind::BaseVelocity => Excitation::BaseVelocity {
                velocity: self.velocity.unwrap_or_default(),
            },
            Kind::BaseHarmonic => Excitation::BaseHarmonic {
                amplitude: self
                    .amplitude
                    .or(self.acceleration.map(|a| a / (omega * omega)))
                    .unwrap_or_default(),
                omega,
                mass,
            },
            Kind::BaseTable => Excitation::BaseTable {
                times: column(&self.times),
                accelerations: column(&self.accelerations),
                mass,
            },
            Kind::Table => Excitation::Table {
                times: column(&self.times),
                forces: column(&self.forces),
            },
        };
        named.loading()
    }
}

/// Request of `POST /v1/transient-response`.
#[request(into = TransientInput, check(needs_mass: system))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "10 kg", "stiffness": "40 kN/m", "damping_ratio": 0.05},
    "excitation": {"type": "half_sine_pulse", "force": "1 kN", "duration": "20 ms"},
    "samples": {"points": 5}
}))]
pub struct TransientRequest {
    /// The system: mass and stiffness (k > 0) are required; c ≥ 0.
    #[field(with = system::stable)]
    pub system: SystemInput,
    /// Initial state (default rest). For base motion, the state just before the base starts
    /// to move, relative to the base (then at rest, so also absolute); for base_velocity the
    /// relative velocity just after the snag is this velocity minus the base's.
    #[field(default = json!({}))]
    #[schema(value_type = Option<InitialInput>)]
    pub initial: InitialInput,
    /// The excitation.
    #[field(required = "{\"type\": …} and the fields its type takes")]
    pub excitation: ExcitationInput,
    /// Sampling (optional): default, the excitation's own length plus five damped periods
    /// (or five time constants), 1001 points; up to 1,000,000.
    #[field(default = json!({}))]
    #[schema(value_type = Option<SamplesInput>)]
    pub samples: SamplesInput,
}

/// A transient request as its solution takes it.
pub struct TransientInput {
    request: TransientRequest,
    /// The excitation as the solution takes it (its pieces, window and base motion).
    loading: Loading,
    /// The window, s: as given, or the default one.
    duration: f64,
    /// The samples and the exact peak search in the window.
    cost: u64,
}

impl TransientRequest {
    /// A force needs the mass (and so the stiffness).
    fn needs_mass(r: &mut Reader, _: &str, system: &SystemInput) {
        if system.sdof.mass().is_none() || system.sdof.stiffness().is_none() {
            r.error(
                system.pointer_of(Param::Mass),
                "required: a transient under a force needs the mass (and so the stiffness)",
            );
        }
    }

    /// The loading, the window and the cost, from all the inputs.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<TransientInput> {
        let sys = &self.system.sdof;
        // `needs_mass` has made sure of the mass.
        let ex = self.excitation.loading(sys.mass()?);
        let duration = match self.samples.duration {
            Some(d) => d,
            None => match ex.default_window(sys) {
                Ok(window) => ex.end + window,
                Err(e) => {
                    r.refuse(e.into());
                    return None;
                }
            },
        };
        // The cost: the samples, and the exact peak search (twice: the displacement and the
        // velocity), whose grid grows with the periods in the window.
        let search = transient::search_cost(sys, &ex.segments, duration);
        if !search.feasible() {
            r.refuse(too_long_to_search(
                &search,
                duration,
                self.samples.duration.is_some(),
            ));
            return None;
        }
        let cost = self
            .samples
            .points
            .saturating_add(2 * search.evaluations as u64)
            .max(ex.segments.len() as u64);
        Some(TransientInput {
            request: self,
            loading: ex,
            duration,
            cost,
        })
    }
}

/// A largest force and when it occurs.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcePeak {
    /// The largest magnitude, N.
    #[schema(example = 1250.0)]
    #[unit("N", torsional = "N*m")]
    pub force: f64,
    /// When, s; `null` when the force is zero throughout (no damper, or no motion), so that
    /// no instant is singled out.
    #[schema(example = 0.012)]
    #[unit("s")]
    pub time_s: Option<f64>,
}

impl ForcePeak {
    fn of(force: f64, time_s: f64) -> ForcePeak {
        ForcePeak {
            force,
            time_s: (force != 0.0).then_some(time_s),
        }
    }
}

/// The state when a pulse (or a ramp) ends.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct PulseEnd {
    /// End of the pulse, s.
    #[schema(example = 0.02)]
    #[unit("s")]
    pub time_s: f64,
    /// x there, m.
    #[schema(example = 0.021)]
    #[unit("m", torsional = "rad")]
    pub displacement: f64,
    /// ẋ there, m/s.
    #[schema(example = -0.3)]
    #[unit("m/s", torsional = "rad/s")]
    pub velocity: f64,
}

/// Summary of the transient.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct TransientSummary {
    /// The largest |x| in the window, located exactly (a zero of the velocity, found by
    /// bisection to the last bit, or a segment boundary).
    pub peak: PeakOutput,
    /// Largest |k·x|.
    pub max_spring_force: ForcePeak,
    /// Largest |c·ẋ| (0, at no time, when undamped).
    pub max_damper_force: ForcePeak,
    /// F0/k for the excitations with a force level (step, ramp_hold, pulses, harmonic), or
    /// −m·a0/k (the relative deflection the base's acceleration would hold statically) for
    /// base_acceleration, m·Y·Ω²/k (that of the peak base acceleration) for base_harmonic, m;
    /// `null` for tables and base_velocity.
    #[schema(example = 0.025)]
    #[unit("m", torsional = "rad")]
    pub static_deflection: Option<f64>,
    /// |peak| / |static_deflection|: the dynamic load factor; `null` without a force level.
    #[schema(example = 1.62)]
    #[unit("1")]
    pub dynamic_load_factor: Option<f64>,
    /// The state at the end of the pulse (rectangular, half-sine) or of the rise (ramp_hold).
    pub pulse_end: Option<PulseEnd>,
    /// Amplitude of the free vibration left once a pulse or a ramp_hold's rise has ended, m,
    /// measured there: √(u² + ((ẋ + ζωn·u)/ωd)²) with u = x − x_rest about the final rest
    /// position x_rest (0 after a pulse, F0/k after the rise); `null` for other excitations or
    /// when the system does not oscillate (ζ ≥ 1).
    #[schema(example = 0.018)]
    #[unit("m", torsional = "rad")]
    pub residual_amplitude: Option<f64>,
}

/// The sampled response; every array has `points` elements.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct TransientSeries {
    /// t, s.
    #[schema(example = json!([0.0, 0.01, 0.02]))]
    #[unit("s")]
    pub time_s: Vec<f64>,
    /// x(t), m (relative to the base for base motion).
    #[schema(example = json!([0.0, 0.004, 0.02]))]
    #[unit("m", torsional = "rad")]
    pub displacement: Vec<f64>,
    /// ẋ(t), m/s.
    #[schema(example = json!([0.0, 0.9, 0.6]))]
    #[unit("m/s", torsional = "rad/s")]
    pub velocity: Vec<f64>,
    /// ẍ(t), m/s².
    #[schema(example = json!([0.0, 80.0, -70.0]))]
    #[unit("m/s^2", torsional = "rad/s^2")]
    pub acceleration: Vec<f64>,
    /// f(t), N (for base motion, the equivalent force −m·a0 on the relative coordinate).
    #[schema(example = json!([0.0, 1000.0, 0.0]))]
    #[unit("N", torsional = "N*m")]
    pub force: Vec<f64>,
    /// For base motion, the absolute displacement of the mass x = z + y, m (z the relative
    /// `displacement`, y the base's motion from y = 0 at t = 0); `null` otherwise.
    #[schema(example = json!(null))]
    #[unit("m")]
    pub absolute_displacement: Option<Vec<f64>>,
    /// For base motion, ẋ = ż + ẏ, m/s; `null` otherwise.
    #[schema(example = json!(null))]
    #[unit("m/s")]
    pub absolute_velocity: Option<Vec<f64>>,
    /// For base motion, ẍ = z̈ + ÿ, m/s² (what an accelerometer on the mass reads); `null`
    /// otherwise.
    #[schema(example = json!(null))]
    #[unit("m/s^2")]
    pub absolute_acceleration: Option<Vec<f64>>,
}

/// Response of `POST /v1/transient-response`.
#[derive(Debug, Serialize, ToSchema)]
pub struct TransientResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// `absolute`, or `relative_to_base` for base motion (x is then the spring deflection).
    #[schema(example = "absolute", value_type = Coordinate)]
    pub coordinate: &'static str,
    /// Peak, largest forces, pulse end and residual vibration.
    pub response: TransientSummary,
    /// The sampled response.
    pub series: TransientSeries,
    /// For the figure and the table: the system.
    #[serde(skip)]
    #[schema(ignore)]
    pub sys: Sdof,
}

/// Transient response to a force history or base motion.
///
/// Exact solutions for every damping regime — superposed closed forms for harmonic pieces and
/// the exact (ramp-invariant) solution for piecewise-linear force — not a step-by-step ODE
/// integrator: a step, ramp, ramp then hold, rectangular or half-sine pulse, a harmonic force
/// with its transient, base motion at constant acceleration or velocity, or a tabulated force.
#[utoipa::path(
    post,
    path = "/v1/transient-response",
    tag = "analyses",
    request_body(content = TransientRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Peak, largest forces, pulse end, residual vibration, series. With `Accept: text/csv` (or `format=csv`): the series as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): displacement and the applied force against time as an SVG plot.",
         content((TransientResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn transient_response(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<TransientAnalysis>(body).await
}

/// `/v1/transient-response` (its answer is [`TransientResponse`]).
pub struct TransientAnalysis;

impl Analysis for TransientAnalysis {
    const NAME: &'static str = "transient-response";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/response/peak/displacement", "peak [m]"),
        ("/response/peak/time_s", "at [s]"),
        ("/response/dynamic_load_factor", "dynamic load factor"),
        ("/response/residual_amplitude", "residual amplitude [m]"),
    ];
    const TABLES: bool = true;
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[(
        &[TransientRequest::KEYS.samples, SamplesInput::KEYS.points],
        "500",
    )];
    // A 100,000-pair force table is about 2 MB of JSON.
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = TransientRequest;

    fn cost(input: &TransientInput) -> u64 {
        input.cost
    }

    type Answer = TransientResponse;

    fn solve(input: TransientInput) -> Result<TransientResponse, ApiError> {
        let TransientInput {
            request:
                TransientRequest {
                    system: SystemInput { sdof: sys, .. },
                    initial,
                    samples,
                    ..
                },
            loading: ex,
            duration,
            ..
        } = input;
        let ex = &ex;
        // The initial state relative to the base: for a base velocity, just after the snag.
        let v0 = initial.velocity - ex.base_velocity.unwrap_or(0.0);
        transient(
            &sys,
            initial.displacement,
            v0,
            ex,
            duration,
            samples.points as usize,
        )
    }

    fn json(answer: TransientResponse, _: Slot) -> Result<Response, ApiError> {
        // About 5 numbers a sample, 8 with the absolute motion of base excitation.
        let per_sample = if answer.series.absolute_displacement.is_some() {
            8
        } else {
            5
        };
        let floats = per_sample * answer.series.time_s.len();
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &TransientResponse) -> Option<Figure<'_>> {
        let torsional = answer.sys.is_torsional();
        let caption = system_caption(
            answer.sys.damping_ratio(),
            answer.sys.natural_frequency().map(|w| w / TAU),
        );
        let series = &answer.series;
        let (y, load, load_name) = if torsional {
            ("angle [rad]", "torque [N·m]", "applied torque")
        } else {
            ("displacement [m]", "force [N]", "applied force")
        };
        let mut figure = time_history(
            format!("Transient response ({caption})"),
            &series.time_s,
            vec![
                (y, "displacement", &series.displacement),
                (load, load_name, &series.force),
            ],
        );
        // The exact peak (not the largest sample), marked on the displacement.
        let peak = &answer.response.peak;
        let unit = if torsional { "rad" } else { "m" };
        figure.panels[0].verticals.push((
            peak.time_s,
            format!(
                "peak {} {unit} at {} s",
                short(peak.displacement),
                short(peak.time_s)
            ),
        ));
        Some(figure)
    }

    fn table(answer: TransientResponse) -> Option<Table> {
        // The free response's columns, and the load.
        let mut header = series_header(&answer.sys);
        header.push(if answer.sys.is_torsional() {
            "torque_n_m"
        } else {
            "force_n"
        });
        let s = answer.series;
        let mut columns = vec![
            Cells::Numbers(s.time_s),
            Cells::Numbers(s.displacement),
            Cells::Numbers(s.velocity),
            Cells::Numbers(s.acceleration),
            Cells::Numbers(s.force),
        ];
        // The absolute motion of the mass, beside the relative one, for base motion.
        if let (Some(x), Some(v), Some(a)) = (
            s.absolute_displacement,
            s.absolute_velocity,
            s.absolute_acceleration,
        ) {
            header.extend([
                "absolute_displacement_m",
                "absolute_velocity_m_s",
                "absolute_acceleration_m_s2",
            ]);
            columns.extend([Cells::Numbers(x), Cells::Numbers(v), Cells::Numbers(a)]);
        }
        Some(Table { header, columns })
    }
}

/// The 422 for a window whose exact peak search would not resolve every extreme, or would
/// take too long.
fn too_long_to_search(cost: &transient::SearchCost, duration: f64, given: bool) -> ApiError {
    let window = if given {
        format!("the window of {duration:.6e} s")
    } else {
        format!(
            "the default window ({duration:.6e} s: the excitation and five periods or time \
             constants of the system)"
        )
    };
    let period = cost
        .period
        .map_or(String::new(), |p| format!(" of {p:.6e} s"));
    let detail = if cost.periods > transient::MAX_SEARCH_PERIODS {
        format!(
            "{window} spans {:.3e} periods of the fastest motion{period} in one piece of the \
             force; the exact peak search resolves at most {} (16 points a period): give a \
             shorter samples.duration, or check the magnitudes and units of the inputs",
            cost.periods,
            transient::MAX_SEARCH_PERIODS
        )
    } else {
        format!(
            "{window} needs about {:.3e} evaluations for the exact peak search, more than the \
             {:.0e} one request may take: give a shorter samples.duration or fewer force \
             segments",
            cost.evaluations,
            transient::MAX_SEARCH_EVALUATIONS
        )
    };
    ApiError::field(
        path(&[TransientRequest::KEYS.samples, SamplesInput::KEYS.duration]),
        detail,
    )
}

/// The transient's answer: the motion sampled, its exact peak and largest forces, the state
/// at a pulse's end and the vibration left after it.
fn transient(
    sys: &Sdof,
    x0: f64,
    v0: f64,
    ex: &Loading,
    duration: f64,
    points: usize,
) -> Result<TransientResponse, ApiError> {
    let tr = Transient::new(sys, x0, v0, &ex.segments)
        .map_err(|e| ApiError::field(path(&[TransientRequest::KEYS.excitation]), e.to_string()))?;
    let (_, c, k) = tr.coefficients();
    let samples = tr.sample(duration, points);
    let (peak, t_peak) = tr.extreme(duration, |s| s.displacement, |s| s.velocity);
    let (v_max, t_v) = tr.extreme(duration, |s| s.velocity, |s| s.acceleration);
    let static_deflection = ex.level.map(|f| f / k);
    let pulse_end = ex.pulse_end.filter(|t| *t <= duration).map(|t| {
        let s = tr.at(t);
        PulseEnd {
            time_s: t,
            displacement: s.displacement,
            velocity: s.velocity,
        }
    });
    // About the rest position the final force holds: 0 after a pulse, F0/k after a rise.
    let times = crate::solver::grid::times(duration, points);
    let base_at: Option<Vec<(f64, f64, f64)>> = ex
        .base
        .as_ref()
        .map(|b| times.iter().map(|t| b.at(*t)).collect());
    let absolute = |pick: fn(&Sample, (f64, f64, f64)) -> f64| -> Option<Vec<f64>> {
        base_at
            .as_ref()
            .map(|ys| samples.iter().zip(ys).map(|(s, y)| pick(s, *y)).collect())
    };
    // About the rest position the final force holds: 0 after a pulse, F0/k after a rise.
    let residual_amplitude = ex.residual_amplitude(sys, &tr);
    Ok(TransientResponse {
        sys: sys.clone(),
        properties: Properties::from(sys),
        coordinate: if ex.relative {
            Coordinate::RelativeToBase
        } else {
            Coordinate::Absolute
        }
        .name(),
        response: TransientSummary {
            peak: PeakOutput {
                displacement: peak,
                time_s: t_peak,
            },
            max_spring_force: ForcePeak::of(k * peak.abs(), t_peak),
            max_damper_force: ForcePeak::of(c * v_max.abs(), t_v),
            static_deflection,
            dynamic_load_factor: static_deflection
                .filter(|d| *d != 0.0)
                .map(|d| peak.abs() / d.abs()),
            pulse_end,
            residual_amplitude,
        },
        series: TransientSeries {
            time_s: times.clone(),
            displacement: samples.iter().map(|s| s.displacement).collect(),
            velocity: samples.iter().map(|s| s.velocity).collect(),
            acceleration: samples.iter().map(|s| s.acceleration).collect(),
            force: samples.iter().map(|s| s.force).collect(),
            absolute_displacement: absolute(|s, y| s.displacement + y.0),
            absolute_velocity: absolute(|s, y| s.velocity + y.1),
            absolute_acceleration: absolute(|s, y| s.acceleration + y.2),
        },
    })
}
