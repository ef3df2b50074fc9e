//! A shock pulse whose shock response spectrum meets a specification, as a sum of wavelets
//! (Smallwood's and Irvine's synthesis for shakers) or of damped sines with a compensating
//! term, iterated on the amplitudes against the exact SRS of the sampled pulse.
//!
//! ```text
//! wavelet m:  a_m(t) = A_m·sin(2π·f_m·τ/N_m)·sin(2π·f_m·τ),  τ = t − d_m ∈ [0, N_m/(2f_m)]
//!             (N_m odd ≥ 3 half-sines; 0 outside)
//! velocity:   v_m(τ) = (A_m/2)·[sin(p τ)/p − sin(q τ)/q],            p = β − α, q = β + α
//! displacement d_m(τ) = (A_m/2)·[(1 − cos p τ)/p² − (1 − cos q τ)/q²],  β = 2πf_m, α = β/N_m
//! ```
//!
//! At the wavelet's end p·τ = (N−1)π and q·τ = (N+1)π, both even multiples of π for odd N: its
//! velocity and displacement are exactly zero there (Irvine, "Shock synthesis using wavelets",
//! 2010; Smallwood, "Characterization and simulation of transient vibrations using band limited
//! temporal moments", Shock and Vibration 1, 1994): the sum ends at rest where it started, so a
//! shaker can play it.
//!
//! ```text
//! damped sine m:  a_m(t) = A_m·e^(−σ τ)·sin(ω τ),  σ = ζ_m·ω, ω = 2πf_m, τ = t − d_m ∈ [0, T − d_m]
//! velocity:       v_m(τ) = A_m·S(τ),  S(τ) = [ω − e^(−στ)(σ sin ωτ + ω cos ωτ)]/(σ² + ω²)
//! displacement:   d_m(τ) = A_m·[ωτ − σ·S(τ) − ω·C(τ)]/(σ² + ω²),
//!                 C(τ) = [σ + e^(−στ)(ω sin ωτ − σ cos ωτ)]/(σ² + ω²)
//! compensation:   a_c(t) = c₁·sin(πt/T) + c₂·sin(2πt/T) on [0, T], with
//!                 c₁ = −π·V/(2T), c₂ = −2π·D/T² − 2c₁
//! ```
//!
//! A sum of damped sines (Smallwood and Nord, "Matching shock spectra with sums of decaying
//! sinusoids compensated for shaker velocity and displacement limitations", Shock and Vibration
//! Bulletin 44, 1974) leaves a velocity V and a displacement D at the end T; the two
//! compensating sines, a half and a full one over the whole pulse (their own velocity at T is
//! 2T·c₁/π and 0, their displacement T²·c₁/π and T²·c₂/(2π)), cancel both, so this pulse too
//! ends at rest. Each damped sine's decay ζ_m is the oscillators' ζ, or more where that would
//! not bring it to e⁻⁷ of its amplitude by T (at most 0.5): it is truncated at T.
//!
//! Each component's frequency is a target frequency (one per third octave of the
//! specification's band, IEC 61260-1's base-10 centres). Wavelets have the most half-sines
//! that fit the duration (odd, 3 to [`MAX_HALF_SINES`]) and are centred in it, or, with a seed,
//! start at uniform random instants (ChaCha20) that keep them inside it; damped sines start at
//! 0, or with a seed at random in the first quarter. The amplitudes start at the target SRS and
//! are multiplied by (aim·target/achieved)^0.8 at their frequencies each iteration (at most 4
//! or ¼ at once), the achieved SRS being the exact maximax of the sampled pulse
//! ([`crate::shock::spectrum`] of the samples as a table, linear between them), until every
//! frequency is within the tolerance or the iterations run out.

use crate::cancel::{self, Stopped};
use crate::shock::{Shock, spectrum};
use rand_chacha::ChaCha20Rng;
use rand_core::{Rng, SeedableRng};
use std::f64::consts::{PI, TAU};

/// The most half-sines a wavelet has.
pub const MAX_HALF_SINES: u32 = 51;

/// The most target frequencies (third octaves) a specification may span: ten decades.
pub const MAX_CHECKS: usize = 101;

/// A damped sine decays to e^(−DECAY) of its amplitude by the end, where its ζ allows.
const DECAY: f64 = 7.0;

