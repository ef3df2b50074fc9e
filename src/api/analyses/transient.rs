//! `POST /v1/transient-response`: the response to a force history, exact in every regime.

use crate::api::analysis::{self, Analysis};
use crate::api::inputs::samples::{
    INITIAL_FIELDS, InitialInput, PeakOutput, SamplesInput, read_samples, series_header,
};
use crate::api::inputs::system::{
    Accept, Properties, SystemInput, load_dimensions, read_initial, read_system_input,
};
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields, show};
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::plot::{Figure, short, system_caption, time_history};
use crate::api::spec::names::name_set;
use crate::api::{ctx::Ctx, ctx::Slot};
use crate::solver::Sdof;
use crate::solver::transient::{self, Loading, Named, Sample, Transient};
use crate::units::num;
use crate::units::{Dimension, Quantity, closest};
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

name_set!(
    /// The excitation of a transient.
    ExcitationType,
    "The kind of excitation; each takes the fields the excitation's table names.",
    crate::api::spec::names::strings(TYPES)
);

/// The excitation types, as `type` names them.
pub const TYPES: [&str; 11] = [
    "step",
    "ramp",
    "ramp_hold",
    "rectangular_pulse",
    "half_sine_pulse",
    "harmonic",
    "base_acceleration",
    "base_velocity",
    "base_harmonic",
    "base_table",
    "table",
];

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
#[derive(ToSchema)]
pub struct ExcitationInput {
    /// One of `step`, `ramp`, `ramp_hold`, `rectangular_pulse`, `half_sine_pulse`, `harmonic`,
    /// `base_acceleration`, `base_velocity`, `base_harmonic`, `base_table`, `table`.
    #[schema(example = "half_sine_pulse", value_type = ExcitationType)]
    pub r#type: &'static str,
    /// Force level or amplitude F0, N; or "2 kN", "50 lbf" (a torque, N·m, for a torsional
    /// system).
    /// Example: `"100 N"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub force: Option<f64>,
    /// Rate of a ramp, N/s; or "5 kN/s" (N·m/s for a torsional system).
    /// Example: `"500 N/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub rate: Option<f64>,
    /// Rise time t1 of a ramp then hold, s; or "50 ms". Must be > 0.
    /// Example: `"50 ms"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub rise_time: Option<f64>,
    /// Duration td of a pulse, s; or "10 ms". Must be > 0.
    /// Example: `"10 ms"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub duration: Option<f64>,
    /// Frequency of a harmonic force (≥ 0) or base motion (> 0); a number is in Hz.
    /// Example: `"5 Hz"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub frequency: Option<f64>,
    /// Constant acceleration a0 of the base (base_acceleration), or the amplitude Y·Ω² of the
    /// base's acceleration (base_harmonic), m/s²; or "0.5 g".
    /// Example: `"0.5 g"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub acceleration: Option<f64>,
    /// Displacement amplitude Y of harmonic base motion, m; or "2 mm".
    /// Example: `"2 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub amplitude: Option<f64>,
    /// Constant velocity v0 of the base from t = 0, m/s; or "5 km/h".
    /// Example: `"2 m/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub velocity: Option<f64>,
    /// Times of a tabulated force, s (numbers, or strings with a unit); from 0, not decreasing
    /// (a repeated time is a jump); up to 100,000.
    #[schema(example = json!([0, "10 ms", 0.02]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Vec<f64>>,
    /// Forces at those times, N (numbers, or strings with a unit).
    #[schema(example = json!([0, "100 N", 0]), value_type = Option<Vec<Qty>>, inline)]
    pub forces: Option<Vec<f64>>,
    /// Base accelerations at those times (base_table), m/s² (numbers, or strings with a unit
    /// such as "2 g").
    #[schema(example = json!([0, "5 g", 0]), value_type = Option<Vec<Qty>>, inline)]
    pub accelerations: Option<Vec<f64>>,
    /// The excitation as the solution takes it: its pieces, window and base motion.
    #[schema(ignore)]
    pub solved: Loading,
}

/// Request of `POST /v1/transient-response`.
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "10 kg", "stiffness": "40 kN/m", "damping_ratio": 0.05},
    "excitation": {"type": "half_sine_pulse", "force": "1 kN", "duration": "20 ms"},
    "samples": {"points": 5}
}))]
pub struct TransientRequest {
    /// The system: mass and stiffness (k > 0) are required; c ≥ 0.
    pub system: SystemInput,
    /// Initial state (default rest). For base motion, the state just before the base starts
    /// to move, relative to the base (then at rest, so also absolute); for base_velocity the
    /// relative velocity just after the snag is this velocity minus the base's.
    #[schema(value_type = Option<InitialInput>)]
    pub initial: InitialInput,
    /// The excitation.
    pub excitation: ExcitationInput,
    /// Sampling (optional): default, the excitation's own length plus five damped periods
    /// (or five time constants), 1001 points; up to 1,000,000.
    #[schema(value_type = Option<SamplesInput>)]
    pub samples: SamplesInput,
    /// The window (as given, or the default one) and the cost of the exact peak search in
    /// it, found while reading.
    #[schema(ignore)]
    pub window: (f64, u64),
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<TransientRequest>);
static EXCITATION_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<ExcitationInput>);

