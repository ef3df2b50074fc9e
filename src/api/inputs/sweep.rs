//! The frequency sweep shared by the steady-state analyses, and reading a driving frequency.

use crate::api::ctx::Ctx;
use crate::api::request::declare::{Field, Named, Spec, named_field, request};
use crate::api::request::input::{Reader, pointer, present};
pub use crate::solver::grid::{Spacing, Sweep};
use crate::units::Dimension;
use crate::units::num;
use serde_json::{Map, Value};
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

/// A sweep over frequency: `points` frequencies from `from` to `to`, both included.
#[request(validate)]
#[derive(ToSchema, Debug, Clone, Copy)]
pub struct SweepInput {
    /// First frequency; a number is in Hz (or "600 rpm", "10 rad/s"); > 0 for a log sweep.
    /// Example: `0.1`.
    #[field(quantity = FREQUENCY, min = 0)]
    pub from: f64,
    /// Last frequency, greater than `from`; a number is in Hz.
    /// Example: `"10 Hz"`.
    #[field(quantity = FREQUENCY, min = 0)]
    pub to: f64,
    /// Number of frequencies, from 2 to the service's `MAX_SWEEP_POINTS` (100,000 unless
    /// configured).
    #[field(min = 2, limit = max_sweep_points, default = 200)]
    #[schema(example = 200, value_type = Option<u64>)]
    pub points: u64,
    /// `linear` or `log` (evenly spaced logarithms).
    #[field(default = "linear")]
    #[schema(example = "log", value_type = Option<spec_names::Spacing>)]
    pub spacing: Spacing,
}

impl SweepInput {
    /// A log sweep starts above 0; a sweep ends above its start.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        if self.spacing == Spacing::Log && self.from <= 0.0 {
            r.error(
                pointer(at, Self::KEYS.from),
                format!(
                    "must be greater than 0 for a log sweep, got {}",
                    num(self.from)
                ),
            );
        } else if self.to <= self.from {
            r.error(
                pointer(at, Self::KEYS.to),
                format!(
                    "must be greater than from ({} Hz), got {} Hz",
                    num(self.from),
                    num(self.to)
                ),
            );
        }
    }
}

impl SweepInput {
    /// The frequencies, Hz.
    pub fn sweep(&self) -> Sweep {
        Sweep::new(self.from, self.to, self.points as usize, self.spacing)
    }
}

/// What a sweep's figure needs besides the answer: the system (its caption, its units) and
/// whether the sweep is log-spaced (then both axes are).
#[derive(Debug, Clone)]
pub struct SweepPlot {
    /// The system swept.
    pub sys: crate::solver::Sdof,
    /// Log-spaced.
    pub log: bool,
}

/// The spacings of a sweep.
pub const SPACINGS: [&str; 2] = ["linear", "log"];

impl Named for Spacing {
    const ALL: &'static [Spacing] = &[Spacing::Linear, Spacing::Log];
    fn name(self) -> &'static str {
        match self {
            Spacing::Linear => SPACINGS[0],
            Spacing::Log => SPACINGS[1],
        }
    }
}
named_field!(Spacing);

/// Reads `body.sweep` (optional).
pub fn read_sweep(r: &mut Reader, body: &Map<String, Value>, ctx: &Ctx) -> Option<SweepInput> {
    let value = body.get("sweep").filter(|v| !v.is_null())?;
    SweepInput::read(r, value, "/sweep", &Spec::NONE, ctx)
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
    known: &[&str],
    what: &str,
) -> Option<&'v Map<String, Value>> {
    if !present(map, key) {
        r.error(pointer("", key), format!("required: {what}"));
        return None;
    }
    r.child(map, "", key, known)
}