/// The largest ζ a damped sine is given.
const MAX_SINE_ZETA: f64 = 0.5;

/// How a pulse is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Odd half-sine-modulated sines, each at rest at both ends.
    Wavelets,
    /// Exponentially decaying sines and two compensating sines over the pulse.
    DampedSines,
}

impl Method {
    /// Both, in the order of their names.
    pub const ALL: [Method; 2] = [Method::Wavelets, Method::DampedSines];

    /// Its name.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Wavelets => "wavelets",
            Method::DampedSines => "damped_sines",
        }
    }
}

/// One wavelet of a pulse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wavelet {
    /// f, Hz.
    pub frequency: f64,
    /// A, m/s².
    pub amplitude: f64,
    /// d, s: when it starts.
    pub delay: f64,
    /// N, odd, ≥ 3.
    pub half_sines: u32,
}

impl Wavelet {
    /// How long it lasts: N/(2f), s.
    pub fn length(&self) -> f64 {
        f64::from(self.half_sines) / (2.0 * self.frequency)
    }

    /// Acceleration, velocity and displacement at t (each 0 before it and, velocity and
    /// displacement, after it too).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let tau = t - self.delay;
        if tau <= 0.0 || tau >= self.length() {
            return [0.0; 3];
        }
        let beta = TAU * self.frequency;
        let alpha = beta / f64::from(self.half_sines);
        let (p, q) = (beta - alpha, beta + alpha);
        let h = 0.5 * self.amplitude;
        [
            self.amplitude * (alpha * tau).sin() * (beta * tau).sin(),
            h * ((p * tau).sin() / p - (q * tau).sin() / q),
            h * ((1.0 - (p * tau).cos()) / (p * p) - (1.0 - (q * tau).cos()) / (q * q)),
        ]
    }
}

/// One damped sine of a pulse: A·e^(−ζωτ)·sin(ωτ) from its delay to `end`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedSine {
    /// f, Hz.
    pub frequency: f64,
    /// A, m/s².
    pub amplitude: f64,
    /// d, s: when it starts.
    pub delay: f64,
    /// ζ_m, its decay.
    pub zeta: f64,
    /// Where it is cut, s (the pulse's end).
    pub end: f64,
}

impl DampedSine {
    /// Acceleration, velocity and displacement at t (0 before it; after `end`, no
    /// acceleration, the velocity reached and the displacement going on with it).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let tau_end = self.end - self.delay;
        let tau = (t - self.delay).min(tau_end);
        if tau <= 0.0 {
            return [0.0; 3];
        }
        let w = TAU * self.frequency;
        let s = self.zeta * w;
        let r = s * s + w * w;
        let e = (-s * tau).exp();
        let (sin, cos) = (w * tau).sin_cos();
        let big_s = (w - e * (s * sin + w * cos)) / r;
        let big_c = (s + e * (w * sin - s * cos)) / r;
        let a = self.amplitude;
        let v = a * big_s;
        let d = a * (w * tau - s * big_s - w * big_c) / r;
        if t - self.delay >= tau_end {
            return [0.0, v, d + v * (t - self.end)];
        }
        [a * e * sin, v, d]
    }
}

/// The two compensating sines of a pulse of damped sines: c₁·sin(πt/T) + c₂·sin(2πt/T) on
/// [0, T].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compensation {
    /// c₁, the half sine's amplitude, m/s².
    pub half: f64,
    /// c₂, the full sine's, m/s².
    pub full: f64,
    /// T, s.
    pub length: f64,
}

impl Compensation {
    /// The one that cancels a velocity `v` and a displacement `d` at T.
    pub fn cancelling(v: f64, d: f64, length: f64) -> Compensation {
        let half = -PI * v / (2.0 * length);
        let full = -TAU * d / (length * length) - 2.0 * half;
        Compensation { half, full, length }
    }

    /// Acceleration, velocity and displacement at t (0 before 0; after T, no acceleration,
    /// the velocity reached and the displacement going on with it).
    pub fn at(&self, t: f64) -> [f64; 3] {
        let l = self.length;
        if t <= 0.0 {
            return [0.0; 3];
        }
        let u = t.min(l);
        let (k1, k2) = (PI / l, TAU / l);
        let (s1, c1) = (k1 * u).sin_cos();
        let (s2, c2) = (k2 * u).sin_cos();
        let v = self.half * (1.0 - c1) / k1 + self.full * (1.0 - c2) / k2;
        let d = self.half * (u - s1 / k1) / k1 + self.full * (u - s2 / k2) / k2;
        if t >= l {
            return [0.0, v, d + v * (t - l)];
        }
        [self.half * s1 + self.full * s2, v, d]
    }
}