/// A largest force and when it occurs.
#[derive(Debug, Serialize, ToSchema)]
pub struct ForcePeak {
    /// The largest magnitude, N.
    #[schema(example = 1250.0)]
    pub force: f64,
    /// When, s; `null` when the force is zero throughout (no damper, or no motion), so that
    /// no instant is singled out.
    #[schema(example = 0.012)]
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
#[derive(Debug, Serialize, ToSchema)]
pub struct PulseEnd {
    /// End of the pulse, s.
    #[schema(example = 0.02)]
    pub time_s: f64,
    /// x there, m.
    #[schema(example = 0.021)]
    pub displacement: f64,
    /// ẋ there, m/s.
    #[schema(example = -0.3)]
    pub velocity: f64,
}

/// Summary of the transient.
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
    pub static_deflection: Option<f64>,
    /// |peak| / |static_deflection|: the dynamic load factor; `null` without a force level.
    #[schema(example = 1.62)]
    pub dynamic_load_factor: Option<f64>,
    /// The state at the end of the pulse (rectangular, half-sine) or of the rise (ramp_hold).
    pub pulse_end: Option<PulseEnd>,
    /// Amplitude of the free vibration left once a pulse or a ramp_hold's rise has ended, m,
    /// measured there: √(u² + ((ẋ + ζωn·u)/ωd)²) with u = x − x_rest about the final rest
    /// position x_rest (0 after a pulse, F0/k after the rise); `null` for other excitations or
    /// when the system does not oscillate (ζ ≥ 1).
    #[schema(example = 0.018)]
    pub residual_amplitude: Option<f64>,
}

/// The sampled response; every array has `points` elements.
#[derive(Debug, Serialize, ToSchema)]
pub struct TransientSeries {
    /// t, s.
    #[schema(example = json!([0.0, 0.01, 0.02]))]
    pub time_s: Vec<f64>,
    /// x(t), m (relative to the base for base motion).
    #[schema(example = json!([0.0, 0.004, 0.02]))]
    pub displacement: Vec<f64>,
    /// ẋ(t), m/s.
    #[schema(example = json!([0.0, 0.9, 0.6]))]
    pub velocity: Vec<f64>,
    /// ẍ(t), m/s².
    #[schema(example = json!([0.0, 80.0, -70.0]))]
    pub acceleration: Vec<f64>,
    /// f(t), N (for base motion, the equivalent force −m·a0 on the relative coordinate).
    #[schema(example = json!([0.0, 1000.0, 0.0]))]
    pub force: Vec<f64>,
    /// For base motion, the absolute displacement of the mass x = z + y, m (z the relative
    /// `displacement`, y the base's motion from y = 0 at t = 0); `null` otherwise.
    #[schema(example = json!(null))]
    pub absolute_displacement: Option<Vec<f64>>,
    /// For base motion, ẋ = ż + ẏ, m/s; `null` otherwise.
    #[schema(example = json!(null))]
    pub absolute_velocity: Option<Vec<f64>>,
    /// For base motion, ẍ = z̈ + ÿ, m/s² (what an accelerometer on the mass reads); `null`
    /// otherwise.
    #[schema(example = json!(null))]
    pub absolute_acceleration: Option<Vec<f64>>,
}

