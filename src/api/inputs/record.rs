//! What the analyses of a measured record share: its clock from evenly spaced times, its
//! values held to the service's range in their unit, Welch's segments (window, detrend,
//! overlap) within the work one request may do, and the spectral density's default options.

use crate::api::ctx::Ctx;
use crate::api::request::declare::{Unit, solver_names};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::numbers::short;
use crate::solver::spectral::{self, Detrend, Options, Window};
use crate::units::{LARGEST, num};

solver_names!(
    /// The windows.
    WindowName for Window,
    "scipy's periodic windows: `hann` (default), `hamming`, `blackman`, `rectangular` (scipy's `boxcar`), `flattop`."
);

solver_names!(
    /// The detrends.
    DetrendName for Detrend,
    "What is taken out of each segment before its window: its mean (`constant`, default), its least-squares line (`linear`), or nothing (`none`)."
);

/// The most samples all segments together may process, as a multiple of the service's
/// `MAX_SERIES_POINTS`: a 75 % overlap processes each sample 4 times, 90 % 10 times; 16 is
/// about 0.2 s of FFTs on one core for a million-sample record.
pub const MAX_PASSES: u64 = 16;

/// Whether a measured record's `unit` (at its pointer) is a signal's (not an angle or a rate)
/// and its `values` (at theirs), read in it, stay in the service's range in SI: each within
/// 1e100, the largest computable. Each refusal recorded.
pub fn measured(
    r: &mut Reader,
    (unit_at, unit): (&str, &Unit),
    (at, values): (&str, &[f64]),
) -> bool {
    if unit.dimension.has_angle() {
        r.error(
            unit_at,
            format!(
                "expected the unit of a measured signal (an acceleration, a velocity, a \
                 length, a force, a stress…), got {:?}, {}",
                unit.text,
                unit.dimension.name()
            ),
        );
        return false;
    }
    // The range is held in SI: 1e100 g is 9.8e100 m/s² (a sample is read in the unit).
    let si = unit.si.abs();
    if let Some(i) = values.iter().position(|x| x.abs() * si > LARGEST) {
        let x = values[i];
        r.error(
            pointer(at, &i.to_string()),
            format!(
                "{} {} is {} in SI, beyond the {} every quantity is held to",
                num(x),
                unit.text,
                num(x * unit.si),
                num(LARGEST)
            ),
        );
        return false;
    }
    if let Err(e) =
        crate::units::record_scale(values).and_then(|m| crate::units::computable(m * si))
    {
        r.error(at, format!("the record's largest magnitude in SI {e}"));
        return false;
    }
    true
}

/// Welch's plan for a record of `n` samples: the segment (`segment_points`, at most n, or the
/// default nearest n/8), ⌊overlap·N⌋ shared, the window and detrend; and the segments, their
/// work within [`MAX_PASSES`] records. `None` with the refusal recorded at the pointers
/// `(segment_points, overlap)`.
pub fn segments(
    r: &mut Reader,
    (segment_at, overlap_at): (&str, &str),
    n: usize,
    (segment_points, overlap): (Option<u64>, f64),
    (window, detrend): (Window, Detrend),
    ctx: &Ctx,
) -> Option<(Options, usize)> {
    let segment = match segment_points {
        Some(s) if s as usize > n => {
            r.error(
                segment_at,
                format!("must be at most the record's {n} samples, got {s}"),
            );
            return None;
        }
        Some(s) => s as usize,
        None => spectral::default_segment(n),
    };
    let shared = (overlap * segment as f64).floor() as usize;
    let segments = spectral::segment_count(n, segment, shared);
    let most = MAX_PASSES.saturating_mul(ctx.limits.max_series_points);
    let work = (segments as u64).saturating_mul(segment as u64);
    if work > most {
        r.error(
            overlap_at,
            format!(
                "{segments} segments of {segment} samples would process {work} samples, \
                 more than the {most} one request may ({MAX_PASSES} times the most \
                 samples of a record); take a smaller overlap"
            ),
        );
        return None;
    }
    let options = Options {
        segment,
        overlap: shared,
        window,
        detrend,
    };
    Some((options, segments))
}

/// Whether a CSV column's name says it is the time.
pub fn is_time(name: &str) -> bool {
    matches!(name, "time" | "t" | "time_s" | "seconds" | "sec" | "s")
}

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
