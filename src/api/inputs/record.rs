//! What the analyses of a measured record share: its clock from evenly spaced times, and the
//! spectral density's default options.

use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::numbers::short;
use crate::solver::spectral::{self, Detrend, Options, Window};
use crate::units::num;

/// How far a time may be off the even grid, in steps, for a record to be evenly sampled.
pub const EVEN_TIMES: f64 = 1e-9;

/// The sample rate of a record's `times` (at `at`, the times' pointer), evenly spaced within
/// [`EVEN_TIMES`] of a step; else the error is recorded at the first time off the grid.
pub fn sample_rate(r: &mut Reader, at: &str, t: &[f64]) -> Option<f64> {
    match spectral::sample_rate_of(t, EVEN_TIMES) {
        Ok(fs) => Some(fs),
        Err((i, off)) => {
            let n = t.len();
            let step = (t[n - 1] - t[0]) / (n - 1).max(1) as f64;
            let detail = if step > 0.0 {
                format!(
                    "the times must be evenly spaced (within {EVEN_TIMES:e} of a step): time {} \
                     s is {} steps of {} s off the even grid from {} s to {} s; resample the \
                     record, or give sample_rate",
                    num(t[i]),
                    short(off),
                    num(step),
                    num(t[0]),
                    num(t[n - 1])
                )
            } else {
                format!(
                    "the times must increase: the last, {} s, is not after the first, {} s",
                    num(t[n - 1]),
                    num(t[0])
                )
            };
            r.error(pointer(at, &i.to_string()), detail);
            None
        }
    }
}

/// A record's sample rate: `sample_rate` if given, else from its `times` (at `at`/`times_key`:
/// as many as the `n` values, evenly spaced); `None` with the error recorded (or none given:
/// the declaration's "one of" group has said so).
pub fn clock(
    r: &mut Reader,
    (at, times_key): (&str, &str),
    rate: Option<f64>,
    times: Option<&[f64]>,
    n: usize,
) -> Option<f64> {
    match (rate, times) {
        (Some(fs), _) => Some(fs),
        (None, Some(t)) if t.len() != n => {
            r.error(
                pointer(at, times_key),
                format!("must have as many times as values ({n}), got {}", t.len()),
            );
            None
        }
        (None, Some(t)) => sample_rate(r, &pointer(at, times_key), t),
        (None, None) => None,
    }
}

/// The spectral density's defaults for a record of `n` samples: Hann, half overlap, the
/// segment nearest n/8, each segment's mean taken out.
pub fn welch_defaults(n: usize) -> Options {
    let segment = spectral::default_segment(n);
    Options {
        segment,
        overlap: segment / 2,
        window: Window::Hann,
        detrend: Detrend::Constant,
    }
}