/// Response of `POST /v1/transient-response`.
#[derive(Debug, Serialize, ToSchema)]
pub struct TransientResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// `absolute`, or `relative_to_base` for base motion (x is then the spring deflection).
    #[schema(example = "absolute", value_type = crate::api::spec::names::Coordinate)]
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
    const PLOT_DEFAULTS: &'static [(&'static str, &'static str)] = &[("samples.points", "500")];
    // A 100,000-pair force table is about 2 MB of JSON.
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = TransientRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, ctx: &Ctx) -> Option<TransientRequest> {
        let system = read_system_input(r, map, Accept::Stable);
        let sys = system.as_ref().map(|s| s.sdof.clone());
        if let Some(s) = &sys
            && (s.mass().is_none() || s.stiffness().is_none())
        {
            r.error(
                "/system/mass",
                "required: a transient under a force needs the mass (and so the stiffness)",
            );
        }
        let (x0, v0) = read_initial(r, map, &INITIAL_FIELDS, sys.as_ref());
        let excitation = read_excitation(r, map, sys.as_ref(), ctx.limits.max_table_pairs);
        let (duration, points) = read_samples(r, map, ctx.limits.max_series_points);
        let (sys, excitation) = (sys?, excitation?);
        if r.has_errors() {
            return None;
        }
        let initial = InitialInput::of((x0, v0));
        let samples = SamplesInput::of((duration, points));
        let ex = &excitation.solved;
        let duration = match samples.duration {
            Some(d) => d,
            None => match ex.default_window(&sys) {
                Ok(window) => ex.end + window,
                Err(e) => {
                    r.refuse(e.into());
                    return None;
                }
            },
        };
        // The cost, from all the inputs: the samples, and the exact peak search (twice: the
        // displacement and the velocity), whose grid grows with the periods in the window.
        let search = transient::search_cost(&sys, &ex.segments, duration);
        if !search.feasible() {
            r.refuse(too_long_to_search(
                &search,
                duration,
                samples.duration.is_some(),
            ));
            return None;
        }
        let cost = (samples.points as u64)
            .saturating_add(2 * search.evaluations as u64)
            .max(ex.segments.len() as u64);
        Some(TransientRequest {
            system: system?,
            initial,
            excitation,
            samples,
            window: (duration, cost),
        })
    }

    fn cost(request: &TransientRequest) -> u64 {
        request.window.1
    }

    type Answer = TransientResponse;

    fn solve(request: TransientRequest) -> Result<TransientResponse, ApiError> {
        let TransientRequest {
            system: SystemInput { sdof: sys, .. },
            initial,
            excitation,
            samples,
            window: (duration, _),
        } = request;
        let ex = &excitation.solved;
        // The initial state relative to the base: for a base velocity, just after the snag.
        let v0 = initial.velocity - ex.base_velocity.unwrap_or(0.0);
        transient(&sys, initial.displacement, v0, ex, duration, samples.points)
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
    ApiError::field("/samples/duration", detail)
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
        .map_err(|e| ApiError::field("/excitation", e.to_string()))?;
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
            "relative_to_base"
        } else {
            "absolute"
        },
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