/// A component of a pulse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Component {
    /// A wavelet.
    Wavelet(Wavelet),
    /// A damped sine.
    DampedSine(DampedSine),
}

impl Component {
    /// Acceleration, velocity and displacement at t.
    pub fn at(&self, t: f64) -> [f64; 3] {
        match self {
            Component::Wavelet(w) => w.at(t),
            Component::DampedSine(s) => s.at(t),
        }
    }

    /// Its frequency, Hz.
    pub fn frequency(&self) -> f64 {
        match self {
            Component::Wavelet(w) => w.frequency,
            Component::DampedSine(s) => s.frequency,
        }
    }

    /// Its amplitude, m/s².
    pub fn amplitude(&self) -> f64 {
        match self {
            Component::Wavelet(w) => w.amplitude,
            Component::DampedSine(s) => s.amplitude,
        }
    }

    /// When it starts, s.
    pub fn delay(&self) -> f64 {
        match self {
            Component::Wavelet(w) => w.delay,
            Component::DampedSine(s) => s.delay,
        }
    }

    /// When its acceleration ends, s.
    pub fn end(&self) -> f64 {
        match self {
            Component::Wavelet(w) => w.delay + w.length(),
            Component::DampedSine(s) => s.end,
        }
    }

    fn scale(&mut self, by: f64) {
        match self {
            Component::Wavelet(w) => w.amplitude *= by,
            Component::DampedSine(s) => s.amplitude *= by,
        }
    }
}

/// What a pulse is asked to meet.
#[derive(Debug, Clone, PartialEq)]
pub struct PulseSpec<'a> {
    /// The target maximax acceleration SRS by breakpoints (Hz, m/s²), log-log between them.
    pub frequencies: &'a [f64],
    /// Its values, m/s², > 0.
    pub values: &'a [f64],
    /// ζ of the oscillators.
    pub zeta: f64,
    /// fs, Hz.
    pub sample_rate: f64,
    /// The longest the pulse may last, s.
    pub duration: f64,
    /// The tolerance, dB: (lower ≤ 0, upper ≥ 0).
    pub tolerance_db: (f64, f64),
    /// The most iterations.
    pub max_iterations: u32,
    /// Wavelets or damped sines.
    pub method: Method,
    /// Random delays from this seed; none: wavelets centred, damped sines at 0.
    pub seed: Option<u64>,
}

/// A pulse and how it meets its specification.
#[derive(Debug, Clone, PartialEq)]
pub struct Pulse {
    /// Its components, one per target frequency that the duration holds.
    pub components: Vec<Component>,
    /// The compensating sines (damped sines only).
    pub compensation: Option<Compensation>,
    /// Acceleration at t_n = n/fs, m/s².
    pub acceleration: Vec<f64>,
    /// Velocity, m/s (from rest).
    pub velocity: Vec<f64>,
    /// Displacement, m (from rest).
    pub displacement: Vec<f64>,
    /// The frequencies checked, Hz.
    pub check_hz: Vec<f64>,
    /// The target SRS at each, m/s².
    pub target: Vec<f64>,
    /// The pulse's exact maximax SRS at each, m/s².
    pub achieved: Vec<f64>,
    /// The frequencies checked that no wavelet fits the duration (three half-sines last
    /// 1.5/f), Hz.
    pub unheld_hz: Vec<f64>,
    /// Iterations taken.
    pub iterations: u32,
    /// Whether every frequency is within the tolerance.
    pub within_tolerance: bool,
}

/// Why there is no pulse.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulseError {
    /// No wavelet fits the duration: it is shorter than 1.5/f at the highest frequency.
    TooShort,
    /// The client left.
    Stopped,
}

impl From<Stopped> for PulseError {
    fn from(_: Stopped) -> Self {
        PulseError::Stopped
    }
}

