//! The frequency sweep shared by the steady-state analyses, and reading a driving frequency.

use crate::api::ctx::Ctx;
use crate::api::request::declare::request;
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
pub use crate::solver::grid::{Spacing, Sweep};
use crate::units::num;
use utoipa::ToSchema;

/// The spec's enum of spacings, named as the spec names it (beside the solver's `Spacing`).
pub mod spec_names {
    crate::api::request::declare::solver_names!(
        /// The spacing of a sweep.
        Spacing for crate::solver::grid::Spacing,
        "Values evenly spaced (`linear`) or with evenly spaced logarithms (`log`)."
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