fn read_excitation(
    r: &mut Reader,
    map: &Map<String, Value>,
    sys: Option<&Sdof>,
    max_pairs: usize,
) -> Option<ExcitationInput> {
    let mass = sys.and_then(Sdof::mass);
    let (_, force_dim, rate_dim) = load_dimensions(sys);
    let torsional = sys.is_some_and(Sdof::is_torsional);
    if !present(map, "excitation") {
        r.error(
            "/excitation",
            format!(
                "required: {{\"type\": …}} with type one of {}",
                TYPES.join(", ")
            ),
        );
        return None;
    }
    let ex = r.child(map, "", "excitation", &EXCITATION_FIELDS)?;
    let at = "/excitation";
    let kind = match ex.get("type") {
        Some(Value::String(s)) if TYPES.contains(&s.as_str()) => s.as_str(),
        other => {
            let hint = other
                .and_then(Value::as_str)
                .and_then(|s| closest(s, TYPES))
                .map(|s| format!(" (did you mean \"{s}\"?)"))
                .unwrap_or_default();
            r.error(
                "/excitation/type",
                format!(
                    "expected one of {}, got {}{hint}",
                    TYPES.join(", "),
                    other.map_or("nothing".into(), show)
                ),
            );
            return None;
        }
    };
    let wanted: &[&str] = match kind {
        "step" => &["force"],
        "ramp" => &["rate"],
        "ramp_hold" => &["force", "rise_time"],
        "rectangular_pulse" | "half_sine_pulse" => &["force", "duration"],
        "harmonic" => &["force", "frequency"],
        "base_acceleration" => &["acceleration"],
        "base_velocity" => &["velocity"],
        "base_harmonic" => &["amplitude", "acceleration", "frequency"],
        "base_table" => &["times", "accelerations"],
        _ => &["times", "forces"],
    };
    for key in ex
        .keys()
        .filter(|k| *k != "type" && !wanted.contains(&k.as_str()))
    {
        if EXCITATION_FIELDS.iter().any(|f| f == key) {
            r.error(
                pointer(at, key),
                format!(
                    "does not apply to type {kind}, which takes: {}",
                    wanted.join(", ")
                ),
            );
        }
    }
    let mut need = |key: &str, dim: Dimension| -> Option<Quantity> {
        let q = r.quantity(ex, at, key, dim);
        if q.is_none() && !present(ex, key) {
            r.error(pointer(at, key), format!("required for type {kind}"));
        }
        q
    };
    let positive = |r: &mut Reader, key: &str, v: f64| {
        r.check(&pointer(at, key), v > 0.0, "must be greater than 0", v)
    };
    let named = match kind {
        "step" => Named::Step {
            force: need("force", force_dim)?.si(),
        },
        "ramp" => Named::Ramp {
            rate: need("rate", rate_dim)?.si(),
        },
        "ramp_hold" => {
            let (f, t1) = (need("force", force_dim), need("rise_time", Dimension::TIME));
            let (force, rise_time) = (f?.si(), t1?.si());
            if !positive(r, "rise_time", rise_time) {
                return None;
            }
            Named::RampHold { force, rise_time }
        }
        "rectangular_pulse" | "half_sine_pulse" => {
            let (f, td) = (need("force", force_dim), need("duration", Dimension::TIME));
            let (force, duration) = (f?.si(), td?.si());
            if !positive(r, "duration", duration) {
                return None;
            }
            if kind == "rectangular_pulse" {
                Named::RectangularPulse { force, duration }
            } else {
                Named::HalfSinePulse { force, duration }
            }
        }
        "harmonic" => {
            let (f, freq) = (
                need("force", force_dim),
                need("frequency", Dimension::FREQUENCY),
            );
            let (force, freq) = (f?.si(), freq?);
            if !r.check(
                "/excitation/frequency",
                freq.si() >= 0.0,
                "must not be negative",
                freq.hz(),
            ) {
                return None;
            }
            Named::Harmonic {
                force,
                omega: freq.si(),
            }
        }
        "base_acceleration" | "base_velocity" | "base_harmonic" | "base_table" if torsional => {
            r.error(
                "/excitation/type",
                format!("{kind} moves a base along a line: it applies to translational systems"),
            );
            return None;
        }
        "base_acceleration" => {
            let acceleration = need("acceleration", Dimension::ACCELERATION)?.si();
            Named::BaseAcceleration {
                acceleration,
                mass: mass?,
            }
        }
        "base_velocity" => Named::BaseVelocity {
            velocity: need("velocity", Dimension::VELOCITY)?.si(),
        },
        "base_harmonic" => {
            let mass = mass?;
            let omega =
                crate::api::inputs::sweep::required_frequency(r, ex, at, "frequency", false)? * TAU;
            let amplitude = match r.one_of(ex, at, &["amplitude", "acceleration"])? {
                "amplitude" => r.quantity(ex, at, "amplitude", Dimension::LENGTH)?.si(),
                _ => {
                    r.quantity(ex, at, "acceleration", Dimension::ACCELERATION)?
                        .si()
                        / (omega * omega)
                }
            };
            Named::BaseHarmonic {
                amplitude,
                omega,
                mass,
            }
        }
        "base_table" => {
            let mass = mass?;
            let (times, accelerations) =
                read_table(r, ex, ("accelerations", Dimension::ACCELERATION), max_pairs)?;
            Named::BaseTable {
                times,
                accelerations,
                mass,
            }
        }
        _ => {
            let (times, forces) = read_table(r, ex, ("forces", force_dim), max_pairs)?;
            Named::Table { times, forces }
        }
    };
    let solved = named.loading();
    // The lists of a table, kept for the request as given.
    let [times, forces, accelerations] = match named {
        Named::BaseTable {
            times,
            accelerations,
            ..
        } => [Some(times), None, Some(accelerations)],
        Named::Table { times, forces } => [Some(times), Some(forces), None],
        _ => [None, None, None],
    };
    let kind = TYPES.iter().copied().find(|t| *t == kind)?;
    // The scalar fields given, in SI (a frequency in Hz), as the request holds them: read
    // again, valid now, only those this type takes.
    let mut given = |key: &str, dim: Dimension| -> Option<f64> {
        if !wanted.contains(&key) {
            return None;
        }
        r.quantity(ex, at, key, dim)
            .map(|q| if key == "frequency" { q.hz() } else { q.si() })
    };
    Some(ExcitationInput {
        r#type: kind,
        force: given("force", force_dim),
        rate: given("rate", rate_dim),
        rise_time: given("rise_time", Dimension::TIME),
        duration: given("duration", Dimension::TIME),
        frequency: given("frequency", Dimension::FREQUENCY),
        acceleration: given("acceleration", Dimension::ACCELERATION),
        amplitude: given("amplitude", Dimension::LENGTH),
        velocity: given("velocity", Dimension::VELOCITY),
        times,
        forces,
        accelerations,
        solved,
    })
}

/// A transient's table: from t = 0.
fn read_table(
    r: &mut Reader,
    ex: &Map<String, Value>,
    column: (&str, Dimension),
    max_pairs: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let (times, values) = crate::api::request::declare::read_columns(
        r,
        ex,
        "/excitation",
        ("times", Dimension::TIME),
        column,
        max_pairs,
    )?;
    if times[0] != 0.0 {
        r.error(
            "/excitation/times/0",
            format!("the table starts at t = 0, got {}", num(times[0])),
        );
        return None;
    }
    Some((times, values))
}
