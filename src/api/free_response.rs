//! `POST /v1/free-response`: the motion from initial conditions, exact in every regime.

use super::error::{ApiError, ErrorResponses};
use super::input::{JsonBody, Qty, Reader, schema_fields};
use super::json_response;
use super::system::{Accept, Properties, SystemInput, read_system};
use crate::solver::free::Series;
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// Largest number of samples in one series.
pub const MAX_POINTS: u64 = 1_000_000;
/// Samples when `samples.points` is not given.
pub const DEFAULT_POINTS: u64 = 1001;

/// The state at t = 0.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct InitialInput {
    /// Initial displacement x₀, m; or "5 mm", "0.2 in". Default 0.
    /// Example: `"5 mm"`.
    #[schema(inline)]
    displacement: Option<Qty>,
    /// Initial velocity v₀, m/s; or "100 mm/s", "3 in/s". Default 0.
    /// Example: `0.1`.
    #[schema(inline)]
    velocity: Option<Qty>,
}

/// The time window and resolution of the series.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct SamplesInput {
    /// Length of the window T, s; or "500 ms", "2 min". Must be > 0. Default: five damped
    /// periods or five time constants of the slowest part, whichever is shorter.
    /// Example: `"2 s"`.
    #[schema(inline)]
    duration: Option<Qty>,
    /// Number of samples, evenly spaced from t = 0 to t = T inclusive: 2 to 1,000,000.
    /// Default 1001.
    #[schema(example = 501, minimum = 2, maximum = 1_000_000)]
    points: Option<u64>,
}

/// Request of `POST /v1/free-response`.
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "10 kg", "stiffness": "1000 N/m", "damping_ratio": 0.05},
    "initial": {"displacement": "5 mm", "velocity": 0},
    "samples": {"duration": "2 s", "points": 5}
}))]
#[allow(dead_code)]
pub struct FreeResponseRequest {
    /// The system. Negative stiffness or damping is accepted here (unstable systems).
    system: SystemInput,
    /// Initial conditions (default: x₀ = 0, v₀ = 0).
    initial: Option<InitialInput>,
    /// Sampling of the series (optional).
    samples: Option<SamplesInput>,
}

static REQUEST_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<FreeResponseRequest>);
static INITIAL_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<InitialInput>);
static SAMPLES_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<SamplesInput>);

/// The largest |x| in the window, located exactly (at a zero of the velocity or an end).
#[derive(Debug, Serialize, ToSchema)]
pub struct PeakOutput {
    /// Signed displacement at the peak, m.
    #[schema(example = 0.005)]
    pub displacement: f64,
    /// When it occurs, s.
    #[schema(example = 0.0)]
    pub time_s: f64,
}

/// The motion in closed form.
#[derive(Debug, Serialize, ToSchema)]
pub struct FreeResponseSummary {
    /// A in x(t) = A·e^(−ζωn·t)·cos(ωd·t − φ), m; `null` when the motion does not oscillate.
    #[schema(example = 0.005_006)]
    pub amplitude: Option<f64>,
    /// φ in that formula, rad (−π..π); `null` when the motion does not oscillate.
    #[schema(example = 0.050_063)]
    pub phase_rad: Option<f64>,
    /// The largest |x| on [0, duration].
    pub peak: PeakOutput,
}

/// Sampled motion; all arrays have `points` elements.
#[derive(Debug, Serialize, ToSchema)]
pub struct SeriesOutput {
    /// t, s.
    #[schema(example = json!([0.0, 0.5, 1.0]))]
    pub time_s: Vec<f64>,
    /// x(t), m.
    #[schema(example = json!([0.005, 0.0004, -0.003]))]
    pub displacement: Vec<f64>,
    /// ẋ(t), m/s.
    #[schema(example = json!([0.0, -0.03, 0.01]))]
    pub velocity: Vec<f64>,
    /// ẍ(t), m/s².
    #[schema(example = json!([-0.5, -0.01, 0.3]))]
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

/// Response of `POST /v1/free-response`.
#[derive(Debug, Serialize, ToSchema)]
pub struct FreeResponseResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// Amplitude, phase and exact peak.
    pub response: FreeResponseSummary,
    /// The sampled series.
    pub series: SeriesOutput,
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
        (status = 200, description = "The motion: properties, closed form, exact peak, series.",
         body = FreeResponseResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn free_response(JsonBody(body): JsonBody) -> Result<Response, ApiError> {
    let mut r = Reader::new();
    let map = r.object(&body, "", &REQUEST_FIELDS);
    let (sys, x0, v0, duration, points) = match map {
        Some(map) => {
            let sys = read_system(&mut r, map, Accept::AnySign);
            let initial = r.child(map, "", "initial", &INITIAL_FIELDS);
            let (x0, v0) = match initial {
                Some(i) => (
                    r.quantity(i, "/initial", "displacement", Dimension::LENGTH)
                        .map(|q| q.si()),
                    r.quantity(i, "/initial", "velocity", Dimension::VELOCITY)
                        .map(|q| q.si()),
                ),
                None => (None, None),
            };
            let samples = r.child(map, "", "samples", &SAMPLES_FIELDS);
            let (duration, points) = match samples {
                Some(s) => {
                    let d = r
                        .quantity(s, "/samples", "duration", Dimension::TIME)
                        .map(|q| q.si());
                    if let Some(d) = d {
                        r.check("/samples/duration", d > 0.0, "must be greater than 0", d);
                    }
                    (d, r.count(s, "/samples", "points", 2, MAX_POINTS))
                }
                None => (None, None),
            };
            (sys, x0, v0, duration, points)
        }
        None => (None, None, None, None, None),
    };
    r.finish()?;
    let sys = sys.ok_or_else(ApiError::internal)?;
    let points = points.unwrap_or(DEFAULT_POINTS) as usize;
    let (x0, v0) = (x0.unwrap_or(0.0), v0.unwrap_or(0.0));

    super::blocking(move || {
        let motion = sys.free_motion(x0, v0)?;
        let duration = duration.unwrap_or_else(|| motion.default_duration());
        let series = motion.sample(duration, points)?;
        let peak = motion.peak(duration);
        let (amplitude, phase) = motion.amplitude_phase().unzip();
        json_response(&FreeResponseResponse {
            properties: Properties::from(&sys),
            response: FreeResponseSummary {
                amplitude,
                phase_rad: phase,
                peak: PeakOutput {
                    displacement: peak.displacement,
                    time_s: peak.time,
                },
            },
            series: series.into(),
        })
    })
    .await
}
