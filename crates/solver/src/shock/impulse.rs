//! The shock as an impulse: the spectrum of an oscillator far below 1/T by the expansion of
//! its response in the shock's moments (see [`impulse_peaks`]).

use super::*;

/// ωn·T below which an oscillator sees the shock as an impulse (fn below 0.001/T): there the
/// closed form of each piece loses digits to cancellation (its particular solution ÿ/ωn² is
/// far larger than the response), and [`impulse_peaks`] answers instead.
pub const IMPULSE_BELOW: f64 = 2.0 * PI * 1e-3;

/// Terms of the impulse response's power series kept for the state the shock leaves.
const SERIES_TERMS: usize = 24;

/// What [`impulse_peaks`] needs of a shock, for every oscillator far below 1/T: the moments
/// μ_k = ∫ (t_end − s)^k·ÿ(s) ds (k < `SERIES_TERMS`, 24), and the shock as linear pieces (a
/// harmonic piece cut into 1,024) for the primary.
#[derive(Debug, Clone)]
pub struct Impulse {
    moments: [f64; SERIES_TERMS],
    linear: Vec<(f64, f64, f64)>,
}

impl Shock {
    /// ÿ at τ from the start of piece `p`.
    fn at_piece(p: &Piece, tau: f64) -> f64 {
        match p.shape {
            Shape::Linear { a0, slope } => a0 + slope * tau,
            Shape::Harmonic { a0, g, omega } => {
                let (s, c) = (omega * tau).sin_cos();
                a0 + g.re * c - g.im * s
            }
        }
    }

    /// The impulse data of the shock (see [`Impulse`]).
    pub fn impulse(&self) -> Impulse {
        let nodes = gauss_legendre();
        let mut moments = [0.0; SERIES_TERMS];
        let mut linear = Vec::with_capacity(self.pieces.len());
        for (i, p) in self.pieces.iter().enumerate() {
            if cancel::requested_at(i) {
                break;
            }
            let cuts = match p.shape {
                Shape::Linear { a0, slope } => {
                    linear.push((p.len, a0, slope));
                    1
                }
                Shape::Harmonic { .. } => {
                    let parts = 1024;
                    let h = p.len / parts as f64;
                    for j in 0..parts {
                        let (a, b) = (
                            Self::at_piece(p, j as f64 * h),
                            Self::at_piece(p, (j + 1) as f64 * h),
                        );
                        linear.push((h, a, (b - a) / h));
                    }
                    64
                }
            };
            let h = p.len / cuts as f64;
            for j in 0..cuts {
                for &(x, w) in &nodes {
                    let tau = h * (j as f64 + (x + 1.0) / 2.0);
                    let weight = w * h / 2.0 * Self::at_piece(p, tau);
                    let arm = self.end - (p.start + tau);
                    let mut power = 1.0;
                    for m in moments.iter_mut() {
                        *m += weight * power;
                        power *= arm;
                    }
                }
            }
        }
        // μ₀ is the velocity change, which the residual divides by ωn far below 1/T: taken
        // exact (a table's trapezoids summed exactly), so that a table with none has none, and
        // its residual is the base's net displacement at any low frequency, not μ₀'s rounding
        // over ωn.
        moments[0] = self.dv;
        Impulse { moments, linear }
    }
}