/// The target at f, log-log between breakpoints (the ends held outside).
pub fn target_at(frequencies: &[f64], values: &[f64], f: f64) -> f64 {
    let n = frequencies.len();
    if f <= frequencies[0] {
        return values[0];
    }
    if f >= frequencies[n - 1] {
        return values[n - 1];
    }
    let i = frequencies
        .partition_point(|x| *x <= f)
        .saturating_sub(1)
        .min(n - 2);
    let slope = (values[i + 1] / values[i]).ln() / (frequencies[i + 1] / frequencies[i]).ln();
    values[i] * (f / frequencies[i]).powf(slope)
}

/// The index range of the base-10 third-octave centres 1000·10^(k/10) Hz from `lo` to `hi`
/// (those within 1e-9 of the band).
fn centre_indices(lo: f64, hi: f64) -> (i64, i64) {
    let index = |f: f64| 10.0 * (f / 1000.0).log10();
    let first = (index(lo * (1.0 - 1e-9))).ceil() as i64;
    let last = (index(hi * (1.0 + 1e-9))).floor() as i64;
    (first, last)
}

/// The frequencies a pulse for the band [lo, hi] is checked at: the base-10 third-octave
/// centres in it, or, in a band narrower than a third octave that holds none, its geometric
/// middle. At most [`MAX_CHECKS`] (`None` beyond).
pub fn check_frequencies(lo: f64, hi: f64) -> Option<Vec<f64>> {
    let (first, last) = centre_indices(lo, hi);
    if last < first {
        return Some(vec![(lo * hi).sqrt()]);
    }
    if last - first >= MAX_CHECKS as i64 {
        return None;
    }
    Some(
        (first..=last)
            .map(|k| 1000.0 * 10f64.powf(k as f64 / 10.0))
            .collect(),
    )
}

/// The samples of a pulse over [0, n/fs).
fn sampled(
    components: &[Component],
    compensation: Option<&Compensation>,
    n: usize,
    fs: f64,
) -> Result<[Vec<f64>; 3], Stopped> {
    let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut add = |from: f64, to: Option<f64>, at: &dyn Fn(f64) -> [f64; 3]| {
        let first = ((from * fs).floor().max(0.0) as usize).min(n);
        // A wavelet is at rest after its end; a truncated damped sine keeps its velocity.
        let last = to.map_or(n, |to| ((to * fs).ceil() as usize + 1).min(n));
        let first = first.min(last);
        let [acc, vel, disp] = &mut out;
        let rows = acc[first..last]
            .iter_mut()
            .zip(&mut vel[first..last])
            .zip(&mut disp[first..last]);
        for (i, ((a, v), d)) in (first..).zip(rows) {
            cancel::check(i)?;
            let [da, dv, dd] = at(i as f64 / fs);
            *a += da;
            *v += dv;
            *d += dd;
        }
        Ok::<(), Stopped>(())
    };
    for c in components {
        let to = matches!(c, Component::Wavelet(_)).then(|| c.end());
        add(c.delay(), to, &|t| c.at(t))?;
    }
    if let Some(k) = compensation {
        add(0.0, None, &|t| k.at(t))?;
    }
    Ok(out)
}

/// The exact maximax SRS of samples at `hz`.
fn srs(acceleration: &[f64], fs: f64, hz: &[f64], zeta: f64) -> Result<Vec<f64>, Stopped> {
    let times: Vec<f64> = (0..acceleration.len()).map(|i| i as f64 / fs).collect();
    let shock = Shock::table(&times, acceleration).map_err(|_| Stopped)?;
    let omegas: Vec<f64> = hz.iter().map(|f| TAU * f).collect();
    let peaks = spectrum(&shock, &omegas, zeta);
    if peaks.len() < hz.len() {
        return Err(Stopped);
    }
    Ok(peaks.iter().map(|p| p.maximax()).collect())
}

/// The samples of a pulse of `length` s at fs, the last at or after its end: ⌈length·fs⌉ + 1,
/// at least 4.
pub fn points(length: f64, sample_rate: f64) -> usize {
    ((length * sample_rate).ceil() as usize + 1).max(4)
}

