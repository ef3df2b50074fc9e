//! Shock response spectrum: the exact peak responses of base-excited oscillators.
//!
//! Each oscillator of the spectrum (natural frequency ωn, damping ratio ζ, σ = ζ·ωn) sits on a
//! base whose acceleration ÿ(t) is the shock. In the relative coordinate z = x − y,
//!
//! ```text
//! z̈ + 2σ·ż + ωn²·z = −ÿ(t),      absolute acceleration of the mass  ẍ = −2σ·ż − ωn²·z
//! ```
//!
//! **Piecewise-linear pieces** (tables, rectangular, sawtooth and trapezoidal pulses), ÿ = a₀ + s·τ
//! over a piece of length h: z = A + B·τ + u(τ) with B = −s/ωn², A = −(a₀ + 2σ·B)/ωn² and u the
//! free motion from the piece's initial state minus (A, B): the exact solution (the
//! ramp-invariant recursion of Smallwood's algorithm, evaluated at any τ rather than at a
//! sampling rate). Then ẍ = a₀ + s·τ + ü(τ), and the extremes of z and of ẍ in the piece are at
//! its ends or at the zeros of ż = B + u̇ and of ẍ' = s + u⃛. Every derivative of u is a free
//! motion too, e^{−στ}·(p·C(τ) + r·S(τ)), whose zeros are known in closed form (tan, tanh or a
//! line, by regime); between two zeros of ü (resp. u⁗) the function ż (resp. ẍ') is monotone
//! and has at most one root, bracketed and refined to the last bit. No step size, no sampling.
//!
//! **Harmonic pieces** (half-sine, haversine), ÿ = a₀ + Re[G·e^{iΩτ}]: the response from rest
//! to the harmonic part by divided differences of the exponential ([`super::divided`], exact
//! as Ω → ωd), plus the free motion; the extremes bracketed on a grid of 1/16 of the shortest
//! period (pulse or oscillator) and refined.
//!
//! **Residual**: after the shock the motion is free from the state it left, z = u(τ), ẍ = ü(τ):
//! its extremes of each sign are at τ = 0 or at the first two zeros of the derivative (those of
//! a damped oscillation shrink by e^{−σπ/ωd} from one to the next), found in closed form: the
//! residual spectrum over all time, not over a finite tail.
//!
//! Definitions (ISO 18431-4; Smallwood, "An improved recursive formula for calculating shock
//! response spectra", Shock and Vibration Bulletin 51, 1981; Irvine, Vibrationdata tutorials):
//! primary = extremes over the shock, residual = after it, maximax = the largest; pseudo
//! velocity = ωn·max|z|.

use super::cancel;
use super::divided::{self, C};
use super::numeric::{exact_sum, gauss_legendre, poly_roots, root, two_product};
use std::f64::consts::PI;

/// A named shock pulse, of peak A and duration T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pulse {
    /// A·sin(πt/T).
    HalfSine,
    /// A·sin²(πt/T) = A/2·(1 − cos(2πt/T)).
    Haversine,
    /// A·t/T, then 0.
    TerminalPeakSawtooth,
    /// A·(1 − t/T).
    InitialPeakSawtooth,
    /// A.
    Rectangular,
    /// Up to A over `rise_time`, held, and down over `rise_time`; 0 < rise_time ≤ T/2.
    Trapezoidal {
        /// The rise (and fall) time, s.
        rise_time: f64,
    },
}

/// One piece of a base acceleration, τ from the piece's start.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// ÿ = a0 + slope·τ.
    Linear { a0: f64, slope: f64 },
    /// ÿ = a0 + Re[g·e^{iΩτ}].
    Harmonic { a0: f64, g: C, omega: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    len: f64,
    shape: Shape,
}

/// Why a table is no shock ([`Shock::table`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableError {
    /// The two columns are not as long.
    Lengths {
        /// How many times.
        times: usize,
        /// How many accelerations.
        accelerations: usize,
    },
    /// Fewer than two points.
    TooShort,
    /// The point at this index holds a value that is not finite.
    NotFinite(usize),
    /// The time at this index is before the one before it.
    Decreasing(usize),
    /// The last time is not after the first: the table does not last.
    NoDuration,
}

impl std::fmt::Display for TableError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TableError::Lengths {
                times,
                accelerations,
            } => write!(
                f,
                "needs as many accelerations as times, got {accelerations} for {times}"
            ),
            TableError::TooShort => f.write_str("needs at least two points"),
            TableError::NotFinite(i) => write!(f, "the point at index {i} is not finite"),
            TableError::Decreasing(i) => {
                write!(f, "the time at index {i} is before the one before it")
            }
            TableError::NoDuration => f.write_str("the last time must be after the first"),
        }
    }
}

/// A measured base acceleration: a [`Shock::table`], so its pieces are straight lines (what a
/// rainflow count of the response, [`relative_history`], needs).
#[derive(Debug, Clone, PartialEq)]
pub struct Record(Shock);

impl Record {
    /// The record of a table ([`Shock::table`]'s rules).
    pub fn new(times: &[f64], accelerations: &[f64]) -> Result<Record, TableError> {
        Shock::table(times, accelerations).map(Record)
    }

    /// The record as a shock.
    pub fn shock(&self) -> &Shock {
        &self.0
    }
}

/// A base-acceleration shock: zero before its first time and after its last.
#[derive(Debug, Clone, PartialEq)]
pub struct Shock {
    pieces: Vec<Piece>,
    start: f64,
    end: f64,
    peak: f64,
    /// ∫ÿ dt, m/s: for a table, the exact sum of its trapezoids rounded once (see
    /// [`exact_sum`]), so that a table whose velocity change is 0 has 0.
    dv: f64,
}

impl Shock {
    /// A named pulse of peak `peak` (m/s²) and duration `duration` (s, > 0).
    pub fn pulse(kind: Pulse, peak: f64, duration: f64) -> Shock {
        let t = duration;
        let linear = |start: f64, len: f64, a0: f64, slope: f64| Piece {
            start,
            len,
            shape: Shape::Linear { a0, slope },
        };
        let pieces = match kind {
            Pulse::HalfSine => vec![Piece {
                start: 0.0,
                len: t,
                // A·sin(Ωτ) = Re[−i·A·e^{iΩτ}].
                shape: Shape::Harmonic {
                    a0: 0.0,
                    g: C::new(0.0, -peak),
                    omega: PI / t,
                },
            }],
            Pulse::Haversine => vec![Piece {
                start: 0.0,
                len: t,
                shape: Shape::Harmonic {
                    a0: peak / 2.0,
                    g: C::new(-peak / 2.0, 0.0),
                    omega: 2.0 * PI / t,
                },
            }],
            Pulse::TerminalPeakSawtooth => vec![linear(0.0, t, 0.0, peak / t)],
            Pulse::InitialPeakSawtooth => vec![linear(0.0, t, peak, -peak / t)],
            Pulse::Rectangular => vec![linear(0.0, t, peak, 0.0)],
            Pulse::Trapezoidal { rise_time: r } => {
                let hold = t - 2.0 * r;
                let mut p = vec![linear(0.0, r, 0.0, peak / r)];
                if hold > 0.0 {
                    p.push(linear(r, hold, peak, 0.0));
                }
                p.push(linear(r + hold.max(0.0), r, peak, -peak / r));
                p
            }
        };
        let mut shock = Shock {
            pieces,
            start: 0.0,
            end: t,
            peak: peak.abs(),
            dv: 0.0,
        };
        shock.dv = shock.pieces_velocity_change();
        shock
    }

