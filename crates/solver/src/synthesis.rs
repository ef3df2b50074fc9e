//! Drive signals: a stationary random time history whose spectrum is a given base-acceleration
//! PSD (a shaker's drive), Gaussian or of a given kurtosis, with sines on it.
//!
//! ```text
//! lines   f_k = k/T, k = 1 … ⌈N/2⌉ − 1     (T = N/fs; no DC, no Nyquist line)
//! x(t_n)  = Σ_k A_k·cos(2π·k·n/N + φ_k),   A_k = √(2·G(f_k)·Δf),  Δf = 1/T
//! ```
//!
//! Random phases φ_k on the exact line amplitudes (Shinozuka & Jan, 1972; the "random phase
//! multisine" of Pintelon & Schoukens, *System Identification*, §2.2): each line of the
//! record's own spectrum carries the target's power G(f_k)·Δf exactly, so the drive's
//! periodogram is the target at every line, not only on average; its values are Gaussian by
//! the central limit theorem over the lines.
//!
//! **Kurtosis above 3** by Winterstein's Hermite transform (Winterstein, "Nonlinear vibration
//! models for extremes and fatigue", J. Eng. Mech. 114(10), 1988): u = x/σ, y = u + c·(u³ − 3u),
//! with c ≥ 0 solved (by bisection on the sample's own moments, exactly) so that the series'
//! kurtosis is the one asked for; then the line amplitudes are put back to the target's with
//! the transformed series' phases and the transform solved again, a few times (Schreiber and
//! Schmitz's iterated amplitude adjustment, Phys. Rev. Lett. 77, 1996), ending on the
//! transform: the kurtosis is met exactly and the PSD within what the iterations leave. The
//! cubic term spreads power up to three times the band's top, which a sample rate below
//! 6·f_max folds back into the band (a warning says so). Limits: symmetric (no skewness);
//! kurtosis up to [`MAX_KURTOSIS`].
//!
//! **Reproducible**: the phases come from ChaCha20 (`rand_chacha`) seeded with the request's
//! seed, drawn as 64-bit integers and mapped to [0, 2π) here; the transforms use rustfft's
//! scalar planner, the sines, powers and logarithms `libm`'s: the same request gives the same
//! bits on every machine.
//!
//! Velocity and displacement are the acceleration's integrals in the frequency domain
//! (V_k = A_k/(iω_k), D_k = −A_k/ω_k², no mean): periodic in the record, so they do not
//! drift. A sine is put on its nearest line (k/T) for the same reason.

use crate::cancel::{self, Stopped};
use crate::random::Psd;
use rand_chacha::ChaCha20Rng;
use rand_core::{Rng, SeedableRng};
use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex64;
use std::f64::consts::TAU;

/// The largest kurtosis a drive may be asked for: the Hermite transform reaches about 93 (its
/// cubic alone), but far above 3 its PSD is mostly the cubic's, not the target's.
pub const MAX_KURTOSIS: f64 = 20.0;

/// Rounds of amplitude adjustment after the first transform of a non-Gaussian drive.
const ADJUSTMENTS: usize = 4;

/// A sine on the random drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tone {
    /// Its frequency, Hz.
    pub frequency: f64,
    /// Its peak acceleration, m/s².
    pub amplitude: f64,
}

/// What a drive is made from.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveSpec<'a> {
    /// The target base-acceleration PSD, (m/s²)²/Hz.
    pub psd: &'a Psd,
    /// Points N (the record is N/fs long).
    pub points: usize,
    /// fs, Hz.
    pub sample_rate: f64,
    /// The stream's seed.
    pub seed: u64,
    /// The kurtosis asked for: 3 (Gaussian) up to [`MAX_KURTOSIS`].
    pub kurtosis: f64,
    /// Sines added to the random part.
    pub tones: &'a [Tone],
}

/// A drive: the series and what was done to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// Acceleration at t_n = n/fs, m/s².
    pub acceleration: Vec<f64>,
    /// Velocity, m/s (no mean).
    pub velocity: Vec<f64>,
    /// Displacement, m (no mean).
    pub displacement: Vec<f64>,
    /// The frequency each tone was put at (its nearest line), Hz.
    pub tone_frequencies: Vec<f64>,
    /// The Hermite coefficient c of a non-Gaussian drive (0 for a Gaussian one).
    pub hermite_c: f64,
    /// The one-sided PSD of the random part at each line k = 0 … N/2 as the drive carries it,
    /// (m/s²)²/Hz: 2·|X_k|²/(N·fs).
    pub line_density: Vec<f64>,
    /// Δf = fs/N, Hz.
    pub resolution_hz: f64,
}