/// The peaks of an oscillator far below 1/T (ωn·T < [`IMPULSE_BELOW`]), where the shock is
/// an impulse to it. With M_j(t) = ∫ (t − s)^j/j!·ÿ(s) ds the base's velocity (j = 0),
/// displacement (1) and their integrals from rest, and h(τ) = Σ c_k·τ^k the impulse response
/// (c₁ = 1, c_(k+2) = −(2σ(k+1)·c_(k+1) + ωn²·c_k)/((k+1)(k+2))):
///
/// ```text
/// the state left      z = −Σ c_k·μ_k,  ż = −Σ k·c_k·μ_(k−1)    (μ_k the moments about the end,
///                                                              24 terms: to rounding)
/// residual            exact, from that state (as for every oscillator)
/// primary             ẍ = 2σ·M₀ + (ωn² − 4σ²)·M₁ + 2σ(4σ² − 2ωn²)·M₂ + O((|s|T)³)
///                     z = −(M₁ − 2σ·M₂ + (4σ² − ωn²)·M₃) + O((|s|T)³)
/// ```
///
/// The primary's truncation is relative (|s|·T)² at most, |s| ≤ 2ωn the roots' largest
/// (ζ ≤ 1): below 2e-4, and shrinking as ωn² below the limit; the residual, which is the
/// maximax here (ωn·|Δv| as ωn·T → 0), is exact. For ζ ≤ 1 (the caller refuses larger ζ,
/// whose roots reach 2ζ·ωn and break the primary's expansion).
pub fn impulse_peaks(imp: &Impulse, omega_n: f64, zeta: f64) -> Peaks {
    let osc = Oscillator::new(omega_n, zeta);
    let (sigma, w2) = (zeta * omega_n, omega_n * omega_n);
    // The impulse response's coefficients c_k, k < SERIES_TERMS.
    let mut c = [0.0; SERIES_TERMS];
    c[1] = 1.0;
    for k in 0..SERIES_TERMS - 2 {
        c[k + 2] =
            -(2.0 * sigma * (k + 1) as f64 * c[k + 1] + w2 * c[k]) / ((k + 1) * (k + 2)) as f64;
    }
    let (mut z, mut v) = (0.0, 0.0);
    for k in (1..SERIES_TERMS).rev() {
        z -= c[k] * imp.moments[k];
        v -= k as f64 * c[k] * imp.moments[k - 1];
    }
    let free = Free { u: z, v };
    let mut residual_z = Range::new();
    Pass::residual(&osc, free, &mut residual_z);
    let mut residual = Range::new();
    Pass::residual(&osc, osc.d(osc.d(free)), &mut residual);
    // The primary: ẍ and z as polynomials in τ on each linear piece, from M₀…M₃ at its start.
    let (ka, kb, kc) = (
        2.0 * sigma,
        w2 - 4.0 * sigma * sigma,
        2.0 * sigma * (4.0 * sigma * sigma - 2.0 * w2),
    );
    let kd = 4.0 * sigma * sigma - w2;
    let mut m = [0.0f64; 4];
    let (mut acc, mut disp) = (Range::new(), Range::new());
    for (i, &(h, a0, slope)) in imp.linear.iter().enumerate() {
        if cancel::requested_at(i) {
            break;
        }
        // M_j(τ) = Σ_{i ≤ j} M_(j−i)(0)·τ^i/i! + a0·τ^(j+1)/(j+1)! + slope·τ^(j+2)/(j+2)!.
        let mut poly = [[0.0f64; 6]; 4];
        let fact = [1.0, 1.0, 2.0, 6.0, 24.0, 120.0];
        for (j, pj) in poly.iter_mut().enumerate() {
            for i in 0..=j {
                pj[i] = m[j - i] / fact[i];
            }
            pj[j + 1] += a0 / fact[j + 1];
            pj[j + 2] += slope / fact[j + 2];
        }
        let acc_poly: Vec<f64> = (0..6)
            .map(|i| ka * poly[0][i] + kb * poly[1][i] + kc * poly[2][i])
            .collect();
        let z_poly: Vec<f64> = (0..6)
            .map(|i| -(poly[1][i] - 2.0 * sigma * poly[2][i] + kd * poly[3][i]))
            .collect();
        let eval = |c: &[f64], t: f64| c.iter().rev().fold(0.0, |a, ci| a * t + ci);
        let d = |c: &[f64]| -> Vec<f64> {
            c.iter()
                .enumerate()
                .skip(1)
                .map(|(i, ci)| i as f64 * ci)
                .collect()
        };
        for t in std::iter::once(h).chain(poly_roots(&d(&acc_poly), h)) {
            acc.see(eval(&acc_poly, t));
        }
        for t in std::iter::once(h).chain(poly_roots(&d(&z_poly), h)) {
            disp.see(eval(&z_poly, t));
        }
        for (j, mj) in m.iter_mut().enumerate() {
            *mj = eval(&poly[j], h);
        }
    }
    Peaks {
        positive_primary: acc.max,
        negative_primary: -acc.min + 0.0,
        positive_residual: residual.max,
        negative_residual: -residual.min + 0.0,
        max_relative_displacement: disp
            .max
            .max(-disp.min)
            .max(residual_z.max)
            .max(-residual_z.min),
    }
}