    /// A tabulated base acceleration, linear between the points (a repeated time is a jump),
    /// zero outside [first time, last time]: as many times as accelerations, at least two,
    /// every value finite, times not decreasing and the last after the first, or the
    /// [`TableError`] that says which is not.
    pub fn table(times: &[f64], accelerations: &[f64]) -> Result<Shock, TableError> {
        if times.len() != accelerations.len() {
            return Err(TableError::Lengths {
                times: times.len(),
                accelerations: accelerations.len(),
            });
        }
        if times.len() < 2 {
            return Err(TableError::TooShort);
        }
        if let Some(i) = times
            .iter()
            .zip(accelerations)
            .position(|(t, a)| !(t.is_finite() && a.is_finite()))
        {
            return Err(TableError::NotFinite(i));
        }
        if let Some(i) = times.windows(2).position(|w| w[1] < w[0]) {
            return Err(TableError::Decreasing(i + 1));
        }
        if times[times.len() - 1] <= times[0] {
            return Err(TableError::NoDuration);
        }
        let mut pieces = Vec::with_capacity(times.len());
        for (i, w) in times.windows(2).enumerate() {
            let len = w[1] - w[0];
            if len > 0.0 {
                let (a0, a1) = (accelerations[i], accelerations[i + 1]);
                pieces.push(Piece {
                    start: w[0],
                    len,
                    shape: Shape::Linear {
                        a0,
                        slope: (a1 - a0) / len,
                    },
                });
            }
        }
        // ∫ÿ dt = ½·Σ h_i·(a_i + a_{i+1}), each product split exactly, the sum rounded once.
        let halves = times
            .windows(2)
            .zip(accelerations.windows(2))
            .filter(|(w, _)| w[1] > w[0])
            .flat_map(|(w, a)| {
                let h = w[1] - w[0];
                let (p0, e0) = two_product(h, a[0]);
                let (p1, e1) = two_product(h, a[1]);
                [p0, e0, p1, e1]
            });
        Ok(Shock {
            pieces,
            start: times[0],
            end: times[times.len() - 1],
            peak: accelerations.iter().fold(0.0, |m, a| m.max(a.abs())),
            dv: 0.5 * exact_sum(halves),
        })
    }

    /// max|ÿ|, m/s².
    pub fn peak_acceleration(&self) -> f64 {
        self.peak
    }

    /// The shock's duration, last time − first time, s.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// The velocity change ∫ÿ dt, m/s (exact for every piece; a table's summed exactly).
    pub fn velocity_change(&self) -> f64 {
        self.dv
    }

    /// ∫ÿ dt of the pieces, each in closed form.
    fn pieces_velocity_change(&self) -> f64 {
        self.pieces
            .iter()
            .map(|p| match p.shape {
                Shape::Linear { a0, slope } => a0 * p.len + slope * p.len * p.len / 2.0,
                Shape::Harmonic { a0, g, omega } => {
                    // ∫₀ʰ Re[g·e^{iΩτ}] dτ = Re[g·(e^{iΩh} − 1)/(iΩ)] = Re[g·h·φ₁(iΩh)].
                    let i = C::new(0.0, omega * p.len);
                    a0 * p.len + (g * divided::phi1(i)).re * p.len
                }
            })
            .sum()
    }

    /// The number of pieces.
    pub fn pieces(&self) -> usize {
        self.pieces.len()
    }

    /// Evaluations of the closed form a spectrum point at ωn (rad/s) costs, about: two per
    /// piece, and some ten per extreme (four a damped period, over the shock).
    pub fn cost_at(&self, omega_n: f64) -> f64 {
        let periods = self.duration() * omega_n / (2.0 * PI);
        // Only a named pulse has a harmonic piece, and it is the first: not a walk over a
        // table's pieces for every frequency (1e5 of each would be 1e10 steps here).
        let harmonic = self
            .pieces
            .iter()
            .take(2)
            .filter_map(|p| match p.shape {
                Shape::Harmonic { omega, .. } => Some(16.0 * p.len * omega.max(omega_n) / PI),
                Shape::Linear { .. } => None,
            })
            .sum::<f64>();
        2.0 * self.pieces.len() as f64 + 40.0 * periods + 2.0 * harmonic
    }
}

/// The peak responses of one oscillator: accelerations of the mass in m/s² (the negative ones
/// as magnitudes), the displacement relative to the base in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peaks {
    /// Largest ẍ during the shock (≥ 0).
    pub positive_primary: f64,
    /// Largest −ẍ during the shock (≥ 0).
    pub negative_primary: f64,
    /// Largest ẍ after it (≥ 0).
    pub positive_residual: f64,
    /// Largest −ẍ after it (≥ 0).
    pub negative_residual: f64,
    /// max|z| over all time.
    pub max_relative_displacement: f64,
}

impl Peaks {
    /// The largest of the four acceleration peaks.
    pub fn maximax(&self) -> f64 {
        self.positive_primary
            .max(self.negative_primary)
            .max(self.positive_residual)
            .max(self.negative_residual)
    }
}

/// The free motion's regime.
#[derive(Debug, Clone, Copy)]
enum Regime {
    /// ζ < 1: C = cos(ωd·τ), S = sin(ωd·τ)/ωd.
    Under { wd: f64 },
    /// ζ = 1: C = 1, S = τ.
    Critical,
    /// ζ > 1: C = cosh(q·τ), S = sinh(q·τ)/q, with the rates σ ∓ q of the two exponentials.
    Over { q: f64, slow: f64, fast: f64 },
}

/// An oscillator ÿ-driven on its base: z̈ + 2σ·ż + ω²·z = −ÿ.
#[derive(Debug, Clone, Copy)]
struct Oscillator {
    w2: f64,
    sigma: f64,
    regime: Regime,
    /// The roots of s² + 2σ·s + ω², for the harmonic pieces.
    roots: [C; 2],
}

/// A free motion u'' + 2σ·u' + ω²·u = 0 by its state (u, u') at τ = 0.
#[derive(Debug, Clone, Copy)]
struct Free {
    u: f64,
    v: f64,
}

impl Oscillator {
    fn new(omega: f64, zeta: f64) -> Oscillator {
        let sigma = zeta * omega;
        let (regime, roots) = if zeta < 1.0 {
            // √((1 − ζ)(1 + ζ)) keeps ωd accurate as ζ → 1.
            let wd = omega * ((1.0 - zeta) * (1.0 + zeta)).sqrt();
            (
                Regime::Under { wd },
                [C::new(-sigma, wd), C::new(-sigma, -wd)],
            )
        } else if zeta == 1.0 {
            (Regime::Critical, [C::new(-sigma, 0.0); 2])
        } else {
            let q = omega * ((zeta - 1.0) * (zeta + 1.0)).sqrt();
            // σ − q = ω²/(σ + q), without the cancellation.
            let (slow, fast) = (omega * omega / (sigma + q), sigma + q);
            (
                Regime::Over { q, slow, fast },
                [C::new(-slow, 0.0), C::new(-fast, 0.0)],
            )
        };
        Oscillator {
            w2: omega * omega,
            sigma,
            regime,
            roots,
        }
    }

    /// (e^{−στ}·C(τ), e^{−στ}·S(τ)): a free motion is u·EC + (u' + σ·u)·ES.
    fn basis(&self, tau: f64) -> (f64, f64) {
        match self.regime {
            Regime::Under { wd } => {
                let e = (-self.sigma * tau).exp();
                let (s, c) = (wd * tau).sin_cos();
                // sin(ωd·τ)/ωd → τ as ωd → 0 (ζ = 1 − 1e-17 rounds ωd to 0).
                let s = if wd > 0.0 { s / wd } else { tau };
                (e * c, e * s)
            }
            Regime::Critical => {
                let e = (-self.sigma * tau).exp();
                (e, e * tau)
            }
            Regime::Over { q, slow, fast } => {
                let (es, ef) = ((-slow * tau).exp(), (-fast * tau).exp());
                let x = 2.0 * q * tau;
                // e^{−στ}·sinh(qτ)/q = e^{−fast·τ}·(e^{2qτ} − 1)/(2q), without cancellation.
                let s = if x < 1.0 {
                    ef * x.exp_m1() / (2.0 * q)
                } else {
                    (es - ef) / (2.0 * q)
                };
                ((es + ef) / 2.0, s)
            }
        }
    }