/// Why a drive cannot be made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveError {
    /// Fewer than 4 points, or no line inside the PSD's band.
    NoLines,
    /// The kurtosis asked for cannot be reached by the transform of this record.
    Kurtosis,
    /// Stopped before its end.
    Stopped,
}

impl From<Stopped> for DriveError {
    fn from(_: Stopped) -> Self {
        DriveError::Stopped
    }
}

/// G(f) of `psd` by `libm` (the same bits everywhere); 0 outside its band.
fn density(psd: &Psd, f: f64) -> f64 {
    let (fs, gs) = psd.breakpoints();
    let (lo, hi) = (fs[0], fs[fs.len() - 1]);
    if !(f >= lo && f <= hi) {
        return 0.0;
    }
    let i = fs
        .partition_point(|x| *x <= f)
        .saturating_sub(1)
        .min(fs.len() - 2);
    let slope = libm::log(gs[i + 1] / gs[i]) / libm::log(fs[i + 1] / fs[i]);
    gs[i] * libm::pow(f / fs[i], slope)
}

/// The uniform phase of a 64-bit draw: its top 53 bits times 2π/2⁵³.
fn phase(draw: u64) -> f64 {
    (draw >> 11) as f64 * (TAU / 9_007_199_254_740_992.0)
}

/// The highest line of N points below the Nyquist frequency: ⌈N/2⌉ − 1.
fn top_line(n: usize) -> usize {
    n.div_ceil(2) - 1
}

/// The inverse transform of a Hermitian spectrum given on lines 0 … top (the rest mirrored):
/// x_n = Σ_k X_k·e^{2πikn/N} over all N lines, real.
fn real_series(spectrum: &[Complex64], n: usize, planner: &mut FftPlannerScalar<f64>) -> Vec<f64> {
    let mut full = vec![Complex64::new(0.0, 0.0); n];
    for (k, x) in spectrum.iter().enumerate().skip(1) {
        full[k] = *x;
        full[n - k] = x.conj();
    }
    planner.plan_fft_inverse(n).process(&mut full);
    full.into_iter().map(|c| c.re).collect()
}

/// The forward transform's lines 0 … top of a real series.
fn lines_of(x: &[f64], top: usize, planner: &mut FftPlannerScalar<f64>) -> Vec<Complex64> {
    let mut full: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    planner.plan_fft_forward(x.len()).process(&mut full);
    full.truncate(top + 1);
    full
}

/// The kurtosis E[(y − μ)⁴]/E[(y − μ)²]² of y = u + c·(u³ − 3u) from the power sums
/// s[j] = Σu^j / N (j = 0 … 12) of u, exactly (no pass over the series).
fn hermite_kurtosis(s: &[f64; 13], c: f64) -> f64 {
    let (a, b) = (1.0 - 3.0 * c, c);
    let e1 = a * s[1] + b * s[3];
    let e2 = a * a * s[2] + 2.0 * a * b * s[4] + b * b * s[6];
    let e3 = a * a * a * s[3] + 3.0 * a * a * b * s[5] + 3.0 * a * b * b * s[7] + b * b * b * s[9];
    let e4 = a.powi(4) * s[4]
        + 4.0 * a.powi(3) * b * s[6]
        + 6.0 * a * a * b * b * s[8]
        + 4.0 * a * b.powi(3) * s[10]
        + b.powi(4) * s[12];
    let m2 = e2 - e1 * e1;
    let m4 = e4 - 4.0 * e1 * e3 + 6.0 * e1 * e1 * e2 - 3.0 * e1.powi(4);
    m4 / (m2 * m2)
}

