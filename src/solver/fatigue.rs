//! Fatigue damage under random stress: Basquin's S–N curve, Palmgren–Miner's sum, rainflow
//! counting of a record (ASTM E1049-85), and the spectral methods that estimate the damage
//! from a stress PSD's moments.
//!
//! ```text
//! S–N curve      N·S^k = C,  C = N_ref·S_ref^k      (S an amplitude; a range S_r = 2·S)
//! Miner          D = Σ n_i / N(S_i) = Σ n_i·(S_i/S_ref)^k / N_ref
//! moments        m_i = ∫ f^i·G(f) df  (Hz),  ν₀ = √(m₂/m₀),  ν_p = √(m₄/m₂),
//!                α₁ = m₁/√(m₀m₂),  α₂ = m₂/√(m₀m₄)
//! narrow band    D = ν₀·T·(√(2m₀))^k·Γ(1 + k/2) / C            (Rayleigh amplitudes)
//! ```
//!
//! The wide-band corrections, as their papers define them and FLife 2.3 implements them:
//!
//! - Wirsching & Light (1980): ρ·D_NB, ρ = a_k + (1 − a_k)(1 − ε)^(b_k), a_k = 0.926 − 0.033k,
//!   b_k = 1.587k − 2.323, ε = √(1 − α₂²);
//! - Tovo (2002), Benasciutti & Tovo (2005), their second method: λ·D_NB,
//!   λ = b + (1 − b)·α₂^(k−1), b = (α₁ − α₂)·[1.112(1 + α₁α₂ − (α₁ + α₂))·e^(2.11α₂) +
//!   (α₁ − α₂)]/(α₂ − 1)²;
//! - Dirlik (1985): the amplitude density of an exponential and two Rayleigh terms,
//!   D = ν_p·T·(√m₀)^k·[G₁Q^kΓ(1 + k) + (√2)^kΓ(1 + k/2)(G₂|R|^k + G₃)]/C;
//! - Zhao & Baker (1992), their first method: a Weibull and a Rayleigh term,
//!   D = ν_p·T·m₀^(k/2)·[w·a^(−k/b)Γ(1 + k/b) + (1 − w)·2^(k/2)Γ(1 + k/2)]/C.
//!
//! The damages are computed with the stresses divided by S_ref (C is never formed: it
//! overflows doubles for a steep curve in Pa).

use crate::solver::cancel;
use statrs::function::gamma::gamma;

/// A Basquin S–N curve, in the amplitude basis: N(S) = N_ref·(S_ref/S)^k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnCurve {
    /// k, the curve's inverse slope.
    pub exponent: f64,
    /// S_ref, a stress amplitude (Pa) that lasts `reference_cycles`.
    pub reference_amplitude: f64,
    /// N_ref.
    pub reference_cycles: f64,
}

impl SnCurve {
    /// The damage of `count` cycles of amplitude `amplitude`: count·(S/S_ref)^k/N_ref.
    pub fn damage(&self, amplitude: f64, count: f64) -> f64 {
        count * (amplitude / self.reference_amplitude).powf(self.exponent) / self.reference_cycles
    }
}

/// The moments of a one-sided PSD given by breakpoints and linear between them, exactly:
/// m_i = ∫ f^i·G(f) df for i = 0, 1, 2, 4 (f in Hz).
pub fn moments_linear(f: &[f64], g: &[f64]) -> [f64; 4] {
    let mut m = [0.0; 4];
    for (w, v) in f.windows(2).zip(g.windows(2)) {
        let (f0, f1, g0, g1) = (w[0], w[1], v[0], v[1]);
        let h = f1 - f0;
        if h <= 0.0 {
            continue;
        }
        let slope = (g1 - g0) / h;
        // G = g0 + slope·(f − f0) = a + slope·f, a = g0 − slope·f0; ∫ f^i·(a + slope·f) df.
        let a = g0 - slope * f0;
        for (j, i) in [0, 1, 2, 4].into_iter().enumerate() {
            let p = |e: i32| (f1.powi(e) - f0.powi(e)) / f64::from(e);
            m[j] += a * p(i + 1) + slope * p(i + 2);
        }
    }
    m
}