    fn at(&self, f: Free, (ec, es): (f64, f64)) -> f64 {
        f.u * ec + (f.v + self.sigma * f.u) * es
    }

    /// The derivative of a free motion, itself a free motion.
    fn d(&self, f: Free) -> Free {
        Free {
            u: f.v,
            v: -2.0 * self.sigma * f.v - self.w2 * f.u,
        }
    }

    /// The zeros of a free motion in (0, limit), in order, into `out`; at most `most`.
    fn zeros(&self, f: Free, limit: f64, most: usize, out: &mut Vec<f64>) {
        out.clear();
        let w = f.v + self.sigma * f.u;
        if (f.u == 0.0 && w == 0.0) || !(f.u.is_finite() && w.is_finite()) {
            return;
        }
        let push = |out: &mut Vec<f64>, t: f64| {
            if t > 0.0 && t < limit {
                out.push(t);
            }
        };
        match self.regime {
            Regime::Under { wd } if wd > 0.0 => {
                // u·cos θ + (w/ωd)·sin θ = 0 at θ = ωd·τ: tan θ = −u·ωd/w.
                let mut theta = (-f.u * wd).atan2(w);
                while theta <= 0.0 {
                    theta += PI;
                }
                // At most `most`, and a NaN (a state beyond doubles) ends it too; a long run
                // draws from the request's budget.
                for k in 0..most {
                    if cancel::requested_at(k) {
                        break;
                    }
                    let t = (theta + k as f64 * PI) / wd;
                    if t >= limit || t.is_nan() {
                        break;
                    }
                    push(out, t);
                }
            }
            Regime::Under { .. } | Regime::Critical => {
                if w != 0.0 {
                    push(out, -f.u / w);
                }
            }
            Regime::Over { q, .. } => {
                // u·cosh + w·sinh/q = 0: tanh(qτ) = −u·q/w.
                let x = -f.u * q / w;
                if w != 0.0 && x > 0.0 && x < 1.0 {
                    push(out, x.atanh() / q);
                }
            }
        }
    }
}

/// The largest and smallest values seen.
#[derive(Debug, Clone, Copy)]
struct Range {
    max: f64,
    min: f64,
}

impl Range {
    fn new() -> Range {
        Range { max: 0.0, min: 0.0 }
    }
    fn see(&mut self, v: f64) {
        self.max = self.max.max(v);
        self.min = self.min.min(v);
    }
}

/// Scratch buffers for one oscillator's pass.
struct Pass {
    osc: Oscillator,
    z: Range,
    acc: Range,
    cuts: Vec<f64>,
    /// The last piece length and the basis there.
    last: (f64, (f64, f64)),
    /// When asked for: every value of z seen, in time order (its turning points among them),
    /// for a rainflow count of the response.
    turning: Option<Vec<f64>>,
    /// Whether a harmonic piece far below the oscillator is searched by its bound
    /// ([`Pass::harmonic_fast`]); the grid search otherwise (the tests hold one to the other).
    fast: bool,
}

impl Pass {
    /// The extremes inside (0, h) of L(τ) = c0 + c1·τ + f(τ), `eh` being the basis at h (the
    /// ends are seen by the caller).
    fn extremes_linear(
        &mut self,
        c0: f64,
        c1: f64,
        f: Free,
        (h, eh): (f64, (f64, f64)),
        into_acc: bool,
    ) {
        let osc = self.osc;
        let f1 = osc.d(f);
        // L' = c1 + f' is monotone between the zeros of f''.
        let most = 1 + (h * self.periods_per_second() * 2.0) as usize + 2;
        let mut cuts = std::mem::take(&mut self.cuts);
        let f2 = osc.d(f1);
        // The zeros of a free motion are π/ωd apart (at most one in any regime that does not
        // oscillate): over a piece shorter than that, a zero is there exactly when the sign
        // changes, and the closed form (an atan2) is not needed otherwise.
        let short = most <= 3;
        if short && (f2.u >= 0.0) == (osc.at(f2, eh) >= 0.0) {
            cuts.clear();
        } else {
            osc.zeros(f2, h, most, &mut cuts);
        }
        let slope = |t: f64| c1 + osc.at(f1, osc.basis(t));
        let value = |t: f64| c0 + c1 * t + osc.at(f, osc.basis(t));
        // (τ, L, L') at the boundaries of monotony.
        let mut prev = (0.0, c0 + f.u, c1 + f1.u);
        // Collecting z's turning points: every root, in time order.
        let every = !into_acc && self.turning.is_some();
        for &t in cuts.iter().chain(std::iter::once(&h)) {
            let b = if t < h { osc.basis(t) } else { eh };
            let cur = (t, c0 + c1 * t + osc.at(f, b), c1 + osc.at(f1, b));
            if prev.2 != 0.0 && cur.2 != 0.0 && prev.2.signum() != cur.2.signum() {
                // L' is monotone here, so L is concave (a maximum inside) or convex (a
                // minimum), and lies below (above) both tangents at the ends: when their
                // crossing cannot beat the extreme seen so far, the root is not needed.
                let (a, la, sa) = prev;
                let (b, lb, sb) = cur;
                let x = (lb - la + sa * a - sb * b) / (sa - sb);
                let bound = la + sa * (x - a);
                let range = if into_acc { &self.acc } else { &self.z };
                // (A NaN bound is refined too.)
                let beaten = if sa > 0.0 {
                    bound <= range.max
                } else {
                    bound >= range.min
                };
                let needed = !beaten || every;
                if needed {
                    let x = root(slope, (a, sa), (b, sb));
                    self.see(into_acc, value(x));
                }
            }
            if t < h {
                // A boundary of monotony: L there too, in case a root sits on it (after the
                // root before it: the values seen are in time order).
                self.see(into_acc, cur.1);
            }
            prev = cur;
        }
        self.cuts = cuts;
    }

    fn periods_per_second(&self) -> f64 {
        match self.osc.regime {
            Regime::Under { wd } => wd / PI / 2.0,
            _ => 0.0,
        }
    }

    fn see(&mut self, into_acc: bool, v: f64) {
        if into_acc {
            self.acc.see(v);
        } else {
            self.z.see(v);
            if let Some(t) = &mut self.turning {
                t.push(v);
            }
        }
    }

    /// A linear piece from state (z, ż): its extremes, and the state at its end.
    fn linear(&mut self, a0: f64, s: f64, h: f64, (z, v): (f64, f64)) -> (f64, f64) {
        let osc = self.osc;
        let b = -s / osc.w2;
        let a = -(a0 + 2.0 * osc.sigma * b) / osc.w2;
        let f = Free { u: z - a, v: v - b };
        let f2 = osc.d(osc.d(f));
        // Tables are mostly evenly spaced: the basis at h is computed once for all pieces.
        if self.last.0 != h {
            self.last = (h, osc.basis(h));
        }
        let e = self.last.1;
        self.extremes_linear(a, b, f, (h, e), false);
        self.extremes_linear(a0, s, f2, (h, e), true);
        let (zh, vh) = (a + b * h + osc.at(f, e), b + osc.at(osc.d(f), e));
        self.see(false, zh);
        self.acc.see(-2.0 * osc.sigma * vh - osc.w2 * zh);
        (zh, vh)
    }

