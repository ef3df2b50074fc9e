//! The fatigue damage and the extreme response of an oscillator on a base sine and on a
//! logarithmic sine sweep, in steady state: the damage spectrum's sine environments.
//!
//! ```text
//! relative displacement  z(f) = (a/ωn²)·H(f/fn),  H(r) = 1/√((1 − r²)² + (2ζr)²)
//! sine at f for T        D = f·T·z(f)^b,  ERS z(f)
//! log sweep f₁ → f₂      df/dt = f·ln2·R/60  (R octaves a minute), each of `sweeps` passes
//!                        D = sweeps·∫ f·z(f)^b dt = sweeps·(60/(ln2·R))·∫_{f₁}^{f₂} z(f)^b df
//!                          = sweeps·(60/(ln2·R))·(a/ωn²)^b·fn·∫_{r₁}^{r₂} H(r)^b dr
//!                        ERS max z over [f₁, f₂]: at r = √(1 − 2ζ²) when inside, else an end
//! ```
//!
//! Damage as the damage spectrum counts it (K = C = 1: a cycle of amplitude z does z^b; a
//! sine's cycles are its periods). The sweep's integral is taken by adaptive Gauss–Kronrod
//! (`random::adaptive`, 1e-12) on (H/H_max)^b, cut at the peak and at r = 1 ± kζ, so that the
//! peak of a light damping and a steep exponent is not stepped over; the scale (a/ωn²)^b and
//! H_max^b are kept in logarithms. Lalanne, *Mechanical Vibration and Shock Analysis*, vol. 4
//! (Fatigue damage), ch. 5 (sine and swept sine: the same integral), and vol. 5 (specification
//! development: the fatigue damage and extreme response spectra).
//!
//! The sweep's damage assumes each oscillator follows it in steady state. It takes some Q
//! cycles to build up; [`sweep_cycles_in_band`] is what the sweep gives it in its half-power
//! band, and the caller warns where that is fewer.

use crate::random::adaptive;
use std::f64::consts::{LN_2, TAU};

/// H(r) = 1/√((1 − r²)² + (2ζr)²).
pub fn gain(r: f64, zeta: f64) -> f64 {
    let u = (1.0 - r) * (1.0 + r);
    1.0 / u.hypot(2.0 * zeta * r)
}

/// The peak of H over [r₁, r₂] and where it is.
fn peak(r1: f64, r2: f64, zeta: f64) -> (f64, f64) {
    let rp = (1.0 - 2.0 * zeta * zeta).max(0.0).sqrt();
    let r = if zeta * zeta < 0.5 && rp > r1 && rp < r2 {
        rp
    } else if gain(r1, zeta) >= gain(r2, zeta) {
        r1
    } else {
        r2
    };
    (r, gain(r, zeta))
}

/// ln D and z of the oscillator (fn Hz, ζ) on a base sine of amplitude `a` (m/s²) at
/// `frequency` Hz for `duration` s, damage exponent b.
pub fn sine(fn_hz: f64, zeta: f64, b: f64, frequency: f64, a: f64, duration: f64) -> (f64, f64) {
    let wn = TAU * fn_hz;
    let ln_z = a.ln() - 2.0 * wn.ln() + gain(frequency / fn_hz, zeta).ln();
    ((frequency * duration).ln() + b * ln_z, ln_z.exp())
}

/// A logarithmic sweep of the base acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sweep {
    /// f₁, Hz.
    pub from: f64,
    /// f₂ > f₁, Hz.
    pub to: f64,
    /// R, octaves a minute.
    pub rate: f64,
    /// a, m/s² (the amplitude, constant over the sweep).
    pub amplitude: f64,
    /// Passes from f₁ to f₂ (or back: the same damage).
    pub sweeps: f64,
}

impl Sweep {
    /// How long it lasts, s: sweeps·60·log₂(f₂/f₁)/R.
    pub fn duration(&self) -> f64 {
        self.sweeps * 60.0 * (self.to / self.from).log2() / self.rate
    }
}

/// ln D and the largest z of the oscillator (fn Hz, ζ) over `sweep`, damage exponent b.
pub fn sweep(fn_hz: f64, zeta: f64, b: f64, sweep: &Sweep) -> (f64, f64) {
    let (r1, r2) = (sweep.from / fn_hz, sweep.to / fn_hz);
    let (rp, h_max) = peak(r1, r2, zeta);
    // Cuts at the ends, the peak and r = 1 ± kζ (k = 1, 4, 16): the integrand's width there.
    let mut cuts = vec![r1, r2, rp];
    for k in [1.0, 4.0, 16.0] {
        cuts.push(1.0 - k * zeta);
        cuts.push(1.0 + k * zeta);
    }
    cuts.retain(|c| *c >= r1 && *c <= r2 && c.is_finite());
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let ln_h_max = h_max.ln();
    let [j] = adaptive(|r| [(b * (gain(r, zeta).ln() - ln_h_max)).exp()], &cuts);
    let wn = TAU * fn_hz;
    let ln_scale = sweep.amplitude.ln() - 2.0 * wn.ln();
    let ln_d = (sweep.sweeps * 60.0 / (LN_2 * sweep.rate)).ln()
        + b * (ln_scale + ln_h_max)
        + fn_hz.ln()
        + j.ln();
    (ln_d, (ln_scale + ln_h_max).exp())
}