/// A PSD's rates and bandwidth parameters, from its moments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectral {
    /// m₀, m₁, m₂, m₄ (Hz^i·unit²).
    pub moments: [f64; 4],
    /// ν₀ = √(m₂/m₀), Hz.
    pub zero_crossing_rate: f64,
    /// ν_p = √(m₄/m₂), Hz.
    pub peak_rate: f64,
    /// α₁ = m₁/√(m₀m₂).
    pub alpha1: f64,
    /// α₂ = m₂/√(m₀m₄), the irregularity factor.
    pub alpha2: f64,
}

impl Spectral {
    /// From the moments m₀, m₁, m₂, m₄ (each > 0).
    pub fn new(moments: [f64; 4]) -> Spectral {
        let [m0, m1, m2, m4] = moments;
        Spectral {
            moments,
            zero_crossing_rate: (m2 / m0).sqrt(),
            peak_rate: (m4 / m2).sqrt(),
            alpha1: m1 / (m0 * m2).sqrt(),
            alpha2: m2 / (m0 * m4).sqrt(),
        }
    }

    /// The narrow-band damage rate (per second): ν₀·(√(2m₀)/S_ref)^k·Γ(1 + k/2)/N_ref.
    pub fn narrowband(&self, sn: &SnCurve) -> f64 {
        let k = sn.exponent;
        let sigma = self.moments[0].sqrt() / sn.reference_amplitude;
        self.zero_crossing_rate * (2f64.sqrt() * sigma).powf(k) * gamma(1.0 + k / 2.0)
            / sn.reference_cycles
    }

    /// Wirsching & Light's damage rate: ρ·D_NB.
    pub fn wirsching_light(&self, sn: &SnCurve) -> f64 {
        let k = sn.exponent;
        let (ak, bk) = (0.926 - 0.033 * k, 1.587 * k - 2.323);
        let eps = (1.0 - self.alpha2 * self.alpha2).max(0.0).sqrt();
        (ak + (1.0 - ak) * (1.0 - eps).powf(bk)) * self.narrowband(sn)
    }

    /// Tovo–Benasciutti's damage rate (their second method): λ·D_NB.
    pub fn tovo_benasciutti(&self, sn: &SnCurve) -> f64 {
        let (a1, a2, k) = (self.alpha1, self.alpha2, sn.exponent);
        let b = (a1 - a2) * (1.112 * (1.0 + a1 * a2 - (a1 + a2)) * (2.11 * a2).exp() + (a1 - a2))
            / ((a2 - 1.0) * (a2 - 1.0));
        (b + (1.0 - b) * a2.powf(k - 1.0)) * self.narrowband(sn)
    }

    /// Dirlik's damage rate.
    pub fn dirlik(&self, sn: &SnCurve) -> f64 {
        let [m0, m1, m2, m4] = self.moments;
        let k = sn.exponent;
        let xm = m1 / m0 * (m2 / m4).sqrt();
        let gamma2 = self.alpha2;
        let g1 = 2.0 * (xm - gamma2 * gamma2) / (1.0 + gamma2 * gamma2);
        let r = (gamma2 - xm - g1 * g1) / (1.0 - gamma2 - g1 + g1 * g1);
        let g2 = (1.0 - gamma2 - g1 + g1 * g1) / (1.0 - r);
        let g3 = 1.0 - g1 - g2;
        let q = 1.25 * (gamma2 - g3 - g2 * r) / g1;
        let sigma = m0.sqrt() / sn.reference_amplitude;
        self.peak_rate
            * sigma.powf(k)
            * (g1 * q.powf(k) * gamma(1.0 + k)
                + 2f64.sqrt().powf(k) * gamma(1.0 + k / 2.0) * (g2 * r.abs().powf(k) + g3))
            / sn.reference_cycles
    }