    /// A harmonic piece from state (z, ż): its extremes, and the state at its end.
    fn harmonic(&mut self, a0: f64, g: C, omega: f64, h: f64, (z0, v0): (f64, f64)) -> (f64, f64) {
        let osc = self.osc;
        let [s1, s2] = osc.roots;
        let wi = C::new(0.0, omega);
        let a = -a0 / osc.w2;
        let f = Free { u: z0 - a, v: v0 };
        let force = -g; // on z, per unit mass: −ÿ
        // (z, ż, ẍ, ẍ') at τ.
        let state = |t: f64| {
            let e = osc.basis(t);
            let e2 = divided::second(s1, s2, wi, t);
            let e1 = divided::first(s2, wi, t);
            let z = a + osc.at(f, e) + (force * e2).re;
            let v = osc.at(osc.d(f), e) + (force * (s1 * e2 + e1)).re;
            let (sn, cs) = (omega * t).sin_cos();
            let base = a0 + g.re * cs - g.im * sn;
            let zdd = -base - 2.0 * osc.sigma * v - osc.w2 * z;
            let acc = zdd + base;
            (z, v, acc, -2.0 * osc.sigma * zdd - osc.w2 * v)
        };
        let fastest = omega.max(osc.w2.sqrt());
        let n = ((16.0 * h * fastest / (2.0 * PI)).ceil() as usize).max(16);
        if let Regime::Under { wd } = osc.regime
            && self.fast
            && wd > FAST_BELOW_RATIO * omega
            && n > FAST_FROM_POINTS
        {
            // Far above the pulse's frequency: the primary is the quasi-static pulse plus a
            // free oscillation of known envelope, searched where it can be largest.
            let forced = (
                force / C::new(osc.w2 - omega * omega, 2.0 * osc.sigma * omega),
                wd,
            );
            self.harmonic_fast(&state, (a, a0, forced), omega, h, (z0, v0));
            let (z, v, _, _) = state(h);
            return (z, v);
        }
        let mut prev = (0.0, state(0.0));
        for j in 1..=n {
            if cancel::requested_at(j) {
                break;
            }
            let t = h * j as f64 / n as f64;
            let cur = (t, state(t));
            self.z.see(cur.1.0);
            self.acc.see(cur.1.2);
            let (p, c) = (prev.1, cur.1);
            if p.1 != 0.0 && c.1 != 0.0 && p.1.signum() != c.1.signum() {
                let x = root(|t| state(t).1, (prev.0, p.1), (t, c.1));
                self.z.see(state(x).0);
            }
            if p.3 != 0.0 && c.3 != 0.0 && p.3.signum() != c.3.signum() {
                let x = root(|t| state(t).3, (prev.0, p.3), (t, c.3));
                self.acc.see(state(x).2);
            }
            prev = cur;
        }
        let (z, v, _, _) = state(h);
        (z, v)
    }

    /// The extremes of z and ẍ over (0, h] of a harmonic piece whose oscillator is far faster
    /// than the pulse (ωd > [`FAST_BELOW_RATIO`]·Ω), exactly, without a grid over every one of
    /// its periods. Each of g = z, ẍ is its particular part and a free motion,
    ///
    /// ```text
    /// g(τ) = P(τ) + F(τ),  P = c + Re[G·e^{iΩτ}] (slow),  F = R·e^{−στ}·cos(ωd·τ − θ)
    /// z:  c = −a₀/ω², G = −g/(ω² − Ω² + 2iσΩ);   ẍ = −2σż − ω²z: c = a₀, G_ẍ = −(ω² + 2iσΩ)·G
    /// ```
    ///
    /// so g ≤ P + R·e^{−στ} everywhere, with equality at the crests of F. The largest g (and
    /// the smallest, with the signs turned) is found by a best-first search over intervals:
    /// an interval's bound is the exact largest of P on it (a sinusoid's) plus R·e^{−σ·start};
    /// the crests near the bound's largest value give the first candidate; an interval whose
    /// bound cannot beat the best value seen is dropped, the others halved down to one period
    /// of F, which is searched as the grid search searches a whole piece (16 points a period,
    /// every sign change of the derivative refined to adjacent doubles). Far from the largest
    /// value every interval is dropped at once: the work is that of the few periods where the
    /// extreme can be, not of all of them (a 1 s pulse seen at 100 kHz has 1e5).
    fn harmonic_fast(
        &mut self,
        state: &impl Fn(f64) -> (f64, f64, f64, f64),
        (a, a0, (gz, wd)): (f64, f64, (C, f64)),
        omega: f64,
        h: f64,
        (z0, v0): (f64, f64),
    ) {
        let osc = self.osc;
        let sigma = osc.sigma;
        // The free part of z from the piece's start, and that of ẍ (its second derivative).
        let free_z = Free {
            u: z0 - (a + gz.re),
            v: v0 + omega * gz.im,
        };
        let free_acc = osc.d(osc.d(free_z));
        let g_acc = C::new(-osc.w2, -2.0 * sigma * omega) * gz;
        for (target, c, g, free) in [(false, a, gz, free_z), (true, a0, g_acc, free_acc)] {
            let amplitude = free.u.hypot((free.v + sigma * free.u) / wd);
            // F = R·e^{−στ}·cos(ωd·τ − θ).
            let theta = ((free.v + sigma * free.u) / wd).atan2(free.u);
            let value = |t: f64| {
                let s = state(t);
                if target { (s.2, s.3) } else { (s.0, s.1) }
            };
            for sign in [1.0, -1.0] {
                let best = Self::fast_extreme(
                    &value,
                    sign,
                    (c, g, omega),
                    (amplitude, theta, sigma, wd),
                    h,
                );
                if target {
                    self.acc.see(best);
                } else {
                    self.z.see(best);
                }
            }
        }
    }

