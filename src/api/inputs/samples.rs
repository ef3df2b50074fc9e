//! The state at t = 0, the time window and its samples, and a series' columns and peak: read
//! and answered by the free and the transient response.

use crate::api::request::input::{Qty, Reader, schema_fields};
use crate::solver::Sdof;
use crate::units::Dimension;
use serde::Serialize;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// Samples when `samples.points` is not given.
pub const DEFAULT_POINTS: u64 = 1001;

/// The state at t = 0.
#[derive(ToSchema, Clone, Copy)]
pub struct InitialInput {
    /// Initial displacement x₀, m; or "5 mm", "0.2 in" (torsional: an angle θ₀, rad, or "6 deg").
    /// Default 0.
    /// Example: `"5 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub displacement: f64,
    /// Initial velocity v₀, m/s; or "100 mm/s", "3 in/s" (torsional: θ̇₀, a number in rad/s, or
    /// "3000 rpm"). Default 0.
    /// Example: `0.1`.
    #[schema(value_type = Option<Qty>, inline)]
    pub velocity: f64,
}

impl InitialInput {
    /// The initial state as read (each default 0).
    pub fn of((x0, v0): (Option<f64>, Option<f64>)) -> InitialInput {
        InitialInput {
            displacement: x0.unwrap_or(0.0),
            velocity: v0.unwrap_or(0.0),
        }
    }
}

/// The time window and resolution of the series.
#[derive(ToSchema, Clone, Copy)]
pub struct SamplesInput {
    /// Length of the window T, s; or "500 ms", "2 min". Must be > 0. Default: five damped
    /// periods or five time constants of the slowest part, whichever is shorter.
    /// Example: `"2 s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub duration: Option<f64>,
    /// Number of samples, evenly spaced from t = 0 to t = T inclusive: 2 to 1,000,000.
    /// Default 1001.
    #[schema(example = 501, minimum = 2, maximum = 1_000_000, value_type = Option<u64>)]
    pub points: usize,
}

impl SamplesInput {
    /// The sampling as read (`points` by default [`DEFAULT_POINTS`]).
    pub fn of((duration, points): (Option<f64>, Option<u64>)) -> SamplesInput {
        SamplesInput {
            duration,
            points: points.unwrap_or(DEFAULT_POINTS) as usize,
        }
    }
}

/// The fields of `initial`.
pub static INITIAL_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<InitialInput>);
static SAMPLES_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<SamplesInput>);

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

/// The column names of a series, with their units (angles for a torsional system).
pub fn series_header(sys: &Sdof) -> Vec<&'static str> {
    if sys.is_torsional() {
        vec![
            "time_s",
            "displacement_rad",
            "velocity_rad_s",
            "acceleration_rad_s2",
        ]
    } else {
        vec![
            "time_s",
            "displacement_m",
            "velocity_m_s",
            "acceleration_m_s2",
        ]
    }
}

/// Reads `body.samples`: (duration > 0 in s, points in 2..=max), each `None` when not given.
pub fn read_samples(
    r: &mut Reader,
    map: &serde_json::Map<String, serde_json::Value>,
    max_points: u64,
) -> (Option<f64>, Option<u64>) {
    let Some(s) = r.child(map, "", "samples", &SAMPLES_FIELDS) else {
        return (None, None);
    };
    let d = r
        .quantity(s, "/samples", "duration", Dimension::TIME)
        .map(|q| q.si());
    if let Some(d) = d {
        r.check("/samples/duration", d > 0.0, "must be greater than 0", d);
    }
    (d, r.count(s, "/samples", "points", 2, max_points))
}