    /// Zhao & Baker's damage rate (their first method).
    pub fn zhao_baker(&self, sn: &SnCurve) -> f64 {
        let (a2, k) = (self.alpha2, sn.exponent);
        let a = 8.0 - 7.0 * a2;
        let b = if a2 < 0.9 {
            1.1
        } else {
            1.1 + 9.0 * (a2 - 0.9)
        };
        let w = (1.0 - a2)
            / (1.0 - (2.0 / std::f64::consts::PI).sqrt() * gamma(1.0 + 1.0 / b) * a.powf(-1.0 / b));
        let sigma = self.moments[0].sqrt() / sn.reference_amplitude;
        self.peak_rate
            * sigma.powf(k)
            * (w * a.powf(-k / b) * gamma(1.0 + k / b)
                + (1.0 - w) * 2f64.powf(k / 2.0) * gamma(1.0 + k / 2.0))
            / sn.reference_cycles
    }
}

/// A counted cycle: its range and mean, and whether it is whole (1) or half (0.5); the
/// indices of its two reversals in the record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// |x₁ − x₂|.
    pub range: f64,
    /// (x₁ + x₂)/2.
    pub mean: f64,
    /// 1 or 0.5.
    pub count: f64,
    /// The index of its first reversal.
    pub start: usize,
    /// The index of its second.
    pub end: usize,
}

/// The reversals of `x` (its turning points, with the first and the last sample), as the
/// `rainflow` package (3.3) finds them: a repeated value is skipped, so a plateau is one
/// point, and the last sample always ends the list.
pub fn reversals(x: &[f64]) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    let (Some(&first), Some(&second)) = (x.first(), x.get(1)) else {
        return out;
    };
    let mut cur = second;
    let mut d_last = cur - first;
    out.push((0, first));
    let mut last = (1, cur);
    for (index, &next) in x.iter().enumerate().skip(2).map(|(i, v)| (i - 1, v)) {
        last = (index + 1, next);
        if next == cur {
            continue;
        }
        let d_next = next - cur;
        if d_last * d_next < 0.0 {
            out.push((index, cur));
        }
        cur = next;
        d_last = d_next;
    }
    out.push(last);
    out
}

/// Rainflow counting per ASTM E1049-85 (the three-point rule on the reversals, the residue
/// counted as half cycles), as the `rainflow` package's `extract_cycles` does, in its order.
/// `None` when stopped (see [`cancel`]).
pub fn rainflow(x: &[f64]) -> Option<Vec<Cycle>> {
    let cycle = |a: (usize, f64), b: (usize, f64), count: f64| Cycle {
        range: (a.1 - b.1).abs(),
        mean: 0.5 * (a.1 + b.1),
        count,
        start: a.0,
        end: b.0,
    };
    let mut out = Vec::new();
    let mut points: std::collections::VecDeque<(usize, f64)> = std::collections::VecDeque::new();
    for (step, point) in reversals(x).into_iter().enumerate() {
        if cancel::requested_at(step) {
            return None;
        }
        points.push_back(point);
        while points.len() >= 3 {
            let n = points.len();
            let (x1, x2, x3) = (points[n - 3].1, points[n - 2].1, points[n - 1].1);
            if (x3 - x2).abs() < (x2 - x1).abs() {
                break;
            }
            if n == 3 {
                out.push(cycle(points[0], points[1], 0.5));
                points.pop_front();
            } else {
                out.push(cycle(points[n - 3], points[n - 2], 1.0));
                let last = points.pop_back()?;
                points.pop_back();
                points.pop_back();
                points.push_back(last);
            }
        }
    }
    while points.len() > 1 {
        out.push(cycle(points[0], points[1], 0.5));
        points.pop_front();
    }
    Some(out)
}