    /// The largest of sign·g on (0, h] (returned as g), g = P + F as [`Pass::harmonic_fast`]
    /// describes; `value` gives g and its derivative.
    fn fast_extreme(
        value: &impl Fn(f64) -> (f64, f64),
        sign: f64,
        (c, g, omega): (f64, C, f64),
        (amplitude, theta, sigma, wd): (f64, f64, f64, f64),
        h: f64,
    ) -> f64 {
        let (gabs, phase) = (g.abs(), g.im.atan2(g.re));
        // sign·P = sign·c + |G|·cos(Ωτ + φ'), φ' = φ (+π for the smallest).
        let phase = if sign > 0.0 { phase } else { phase + PI };
        // The largest of cos(Ωτ + φ') over [t0, t1]: 1 where a crest falls inside.
        let cos_max = |t0: f64, t1: f64| {
            let (x0, x1) = (omega * t0 + phase, omega * t1 + phase);
            let k = (x0 / (2.0 * PI)).ceil();
            if k * 2.0 * PI <= x1 {
                1.0
            } else {
                x0.cos().max(x1.cos())
            }
        };
        let bound =
            |t0: f64, t1: f64| sign * c + gabs * cos_max(t0, t1) + amplitude * (-sigma * t0).exp();
        // What a bound must beat by: rounding, relative to the scale of g.
        let margin = 1e-12 * (c.abs() + gabs + amplitude);
        let period = 2.0 * PI / wd;
        let mut best = f64::NEG_INFINITY;
        let see = |t: f64, best: &mut f64| {
            let v = sign * value(t).0;
            if v > *best {
                *best = v;
            }
        };
        see(h, &mut best);
        // The first candidates: the crests of sign·F near where the bound is largest.
        let coarse = 64;
        let top = (0..=coarse)
            .map(|i| h * i as f64 / coarse as f64)
            .max_by(|x, y| {
                let b = |t: f64| {
                    sign * c + gabs * (omega * t + phase).cos() + amplitude * (-sigma * t).exp()
                };
                b(*x).total_cmp(&b(*y))
            })
            .unwrap_or(h);
        let crest0 = if sign > 0.0 { theta } else { theta + PI };
        let k = ((top * wd - crest0) / (2.0 * PI)).round();
        for dk in [-1.0, 0.0, 1.0] {
            let t = (crest0 + 2.0 * PI * (k + dk)) / wd;
            if t > 0.0 && t <= h {
                see(t, &mut best);
            }
        }
        // Best first: the interval whose bound is largest.
        let mut open: std::collections::BinaryHeap<Open> = std::collections::BinaryHeap::new();
        open.push(Open {
            bound: bound(0.0, h),
            from: 0.0,
            to: h,
        });
        let mut step = 0;
        while let Some(Open { bound: b, from, to }) = open.pop() {
            step += 1;
            if cancel::requested_at(step) || b <= best + margin {
                break;
            }
            if to - from > period {
                let mid = 0.5 * (from + to);
                for (x, y) in [(from, mid), (mid, to)] {
                    let b = bound(x, y);
                    if b > best + margin {
                        open.push(Open {
                            bound: b,
                            from: x,
                            to: y,
                        });
                    }
                }
                continue;
            }
            // One period or less: every extreme of g in it, as the grid search finds them.
            let points = 16;
            let mut prev = (from, value(from).1);
            for j in 1..=points {
                let t = from + (to - from) * j as f64 / points as f64;
                let cur = (t, value(t).1);
                see(t, &mut best);
                if prev.1 != 0.0 && cur.1 != 0.0 && prev.1.signum() != cur.1.signum() {
                    let x = root(|t| value(t).1, prev, cur);
                    see(x, &mut best);
                }
                prev = cur;
            }
        }
        sign * best
    }

    /// The extremes over τ ≥ 0 of a free motion (and 0, its limit), into `range`.
    fn residual(osc: &Oscillator, f: Free, range: &mut Range) {
        range.see(f.u);
        let mut cuts = Vec::with_capacity(2);
        osc.zeros(osc.d(f), f64::INFINITY, 2, &mut cuts);
        for t in cuts {
            range.see(osc.at(f, osc.basis(t)));
        }
    }
}

/// An interval of a harmonic piece still open in [`Pass::fast_extreme`]'s search, by its
/// bound (the heap's order).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    bound: f64,
    from: f64,
    to: f64,
}

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.bound.total_cmp(&other.bound)
    }
}

/// ωd over the pulse's Ω from which a harmonic piece's extremes are searched by their bound
/// ([`Pass::harmonic_fast`]) rather than on a grid: the pulse is then quasi-static to the
/// oscillator, and its particular part well apart from resonance.
const FAST_BELOW_RATIO: f64 = 32.0;

/// Grid points of a harmonic piece from which the bounded search is used (below, the grid
/// costs less than the search's set-up).
const FAST_FROM_POINTS: usize = 4096;

/// The peaks of the oscillator of natural frequency `omega_n` (rad/s, > 0) and damping ratio
/// `zeta` (≥ 0) on a base driven by `shock`, from rest.
pub fn peaks(shock: &Shock, omega_n: f64, zeta: f64) -> Peaks {
    peaks_searched(shock, omega_n, zeta, true)
}

/// [`peaks`], a harmonic piece far below the oscillator searched by its bound (`fast`) or on
/// the grid.
fn peaks_searched(shock: &Shock, omega_n: f64, zeta: f64, fast: bool) -> Peaks {
    let osc = Oscillator::new(omega_n, zeta);
    let mut pass = Pass {
        osc,
        z: Range::new(),
        acc: Range::new(),
        cuts: Vec::new(),
        last: (f64::NAN, (0.0, 0.0)),
        turning: None,
        fast,
    };
    let mut state = (0.0, 0.0);
    for (i, p) in shock.pieces.iter().enumerate() {
        if cancel::requested_at(i) {
            break;
        }
        // A gap between pieces (none in a table or pulse): free motion, ÿ = 0.
        state = match p.shape {
            Shape::Linear { a0, slope } => pass.linear(a0, slope, p.len, state),
            Shape::Harmonic { a0, g, omega } => pass.harmonic(a0, g, omega, p.len, state),
        };
    }
    let (z, v) = state;
    let free = Free { u: z, v };
    let mut residual_z = Range::new();
    Pass::residual(&osc, free, &mut residual_z);
    // After the shock ẍ = ü: the free motion whose state is (ü, u⃛) at the end.
    let acc = osc.d(osc.d(free));
    let mut residual = Range::new();
    Pass::residual(&osc, acc, &mut residual);
    Peaks {
        positive_primary: pass.acc.max,
        negative_primary: -pass.acc.min + 0.0,
        positive_residual: residual.max,
        negative_residual: -residual.min + 0.0,
        max_relative_displacement: pass
            .z
            .max
            .max(-pass.z.min)
            .max(residual_z.max)
            .max(-residual_z.min),
    }
}

mod impulse;
pub use impulse::{IMPULSE_BELOW, Impulse, impulse_peaks};

/// The relative displacement z of the oscillator (ωn rad/s, ζ) over the shock, from rest:
/// its value at the start (0), at every extreme and at every piece's end, in time order —
/// its turning points among them, exact as the peaks are (the residual free vibration after
/// the shock not included). For a rainflow count of the response; `Err` when stopped.
pub fn relative_history(
    record: &Record,
    omega_n: f64,
    zeta: f64,
) -> Result<Vec<f64>, cancel::Stopped> {
    let shock = record.shock();
    let mut pass = Pass {
        osc: Oscillator::new(omega_n, zeta),
        z: Range::new(),
        acc: Range::new(),
        cuts: Vec::new(),
        last: (f64::NAN, (0.0, 0.0)),
        turning: Some(vec![0.0]),
        fast: true,
    };
    let mut state = (0.0, 0.0);
    for (i, p) in shock.pieces.iter().enumerate() {
        cancel::check(i)?;
        // A record's pieces are lines: `Shock::table` makes no other.
        if let Shape::Linear { a0, slope } = p.shape {
            state = pass.linear(a0, slope, p.len, state);
        }
    }
    Ok(pass.turning.unwrap_or_default())
}

/// Pieces × oscillators from which [`spectrum`] runs on two threads: about 4 ms of work at
/// some 44 ns per piece and oscillator (BENCHMARKS.md), where a thread's start (tens of µs)
/// no longer counts.
pub const PARALLEL_FROM: usize = 100_000;

/// [`peaks`] for each natural frequency of `omegas` (rad/s), in order. From
/// [`PARALLEL_FROM`] pieces × oscillators on, on two threads, alternate oscillators each (the
/// cost of an oscillator grows with its frequency, so alternating balances the halves): the
/// same values either way. The helper thread runs inside the request's cancellation token;
/// when it is set, both stop and the spectrum is cut short (the caller discards it).
///
/// An oscillator far below 1/T (ωn·T < [`IMPULSE_BELOW`]) is answered by its impulse
/// expansion ([`impulse_peaks`]) when ζ ≤ 1; above, by the closed form (the caller refuses
/// such frequencies for ζ > 1).
pub fn spectrum(shock: &Shock, omegas: &[f64], zeta: f64) -> Vec<Peaks> {
    let below = IMPULSE_BELOW / shock.duration();
    let imp = (zeta <= 1.0 && omegas.iter().any(|&w| w < below)).then(|| shock.impulse());
    let one = |w: f64| match &imp {
        Some(imp) if w < below => impulse_peaks(imp, w, zeta),
        _ => peaks(shock, w, zeta),
    };
    let run = |from: usize, step: usize| {
        let mut out = Vec::with_capacity(omegas.len().div_ceil(step));
        for &w in omegas.iter().skip(from).step_by(step) {
            if cancel::requested() {
                break;
            }
            out.push(one(w));
        }
        out
    };
    if omegas.len() < 2 || shock.pieces().saturating_mul(omegas.len()) < PARALLEL_FROM {
        return run(0, 1);
    }
    let (even, odd) = alternate(&run);
    let mut out = Vec::with_capacity(omegas.len());
    for i in 0..omegas.len() {
        let half = if i % 2 == 0 { &even } else { &odd };
        match half.get(i / 2) {
            Some(p) => out.push(*p),
            None => break,
        }
    }
    out
}

