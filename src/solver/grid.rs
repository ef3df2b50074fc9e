//! Evenly spaced samples: the one grid every series and sweep uses.
//!
//! ```text
//! x_i = from + (to − from)·i/(n − 1)     i = 0 … n − 1, x_(n−1) = to exactly
//! x_i = from·(to/from)^(i/(n − 1))        log spacing (evenly spaced logarithms)
//! ```
//!
//! `i/(n−1)·span` rather than `i·h`: no error accumulates and the last point lands exactly on
//! the end (a window of 1 s ends at 1.0, not 0.9999999999999999).

/// How the points of a sweep are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spacing {
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced logarithms (a constant ratio); needs `from > 0`.
    Log,
}

/// The fraction i/(n−1) of the way along a grid of `points` (0 for a single point).
fn fraction(i: usize, points: usize) -> f64 {
    i as f64 / points.saturating_sub(1).max(1) as f64
}

/// Point `i` of `points` from `from` to `to` (the last one exactly `to`).
pub fn point(from: f64, to: f64, i: usize, points: usize, spacing: Spacing) -> f64 {
    if i + 1 == points {
        return to;
    }
    let f = fraction(i, points);
    match spacing {
        Spacing::Linear => from + (to - from) * f,
        Spacing::Log => from * (to / from).powf(f),
    }
}

/// Sample time `i` of `points` over [0, duration].
pub fn time(duration: f64, i: usize, points: usize) -> f64 {
    point(0.0, duration, i, points, Spacing::Linear)
}

/// The `points` sample times over [0, duration].
pub fn times(duration: f64, points: usize) -> Vec<f64> {
    (0..points).map(|i| time(duration, i, points)).collect()
}

/// A sweep of `points` values from `from` to `to`, with its spacing kept (a plot draws a log
/// sweep on a log axis).
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The values, in the sweep's own unit (Hz for a frequency sweep).
    pub values: Vec<f64>,
    /// How they are spaced.
    pub spacing: Spacing,
}

impl Sweep {
    /// The sweep from `from` to `to`.
    pub fn new(from: f64, to: f64, points: usize, spacing: Spacing) -> Sweep {
        Sweep {
            values: (0..points)
                .map(|i| point(from, to, i, points, spacing))
                .collect(),
            spacing,
        }
    }

    /// Whether it is log-spaced.
    pub fn is_log(&self) -> bool {
        self.spacing == Spacing::Log
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ends_are_exact_and_the_steps_even() {
        let t = times(1.0, 11);
        assert_eq!(t[0], 0.0);
        assert_eq!(t[10], 1.0);
        assert_eq!(t[3], 0.3);
        assert_eq!(times(0.7, 1), vec![0.7]);
        let s = Sweep::new(1.0, 1000.0, 4, Spacing::Log);
        assert_eq!(s.values[3], 1000.0);
        for (got, want) in s.values.iter().zip([1.0, 10.0, 100.0, 1000.0]) {
            assert!((got - want).abs() <= 1e-13 * want, "{got} vs {want}");
        }
        assert!(s.is_log());
        assert_eq!(
            Sweep::new(0.0, 3.0, 4, Spacing::Linear).values,
            [0.0, 1.0, 2.0, 3.0]
        );
    }
}