/// About how many evaluations [`pulse`] takes with the frequencies `checks`: per iteration
/// (and one more), the samples of every component (at most one per sample each) and the SRS
/// of the pulse at every frequency (two per sample, and some forty per period of each
/// oscillator over the pulse).
pub fn pulse_cost(checks: &[f64], sample_rate: f64, duration: f64, max_iterations: u32) -> f64 {
    let n = points(duration, sample_rate) as f64;
    let periods: f64 = checks.iter().map(|f| f * duration).sum();
    let per_iteration = checks.len() as f64 * 3.0 * n + 40.0 * periods;
    (f64::from(max_iterations) + 1.0) * per_iteration
}

/// The uniform draw in [0, 1) of 64 random bits: their top 53 times 2⁻⁵³.
fn unit(draw: u64) -> f64 {
    (draw >> 11) as f64 / 9_007_199_254_740_992.0
}

/// The components of a pulse of `length` s at the checked frequencies, amplitudes the target's,
/// and which frequencies they leave out.
fn components(
    spec: &PulseSpec,
    check_hz: &[f64],
    target: &[f64],
    length: f64,
) -> (Vec<(usize, Component)>, Vec<f64>) {
    let mut rng = spec.seed.map(ChaCha20Rng::seed_from_u64);
    let mut draw = || rng.as_mut().map(|r| unit(r.next_u64()));
    let mut out = Vec::with_capacity(check_hz.len());
    let mut unheld = Vec::new();
    for (i, (&fm, &a)) in check_hz.iter().zip(target).enumerate() {
        match spec.method {
            Method::Wavelets => {
                let fit = (2.0 * fm * length).floor().min(f64::from(MAX_HALF_SINES)) as u32;
                if fit < 3 {
                    unheld.push(fm);
                    continue;
                }
                let half_sines = if fit.is_multiple_of(2) { fit - 1 } else { fit };
                let own = f64::from(half_sines) / (2.0 * fm);
                let room = (length - own).max(0.0);
                let delay = draw().map_or(0.5 * room, |u| u * room);
                out.push((
                    i,
                    Component::Wavelet(Wavelet {
                        frequency: fm,
                        amplitude: a,
                        delay,
                        half_sines,
                    }),
                ));
            }
            Method::DampedSines => {
                let delay = draw().map_or(0.0, |u| 0.25 * u * length);
                let zeta = (DECAY / (TAU * fm * (length - delay)))
                    .max(spec.zeta)
                    .min(MAX_SINE_ZETA);
                out.push((
                    i,
                    Component::DampedSine(DampedSine {
                        frequency: fm,
                        amplitude: a,
                        delay,
                        zeta,
                        end: length,
                    }),
                ));
            }
        }
    }
    (out, unheld)
}

