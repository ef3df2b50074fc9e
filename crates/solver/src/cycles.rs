//! What is done with counted cycles ([`crate::fatigue::rainflow`]): each corrected for its
//! mean stress to the fully reversed amplitude that does the same damage, and all of them
//! binned into a rainflow matrix.
//!
//! ```text
//! Goodman    S_eq = S_a / (1 − S_m/S_u)
//! Gerber     S_eq = S_a / (1 − (S_m/S_u)²)          (S_m < 0 taken as 0)
//! Soderberg  S_eq = S_a / (1 − S_m/S_y)
//! Morrow     S_eq = S_a / (1 − S_m/σ_f')
//! SWT        S_eq = √(S_max·S_a),  S_max = S_m + S_a  (0 where S_max ≤ 0)
//! ```
//!
//! S_a is the cycle's amplitude (half its range), S_m its mean. Goodman (1899), Gerber (1874),
//! Soderberg (1930), Morrow (1968, with the fatigue strength coefficient σ_f') and Smith,
//! Watson & Topper (1970); as Dowling, *Mechanical Behavior of Materials*, 4th ed., §9.7 and
//! §10.5 give them. A compressive mean lowers S_eq in Goodman's, Soderberg's and Morrow's
//! lines as they are drawn; Gerber's parabola is even in S_m and would make compression as
//! harmful as tension, so a compressive mean counts as 0 there (its usual use). SWT gives no
//! damage to a cycle that never goes into tension. A mean at or beyond the strength the
//! correction divides by makes its denominator 0 or negative: the cycle would fail
//! statically, and [`equivalent`] says which one.

/// A mean-stress correction and the strength it takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Correction {
    /// Goodman's line, S_u.
    Goodman {
        /// The ultimate strength S_u, Pa.
        ultimate: f64,
    },
    /// Gerber's parabola, S_u.
    Gerber {
        /// The ultimate strength S_u, Pa.
        ultimate: f64,
    },
    /// Soderberg's line, S_y.
    Soderberg {
        /// The yield strength S_y, Pa.
        yield_strength: f64,
    },
    /// Morrow's line, σ_f'.
    Morrow {
        /// The fatigue strength coefficient σ_f', Pa.
        coefficient: f64,
    },
    /// Smith, Watson and Topper's √(S_max·S_a).
    Swt,
}

/// A cycle whose mean the correction cannot take: it is at or beyond the strength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeyondMaterial {
    /// The cycle's index in the count.
    pub index: usize,
    /// Its mean, Pa.
    pub mean: f64,
    /// Its amplitude, Pa.
    pub amplitude: f64,
    /// The strength it reaches, Pa.
    pub strength: f64,
}

impl Correction {
    /// The names, in the order of [`Correction::name`]'s cases.
    pub const NAMES: [&'static str; 5] = ["goodman", "gerber", "soderberg", "morrow", "swt"];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Correction::Goodman { .. } => "goodman",
            Correction::Gerber { .. } => "gerber",
            Correction::Soderberg { .. } => "soderberg",
            Correction::Morrow { .. } => "morrow",
            Correction::Swt => "swt",
        }
    }

    /// S_eq of a cycle of amplitude `a` ≥ 0 and mean `m` (see the module), or `None` where
    /// m is at or beyond the strength.
    pub fn amplitude(self, a: f64, m: f64) -> Option<f64> {
        let line = |strength: f64, m: f64| {
            let d = 1.0 - m / strength;
            (d > 0.0).then(|| a / d)
        };
        match self {
            Correction::Goodman { ultimate } => line(ultimate, m),
            Correction::Soderberg { yield_strength } => line(yield_strength, m),
            Correction::Morrow { coefficient } => line(coefficient, m),
            Correction::Gerber { ultimate } => {
                let r = m.max(0.0) / ultimate;
                let d = (1.0 - r) * (1.0 + r);
                (d > 0.0).then(|| a / d)
            }
            Correction::Swt => {
                let top = m + a;
                // √(S_max·S_a) as a product of square roots: no square to overflow.
                Some(if top > 0.0 {
                    top.sqrt() * a.sqrt()
                } else {
                    0.0
                })
            }
        }
    }

    /// The strength it divides by, Pa (none for SWT).
    pub fn strength(self) -> Option<f64> {
        match self {
            Correction::Goodman { ultimate } | Correction::Gerber { ultimate } => Some(ultimate),
            Correction::Soderberg { yield_strength } => Some(yield_strength),
            Correction::Morrow { coefficient } => Some(coefficient),
            Correction::Swt => None,
        }
    }
}

/// S_eq of each cycle (range, mean), or the first that is beyond the material.
pub fn equivalent(
    correction: Correction,
    cycles: impl Iterator<Item = (f64, f64)>,
) -> Result<Vec<f64>, BeyondMaterial> {
    cycles
        .enumerate()
        .map(|(index, (range, mean))| {
            let amplitude = 0.5 * range;
            correction.amplitude(amplitude, mean).ok_or(BeyondMaterial {
                index,
                mean,
                amplitude,
                strength: correction.strength().unwrap_or(f64::INFINITY),
            })
        })
        .collect()
}