/// y = u + c·(u³ − 3u) of x normalized to unit rms, with c such that its kurtosis is
/// `target` (bisection on the exact moments: 200 halvings at most, each of a closed form).
fn hermite(x: &[f64], target: f64) -> Result<(Vec<f64>, f64), DriveError> {
    let n = x.len() as f64;
    let sigma = (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    if sigma.is_nan() || sigma <= 0.0 {
        return Err(DriveError::NoLines);
    }
    let mut s = [0.0; 13];
    for (i, &v) in x.iter().enumerate() {
        cancel::check(i)?;
        let u = v / sigma;
        let mut p = 1.0;
        for sj in s.iter_mut() {
            *sj += p;
            p *= u;
        }
    }
    for sj in s.iter_mut() {
        *sj /= n;
    }
    // The kurtosis rises with c from the sample's own (about 3) while 1 − 3c > 0; the
    // cubic's 93 is its limit beyond.
    let (mut lo, mut hi) = (0.0, 1.0 / 3.0);
    if hermite_kurtosis(&s, lo) >= target {
        return Ok((x.iter().map(|v| v / sigma).collect(), 0.0));
    }
    let highest = hermite_kurtosis(&s, hi);
    if highest.is_nan() || highest < target {
        return Err(DriveError::Kurtosis);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if hermite_kurtosis(&s, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let c = 0.5 * (lo + hi);
    let y = x
        .iter()
        .map(|v| {
            let u = v / sigma;
            u + c * (u * u * u - 3.0 * u)
        })
        .collect();
    Ok((y, c))
}

/// A drive of `spec.points` samples (see the module's formulas). Cost: about 4 + 2·(rounds)
/// transforms of N points, and a pass per round.
pub fn drive(spec: &DriveSpec) -> Result<Drive, DriveError> {
    let n = spec.points;
    if n < 4 {
        return Err(DriveError::NoLines);
    }
    let fs = spec.sample_rate;
    let df = fs / n as f64;
    let top = top_line(n);
    let mut planner = FftPlannerScalar::new();
    let mut rng = ChaCha20Rng::seed_from_u64(spec.seed);
    // Line amplitudes: X_k = (A_k/2)·e^{iφ_k}, A_k = √(2·G·Δf) (one phase drawn per line,
    // in order, whether or not the line carries power: a longer band keeps the others').
    let mut target = vec![0.0; top + 1];
    let mut spectrum = vec![Complex64::new(0.0, 0.0); top + 1];
    for k in 1..=top {
        cancel::check(k)?;
        let a = (2.0 * density(spec.psd, k as f64 * df) * df).sqrt();
        let p = phase(rng.next_u64());
        target[k] = 0.5 * a;
        spectrum[k] = Complex64::new(0.5 * a * libm::cos(p), 0.5 * a * libm::sin(p));
    }
    if target.iter().all(|a| *a == 0.0) {
        return Err(DriveError::NoLines);
    }
    let mut x = real_series(&spectrum, n, &mut planner);
    let rms_target = (target.iter().map(|a| 2.0 * a * a).sum::<f64>()).sqrt();
    let mut hermite_c = 0.0;
    if spec.kurtosis > 3.0 {
        let mut round = 0;
        loop {
            let (y, c) = hermite(&x, spec.kurtosis)?;
            hermite_c = c;
            x = y;
            if round == ADJUSTMENTS {
                break;
            }
            round += 1;
            // The target's amplitudes with the transformed series' phases.
            let lines = lines_of(&x, top, &mut planner);
            for (k, line) in lines.iter().enumerate() {
                let m = line.norm();
                spectrum[k] = if k == 0 || m == 0.0 {
                    Complex64::new(0.0, 0.0)
                } else {
                    line * (target[k] / m)
                };
            }
            x = real_series(&spectrum, n, &mut planner);
        }
        // Back to the target's rms, the mean taken out (the transform of a zero-mean series
        // keeps a small one).
        let mean = x.iter().sum::<f64>() / n as f64;
        let rms = (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64).sqrt();
        for v in x.iter_mut() {
            *v = (*v - mean) * (rms_target / rms);
        }
    }
    let random_lines = lines_of(&x, top, &mut planner);
    let scale = 2.0 / (n as f64 * fs);
    let mut line_density: Vec<f64> = random_lines.iter().map(|l| l.norm_sqr() * scale).collect();
    line_density[0] = 0.0;
    // The tones on their nearest lines: a·sin(2π·k·n/N), the phase from k·n mod N exactly.
    let mut tone_frequencies = Vec::with_capacity(spec.tones.len());
    for tone in spec.tones {
        let k = ((tone.frequency / df).round() as usize).clamp(1, top);
        tone_frequencies.push(k as f64 * df);
        for (i, v) in x.iter_mut().enumerate() {
            cancel::check(i)?;
            let turn = ((k as u128 * i as u128) % n as u128) as f64 / n as f64;
            *v += tone.amplitude * libm::sin(TAU * turn);
        }
    }
    // The integrals, line by line: ω_k = 2π·k·Δf.
    let lines = lines_of(&x, top, &mut planner);
    let integral = |power: i32| {
        let mut out = vec![Complex64::new(0.0, 0.0); top + 1];
        for k in 1..=top {
            let w = TAU * k as f64 * df;
            // 1/(iω) and −1/ω² = 1/(iω)².
            let factor = Complex64::new(0.0, -1.0 / w).powi(power);
            out[k] = lines[k] * factor / n as f64;
        }
        out
    };
    let velocity = real_series(&integral(1), n, &mut planner);
    let displacement = real_series(&integral(2), n, &mut planner);
    Ok(Drive {
        acceleration: x,
        velocity,
        displacement,
        tone_frequencies,
        hermite_c,
        line_density,
        resolution_hz: df,
    })
}

/// The transforms a drive of `points` samples costs, in units of N·log₂N (for the budget).
pub fn drive_cost(points: usize, kurtosis: f64) -> u64 {
    let rounds = if kurtosis > 3.0 {
        2 * ADJUSTMENTS + 2
    } else {
        0
    };
    let n = points.max(2) as f64;
    ((4 + rounds) as f64 * n * n.log2().max(1.0)) as u64
}

/// One third octave of a drive against its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandCheck {
    /// The base-10 centre, Hz.
    pub center_hz: f64,
    /// The lower edge, Hz.
    pub lower_hz: f64,
    /// The upper edge, Hz.
    pub upper_hz: f64,
    /// √∫G df over the band, exactly ([`band_power`]), m/s².
    pub target_rms: f64,
    /// The same from the drive's random part, line by line ([`crate::spectral::band_levels`]
    /// of [`Drive::line_density`]), m/s².
    pub achieved_rms: f64,
}

/// What a drive is, from its own series.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// rms of the acceleration (tones included), m/s².
    pub rms: f64,
    /// √(∫G df + Σ a²/2), m/s².
    pub rms_target: f64,
    /// E[(x − μ)⁴]/σ⁴.
    pub kurtosis: f64,
    /// max |x| / rms.
    pub crest_factor: f64,
    /// The third octaves (IEC 61260-1, base 10) wholly inside the PSD's band and below the
    /// Nyquist frequency.
    pub bands: Vec<BandCheck>,
}

/// The check of a drive made from `spec`.
pub fn check(spec: &DriveSpec, drive: &Drive) -> Check {
    let x = &drive.acceleration;
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut m2, mut m4, mut peak) = (0.0, 0.0, 0.0f64);
    for v in x {
        let d = v - mean;
        m2 += d * d;
        peak = peak.max(v.abs());
    }
    m2 /= n;
    let sigma = m2.sqrt();
    // The fourth moment of the normalized series: its powers stay within the doubles
    // whatever the acceleration's scale.
    for v in x {
        let u = (v - mean) / sigma;
        m4 += u * u * u * u;
    }
    m4 /= n;
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let tones: f64 = spec
        .tones
        .iter()
        .map(|t| 0.5 * t.amplitude * t.amplitude)
        .sum();
    let (lo, hi) = spec.psd.band();
    let bands = crate::spectral::band_levels(
        &drive.line_density,
        drive.resolution_hz,
        spec.sample_rate,
        crate::spectral::Bands::ThirdOctave,
    )
    .into_iter()
    .filter(|b| b.lower_hz >= lo * (1.0 - 1e-12) && b.upper_hz <= hi * (1.0 + 1e-12))
    .map(|b| BandCheck {
        center_hz: b.center_hz,
        lower_hz: b.lower_hz,
        upper_hz: b.upper_hz,
        target_rms: band_power(spec.psd, b.lower_hz, b.upper_hz).sqrt(),
        achieved_rms: b.rms,
    })
    .collect();
    Check {
        rms,
        rms_target: (spec.psd.moment(0) + tones).sqrt(),
        kurtosis: m4,
        crest_factor: peak / rms,
        bands,
    }
}

