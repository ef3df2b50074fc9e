//! Random vibration of a base-driven oscillator: a base-acceleration PSD and the rms response.
//!
//! The PSD G(f) (one-sided, (m/s²)²/Hz) is given by breakpoints and interpolated log-log, a
//! power law on each segment, zero outside:
//!
//! ```text
//! G(f) = Gᵢ·(f/fᵢ)^bᵢ,   bᵢ = ln(Gᵢ₊₁/Gᵢ)/ln(fᵢ₊₁/fᵢ)      (10·log₁₀2·bᵢ dB/octave)
//! ∫ G df over a segment = Gᵢ·fᵢ·L·φ₁((bᵢ + 1)·L),   L = ln(fᵢ₊₁/fᵢ),  φ₁(x) = (eˣ − 1)/x
//! ```
//!
//! (φ₁ keeps the −3 dB/octave segment, b = −1, exact). The oscillator's responses, r = f/fn:
//!
//! ```text
//! |Tₐ(f)|² = (1 + (2ζr)²) / ((1 − r²)² + (2ζr)²)        absolute acceleration / base acceleration
//! |H_z(f)|² = 1 / (ωn⁴·((1 − r²)² + (2ζr)²))             relative displacement / base acceleration
//! σ² = ∫ |T|²·G df,    ν₀⁺ = √(m₂/m₀) (moments of the response acceleration's PSD, in Hz)
//! ```
//!
//! The integrals are taken over the whole band in ln f by one adaptive Gauss–Kronrod rule
//! (10/21 points, the interval of largest error bisected first, QUADPACK's QAG, at most
//! [`MAX_INTERVALS`] bisections), with the PSD's breakpoints, the resonance and
//! fn·(1 ± 4ᵏ·ζ) as the first cuts so that a peak of width 2ζ·fn is resolved however
//! sharp, to 1e-12 relative. Miles' equation σₐ ≈ √(π/2·fn·Q·G(fn)), the flat-PSD,
//! light-damping limit, is given beside it. Sources: Miles, "On structural fatigue under random
//! loading", J. Aeronaut. Sci. 21 (1954); Davenport, "Note on the distribution of the largest
//! value of a random function", Proc. ICE 28 (1964); Irvine, Vibrationdata tutorials; Piessens
//! et al., *QUADPACK* (1983).

use super::cancel;
use super::divided::{C, phi1};
use std::f64::consts::{PI, TAU};

/// Bisections one integral may make (QUADPACK's `limit`, beyond its first pieces): the cap.
pub const MAX_INTERVALS: usize = 4000;

/// The relative accuracy the integrals are taken to.
pub const TOLERANCE: f64 = 1e-12;

/// Euler–Mascheroni constant, for Davenport's peak factor.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// A base-acceleration PSD by breakpoints, log-log between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    f: Vec<f64>,
    g: Vec<f64>,
    slope: Vec<f64>,
}

impl Psd {
    /// From breakpoints: at least two, frequencies > 0 and increasing, values > 0 (the caller
    /// checks).
    pub fn new(frequencies: &[f64], values: &[f64]) -> Psd {
        let slope = frequencies
            .windows(2)
            .zip(values.windows(2))
            .map(|(f, g)| (g[1] / g[0]).ln() / (f[1] / f[0]).ln())
            .collect();
        Psd {
            f: frequencies.to_vec(),
            g: values.to_vec(),
            slope,
        }
    }

    /// Its breakpoints: the frequencies, Hz, and the values at them.
    pub fn breakpoints(&self) -> (&[f64], &[f64]) {
        (&self.f, &self.g)
    }

    /// The band: first and last breakpoint, Hz.
    pub fn band(&self) -> (f64, f64) {
        (self.f[0], self.f[self.f.len() - 1])
    }

    /// The slope of each segment, dB/octave.
    pub fn slopes_db_per_octave(&self) -> Vec<f64> {
        self.slope.iter().map(|b| 10.0 * 2f64.log10() * b).collect()
    }

    /// The segments.
    pub fn segments(&self) -> usize {
        self.slope.len()
    }