/// The fatigue damage spectrum (FDS) and extreme response spectrum (ERS) of one oscillator,
/// unit-free (K = 1, C = 1: the damage of a cycle of amplitude z is z^b, z in m), after
/// Lalanne, *Mechanical Vibration and Shock Analysis*, vol. 5 (2014), and Henderson &
/// Piersol, "Fatigue damage related descriptor for random vibration test environments",
/// Sound and Vibration 29 (1995).
///
/// The narrow-band damage over T of a Gaussian response of rms σ_z crossing zero upwards ν₀⁺
/// times a second: D = ν₀⁺·T·(√2·σ_z)^b·Γ(1 + b/2) (Rayleigh amplitudes).
pub fn narrowband_damage(sigma_z: f64, nu: f64, duration: f64, b: f64) -> f64 {
    nu * duration * (2f64.sqrt() * sigma_z).powf(b) * gamma(1.0 + b / 2.0)
}

/// The expected largest response over T: σ_z·√(2·ln(ν₀⁺T)); `None` when ν₀⁺T ≤ 1.
pub fn extreme_response(sigma_z: f64, nu: f64, duration: f64) -> Option<f64> {
    let n = nu * duration;
    (n > 1.0).then(|| sigma_z * (2.0 * n.ln()).sqrt())
}

/// Σ count·(range/2)^b of `history`'s rainflow count (ASTM E1049-85, half cycles 0.5), and
/// its largest |value|; `None` when stopped.
pub fn rainflow_damage(history: &[f64], b: f64) -> Option<(f64, f64)> {
    let cycles = rainflow(history)?;
    let damage = cycles
        .iter()
        .map(|c| c.count * (c.range / 2.0).powf(b))
        .sum();
    Some((damage, history.iter().fold(0.0, |m: f64, v| m.max(v.abs()))))
}

/// The PSD (base acceleration, (m/s²)²/Hz) that does `damage` to the oscillator fn, Q over
/// `test_duration` in the narrow-band approximation with Miles' σ_z² = Q·G/(32π³fn³) and
/// ν₀⁺ = fn: G = (32π³fn³/Q)·[D/(fn·T·2^(b/2)·Γ(1 + b/2))]^(2/b).
pub fn equivalent_psd(fn_hz: f64, q: f64, b: f64, damage: f64, test_duration: f64) -> f64 {
    let pi3 = std::f64::consts::PI.powi(3);
    let per = damage / (fn_hz * test_duration * 2f64.powf(b / 2.0) * gamma(1.0 + b / 2.0));
    32.0 * pi3 * fn_hz.powi(3) / q * per.powf(2.0 / b)
}