/// `run(0, 2)` here and `run(1, 2)` on a helper thread inside this thread's cancellation
/// token: the even and the odd oscillators' peaks.
fn alternate<F>(run: &F) -> (Vec<Peaks>, Vec<Peaks>)
where
    F: Fn(usize, usize) -> Vec<Peaks> + Sync,
{
    let token = cancel::current();
    std::thread::scope(|scope| {
        let odd = scope.spawn(|| cancel::within(token.as_ref(), || run(1, 2)));
        let even = run(0, 2);
        // A panic of the helper is the request's (a 500).
        let odd = odd.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
        (even, odd)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn the_impulse_limit_meets_the_closed_form_where_both_hold() {
        // Just above 0.001/T the closed form holds to about 1e-16/(ωT)² ≈ 1e-12: the impulse
        // expansion agrees there, its residual to rounding, its primary to its truncation.
        let t = 0.011;
        let table = Shock::table(&[0.0, 0.002, 0.0065, 0.011], &[0.0, 300.0, -120.0, 40.0])
            .expect("a table");
        for shock in [
            Shock::pulse(Pulse::HalfSine, 490.0, t),
            Shock::pulse(Pulse::Rectangular, -50.0, t),
            Shock::pulse(Pulse::Trapezoidal { rise_time: 0.002 }, 100.0, t),
            table,
        ] {
            let imp = shock.impulse();
            for zeta in [0.0, 0.05, 0.5, 1.0] {
                let w = 2.0 * IMPULSE_BELOW / t;
                let (exact, series) = (peaks(&shock, w, zeta), impulse_peaks(&imp, w, zeta));
                let close = |a: f64, b: f64, tol: f64, what: &str| {
                    assert!(
                        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300),
                        "ζ = {zeta} {what}: {a} vs {b}"
                    );
                };
                close(
                    exact.positive_residual,
                    series.positive_residual,
                    1e-9,
                    "+residual",
                );
                close(
                    exact.negative_residual,
                    series.negative_residual,
                    1e-9,
                    "−residual",
                );
                close(
                    exact.max_relative_displacement,
                    series.max_relative_displacement,
                    1e-9,
                    "z",
                );
                let scale = exact.maximax();
                for (a, b, what) in [
                    (exact.positive_primary, series.positive_primary, "+primary"),
                    (exact.negative_primary, series.negative_primary, "−primary"),
                ] {
                    assert!(
                        (a - b).abs() <= 2e-4 * a.max(b) + 1e-12 * scale,
                        "ζ = {zeta} {what}: {a} vs {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn far_below_one_over_t_the_spectrum_is_omega_times_the_velocity_change() {
        let shock = Shock::pulse(Pulse::HalfSine, 490.0, 0.011);
        let dv = shock.velocity_change();
        let imp = shock.impulse();
        for k in 1..8 {
            let w = IMPULSE_BELOW / 0.011 / 10f64.powi(k);
            let p = impulse_peaks(&imp, w, 0.0);
            let wt = w * 0.011;
            // ẍ = −ω²z after the shock: ω·|Δv| to first order in ωT.
            assert!(
                (p.maximax() - w * dv).abs() <= 2.0 * wt * w * dv,
                "{k}: {} vs {}",
                p.maximax(),
                w * dv
            );
            assert!((p.max_relative_displacement - dv / w).abs() <= 2.0 * wt * dv / w);
            assert!(p.positive_primary <= 2.0 * wt * p.maximax());
        }
    }

    #[test]
    fn a_spectrum_on_two_threads_is_the_spectrum_on_one() {
        // A 20,000-piece table (a decaying chirp) at 61 frequencies: past PARALLEL_FROM.
        let dt = 1e-5;
        let times: Vec<f64> = (0..20_001).map(|i| i as f64 * dt).collect();
        let acc: Vec<f64> = times
            .iter()
            .map(|t| (-40.0 * t).exp() * (TAU * (100.0 + 2e4 * t) * t).sin())
            .collect();
        let shock = Shock::table(&times, &acc).expect("a table");
        let omegas: Vec<f64> = (0..61)
            .map(|k| TAU * 10.0 * 2f64.powf(k as f64 / 6.0))
            .collect();
        assert!(shock.pieces() * omegas.len() >= PARALLEL_FROM);
        let two = spectrum(&shock, &omegas, 0.05);
        let one: Vec<Peaks> = omegas.iter().map(|&w| peaks(&shock, w, 0.05)).collect();
        assert_eq!(two, one);
        // Below the threshold, one thread; an odd count and a single oscillator too.
        assert_eq!(spectrum(&shock, &omegas[..3], 0.05), one[..3].to_vec());
        assert_eq!(spectrum(&shock, &omegas[..1], 0.05), one[..1].to_vec());
        assert!(spectrum(&shock, &[], 0.05).is_empty());
    }

    #[test]
    fn a_cancelled_spectrum_stops_on_both_threads() {
        let times: Vec<f64> = (0..20_001).map(|i| i as f64 * 1e-5).collect();
        let acc: Vec<f64> = times.iter().map(|t| (TAU * 300.0 * t).sin()).collect();
        let shock = Shock::table(&times, &acc).expect("a table");
        let omegas = vec![TAU * 100.0; 40];
        let token = cancel::Token::new();
        token.set();
        let got = cancel::scope(&token, || spectrum(&shock, &omegas, 0.05));
        assert!(got.is_empty(), "{} oscillators computed", got.len());
        // Each half on its own: the helper thread sees the token too.
        let run = |from: usize, step: usize| {
            let mut out = Vec::new();
            for &w in omegas.iter().skip(from).step_by(step) {
                if cancel::requested() {
                    break;
                }
                out.push(peaks(&shock, w, 0.05));
            }
            out
        };
        let (even, odd) = cancel::scope(&token, || alternate(&run));
        assert!(
            even.is_empty() && odd.is_empty(),
            "{} and {}",
            even.len(),
            odd.len()
        );
        // Not cancelled: both halves whole.
        let (even, odd) = alternate(&run);
        assert_eq!((even.len(), odd.len()), (20, 20));
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    /// The undamped spectrum of a rectangular pulse, A for T: ẍ = A·(1 − cos ωt) during it,
    /// then an oscillation of amplitude 2A·|sin(ωT/2)| (Harris' Shock and Vibration Handbook,
    /// ch. 8).
    #[test]
    fn undamped_rectangular_pulse_is_the_closed_form() {
        let (a, t) = (9.81 * 50.0, 0.011);
        let mut worst: f64 = 0.0;
        for k in 0..400 {
            let wt = 0.05 + k as f64 * 0.05;
            for wt in [wt, PI * (1.0 + 1e-9), PI * (1.0 - 1e-9), TAU] {
                let p = peaks(&Shock::pulse(Pulse::Rectangular, a, t), wt / t, 0.0);
                let primary = if wt < PI {
                    a * (1.0 - wt.cos())
                } else {
                    2.0 * a
                };
                let residual = 2.0 * a * (wt / 2.0).sin().abs();
                worst = worst.max(rel(p.positive_primary, primary));
                assert!(p.negative_primary <= 1e-9 * a, "{wt}: {p:?}");
                if residual > 1e-6 * a {
                    worst = worst
                        .max(rel(p.positive_residual, residual))
                        .max(rel(p.negative_residual, residual));
                }
                let z = p.max_relative_displacement * (wt / t).powi(2);
                worst = worst.max(rel(z, primary.max(residual)));
            }
        }
        assert!(worst < 1e-11, "largest relative error {worst:e}");
    }

    /// Undamped half-sine A·sin(Ωt), T = π/Ω: residual acceleration 2AΩω·|cos(ωT/2)|/|ω² − Ω²|,
    /// written without cancellation for ω = Ω(1 + δ) as 2Aω·|sin(πδ/2)|/(Ω·|δ|·(2 + δ)), whose
    /// limit at δ = 0 is πA/2: the removable singularity approached from both sides.
    #[test]
    fn undamped_half_sine_residual_is_exact_at_and_near_its_resonance() {
        let (a, t) = (490.0, 0.011);
        let big_omega = PI / t;
        let exact = |w: f64| {
            // w − Ω is exact (Sterbenz) near Ω.
            let delta = (w - big_omega) / big_omega;
            if delta == 0.0 {
                PI * a / 2.0
            } else {
                2.0 * a * w * (PI * delta / 2.0).sin().abs()
                    / (big_omega * delta.abs() * (2.0 + delta))
            }
        };
        let mut worst: f64 = 0.0;
        let mut ws = vec![
            big_omega,
            0.3 / t,
            1.0 / t,
            2.0 / t,
            5.0 / t,
            20.0 / t,
            100.0 / t,
        ];
        for k in 1..=15 {
            ws.extend([-1.0, 1.0].map(|side| big_omega * (1.0 + side * 10f64.powi(-k))));
        }
        for w in ws {
            let p = peaks(&Shock::pulse(Pulse::HalfSine, a, t), w, 0.0);
            if exact(w) > 1e-6 * a {
                worst = worst.max(rel(p.positive_residual, exact(w)));
                worst = worst.max(rel(p.negative_residual, exact(w)));
            }
        }
        assert!(worst < 1e-12, "largest relative error {worst:e}");
    }

    /// Far below the pulse's frequencies the shock is an impulse Δv: the residual acceleration
    /// tends to ωn·|Δv|; far above, the mass follows the base and the maximax tends to the
    /// pulse's peak.
    #[test]
    fn the_impulse_and_the_static_limits() {
        let (a, t) = (490.0, 0.011);
        for kind in [
            Pulse::HalfSine,
            Pulse::Haversine,
            Pulse::TerminalPeakSawtooth,
            Pulse::InitialPeakSawtooth,
            Pulse::Rectangular,
            Pulse::Trapezoidal { rise_time: 0.002 },
        ] {
            let shock = Shock::pulse(kind, a, t);
            let dv = shock.velocity_change();
            for wt in [1e-2, 1e-3, 1e-4] {
                // Undamped: the free oscillation after an impulse Δv has the amplitude ω·Δv.
                let w = wt / t;
                let p = peaks(&shock, w, 0.0);
                assert!(
                    rel(p.maximax(), w * dv.abs()) < wt,
                    "{kind:?} ωT {wt}: {} against ωΔv {}",
                    p.maximax(),
                    w * dv.abs()
                );
            }
            // Smooth pulses only: a jump excites the oscillator at any frequency.
            if matches!(kind, Pulse::HalfSine | Pulse::Haversine) {
                let p = peaks(&shock, 2e4 * TAU, 0.05);
                assert!(rel(p.maximax(), a) < 1e-3, "{kind:?}: {p:?}");
            }
        }
        let dv = Shock::pulse(Pulse::HalfSine, a, t).velocity_change();
        assert!(rel(dv, 2.0 * a * t / PI) < 1e-15);
        let dv = Shock::pulse(Pulse::Trapezoidal { rise_time: 0.002 }, a, t).velocity_change();
        assert!(rel(dv, a * (t - 0.002)) < 1e-15);
    }

    /// The reference: m = 1, RK4 with `steps` per piece, the extremes read off the samples by
    /// a parabola through the three around each discrete one, and the free motion after the
    /// shock followed for `tail` s.
    /// The bounded search of a harmonic piece far below the oscillator is the grid search's
    /// answer: half-sine and haversine pulses at fn·T from 100 to 20,000 (up to 20,000
    /// periods over the pulse), undamped to heavily damped, to 1e-12 of the peak; and it makes
    /// far fewer evaluations (counted by the budget).
    #[test]
    fn a_pulse_far_below_the_oscillator_is_searched_exactly_by_its_bound() {
        for kind in [Pulse::HalfSine, Pulse::Haversine] {
            let shock = Shock::pulse(kind, 490.0, 0.011);
            for fn_t in [100.0, 317.3, 2_000.0, 20_000.0] {
                let w = TAU * fn_t / 0.011;
                for zeta in [0.0, 1e-4, 0.01, 0.05, 0.3, 0.9] {
                    let fast = peaks_searched(&shock, w, zeta, true);
                    let grid = peaks_searched(&shock, w, zeta, false);
                    let scale = grid.maximax();
                    for (name, a, b) in [
                        ("+primary", fast.positive_primary, grid.positive_primary),
                        ("−primary", fast.negative_primary, grid.negative_primary),
                        ("+residual", fast.positive_residual, grid.positive_residual),
                        ("−residual", fast.negative_residual, grid.negative_residual),
                    ] {
                        assert!(
                            (a - b).abs() <= 1e-12 * scale,
                            "{kind:?} fn·T {fn_t} ζ {zeta} {name}: {a} vs {b}"
                        );
                    }
                    let z = grid.max_relative_displacement;
                    assert!(
                        (fast.max_relative_displacement - z).abs() <= 1e-12 * z,
                        "{kind:?} fn·T {fn_t} ζ {zeta} max|z|"
                    );
                }
            }
        }
        // The work: a budget that the grid search runs through stops it, not the search.
        let shock = Shock::pulse(Pulse::HalfSine, 100.0, 1.0);
        let w = TAU * 1e5;
        let small = cancel::Token::with_budget(200_000, None);
        cancel::scope(&small, || peaks_searched(&shock, w, 0.05, true));
        assert!(!small.is_set(), "the bounded search within 200,000 steps");
        let grid = cancel::Token::with_budget(200_000, None);
        cancel::scope(&grid, || peaks_searched(&shock, w, 0.05, false));
        assert!(grid.is_set(), "the grid search is past 200,000 steps");
    }

    fn rk4_peaks(times: &[f64], acc: &[f64], w: f64, zeta: f64, steps: usize, tail: f64) -> Peaks {
        let (c, k) = (2.0 * zeta * w, w * w);
        let mut state = (0.0, 0.0);
        let mut z_range = Range::new();
        let mut a_prim = Range::new();
        let mut a_res = Range::new();
        let f = |ydd: f64, (z, v): (f64, f64)| (v, -ydd - c * v - k * z);
        // Samples of (value) to refine discrete extremes.
        let mut last3_z = [0.0f64; 3];
        let mut last3_a = [0.0f64; 3];
        let refine = |r: &mut Range, s: [f64; 3]| {
            let (a, b, c) = (s[0], s[1], s[2]);
            // Not across a piece's boundary, where the derivative may jump (NaN: not yet three).
            if a.is_finite() && ((b >= a && b >= c) || (b <= a && b <= c)) {
                let d = a - 2.0 * b + c;
                let v = if d != 0.0 {
                    b - (c - a) * (c - a) / (8.0 * d)
                } else {
                    b
                };
                r.see(v);
            }
            r.see(b);
        };
        let mut run =
            |t0: f64, t1: f64, a0: f64, a1: f64, n: usize, prim: bool, state: &mut (f64, f64)| {
                let h = (t1 - t0) / n as f64;
                let ydd = |tau: f64| {
                    if t1 > t0 {
                        a0 + (a1 - a0) * tau / (t1 - t0)
                    } else {
                        0.0
                    }
                };
                last3_z = [f64::NAN, f64::NAN, state.0];
                last3_a = [f64::NAN, f64::NAN, -c * state.1 - k * state.0];
                for j in 0..n {
                    let tau = j as f64 * h;
                    let s = *state;
                    let k1 = f(ydd(tau), s);
                    let k2 = f(
                        ydd(tau + h / 2.0),
                        (s.0 + h / 2.0 * k1.0, s.1 + h / 2.0 * k1.1),
                    );
                    let k3 = f(
                        ydd(tau + h / 2.0),
                        (s.0 + h / 2.0 * k2.0, s.1 + h / 2.0 * k2.1),
                    );
                    let k4 = f(ydd(tau + h), (s.0 + h * k3.0, s.1 + h * k3.1));
                    *state = (
                        s.0 + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                        s.1 + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
                    );
                    let acc = -c * state.1 - k * state.0;
                    last3_z = [last3_z[1], last3_z[2], state.0];
                    last3_a = [last3_a[1], last3_a[2], acc];
                    refine(&mut z_range, last3_z);
                    refine(if prim { &mut a_prim } else { &mut a_res }, last3_a);
                }
            };
        for i in 0..times.len() - 1 {
            if times[i + 1] > times[i] {
                run(
                    times[i],
                    times[i + 1],
                    acc[i],
                    acc[i + 1],
                    steps,
                    true,
                    &mut state,
                );
            }
        }
        let end_acc = -c * state.1 - k * state.0;
        let n = (tail * w * 400.0) as usize + 1000;
        let end = times[times.len() - 1];
        run(end, end + tail, 0.0, 0.0, n, false, &mut state);
        a_res.see(end_acc);
        a_prim.see(end_acc);
        Peaks {
            positive_primary: a_prim.max,
            negative_primary: -a_prim.min,
            positive_residual: a_res.max,
            negative_residual: -a_res.min,
            max_relative_displacement: z_range.max.max(-z_range.min),
        }
    }

    /// A table with jumps, uneven steps and both signs, in every damping regime (at and on
    /// both sides of critical), against fine RK4.
    #[test]
    fn a_table_matches_fine_rk4_in_every_regime() {
        let times = [
            0.001, 0.002, 0.0035, 0.0035, 0.005, 0.0071, 0.009, 0.009, 0.0102,
        ];
        let acc = [0.0, 300.0, 120.0, -200.0, -50.0, 400.0, 10.0, 0.0, -80.0];
        let shock = Shock::table(&times, &acc).expect("a table");
        let mut worst: f64 = 0.0;
        for zeta in [0.0, 0.05, 0.5, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 2.5] {
            for fhz in [20.0, 150.0, 700.0, 3000.0] {
                let w = TAU * fhz;
                let exact = peaks(&shock, w, zeta);
                // The free motion after the shock: a few periods, or time constants.
                let tail = if zeta < 0.9 {
                    3.0 / fhz
                } else {
                    12.0 * zeta / w * 2.0 * zeta
                };
                let reference = rk4_peaks(&times, &acc, w, zeta, 4000, tail);
                let scale = reference.maximax();
                for (name, e, r, s) in [
                    (
                        "+primary",
                        exact.positive_primary,
                        reference.positive_primary,
                        scale,
                    ),
                    (
                        "-primary",
                        exact.negative_primary,
                        reference.negative_primary,
                        scale,
                    ),
                    (
                        "+residual",
                        exact.positive_residual,
                        reference.positive_residual,
                        scale,
                    ),
                    (
                        "-residual",
                        exact.negative_residual,
                        reference.negative_residual,
                        scale,
                    ),
                    (
                        "z",
                        exact.max_relative_displacement,
                        reference.max_relative_displacement,
                        reference.max_relative_displacement,
                    ),
                ] {
                    let err = (e - r).abs() / s;
                    assert!(err < 1e-7, "ζ {zeta}, {fhz} Hz, {name}: {e} against {r}");
                    worst = worst.max(err);
                }
            }
        }
        eprintln!("table against RK4: largest error {worst:e} of the maximax");
    }

    /// The harmonic and the linear paths agree: a half-sine and a haversine against their
    /// tables of 20,001 points (interpolation error about 1e-9 of the peak).
    #[test]
    fn a_smooth_pulse_is_its_fine_table() {
        let (a, t) = (490.0, 0.011);
        for kind in [Pulse::HalfSine, Pulse::Haversine] {
            let n = 20_000;
            let times: Vec<f64> = (0..=n).map(|j| t * j as f64 / n as f64).collect();
            let acc: Vec<f64> = times
                .iter()
                .map(|&s| match kind {
                    Pulse::HalfSine => a * (PI * s / t).sin(),
                    _ => a * (PI * s / t).sin().powi(2),
                })
                .collect();
            let (pulse, table) = (
                Shock::pulse(kind, a, t),
                Shock::table(&times, &acc).expect("a table"),
            );
            assert!(rel(table.velocity_change(), pulse.velocity_change()) < 1e-8);
            for zeta in [0.0, 0.05, 0.3] {
                for fhz in [5.0, 45.0, 45.454_545_454_545_45, 90.9, 400.0, 2000.0] {
                    let (p, q) = (
                        peaks(&pulse, TAU * fhz, zeta),
                        peaks(&table, TAU * fhz, zeta),
                    );
                    let s = p.maximax();
                    for (e, r) in [
                        (p.positive_primary, q.positive_primary),
                        (p.negative_primary, q.negative_primary),
                        (p.positive_residual, q.positive_residual),
                        (p.negative_residual, q.negative_residual),
                    ] {
                        assert!(
                            (e - r).abs() < 1e-7 * s,
                            "{kind:?} ζ {zeta} {fhz} Hz: {p:?} {q:?}"
                        );
                    }
                    let (zp, zq) = (p.max_relative_displacement, q.max_relative_displacement);
                    assert!(rel(zp, zq) < 1e-7, "{kind:?} ζ {zeta} {fhz} Hz: {zp} {zq}");
                }
            }
        }
    }

    #[test]
    fn a_table_is_refused_for_what_makes_it_no_shock() {
        let ok = [0.0, 1.0, 1.0, 2.0];
        let a = [0.0, 1.0, 2.0, 0.0];
        assert!(Shock::table(&ok, &a).is_ok());
        assert_eq!(
            Shock::table(&ok, &a[..3]),
            Err(TableError::Lengths {
                times: 4,
                accelerations: 3
            })
        );
        assert_eq!(Shock::table(&[0.0], &[1.0]), Err(TableError::TooShort));
        assert_eq!(
            Shock::table(&[0.0, 2.0, 1.0], &[0.0; 3]),
            Err(TableError::Decreasing(2))
        );
        assert_eq!(
            Shock::table(&[1.0, 1.0], &[0.0, 5.0]),
            Err(TableError::NoDuration)
        );
        assert_eq!(
            Shock::table(&[0.0, 1.0], &[0.0, f64::NAN]),
            Err(TableError::NotFinite(1))
        );
        let record = Record::new(&ok, &a).expect("a record");
        assert_eq!(record.shock().duration(), 2.0);
    }
}