    /// G(f); 0 outside the band.
    pub fn at(&self, f: f64) -> f64 {
        let (lo, hi) = self.band();
        if !(f >= lo && f <= hi) {
            return 0.0;
        }
        let i = self
            .f
            .partition_point(|x| *x <= f)
            .saturating_sub(1)
            .min(self.slope.len() - 1);
        self.g[i] * (f / self.f[i]).powf(self.slope[i])
    }

    /// ∫ G(f)·(2πf)^p df over the band, exactly (p = 0: the mean square acceleration; −2:
    /// velocity; −4: displacement).
    pub fn moment(&self, p: i32) -> f64 {
        (0..self.slope.len())
            .map(|i| {
                let l = (self.f[i + 1] / self.f[i]).ln();
                let e = self.slope[i] + f64::from(p) + 1.0;
                self.g[i] * self.f[i].powi(p + 1) * TAU.powi(p) * l * phi1(C::new(e * l, 0.0)).re
            })
            .sum()
    }
}

/// The rms response of one oscillator, and the moments behind it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// ∫|Tₐ|²·G df, (m/s²)².
    pub acceleration_ms: f64,
    /// ∫ f²·|Tₐ|²·G df, Hz²·(m/s²)².
    pub acceleration_m2: f64,
    /// ω_ref⁴·∫|H_z|²·G df, (m/s²)²: the relative displacement's mean square times ω_ref⁴,
    /// which keeps it within doubles wherever fn lies against the band (|H_z|² ≈ 1/ωn⁴ far
    /// above it, 1/ω⁴ far below: a mean square of 1e-360 m² and more).
    pub displacement_scaled: f64,
    /// ω_ref²·∫ ω²·|H_z|²·G df, (m/s²)²: the relative velocity's, likewise.
    pub velocity_scaled: f64,
    /// ω_ref, rad/s: ωn, or 2π times the band's lowest frequency when fn lies below it.
    pub omega_ref: f64,
}

impl Response {
    /// ν₀⁺ = √(m₂/m₀) of the response acceleration, Hz.
    pub fn zero_crossing_rate(&self) -> f64 {
        (self.acceleration_m2 / self.acceleration_ms).sqrt()
    }

    /// The rms relative displacement √∫|H_z|²·G df, m.
    pub fn displacement_rms(&self) -> f64 {
        self.displacement_scaled.sqrt() / self.omega_ref / self.omega_ref
    }

    /// ln of the rms relative displacement (for a power of it that leaves the doubles).
    pub fn ln_displacement_rms(&self) -> f64 {
        0.5 * self.displacement_scaled.ln() - 2.0 * self.omega_ref.ln()
    }

    /// The rms relative velocity √∫ω²·|H_z|²·G df, m/s.
    pub fn velocity_rms(&self) -> f64 {
        self.velocity_scaled.sqrt() / self.omega_ref
    }

    /// ν₀⁺ of the relative displacement, √(∫ω²|H_z|²G df / ∫|H_z|²G df)/(2π), Hz.
    pub fn displacement_zero_crossing_rate(&self) -> f64 {
        self.omega_ref * (self.velocity_scaled / self.displacement_scaled).sqrt() / TAU
    }
}

/// |Tₐ|² and |H_z|²·ω_ref⁴ at f for (fn, ζ), without an intermediate that overflows: r = f/fn
/// anywhere from 1e-200 to 1e200.
///
/// ```text
/// r ≤ 1:  |Tₐ|² = (1 + (2ζr)²)/d(r),          |H_z|² = 1/(ωn⁴·d(r))
/// r > 1:  |Tₐ|² = (s⁴ + (2ζs)²)/d(s), s = 1/r, |H_z|² = 1/(ω⁴·d(s))
///         d(x) = ((1 − x)(1 + x))² + (2ζx)²  (without the cancellation near x = 1)
/// ```
pub fn transmissibility_scaled(f: f64, fn_hz: f64, zeta: f64, omega_ref: f64) -> (f64, f64) {
    let d = |x: f64| ((1.0 - x) * (1.0 + x)).powi(2) + (2.0 * zeta * x).powi(2);
    let r = f / fn_hz;
    if r <= 1.0 {
        let q = omega_ref / (TAU * fn_hz);
        (
            (1.0 + (2.0 * zeta * r).powi(2)) / d(r),
            (q * q).powi(2) / d(r),
        )
    } else {
        let s = fn_hz / f;
        let q = omega_ref / (TAU * f);
        (
            (s.powi(4) + (2.0 * zeta * s).powi(2)) / d(s),
            (q * q).powi(2) / d(s),
        )
    }
}