/// The cycles the oscillator (fn, ζ) spends in its half-power band fn·(1 ∓ ζ) during one pass
/// of `sweep` (`None` when the band is not wholly inside it): fn·ln((1 + ζ)/(1 − ζ))·60/(ln2·R).
pub fn sweep_cycles_in_band(fn_hz: f64, zeta: f64, sweep: &Sweep) -> Option<f64> {
    let (lo, hi) = (fn_hz * (1.0 - zeta), fn_hz * (1.0 + zeta));
    (zeta < 1.0 && lo >= sweep.from && hi <= sweep.to)
        .then(|| fn_hz * ((1.0 + zeta) / (1.0 - zeta)).ln() * 60.0 / (LN_2 * sweep.rate))
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_is_its_closed_form() {
        let (fn_hz, zeta, b, f, a, t) = (100.0, 0.05, 6.0, 80.0, 9.80665, 60.0);
        let (ln_d, z) = sine(fn_hz, zeta, b, f, a, t);
        let wn = TAU * fn_hz;
        let r: f64 = f / fn_hz;
        let want_z = a / (wn * wn) / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt();
        assert!((z / want_z - 1.0).abs() < 1e-14);
        assert!((ln_d.exp() / (f * t * want_z.powf(b)) - 1.0).abs() < 1e-12);
    }

    /// ∫ H^b dr by the composite Simpson rule on `n` intervals in each of the pieces
    /// [r₁, 1 − 20ζ], [1 − 20ζ, 1 + 20ζ], [1 + 20ζ, r₂].
    fn simpson(r1: f64, r2: f64, zeta: f64, b: f64, n: usize) -> f64 {
        let piece = |a: f64, c: f64| {
            let h = (c - a) / n as f64;
            let g = |r: f64| gain(r, zeta).powf(b);
            let mut s = g(a) + g(c);
            for i in 1..n {
                s += g(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            s * h / 3.0
        };
        let (p, q) = ((1.0 - 20.0 * zeta).max(r1), (1.0 + 20.0 * zeta).min(r2));
        piece(r1, p) + piece(p, q) + piece(q, r2)
    }

    #[test]
    fn a_sweep_is_its_integral_by_another_rule_from_light_to_heavy_damping() {
        for (zeta, b) in [(0.05, 6.0), (0.005, 12.0), (0.3, 3.0), (0.001, 50.0)] {
            let s = Sweep {
                from: 20.0,
                to: 2000.0,
                rate: 1.0,
                amplitude: 5.0,
                sweeps: 2.0,
            };
            let fn_hz = 150.0;
            let (ln_d, z) = sweep(fn_hz, zeta, b, &s);
            let wn = TAU * fn_hz;
            let j = simpson(s.from / fn_hz, s.to / fn_hz, zeta, b, 200_000);
            let ln_want = (s.sweeps * 60.0 / (LN_2 * s.rate)).ln()
                + b * (s.amplitude / (wn * wn)).ln()
                + fn_hz.ln()
                + j.ln();
            assert!(
                (ln_d - ln_want).abs() < 1e-9,
                "ζ {zeta}, b {b}: {ln_d} {ln_want}"
            );
            let rp = (1.0 - 2.0 * zeta * zeta).sqrt();
            let z_want = s.amplitude / (wn * wn) * gain(rp, zeta);
            assert!((z / z_want - 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn a_sweep_that_misses_the_resonance_peaks_at_its_nearer_end() {
        let s = Sweep {
            from: 200.0,
            to: 400.0,
            rate: 2.0,
            amplitude: 1.0,
            sweeps: 1.0,
        };
        let (_, z) = sweep(100.0, 0.05, 4.0, &s);
        let wn = TAU * 100.0;
        assert!((z / (gain(2.0, 0.05) / (wn * wn)) - 1.0).abs() < 1e-14);
        assert_eq!(sweep_cycles_in_band(100.0, 0.05, &s), None);
        assert!((s.duration() - 30.0).abs() < 1e-12);
        let inside = Sweep { from: 50.0, ..s };
        let cycles = sweep_cycles_in_band(100.0, 0.05, &inside).unwrap();
        assert!((cycles - 100.0 * (1.05f64 / 0.95).ln() * 30.0 / LN_2).abs() < 1e-9);
    }
}
