//! A shock pulse whose shock response spectrum meets a specification: a sum of wavelets
//! (Smallwood's and Irvine's synthesis for shakers), iterated on the amplitudes against the
//! exact SRS of the sampled pulse.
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
//! Each wavelet's frequency is a target frequency (one per third octave of the specification's
//! band, IEC 61260-1's base-10 centres), its half-sines the most that fit the duration (odd, 3
//! to [`MAX_HALF_SINES`]), all centred on one instant. The amplitudes start at the target SRS
//! and are multiplied by (target/achieved)^0.8 at their frequencies each iteration, the achieved
//! SRS being the exact maximax of the sampled pulse ([`crate::shock::spectrum`] of the samples
//! as a table, linear between them), until every frequency is within the tolerance.

use crate::cancel::{self, Stopped};
use crate::shock::{Shock, spectrum};
use std::f64::consts::TAU;

/// The most half-sines a wavelet has.
pub const MAX_HALF_SINES: u32 = 51;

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

/// What a pulse is asked to meet (`duration` is stretched to 1.5/f₀, three half-sines at the
/// lowest frequency checked, when shorter).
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
}

/// A pulse and how it meets its specification.
#[derive(Debug, Clone, PartialEq)]
pub struct Pulse {
    /// Its wavelets.
    pub wavelets: Vec<Wavelet>,
    /// Acceleration at t_n = n/fs, m/s².
    pub acceleration: Vec<f64>,
    /// Velocity, m/s (from rest).
    pub velocity: Vec<f64>,
    /// Displacement, m (from rest).
    pub displacement: Vec<f64>,
    /// The frequencies checked (the wavelets'), Hz.
    pub check_hz: Vec<f64>,
    /// The target SRS at each, m/s².
    pub target: Vec<f64>,
    /// The pulse's exact maximax SRS at each, m/s².
    pub achieved: Vec<f64>,
    /// Iterations taken.
    pub iterations: u32,
    /// Whether every frequency is within the tolerance.
    pub within_tolerance: bool,
}

/// The target at f, log-log between breakpoints (the ends held outside).
fn target_at(frequencies: &[f64], values: &[f64], f: f64) -> f64 {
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

/// The base-10 third-octave centres from `lo` to `hi` (those within 1e-9 of the band).
fn centres(lo: f64, hi: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let first = (10.0 * (lo / 1000.0).log10()).floor() as i32 - 1;
    for k in first..first + 400 {
        let c = 1000.0 * 10f64.powf(f64::from(k) / 10.0);
        if c > hi * (1.0 + 1e-9) {
            break;
        }
        if c >= lo * (1.0 - 1e-9) {
            out.push(c);
        }
    }
    out
}

/// The samples of a sum of wavelets over [0, n/fs).
fn sampled(wavelets: &[Wavelet], n: usize, fs: f64) -> Result<[Vec<f64>; 3], Stopped> {
    let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    for w in wavelets {
        let first = (w.delay * fs).floor().max(0.0) as usize;
        let last = (((w.delay + w.length()) * fs).ceil() as usize + 1).min(n);
        let first = first.min(last);
        let [acc, vel, disp] = &mut out;
        let rows = acc[first..last]
            .iter_mut()
            .zip(&mut vel[first..last])
            .zip(&mut disp[first..last]);
        for (i, ((a, v), d)) in (first..).zip(rows) {
            cancel::check(i)?;
            let [da, dv, dd] = w.at(i as f64 / fs);
            *a += da;
            *v += dv;
            *d += dd;
        }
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

/// A pulse for `spec` (see the module): `Err` only when stopped.
pub fn pulse(spec: &PulseSpec) -> Result<Pulse, Stopped> {
    let (f, g) = (spec.frequencies, spec.values);
    let (lo, hi) = (f[0], f[f.len() - 1]);
    let mut check_hz = centres(lo, hi);
    if check_hz.is_empty() {
        check_hz.push((lo * hi).sqrt());
    }
    let target: Vec<f64> = check_hz.iter().map(|&x| target_at(f, g, x)).collect();
    // Every wavelet centred in the duration; the lowest needs 3 half-sines, 1.5/f₀, so a
    // duration shorter than that is stretched to it (the caller says so).
    let centre = 0.5 * spec.duration.max(1.5 / check_hz[0]);
    let mut wavelets: Vec<Wavelet> = check_hz
        .iter()
        .zip(&target)
        .map(|(&fm, &a)| {
            let fit = (2.0 * fm * 2.0 * centre).floor() as u32;
            let odd = if fit.is_multiple_of(2) {
                fit.saturating_sub(1)
            } else {
                fit
            };
            let half_sines = odd.clamp(3, MAX_HALF_SINES);
            let length = f64::from(half_sines) / (2.0 * fm);
            Wavelet {
                frequency: fm,
                amplitude: a,
                delay: (centre - 0.5 * length).max(0.0),
                half_sines,
            }
        })
        .collect();
    let end = wavelets
        .iter()
        .map(|w| w.delay + w.length())
        .fold(0.0, f64::max);
    let n = ((end * spec.sample_rate).ceil() as usize + 2).max(4);
    let (lower, upper) = spec.tolerance_db;
    let mut iterations = 0;
    loop {
        let [acc, ..] = sampled(&wavelets, n, spec.sample_rate)?;
        let achieved = srs(&acc, spec.sample_rate, &check_hz, spec.zeta)?;
        let errors: Vec<f64> = achieved
            .iter()
            .zip(&target)
            .map(|(a, t)| 20.0 * (a / t).log10())
            .collect();
        let within = errors.iter().all(|e| *e >= lower && *e <= upper);
        if within || iterations >= spec.max_iterations {
            let [acceleration, velocity, displacement] = sampled(&wavelets, n, spec.sample_rate)?;
            return Ok(Pulse {
                wavelets,
                acceleration,
                velocity,
                displacement,
                check_hz,
                target,
                achieved,
                iterations,
                within_tolerance: within,
            });
        }
        iterations += 1;
        // Aim half-way from 0 dB to the middle of the tolerance band (for −1.5/+3 dB,
        // +0.375 dB): inside it with room on both sides.
        let aim = 10f64.powf((lower + upper) / 4.0 / 20.0);
        for ((w, a), t) in wavelets.iter_mut().zip(&achieved).zip(&target) {
            if *a > 0.0 {
                w.amplitude *= (aim * t / a).powf(0.8);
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
}
