//! The frequency sweep shared by the steady-state analyses, and reading a driving frequency.

use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields, show};
pub use crate::solver::grid::{Spacing, Sweep};
use crate::units::Dimension;
use crate::units::num;
use serde_json::{Map, Value};
use std::sync::LazyLock;
use utoipa::ToSchema;

/// The spec's enum of spacings, named as the spec names it (beside the solver's `Spacing`).
pub mod spec_names {
    crate::api::spec::names::name_set!(
        /// The spacing of a sweep.
        Spacing,
        "Values evenly spaced (`linear`) or with evenly spaced logarithms (`log`).",
        crate::api::spec::names::strings(super::SPACINGS)
    );
}

/// Frequencies when `sweep.points` is not given.
pub const DEFAULT_SWEEP_POINTS: u64 = 200;

/// A sweep over frequency: `points` frequencies from `from` to `to`, both included.
#[derive(ToSchema, Debug, Clone, Copy)]
pub struct SweepInput {
    /// First frequency; a number is in Hz (or "600 rpm", "10 rad/s"). ≥ 0 (> 0 for a log sweep).
    /// Example: `0.1`.
    #[schema(value_type = Qty, inline)]
    pub from: f64,
    /// Last frequency, greater than `from`; a number is in Hz.
    /// Example: `"10 Hz"`.
    #[schema(value_type = Qty, inline)]
    pub to: f64,
    /// Number of frequencies, 2 to 100,000. Default 200.
    #[schema(example = 200, minimum = 2, maximum = 100_000, value_type = Option<u64>)]
    pub points: u64,
    /// `linear` (default) or `log` (evenly spaced logarithms).
    #[schema(example = "log", value_type = Option<spec_names::Spacing>)]
    pub spacing: Spacing,
}

impl SweepInput {
    /// The frequencies, Hz.
    pub fn sweep(&self) -> Sweep {
        Sweep::new(self.from, self.to, self.points as usize, self.spacing)
    }
}

static SWEEP_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<SweepInput>);

/// What a sweep's figure needs besides the answer: the system (its caption, its units) and
/// whether the sweep is log-spaced (then both axes are).
#[derive(Debug, Clone)]
pub struct SweepPlot {
    /// The system swept.
    pub sys: crate::solver::Sdof,
    /// Log-spaced.
    pub log: bool,
}

/// Reads `body.sweep` (optional).
/// The spacings of a sweep.
pub const SPACINGS: [&str; 2] = ["linear", "log"];

pub fn read_sweep(
    r: &mut Reader,
    body: &Map<String, Value>,
    max_points: u64,
) -> Option<SweepInput> {
    let at = "/sweep";
    let map = r.child(body, "", "sweep", &SWEEP_FIELDS)?;
    let from = required_frequency(r, map, at, "from", true);
    let to = required_frequency(r, map, at, "to", true);
    let points = r
        .count(map, at, "points", 2, max_points)
        .unwrap_or(DEFAULT_SWEEP_POINTS);
    let log = match map.get("spacing") {
        None | Some(Value::Null) => false,
        Some(Value::String(s)) if s == SPACINGS[0] => false,
        Some(Value::String(s)) if s == SPACINGS[1] => true,
        Some(other) => {
            r.error(
                pointer(at, "spacing"),
                format!("expected \"linear\" or \"log\", got {}", show(other)),
            );
            return None;
        }
    };
    let (from, to) = (from?, to?);
    if log && from <= 0.0 {
        r.error(
            "/sweep/from",
            format!("must be greater than 0 for a log sweep, got {}", num(from)),
        );
        return None;
    }
    if to <= from {
        r.error(
            "/sweep/to",
            format!(
                "must be greater than from ({} Hz), got {} Hz",
                num(from),
                num(to)
            ),
        );
        return None;
    }
    let spacing = if log { Spacing::Log } else { Spacing::Linear };
    Some(SweepInput {
        from,
        to,
        points,
        spacing,
    })
}

/// A frequency field, in Hz, that must be there (`zero_ok`: ≥ 0 rather than > 0).
pub fn required_frequency(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    key: &str,
    zero_ok: bool,
) -> Option<f64> {
    let here = pointer(at, key);
    let Some(q) = r.quantity(map, at, key, Dimension::FREQUENCY) else {
        if !present(map, key) {
            r.error(
                here,
                "required: a frequency (a number is in Hz; or \"3600 rpm\")",
            );
        }
        return None;
    };
    let hz = q.hz();
    let ok = if zero_ok { hz >= 0.0 } else { hz > 0.0 };
    let rule = if zero_ok {
        "must not be negative"
    } else {
        "must be greater than 0"
    };
    r.check(&here, ok, rule, hz).then_some(hz)
}

/// A positive quantity that must be there.
pub fn required_positive(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    key: &str,
    dimension: Dimension,
    what: &str,
) -> Option<f64> {
    let here = pointer(at, key);
    let Some(q) = r.quantity(map, at, key, dimension) else {
        if !present(map, key) {
            r.error(here, format!("required: {what}"));
        }
        return None;
    };
    let v = q.si();
    r.check(&here, v > 0.0, "must be greater than 0", v)
        .then_some(v)
}

/// A required object.
pub fn required_child<'v>(
    r: &mut Reader,
    map: &'v Map<String, Value>,
    key: &str,
    known: &[String],
    what: &str,
) -> Option<&'v Map<String, Value>> {
    if !present(map, key) {
        r.error(pointer("", key), format!("required: {what}"));
        return None;
    }
    r.child(map, "", key, known)
}