/// [`rainflow_damage`] of the exact relative response of each oscillator (ωn in `omegas`,
/// rad/s) to a tabulated base acceleration, on two threads (alternate oscillators each,
/// inside the request's cancellation token): the damage and the largest |z| of each, in
/// order; `None` when stopped.
pub fn record_spectrum(
    shock: &crate::solver::shock::Shock,
    omegas: &[f64],
    zeta: f64,
    b: f64,
) -> Option<Vec<(f64, f64)>> {
    let one = |w: f64| {
        let history = crate::solver::shock::relative_history(shock, w, zeta)?;
        rainflow_damage(&history, b)
    };
    let run = |from: usize| -> Option<Vec<(f64, f64)>> {
        omegas
            .iter()
            .skip(from)
            .step_by(2)
            .map(|&w| one(w))
            .collect()
    };
    let token = cancel::current();
    let (even, odd) = std::thread::scope(|scope| {
        let odd = scope.spawn(|| cancel::within(token.as_ref(), || run(1)));
        let even = run(0);
        // A panic of the helper is the request's (a 500).
        let odd = odd.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
        (even, odd)
    });
    let (even, odd) = (even?, odd?);
    Some(
        (0..omegas.len())
            .filter_map(|i| {
                if i % 2 == 0 {
                    even.get(i / 2)
                } else {
                    odd.get(i / 2)
                }
            })
            .copied()
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ASTM E1049-85, fig. 6 (the standard's example): −2, 1, −3, 5, −1, 3, −4, 4, −2 gives
    /// ranges 3 (½), 4 (½), 4 (1), 8 (½), 9 (½), 8 (½), 6 (½).
    #[test]
    fn the_astm_example_is_counted_as_the_standard_counts_it() {
        let x = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
        let cycles = rainflow(&x).expect("counted");
        let got: Vec<(f64, f64)> = cycles.iter().map(|c| (c.range, c.count)).collect();
        // As the rainflow package lists them (its order: as they close).
        assert_eq!(
            got,
            [
                (3.0, 0.5),
                (4.0, 0.5),
                (4.0, 1.0),
                (8.0, 0.5),
                (9.0, 0.5),
                (8.0, 0.5),
                (6.0, 0.5)
            ]
        );
        let total: f64 = cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, 4.0);
    }

    #[test]
    fn reversals_skip_plateaus_and_keep_the_ends() {
        assert_eq!(reversals(&[1.0]), []);
        assert_eq!(reversals(&[1.0, 2.0]), [(0, 1.0), (1, 2.0)]);
        assert_eq!(
            reversals(&[0.0, 1.0, 1.0, 1.0, 0.0, 2.0, 2.0]),
            [(0, 0.0), (3, 1.0), (4, 0.0), (6, 2.0)]
        );
        assert_eq!(reversals(&[0.0, 1.0, 2.0, 3.0]), [(0, 0.0), (3, 3.0)]);
    }

    #[test]
    fn the_equivalent_psd_does_the_damage_it_was_made_for() {
        // Its own narrow-band damage with Miles' σ_z and ν₀ = fn, over the test's duration.
        for (fn_hz, q, b) in [(50.0, 10.0, 4.0), (800.0, 25.0, 8.5), (12.0, 5.0, 3.0)] {
            let damage = 3.7e-9;
            let g = equivalent_psd(fn_hz, q, b, damage, 3600.0);
            let sigma = (q * g / (32.0 * std::f64::consts::PI.powi(3) * fn_hz.powi(3))).sqrt();
            let back = narrowband_damage(sigma, fn_hz, 3600.0, b);
            assert!(
                (back - damage).abs() <= 1e-12 * damage,
                "{back} vs {damage}"
            );
        }
    }

    #[test]
    fn moments_of_a_flat_band_are_its_closed_form() {
        // G = 2 on [10, 30]: m_i = 2·(30^(i+1) − 10^(i+1))/(i + 1).
        let m = moments_linear(&[10.0, 20.0, 30.0], &[2.0, 2.0, 2.0]);
        for (j, i) in [0, 1, 2, 4].into_iter().enumerate() {
            let want = 2.0 * (30f64.powi(i + 1) - 10f64.powi(i + 1)) / f64::from(i + 1);
            assert!(
                (m[j] - want).abs() <= 1e-14 * want,
                "m{i}: {} vs {want}",
                m[j]
            );
        }
        // A ramp 0 → 1 on [0, 1]: m₀ = 1/2, m₁ = 1/3, m₂ = 1/4, m₄ = 1/6.
        let r = moments_linear(&[0.0, 1.0], &[0.0, 1.0]);
        assert_eq!(r, [0.5, 1.0 / 3.0, 0.25, 1.0 / 6.0]);
    }

    #[test]
    fn a_narrow_band_is_its_closed_form_and_the_corrections_vanish_there() {
        // A band 1 % wide: α₂ → 1, every method → the narrow band.
        let m = moments_linear(&[99.5, 100.5], &[1e12, 1e12]);
        let s = Spectral::new(m);
        let sn = SnCurve {
            exponent: 4.0,
            reference_amplitude: 1e8,
            reference_cycles: 1e6,
        };
        // √(2m₀)^k·Γ(3)·ν₀/(S_ref^k·N_ref), m₀ = 1e12.
        let want = s.zero_crossing_rate * (2e12f64).powi(2) * 2.0 / (1e32 * 1e6);
        assert!((s.narrowband(&sn) - want).abs() <= 1e-12 * want);
        for (name, d) in [
            ("WL", s.wirsching_light(&sn)),
            ("TB", s.tovo_benasciutti(&sn)),
            ("Dirlik", s.dirlik(&sn)),
            ("ZB", s.zhao_baker(&sn)),
        ] {
            assert!((d / want - 1.0).abs() < 0.02, "{name}: {d} vs {want}");
        }
    }
}