/// A rainflow matrix: counts by range bin (rows) and mean bin (columns).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// The range bins' edges, from 0 to the largest range, Pa.
    pub range_edges: Vec<f64>,
    /// The mean bins' edges, from the least mean to the largest, Pa.
    pub mean_edges: Vec<f64>,
    /// `counts[i][j]`: the cycles (half cycles as 0.5) with range in bin i and mean in bin j.
    pub counts: Vec<Vec<f64>>,
}

/// `n` equal bins from `lo` to `hi`: n + 1 edges, the last exactly `hi`.
fn edges(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let mut e: Vec<f64> = (0..=n)
        .map(|i| lo + (hi - lo) * (i as f64 / n as f64))
        .collect();
    e[n] = hi;
    e
}

/// The bin of `v` among `edges` (increasing): i where edges[i] ≤ v < edges[i + 1], the last
/// bin closed (numpy's `histogram` rule), or the last for a single-valued axis.
fn bin(edges: &[f64], v: f64) -> usize {
    let bins = edges.len() - 1;
    edges
        .partition_point(|e| *e <= v)
        .saturating_sub(1)
        .min(bins - 1)
}

/// The rainflow matrix of cycles (range, mean, count) in `range_bins` × `mean_bins` equal
/// bins, ranges from 0 to the largest, means from the least to the largest (numpy's
/// `histogram2d` with these edges and the counts as weights gives the same).
pub fn matrix(cycles: &[(f64, f64, f64)], range_bins: usize, mean_bins: usize) -> Matrix {
    let (range_bins, mean_bins) = (range_bins.max(1), mean_bins.max(1));
    let top = cycles.iter().fold(0.0f64, |m, c| m.max(c.0));
    let (lo, hi) = cycles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.1), hi.max(c.1))
        });
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.0, 0.0) };
    let range_edges = edges(0.0, top, range_bins);
    let mean_edges = edges(lo, hi, mean_bins);
    let mut counts = vec![vec![0.0; mean_bins]; range_bins];
    for &(range, mean, count) in cycles {
        counts[bin(&range_edges, range)][bin(&mean_edges, mean)] += count;
    }
    Matrix {
        range_edges,
        mean_edges,
        counts,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn each_correction_is_its_closed_form_and_none_at_the_strength() {
        let (a, m) = (100e6, 150e6);
        let su = 600e6;
        let g = Correction::Goodman { ultimate: su };
        assert!((g.amplitude(a, m).unwrap() - a / (1.0 - m / su)).abs() < 1e-6);
        let ge = Correction::Gerber { ultimate: su };
        assert!((ge.amplitude(a, m).unwrap() - a / (1.0 - (m / su).powi(2))).abs() < 1e-6);
        assert_eq!(ge.amplitude(a, -m), Some(a));
        let so = Correction::Soderberg {
            yield_strength: 400e6,
        };
        assert!((so.amplitude(a, m).unwrap() - a / (1.0 - m / 400e6)).abs() < 1e-6);
        let mo = Correction::Morrow { coefficient: 900e6 };
        assert!((mo.amplitude(a, m).unwrap() - a / (1.0 - m / 900e6)).abs() < 1e-6);
        let swt = Correction::Swt.amplitude(a, m).unwrap();
        assert!((swt - ((m + a) * a).sqrt()).abs() < 1e-6);
        assert_eq!(Correction::Swt.amplitude(a, -2.0 * a), Some(0.0));
        // A fully reversed cycle is itself under every correction.
        for c in [g, ge, so, mo, Correction::Swt] {
            assert!(
                (c.amplitude(a, 0.0).unwrap() / a - 1.0).abs() < 1e-15,
                "{c:?}"
            );
        }
        // At the strength and beyond: none, and the count names the cycle.
        assert_eq!(g.amplitude(a, su), None);
        assert_eq!(ge.amplitude(a, 2.0 * su), None);
        let beyond = equivalent(g, [(2e8, 0.0), (2e8, su)].into_iter()).unwrap_err();
        assert_eq!((beyond.index, beyond.strength), (1, su));
    }

    #[test]
    fn the_matrix_bins_every_count_once_by_numpys_rule() {
        let cycles = [
            (10.0, -5.0, 1.0),
            (20.0, 0.0, 0.5),
            (20.0, 5.0, 0.5),
            (5.0, 5.0, 1.0),
            (0.0, -5.0, 1.0),
        ];
        let m = matrix(&cycles, 4, 2);
        assert_eq!(m.range_edges, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
        assert_eq!(m.mean_edges, vec![-5.0, 0.0, 5.0]);
        let total: f64 = m.counts.iter().flatten().sum();
        assert_eq!(total, 4.0);
        // 10 on an inner edge goes up; 20, the last edge, into the last bin; 0 into the first.
        assert_eq!(m.counts[2][0], 1.0);
        assert_eq!(m.counts[3][1], 1.0);
        assert_eq!(m.counts[1][1], 1.0);
        assert_eq!(m.counts[0][0], 1.0);
        // One mean only: a single-valued axis, every count in its last bin.
        let flat = matrix(&[(1.0, 2.0, 1.0), (3.0, 2.0, 0.5)], 2, 3);
        assert_eq!(flat.counts.iter().flatten().sum::<f64>(), 1.5);
        assert_eq!(flat.counts[1][2], 0.5);
    }
}