/// ∫ G df over [lo, hi] ∩ the PSD's band, exactly (each segment a power law).
pub fn band_power(psd: &Psd, lo: f64, hi: f64) -> f64 {
    let (fs, gs) = psd.breakpoints();
    let mut total = 0.0;
    for i in 0..fs.len() - 1 {
        let (a, b) = (lo.max(fs[i]), hi.min(fs[i + 1]));
        if b <= a {
            continue;
        }
        let slope = (gs[i + 1] / gs[i]).ln() / (fs[i + 1] / fs[i]).ln();
        let e = slope + 1.0;
        // g_i·f_i·((b/f_i)^e − (a/f_i)^e)/e, as (a/f_i)^e·a·… without cancellation near e = 0.
        let (la, lb) = ((a / fs[i]).ln(), (b / fs[i]).ln());
        let d = lb - la;
        let ratio = if (e * d).abs() < 1e-8 {
            d * (1.0 + 0.5 * e * d)
        } else {
            (e * d).exp_m1() / e
        };
        total += gs[i] * fs[i] * (e * la).exp() * ratio;
    }
    total
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::spectral::{Bands, band_levels};

    /// A NAVMAT P-9492-like PSD: +3 dB/oct from 20 to 80 Hz, 0.04 g²/Hz to 350 Hz, −3 dB/oct
    /// to 2 kHz (6.06 g rms), in SI.
    fn navmat() -> Psd {
        let g2 = 9.80665f64 * 9.80665;
        Psd::new(
            &[20.0, 80.0, 350.0, 2000.0],
            &[0.01 * g2, 0.04 * g2, 0.04 * g2, 0.007 * g2],
        )
    }

    fn spec(psd: &Psd, seconds: f64, kurtosis: f64) -> DriveSpec<'_> {
        DriveSpec {
            psd,
            points: (seconds * 5120.0) as usize,
            sample_rate: 5120.0,
            seed: 7,
            kurtosis,
            tones: &[],
        }
    }

    fn kurtosis(x: &[f64]) -> f64 {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let m2 = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n;
        let m4 = x.iter().map(|v| (v - m).powi(4)).sum::<f64>() / n;
        m4 / (m2 * m2)
    }

    /// The worst third-octave error, dB, of the drive's own spectrum against the target's
    /// exact band power, over the bands inside the PSD's band.
    fn worst_band_db(psd: &Psd, d: &Drive, fs: f64) -> f64 {
        let (lo, hi) = psd.band();
        band_levels(&d.line_density, d.resolution_hz, fs, Bands::ThirdOctave)
            .iter()
            .filter(|b| b.lower_hz >= lo && b.upper_hz <= hi)
            .map(|b| {
                let want = band_power(psd, b.lower_hz, b.upper_hz).sqrt();
                (20.0 * (b.rms / want).log10()).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_gaussian_drive_has_the_target_at_every_band_and_its_rms() {
        let psd = navmat();
        let d = drive(&spec(&psd, 20.0, 3.0)).unwrap();
        let rms = (d.acceleration.iter().map(|v| v * v).sum::<f64>() / d.acceleration.len() as f64)
            .sqrt();
        let want = psd.moment(0).sqrt();
        assert!((rms / want - 1.0).abs() < 0.01, "{rms} {want}");
        assert!(worst_band_db(&psd, &d, 5120.0) < 1.0);
        let k = kurtosis(&d.acceleration);
        assert!((k - 3.0).abs() < 0.3, "{k}");
    }

    #[test]
    fn a_kurtosis_is_met_with_the_psd_kept() {
        let psd = navmat();
        let d = drive(&spec(&psd, 20.0, 6.0)).unwrap();
        let k = kurtosis(&d.acceleration);
        assert!((k / 6.0 - 1.0).abs() < 0.1, "{k}");
        let worst = worst_band_db(&psd, &d, 5120.0);
        assert!(worst < 1.5, "{worst} dB");
        assert!(d.hermite_c > 0.0);
    }

    #[test]
    fn the_same_seed_gives_the_same_bits_and_another_seed_another_series() {
        let psd = navmat();
        let a = drive(&spec(&psd, 1.0, 5.0)).unwrap();
        let b = drive(&spec(&psd, 1.0, 5.0)).unwrap();
        assert!(
            a.acceleration
                .iter()
                .zip(&b.acceleration)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
        let other = drive(&DriveSpec {
            seed: 8,
            ..spec(&psd, 1.0, 5.0)
        })
        .unwrap();
        assert_ne!(a.acceleration, other.acceleration);
    }

    #[test]
    fn velocity_and_displacement_are_the_integrals_without_drift() {
        let psd = Psd::new(&[20.0, 200.0], &[1.0, 1.0]);
        let d = drive(&DriveSpec {
            points: 40_000,
            sample_rate: 4000.0,
            ..spec(&psd, 1.0, 3.0)
        })
        .unwrap();
        let dt = 1.0 / 4000.0;
        // The derivative of the velocity by the spectral identity is the acceleration: checked
        // by central differences (band-limited to 200 Hz at 4 kHz: O((ωΔt)²) ≈ 1 %).
        let n = d.velocity.len();
        let peak = d.acceleration.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 1..n - 1 {
            let dv = (d.velocity[i + 1] - d.velocity[i - 1]) / (2.0 * dt);
            assert!((dv - d.acceleration[i]).abs() < 0.03 * peak, "{i}");
            let dx = (d.displacement[i + 1] - d.displacement[i - 1]) / (2.0 * dt);
            let vpeak = d.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((dx - d.velocity[i]).abs() < 0.03 * vpeak, "{i}");
        }
        // No mean, and no walk: the ends meet.
        for s in [&d.velocity, &d.displacement] {
            let peak = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((s.iter().sum::<f64>() / n as f64).abs() < 1e-9 * peak);
            assert!((s[0] - s[n - 1]).abs() < 0.05 * peak);
        }
    }

    #[test]
    fn a_tone_is_on_its_nearest_line_at_its_peak() {
        let psd = Psd::new(&[20.0, 200.0], &[1e-6, 1e-6]);
        let tones = [Tone {
            frequency: 50.03,
            amplitude: 10.0,
        }];
        let d = drive(&DriveSpec {
            tones: &tones,
            ..spec(&psd, 2.0, 3.0)
        })
        .unwrap();
        assert!((d.tone_frequencies[0] - 50.0).abs() < 1e-12);
        let peak = d.acceleration.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak / 10.0 - 1.0).abs() < 0.02, "{peak}");
    }

    #[test]
    fn band_power_is_the_integral_of_each_power_law() {
        let psd = navmat();
        assert!((band_power(&psd, 0.0, 1e9) / psd.moment(0) - 1.0).abs() < 1e-12);
        // A flat segment: G·(b − a); a −3 dB/oct one near slope −1.
        let flat = Psd::new(&[10.0, 100.0], &[2.0, 2.0]);
        assert!((band_power(&flat, 20.0, 30.0) - 20.0).abs() < 1e-12);
        let inverse = Psd::new(&[10.0, 100.0], &[1.0, 0.1]);
        let want = 10.0 * (50.0f64 / 20.0).ln();
        assert!((band_power(&inverse, 20.0, 50.0) / want - 1.0).abs() < 1e-12);
    }

    #[test]
    fn band_power_is_exact_near_a_slope_of_minus_one() {
        // G = (f/10)^b on 10–100 Hz, b = −1 ± 10⁻ᵏ: the closed form against composite
        // Gauss–Legendre in ln f (64 panels of 16 nodes), which has no removable singularity.
        let rule = crate::numeric::gauss_legendre();
        for k in 2..=14 {
            for sign in [-1.0, 1.0] {
                let b = -1.0 + sign * 10f64.powi(-k);
                let psd = Psd::new(&[10.0, 100.0], &[1.0, 10f64.powf(b)]);
                let (lo, hi) = (12.0f64.ln(), 70.0f64.ln());
                let h = (hi - lo) / 64.0;
                let mut want = 0.0;
                for p in 0..64 {
                    for &(x, w) in &rule {
                        let u = lo + h * (p as f64 + 0.5 * (x + 1.0));
                        let f = u.exp();
                        want += 0.5 * h * w * (f / 10.0).powf(b) * f;
                    }
                }
                let got = band_power(&psd, 12.0, 70.0);
                assert!(
                    (got / want - 1.0).abs() < 1e-12,
                    "b = {b}: {got} against {want}"
                );
            }
        }
    }

    #[test]
    fn too_short_or_out_of_band_is_refused() {
        let psd = Psd::new(&[2000.0, 2400.0], &[1.0, 1.0]);
        assert_eq!(
            drive(&DriveSpec {
                points: 3,
                ..spec(&psd, 1.0, 3.0)
            }),
            Err(DriveError::NoLines)
        );
        // fs = 5120 Hz: every line of the band is above... no: 2000–2400 is inside; a band
        // above Nyquist has none.
        let high = Psd::new(&[3000.0, 4000.0], &[1.0, 1.0]);
        assert_eq!(drive(&spec(&high, 1.0, 3.0)), Err(DriveError::NoLines));
        assert!(drive(&spec(&psd, 1.0, 3.0)).is_ok());
    }
}