/// |Tₐ|² and |H_z|² at f for (fn, ζ).
pub fn transmissibility(f: f64, fn_hz: f64, zeta: f64) -> (f64, f64) {
    let w = TAU * fn_hz;
    let (t, h) = transmissibility_scaled(f, fn_hz, zeta, w);
    (t, h / (w * w) / (w * w))
}

/// The response of the oscillator (fn Hz, ζ > 0) to the PSD: the four integrals, each to
/// [`TOLERANCE`] relative.
pub fn response(psd: &Psd, fn_hz: f64, zeta: f64) -> Response {
    let ln_f: Vec<f64> = psd.f.iter().map(|f| f.ln()).collect();
    let (lo, hi) = psd.band();
    let omega_ref = TAU * fn_hz.max(lo);
    // The breakpoints, and the peak and its flanks, where the integrand changes on the scale
    // ζ·fn: one adaptive integral over the band, whose work is bounded as a whole.
    let mut cuts = ln_f.clone();
    for k in [0.0, 1.0, 4.0, 16.0, 64.0, 256.0] {
        for side in [-1.0, 1.0] {
            let f = fn_hz * (1.0 + side * k * zeta);
            if f > lo && f < hi {
                cuts.push(f.ln());
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    // In u = ln f: G = Gᵢ·e^{bᵢ(u − uᵢ)} on segment i, df = f·du.
    let total = adaptive(
        |u| {
            let i = ln_f
                .partition_point(|x| *x <= u)
                .saturating_sub(1)
                .min(psd.slope.len() - 1);
            let f = u.exp();
            let (t, h) = transmissibility_scaled(f, fn_hz, zeta, omega_ref);
            let g = psd.g[i] * (psd.slope[i] * (u - ln_f[i])).exp() * f;
            let w = TAU * f / omega_ref;
            [t * g, f * f * t * g, h * g, w * w * h * g]
        },
        &cuts,
    );
    Response {
        acceleration_ms: total[0],
        acceleration_m2: total[1],
        displacement_scaled: total[2],
        velocity_scaled: total[3],
        omega_ref,
    }
}

/// Miles' equation √(π/2·fn·Q·G(fn)), m/s² rms; `None` when fn is outside the PSD's band.
pub fn miles(psd: &Psd, fn_hz: f64, zeta: f64) -> Option<f64> {
    let (lo, hi) = psd.band();
    (fn_hz >= lo && fn_hz <= hi).then(|| (PI / 2.0 * fn_hz / (2.0 * zeta) * psd.at(fn_hz)).sqrt())
}

/// Davenport's expected peak factor √(2 ln ν₀T) + γ/√(2 ln ν₀T) over T s at ν₀ crossings per
/// second; `None` when ν₀·T ≤ 1, where the asymptotic formula does not hold.
pub fn peak_factor(zero_crossing_rate: f64, duration: f64) -> Option<f64> {
    let n = zero_crossing_rate * duration;
    (n > 1.0).then(|| {
        let s = (2.0 * n.ln()).sqrt();
        s + EULER_GAMMA / s
    })
}

/// Gauss–Kronrod 21 nodes on [−1, 1] (the positive half, the last one 0) and weights;
/// the 10-point Gauss weights of the odd-indexed ones (QUADPACK `qk21`).
const XGK: [f64; 11] = [
    0.995_657_163_025_808_1,
    0.973_906_528_517_171_7,
    0.930_157_491_355_708_2,
    0.865_063_366_688_984_5,
    0.780_817_726_586_416_9,
    0.679_409_568_299_024_4,
    0.562_757_134_668_604_7,
    0.433_395_394_129_247_2,
    0.294_392_862_701_460_2,
    0.148_874_338_981_631_2,
    0.0,
];
const WGK: [f64; 11] = [
    0.011_694_638_867_371_874,
    0.032_558_162_307_964_73,
    0.054_755_896_574_351_996,
    0.075_039_674_810_919_95,
    0.093_125_454_583_697_6,
    0.109_387_158_802_297_64,
    0.123_491_976_262_065_85,
    0.134_709_217_311_473_33,
    0.142_775_938_577_060_08,
    0.147_739_104_901_338_5,
    0.149_445_554_002_916_9,
];
const WG: [f64; 5] = [
    0.066_671_344_308_688_14,
    0.149_451_349_150_580_6,
    0.219_086_362_515_982_04,
    0.269_266_719_309_996_36,
    0.295_524_224_714_752_9,
];

/// One G10/K21 rule on [a, b]: the Kronrod value and |Kronrod − Gauss| per component.
fn kronrod<const N: usize>(g: &impl Fn(f64) -> [f64; N], a: f64, b: f64) -> ([f64; N], [f64; N]) {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut k = [0.0; N];
    let mut gs = [0.0; N];
    let centre = g(c);
    for j in 0..N {
        k[j] = WGK[10] * centre[j];
    }
    for (i, (&x, &w)) in XGK[..10].iter().zip(&WGK[..10]).enumerate() {
        let (l, r) = (g(c - h * x), g(c + h * x));
        for j in 0..N {
            let s = l[j] + r[j];
            k[j] += w * s;
            if i % 2 == 1 {
                gs[j] += WG[i / 2] * s;
            }
        }
    }
    let mut err = [0.0; N];
    for j in 0..N {
        k[j] *= h;
        err[j] = (k[j] - gs[j] * h).abs();
    }
    (k, err)
}

/// ∫ g over \[cuts\[0\], cuts\[last\]\], each piece between cuts a first interval; the interval of
/// largest error (relative to each component's total) is bisected until all are within
/// [`TOLERANCE`], or after [`MAX_INTERVALS`] bisections, or when the work is cancelled.
pub fn adaptive<const N: usize>(g: impl Fn(f64) -> [f64; N], cuts: &[f64]) -> [f64; N] {
    struct Piece<const N: usize> {
        a: f64,
        b: f64,
        value: [f64; N],
        error: [f64; N],
    }
    let mut pieces: Vec<Piece<N>> = cuts
        .windows(2)
        .map(|w| {
            let (value, error) = kronrod(&g, w[0], w[1]);
            Piece {
                a: w[0],
                b: w[1],
                value,
                error,
            }
        })
        .collect();
    // The running totals, kept as pieces are split (recomputed from the pieces at the end).
    let (mut total, mut error) = ([0.0; N], [0.0; N]);
    for p in &pieces {
        for j in 0..N {
            total[j] += p.value[j];
            error[j] += p.error[j];
        }
    }
    // Pieces at the resolution of doubles, which no bisection can improve.
    let mut settled: Vec<Piece<N>> = Vec::new();
    // Each turn splits one piece in two: at most MAX_INTERVALS turns, whatever the cuts.
    for _ in 0..MAX_INTERVALS {
        // A value beyond doubles is not refined: the caller reports it as such.
        let finite = total.iter().chain(&error).all(|v| v.is_finite());
        let done = (0..N).all(|j| error[j] <= TOLERANCE * total[j].abs() || error[j] == 0.0);
        // A turn evaluates two 21-point rules: 42 steps of the budget.
        if done || !finite || cancel::charge(42) {
            break;
        }
        // The worst piece, by its share of the relative error of any component.
        let share = |p: &Piece<N>| {
            (0..N)
                .map(|j| p.error[j] / total[j].abs().max(f64::MIN_POSITIVE))
                .fold(0.0, f64::max)
        };
        let Some((worst, _)) = pieces
            .iter()
            .enumerate()
            .map(|(i, p)| (i, share(p)))
            .max_by(|x, y| x.1.total_cmp(&y.1))
        else {
            break;
        };
        let p = pieces.swap_remove(worst);
        let mid = 0.5 * (p.a + p.b);
        if !(mid > p.a && mid < p.b) {
            for (e, pe) in error.iter_mut().zip(p.error) {
                *e -= pe;
            }
            settled.push(Piece {
                error: [0.0; N],
                ..p
            });
            continue;
        }
        for j in 0..N {
            total[j] -= p.value[j];
            error[j] -= p.error[j];
        }
        for (a, b) in [(p.a, mid), (mid, p.b)] {
            let (value, err) = kronrod(&g, a, b);
            for j in 0..N {
                total[j] += value[j];
                error[j] += err[j];
            }
            pieces.push(Piece {
                a,
                b,
                value,
                error: err,
            });
        }
    }
    let mut sum = [0.0; N];
    for p in pieces.iter().chain(&settled) {
        for (t, v) in sum.iter_mut().zip(p.value) {
            *t += v;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn the_kronrod_rule_is_exact_to_degree_31() {
        for k in 0..=31 {
            let (v, _) = kronrod(&|x: f64| [x.powi(k)], -1.0, 1.0);
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            assert!(
                (v[0] - exact).abs() < 4e-16,
                "x^{k}: {} against {exact}",
                v[0]
            );
        }
    }

    /// NAVMAT P-9492: +3 dB/octave from 20 to 80 Hz, 0.04 g²/Hz to 350 Hz, −3 dB/octave to
    /// 2000 Hz: 6.06 grms (the figure every test lab quotes); the closed form of each segment
    /// against an adaptive integral of G itself.
    #[test]
    fn navmat_is_six_grms() {
        let g2 = 9.806_65f64.powi(2);
        let psd = Psd::new(
            &[20.0, 80.0, 350.0, 2000.0],
            &[0.01 * g2, 0.04 * g2, 0.04 * g2, 0.04 * g2 * 350.0 / 2000.0],
        );
        let grms = psd.moment(0).sqrt() / 9.806_65;
        assert!((grms - 6.06).abs() < 0.005, "{grms}");
        let numeric = adaptive(
            |u| [psd.at(u.exp()) * u.exp()],
            &[20f64.ln(), 80f64.ln(), 350f64.ln(), 2000f64.ln()],
        );
        assert!(rel(numeric[0], psd.moment(0)) < 1e-13);
        let slopes = psd.slopes_db_per_octave();
        assert!((slopes[0] - 3.0103).abs() < 1e-4 && slopes[1] == 0.0);
        for p in [-4, -2] {
            let numeric = adaptive(
                |u| [psd.at(u.exp()) * u.exp() * (TAU * u.exp()).powi(p)],
                &[20f64.ln(), 80f64.ln(), 350f64.ln(), 2000f64.ln()],
            );
            assert!(rel(numeric[0], psd.moment(p)) < 1e-13, "p = {p}");
        }
    }

    /// A flat PSD over fn·[1e-6, 1e6]: ∫₀^∞|Tₐ|² dr = π(1 + 4ζ²)/(4ζ) and
    /// ∫₀^∞ dr/((1 − r²)² + (2ζr)²) = π/(4ζ), the tails outside the band taken off in closed
    /// form: the integrals to 1e-10 however sharp the peak.
    #[test]
    fn a_flat_psd_is_the_closed_form_for_any_damping() {
        let (fn_hz, g) = (200.0, 0.5);
        let (eps, big) = (1e-6, 1e6);
        let psd = Psd::new(&[fn_hz * eps, fn_hz * big], &[g, g]);
        let mut worst: f64 = 0.0;
        for zeta in [1e-4, 1e-3, 0.01, 0.05, 0.3, 0.7, 1.0, 2.0] {
            let r = response(&psd, fn_hz, zeta);
            let z2 = 4.0 * zeta * zeta;
            // ∫₀^ε (1 + …) dr ≈ ε(1 + (2 − z2)ε²/3…), ∫_R^∞ (1 + z2·r²)/r⁴ dr ≈ z2/R + …
            let tails_a = eps + z2 / big + (1.0 - z2 * (2.0 - z2)) / (3.0 * big.powi(3));
            let exact_a = fn_hz * g * (PI * (1.0 + z2) / (4.0 * zeta) - tails_a);
            let wn4 = (TAU * fn_hz).powi(4);
            let exact_z = fn_hz * g / wn4 * (PI / (4.0 * zeta) - eps - 1.0 / (3.0 * big.powi(3)));
            worst = worst.max(rel(r.acceleration_ms, exact_a));
            worst = worst.max(rel(r.displacement_rms().powi(2), exact_z));
            let miles = miles(&psd, fn_hz, zeta).expect("inside the band");
            assert!(rel(miles * miles * (1.0 + z2), exact_a) < 1e-5, "ζ {zeta}");
        }
        assert!(worst < 1e-10, "largest relative error {worst:e}");
    }

    /// Against an independent quadrature: composite Simpson over 1,000,000 steps in ln f per segment,
    /// on a sloped profile with the resonance inside a segment and ζ = 1e-4.
    #[test]
    fn a_sloped_profile_matches_fine_simpson() {
        let psd = Psd::new(&[20.0, 80.0, 350.0, 2000.0], &[0.96, 3.85, 3.85, 0.67]);
        for (fn_hz, zeta) in [(200.0, 1e-4), (200.0, 0.05), (1234.5, 0.02), (21.0, 0.3)] {
            let r = response(&psd, fn_hz, zeta);
            // Per segment, so that no kink of the PSD falls inside a Simpson panel.
            let n = 1_000_000;
            let mut s = [0.0f64; 4];
            for seg in [(20.0, 80.0), (80.0, 350.0), (350.0, 2000.0)] {
                let (a, b) = (f64::ln(seg.0), f64::ln(seg.1));
                let h = (b - a) / n as f64;
                for i in 0..=n {
                    let u = a + h * i as f64;
                    // exp(ln 20) may round below 20, outside the band.
                    let f = u.exp().clamp(seg.0, seg.1);
                    let (t, hz) = transmissibility(f, fn_hz, zeta);
                    let g = psd.at(f) * f;
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let v = [t * g, f * f * t * g, hz * g, (TAU * f).powi(2) * hz * g];
                    for j in 0..4 {
                        s[j] += w * v[j] * h / 3.0;
                    }
                }
            }
            let got = [
                r.acceleration_ms,
                r.acceleration_m2,
                r.displacement_rms().powi(2),
                r.velocity_rms().powi(2),
            ];
            for j in 0..4 {
                assert!(
                    rel(got[j], s[j]) < 1e-9,
                    "fn {fn_hz} ζ {zeta} [{j}]: {} against {}",
                    got[j],
                    s[j]
                );
            }
        }
    }

    /// Far above the band the mass follows the base (z ≈ −ÿ/ωn²), far below it stays still
    /// (z ≈ −y): the relative displacement's rms is then √∫G/ωn⁴ df and √∫G/ω⁴ df, held to
    /// 1e-9 at 1e±90 times the band's frequencies, where the mean square itself (1e-360 m²
    /// and 1e+360) is no double.
    #[test]
    fn the_response_far_outside_the_band_is_quasi_static_or_the_base_motion() {
        let psd = Psd::new(&[20.0, 2000.0], &[0.5, 0.5]);
        for (fn_hz, z) in [(2e92, 0.05), (2e-89, 0.05), (1e100, 0.3)] {
            let r = response(&psd, fn_hz, z);
            let wn = TAU * fn_hz;
            let want = if fn_hz > 2000.0 {
                (psd.moment(0)).sqrt() / wn / wn
            } else {
                psd.moment(-4).sqrt()
            };
            let got = r.displacement_rms();
            assert!(
                rel(got, want) < 1e-9,
                "fn {fn_hz}: {got:e} against {want:e}"
            );
            assert!(
                rel(r.ln_displacement_rms(), want.ln()) < 1e-12,
                "fn {fn_hz}: its logarithm"
            );
            let nu = r.displacement_zero_crossing_rate();
            assert!(nu.is_finite() && nu > 0.0, "fn {fn_hz}: ν₀ {nu}");
        }
    }

    #[test]
    fn davenport_peak_factor() {
        let k = peak_factor(100.0, 100.0).expect("many crossings");
        let s = (2.0 * 1e4f64.ln()).sqrt();
        assert!((k - (s + 0.5772156649 / s)).abs() < 1e-9 && (k - 4.4264).abs() < 1e-4);
        assert_eq!(peak_factor(0.5, 1.0), None);
    }
}