/// A pulse for `spec` (see the module).
pub fn pulse(spec: &PulseSpec) -> Result<Pulse, PulseError> {
    let (f, g) = (spec.frequencies, spec.values);
    let (lo, hi) = (f[0], f[f.len() - 1]);
    let check_hz = check_frequencies(lo, hi).unwrap_or_else(|| vec![(lo * hi).sqrt()]);
    let target: Vec<f64> = check_hz.iter().map(|&x| target_at(f, g, x)).collect();
    let length = spec.duration;
    let (mut parts, unheld_hz) = components(spec, &check_hz, &target, length);
    if parts.is_empty() {
        return Err(PulseError::TooShort);
    }
    let end = parts.iter().map(|(_, c)| c.end()).fold(0.0, f64::max);
    let fs = spec.sample_rate;
    let n = points(end, fs);
    let (lower, upper) = spec.tolerance_db;
    // Aim half-way from 0 dB to the middle of the tolerance band (for −1.5/+3 dB, +0.375 dB):
    // inside it with room on both sides.
    let aim = 10f64.powf((lower + upper) / 4.0 / 20.0);
    let ceiling = 1e3 * target.iter().fold(0.0, |m: f64, t| m.max(*t));
    let mut iterations = 0;
    loop {
        let only: Vec<Component> = parts.iter().map(|(_, c)| *c).collect();
        let compensation = match spec.method {
            Method::Wavelets => None,
            Method::DampedSines => {
                let [v, d] = only.iter().fold([0.0; 2], |[v, d], c| {
                    let [_, dv, dd] = c.at(end);
                    [v + dv, d + dd]
                });
                Some(Compensation::cancelling(v, d, end))
            }
        };
        let [acc, mut vel, mut disp] = sampled(&only, compensation.as_ref(), n, fs)?;
        if compensation.is_some() {
            // From the end on the compensation has brought the pulse to rest: exactly, where
            // the closed forms' sum leaves a rounding residue (some 1e-16 of the peak) that
            // would not scale with the pulse.
            let from = ((end * fs).ceil() as usize).min(n);
            vel[from..].iter_mut().for_each(|v| *v = 0.0);
            disp[from..].iter_mut().for_each(|d| *d = 0.0);
        }
        let achieved = srs(&acc, fs, &check_hz, spec.zeta)?;
        let within = achieved.iter().zip(&target).all(|(a, t)| {
            let e = 20.0 * (a / t).log10();
            e >= lower && e <= upper
        });
        if within || iterations >= spec.max_iterations {
            return Ok(Pulse {
                components: only,
                compensation,
                acceleration: acc,
                velocity: vel,
                displacement: disp,
                check_hz,
                target,
                achieved,
                unheld_hz,
                iterations,
                within_tolerance: within,
            });
        }
        iterations += 1;
        for (i, c) in &mut parts {
            let (a, t) = (achieved[*i], target[*i]);
            if a > 0.0 {
                let by = (aim * t / a).powf(0.8).clamp(0.25, 4.0);
                let most = ceiling / c.amplitude().abs().max(f64::MIN_POSITIVE);
                c.scale(by.min(most));
            }
        }
    }
}
#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn a_wavelet_ends_at_rest_and_integrates_to_its_velocity_and_displacement() {
        let w = Wavelet {
            frequency: 100.0,
            amplitude: 3.0,
            delay: 0.001,
            half_sines: 7,
        };
        let end = w.delay + w.length();
        let [_, v, d] = w.at(end * (1.0 - 1e-12));
        assert!(v.abs() < 1e-9 && d.abs() < 1e-12, "{v} {d}");
        // Trapezoid integration of the acceleration (and of the velocity) at 1 µs.
        let dt = 1e-6;
        let (mut v_num, mut d_num) = (0.0, 0.0);
        let mut t = 0.0;
        while t < end {
            let [a0, v0, _] = w.at(t);
            let [a1, v1, _] = w.at(t + dt);
            v_num += 0.5 * (a0 + a1) * dt;
            d_num += 0.5 * (v0 + v1) * dt;
            t += dt;
            let [_, v, d] = w.at(t);
            assert!((v_num - v).abs() < 1e-6 && (d_num - d).abs() < 1e-8, "{t}");
        }
    }

    /// Trapezoid integration of `at`'s acceleration (and velocity) at 1 µs from 0 to `end`,
    /// held to its own velocity and displacement.
    fn integrates(at: &dyn Fn(f64) -> [f64; 3], end: f64, tolerance: (f64, f64)) {
        let dt = 1e-6;
        let (mut v_num, mut d_num) = (0.0, 0.0);
        let mut t = 0.0;
        while t < end {
            let [a0, v0, _] = at(t);
            let [a1, v1, _] = at(t + dt);
            v_num += 0.5 * (a0 + a1) * dt;
            d_num += 0.5 * (v0 + v1) * dt;
            t += dt;
            let [_, v, d] = at(t);
            assert!(
                (v_num - v).abs() < tolerance.0 && (d_num - d).abs() < tolerance.1,
                "{t}: {v_num} {v}, {d_num} {d}"
            );
        }
    }

    #[test]
    fn a_damped_sine_integrates_to_its_velocity_and_displacement_and_keeps_them_after_its_end() {
        for zeta in [0.0, 1e-9, 0.05, 0.5] {
            let s = DampedSine {
                frequency: 80.0,
                amplitude: 3.0,
                delay: 0.002,
                zeta,
                end: 0.03,
            };
            integrates(&|t| s.at(t), 0.0299, (1e-6, 1e-8));
            let [a, v, d] = s.at(0.04);
            let [_, v_end, d_end] = s.at(0.03);
            assert!(a == 0.0 && v == v_end && (d - (d_end + 0.01 * v_end)).abs() < 1e-15);
        }
    }

    #[test]
    fn the_compensation_integrates_and_cancels_what_it_is_given() {
        let (v, d, l) = (0.37, -0.0021, 0.05);
        let k = Compensation::cancelling(v, d, l);
        integrates(&|t| k.at(t), 0.06, (1e-6, 1e-8));
        let [a, kv, kd] = k.at(l);
        assert!(
            a == 0.0 && (kv + v).abs() < 1e-15 && (kd + d).abs() < 1e-16,
            "{kv} {kd}"
        );
    }

    /// The maximax absolute acceleration of an oscillator (fn, ζ) on the base acceleration
    /// `y` sampled at fs, by RK4 on z'' + 2ζωz' + ω²z = −ÿ.
    fn stepped_maximax(y: &[f64], fs: f64, fn_hz: f64, zeta: f64) -> f64 {
        let w = TAU * fn_hz;
        let base = |t: f64| {
            let x = t * fs;
            let i = x.floor() as usize;
            if i + 1 >= y.len() {
                return 0.0;
            }
            let r = x - i as f64;
            y[i] * (1.0 - r) + y[i + 1] * r
        };
        let f = |t: f64, z: f64, v: f64| (v, -base(t) - 2.0 * zeta * w * v - w * w * z);
        let dt = 0.1 / fs;
        let end = y.len() as f64 / fs + 2.0 / fn_hz;
        let (mut t, mut z, mut v, mut most) = (0.0, 0.0, 0.0, 0.0f64);
        while t < end {
            let (k1z, k1v) = f(t, z, v);
            let (k2z, k2v) = f(t + dt / 2.0, z + dt / 2.0 * k1z, v + dt / 2.0 * k1v);
            let (k3z, k3v) = f(t + dt / 2.0, z + dt / 2.0 * k2z, v + dt / 2.0 * k2v);
            let (k4z, k4v) = f(t + dt, z + dt * k3z, v + dt * k3v);
            z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            t += dt;
            most = most.max((2.0 * zeta * w * v + w * w * z).abs());
        }
        most
    }

    #[test]
    fn a_ramp_plateau_srs_is_met_within_tolerance_by_a_short_pulse_at_rest() {
        // 10 g at 10 Hz rising to 1,000 g at 2 kHz, flat to 10 kHz, Q = 10.
        let g = 9.80665;
        let spec = PulseSpec {
            frequencies: &[10.0, 2000.0, 10_000.0],
            values: &[10.0 * g, 1000.0 * g, 1000.0 * g],
            zeta: 0.05,
            sample_rate: 100_000.0,
            duration: 0.2,
            tolerance_db: (-1.5, 3.0),
            max_iterations: 60,
            method: Method::Wavelets,
            seed: None,
        };
        let p = pulse(&spec).unwrap();
        assert!(
            p.within_tolerance,
            "{:?}",
            p.achieved
                .iter()
                .zip(&p.target)
                .map(|(a, t)| 20.0 * (a / t).log10())
                .collect::<Vec<_>>()
        );
        let length = p.acceleration.len() as f64 / spec.sample_rate;
        assert!(length <= 0.2 + 1e-3, "{length}");
        let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (v, d) = (&p.velocity, &p.displacement);
        assert!(v[v.len() - 1].abs() <= 0.01 * peak(v));
        assert!(d[d.len() - 1].abs() <= 0.01 * peak(d));
        assert!(p.check_hz.len() >= 30);
        // The achieved SRS against an independent one: the oscillator stepped by RK4 at a
        // tenth of the sample interval through the samples (linear between them) and for
        // two periods after, its largest absolute acceleration.
        for (i, &fm) in p.check_hz.iter().enumerate().step_by(10) {
            let want = stepped_maximax(&p.acceleration, spec.sample_rate, fm, spec.zeta);
            assert!(
                (p.achieved[i] / want - 1.0).abs() < 1e-3,
                "{fm} Hz: {} against {want}",
                p.achieved[i]
            );
        }
    }

    /// The ramp-plateau specification of the test above, by `method`, with `seed`.
    fn ramp_plateau(method: Method, seed: Option<u64>, duration: f64) -> PulseSpec<'static> {
        const G: f64 = 9.80665;
        PulseSpec {
            frequencies: &[10.0, 2000.0, 10_000.0],
            values: &[10.0 * G, 1000.0 * G, 1000.0 * G],
            zeta: 0.05,
            sample_rate: 100_000.0,
            duration,
            tolerance_db: (-1.5, 3.0),
            max_iterations: 60,
            method,
            seed,
        }
    }

    fn errors_db(p: &Pulse) -> Vec<f64> {
        p.achieved
            .iter()
            .zip(&p.target)
            .map(|(a, t)| 20.0 * (a / t).log10())
            .collect()
    }

    #[test]
    fn damped_sines_with_their_compensation_meet_the_ramp_plateau_and_end_at_rest() {
        let spec = ramp_plateau(Method::DampedSines, None, 0.2);
        let p = pulse(&spec).unwrap();
        assert!(p.within_tolerance, "{:?}", errors_db(&p));
        assert_eq!(p.components.len(), p.check_hz.len());
        assert!(p.compensation.is_some());
        let n = p.acceleration.len();
        assert!((n - 1) as f64 / spec.sample_rate <= 0.2 + 1e-12, "{n}");
        let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (v, d) = (&p.velocity, &p.displacement);
        assert!(v[n - 1] == 0.0 && d[n - 1] == 0.0);
        // The closed forms themselves at the end: the damped sines' velocity and displacement
        // and the compensation's cancel to rounding.
        let k = p.compensation.unwrap();
        let end = k.length;
        let [mut v_end, mut d_end] = [k.at(end)[1], k.at(end)[2]];
        for c in &p.components {
            let [_, dv, dd] = c.at(end);
            v_end += dv;
            d_end += dd;
        }
        assert!(v_end.abs() <= 1e-12 * peak(v), "{v_end} {}", peak(v));
        assert!(d_end.abs() <= 1e-12 * peak(d), "{d_end} {}", peak(d));
        for (i, &fm) in p.check_hz.iter().enumerate().step_by(15) {
            let want = stepped_maximax(&p.acceleration, spec.sample_rate, fm, spec.zeta);
            assert!((p.achieved[i] / want - 1.0).abs() < 1e-3, "{fm} Hz");
        }
    }

    #[test]
    fn a_seed_draws_delays_inside_the_duration_the_same_every_time() {
        let spec = ramp_plateau(Method::Wavelets, Some(7), 0.25);
        let p = pulse(&spec).unwrap();
        assert!(p.within_tolerance, "{:?}", errors_db(&p));
        for c in &p.components {
            assert!(c.delay() >= 0.0 && c.end() <= 0.25 + 1e-12, "{c:?}");
        }
        let again = pulse(&spec).unwrap();
        let bits = |p: &Pulse| {
            p.acceleration
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&p), bits(&again));
        let other = pulse(&ramp_plateau(Method::Wavelets, Some(8), 0.25)).unwrap();
        assert_ne!(bits(&p), bits(&other));
        let centred = pulse(&ramp_plateau(Method::Wavelets, None, 0.25)).unwrap();
        let delays = |p: &Pulse| p.components.iter().map(|c| c.delay()).collect::<Vec<_>>();
        assert_ne!(delays(&p), delays(&centred));
    }

    #[test]
    fn a_duration_too_short_for_the_lowest_frequencies_says_which_it_leaves_out() {
        // 20 ms holds three half-sines (1.5/f) from 75 Hz up: the bands from 10 to 63 Hz
        // have no wavelet, and a pulse at rest at both ends cannot reach 10 g there.
        let spec = ramp_plateau(Method::Wavelets, None, 0.02);
        let p = pulse(&spec).unwrap();
        assert!(!p.within_tolerance);
        assert_eq!(p.unheld_hz.len(), 9, "{:?}", p.unheld_hz);
        assert!(p.unheld_hz.iter().all(|f| 1.5 / f > 0.02));
        assert!(errors_db(&p)[0] < -1.5);
        let mut nothing = ramp_plateau(Method::Wavelets, None, 1e-4);
        nothing.duration = 1e-4;
        assert_eq!(pulse(&nothing), Err(PulseError::TooShort));
    }

    #[test]
    fn the_check_frequencies_are_the_third_octave_centres_of_the_band() {
        let f = check_frequencies(10.0, 10_000.0).unwrap();
        assert_eq!(f.len(), 31);
        assert!((f[0] - 10.0).abs() < 1e-12 && (f[30] - 10_000.0).abs() < 1e-9);
        assert_eq!(check_frequencies(105.0, 110.0).unwrap().len(), 1);
        assert_eq!(check_frequencies(1e-3, 1e7).unwrap().len(), 101);
        assert_eq!(check_frequencies(1e-3, 1.3e7), None);
    }
}
