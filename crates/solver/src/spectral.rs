//! The power spectral density of an evenly sampled record: Welch's method, as
//! `scipy.signal.welch` computes it.
//!
//! ```text
//! segments    x_s[j] = x[s·step + j],  j = 0 … N − 1,  step = N − overlap,
//!             s = 0 … S − 1,  S = ⌊(n − overlap)/step⌋   (the samples past the last whole
//!             segment are not used)
//! each        d = detrend(x_s) · w                        (constant: minus the mean; linear:
//!             minus the least-squares line; none)
//!             X_k = Σ_j d[j]·e^(−2πi·jk/N),  k = 0 … ⌊N/2⌋
//! density     G_k = c_k · (1/S)·Σ_s |X_k|² / (fs·Σ_j w[j]²)
//!             c_k = 2 but at k = 0 and, for even N, at k = N/2 (one-sided)
//! frequencies f_k = k·fs/N
//! ```
//!
//! The windows are scipy's periodic ("DFT-even") windows of length N, `get_window(name, N)`:
//! Hann and Hamming (generalised Hamming, α = 0.5 and 0.54), Blackman (0.42, 0.5, 0.08), the
//! flat top of D'Antona & Ferrero (scipy's five coefficients), rectangular (boxcar). Sources:
//! P. D. Welch, "The use of fast Fourier transform for the estimation of power spectra",
//! IEEE Trans. Audio Electroacoust. 15 (1967) 70–73; J. S. Bendat & A. G. Piersol, *Random
//! Data*, 4th ed., §11.5 (the confidence interval of a PSD estimate, ν = 2S degrees of
//! freedom); IEC 61260-1:2014 (base-10 octave bands). The FFT is `realfft`'s (rustfft).

use crate::cancel;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
use std::f64::consts::TAU;

/// A data window, scipy's periodic form of length N (x = 2πj/N).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// 0.5 − 0.5·cos x.
    Hann,
    /// 0.54 − 0.46·cos x.
    Hamming,
    /// 0.42 − 0.5·cos x + 0.08·cos 2x.
    Blackman,
    /// 1.
    Rectangular,
    /// a₀ − a₁·cos x + a₂·cos 2x − a₃·cos 3x + a₄·cos 4x, scipy's `flattop` coefficients.
    Flattop,
}

impl Window {
    /// Every window, in the order of their names.
    pub const ALL: [Window; 5] = [
        Window::Hann,
        Window::Hamming,
        Window::Blackman,
        Window::Rectangular,
        Window::Flattop,
    ];

    /// Its name, as scipy's `get_window` takes it (`boxcar` is `rectangular` here).
    pub fn as_str(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Hamming => "hamming",
            Window::Blackman => "blackman",
            Window::Rectangular => "rectangular",
            Window::Flattop => "flattop",
        }
    }

    /// The cosine-sum coefficients a₀, a₁, … (w = Σ (−1)^m·a_m·cos(m·x)).
    fn coefficients(self) -> &'static [f64] {
        match self {
            Window::Hann => &[0.5, 0.5],
            Window::Hamming => &[0.54, 0.46],
            Window::Blackman => &[0.42, 0.50, 0.08],
            Window::Rectangular => &[1.0],
            Window::Flattop => &[
                0.215_578_95,
                0.416_631_58,
                0.277_263_158,
                0.083_578_947,
                0.006_947_368,
            ],
        }
    }

    /// Its N values, w\[j\] for j = 0 … N − 1.
    pub fn values(self, n: usize) -> Vec<f64> {
        let a = self.coefficients();
        (0..n)
            .map(|j| {
                let x = TAU * j as f64 / n as f64;
                a.iter()
                    .enumerate()
                    .map(|(m, am)| {
                        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
                        sign * am * (m as f64 * x).cos()
                    })
                    .sum()
            })
            .collect()
    }
}

/// What is taken out of each segment before its window (scipy's `detrend`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detrend {
    /// The segment's mean.
    Constant,
    /// The segment's least-squares straight line.
    Linear,
    /// Nothing.
    None,
}

impl Detrend {
    /// Every detrend, in the order of their names.
    pub const ALL: [Detrend; 3] = [Detrend::Constant, Detrend::Linear, Detrend::None];

    /// Its name.
    pub fn as_str(self) -> &'static str {
        match self {
            Detrend::Constant => "constant",
            Detrend::Linear => "linear",
            Detrend::None => "none",
        }
    }

    /// Takes the trend out of `x` in place.
    pub fn apply(self, x: &mut [f64]) {
        let n = x.len();
        if n == 0 || self == Detrend::None {
            return;
        }
        let mean = x.iter().sum::<f64>() / n as f64;
        if self == Detrend::Constant || n < 2 {
            x.iter_mut().for_each(|v| *v -= mean);
            return;
        }
        // The line through the centred abscissa t = j − (n − 1)/2: slope Σt·x / Σt², and
        // Σt² = n(n² − 1)/12 exactly.
        let mid = (n as f64 - 1.0) / 2.0;
        let tt = n as f64 * (n as f64 * n as f64 - 1.0) / 12.0;
        let tx: f64 = x
            .iter()
            .enumerate()
            .map(|(j, v)| (j as f64 - mid) * (v - mean))
            .sum();
        let slope = tx / tt;
        x.iter_mut()
            .enumerate()
            .for_each(|(j, v)| *v -= mean + slope * (j as f64 - mid));
    }
}

/// How a record is cut and weighted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// N, the samples of a segment (2 ≤ N ≤ n).
    pub segment: usize,
    /// The samples two neighbouring segments share (< N).
    pub overlap: usize,
    /// The window.
    pub window: Window,
    /// The detrend of each segment.
    pub detrend: Detrend,
}

/// S, the segments of `segment` samples, `overlap` shared, in a record of `n` samples.
pub fn segment_count(n: usize, segment: usize, overlap: usize) -> usize {
    let step = segment.saturating_sub(overlap).max(1);
    if n < segment {
        return 0;
    }
    (n - overlap) / step
}

/// The default segment: the power of two nearest n/8 (the larger on a tie), at least 16 and
/// at most n.
pub fn default_segment(n: usize) -> usize {
    let x = n as f64 / 8.0;
    let below = if x >= 1.0 {
        1usize << (x.log2().floor() as u32).min(62)
    } else {
        1
    };
    let above = below.saturating_mul(2);
    let nearest = if x - (below as f64) < above as f64 - x {
        below
    } else {
        above
    };
    nearest.max(16).min(n)
}

/// A one-sided PSD estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Welch {
    /// f_k = k·fs/N, Hz.
    pub frequency_hz: Vec<f64>,
    /// G_k, the record's unit squared per Hz.
    pub density: Vec<f64>,
    /// S, the segments averaged.
    pub segments: usize,
}

/// Why a record has no estimate ([`welch`], [`upsample`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordError {
    /// The computation was stopped (see [`cancel`]).
    Stopped,
    /// The segment is shorter than 2 samples, its overlap not shorter than it, or the record
    /// shorter than it.
    Segment {
        /// The record's samples.
        samples: usize,
        /// The segment's.
        segment: usize,
        /// The overlap's.
        overlap: usize,
    },
    /// The upsampled record would hold more samples than an index can count.
    TooLong,
    /// The FFT refused its buffers (they are its own, made for its length: a defect, said
    /// rather than hidden).
    Fft(String),
}

impl std::fmt::Display for RecordError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RecordError::Stopped => cancel::Stopped.fmt(f),
            RecordError::Segment {
                samples,
                segment,
                overlap,
            } => write!(
                f,
                "a segment of {segment} samples sharing {overlap} does not fit a record of \
                 {samples} (it needs 2 ≤ overlap + 1 ≤ segment ≤ samples)"
            ),
            RecordError::TooLong => f.write_str("the upsampled record would be too long"),
            RecordError::Fft(e) => write!(f, "the FFT refused its buffers: {e}"),
        }
    }
}

impl From<cancel::Stopped> for RecordError {
    fn from(_: cancel::Stopped) -> RecordError {
        RecordError::Stopped
    }
}

impl From<realfft::FftError> for RecordError {
    fn from(e: realfft::FftError) -> RecordError {
        RecordError::Fft(e.to_string())
    }
}

/// The segments of a record of `n` samples as `options` cut it: S ≥ 1, or why not.
pub(crate) fn plan(n: usize, options: &Options) -> Result<usize, RecordError> {
    let segments = segment_count(n, options.segment, options.overlap);
    if options.segment < 2 || options.overlap >= options.segment || segments == 0 {
        return Err(RecordError::Segment {
            samples: n,
            segment: options.segment,
            overlap: options.overlap,
        });
    }
    Ok(segments)
}

/// Each segment detrended, windowed and transformed, one after another (`realfft`'s plan and
/// buffers made once).
pub(crate) struct Transformer {
    fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    window: Vec<f64>,
    detrend: Detrend,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl Transformer {
    /// For segments of `options.segment` samples.
    pub(crate) fn new(options: &Options) -> Transformer {
        let n = options.segment;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        Transformer {
            window: options.window.values(n),
            detrend: options.detrend,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
        }
    }

    /// Σ w[j]², the window's power.
    pub(crate) fn power(&self) -> f64 {
        self.window.iter().map(|w| w * w).sum()
    }

    /// X_k, k = 0 … ⌊N/2⌋, of one segment (N samples).
    pub(crate) fn transform(&mut self, segment: &[f64]) -> Result<&[Complex<f64>], RecordError> {
        self.input.copy_from_slice(segment);
        self.detrend.apply(&mut self.input);
        self.input
            .iter_mut()
            .zip(&self.window)
            .for_each(|(v, w)| *v *= w);
        self.fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)?;
        Ok(&self.output)
    }
}

/// c_k of the one-sided density: 1 at k = 0 and, for even N, at the last bin (N/2); else 2.
pub(crate) fn one_sided(k: usize, bins: usize, segment: usize) -> f64 {
    if k == 0 || (segment.is_multiple_of(2) && k == bins - 1) {
        1.0
    } else {
        2.0
    }
}

/// Welch's estimate of the PSD of `x` sampled at `fs` Hz (see the module's formula); `Err`
/// when the computation is stopped (see [`cancel`]), or when the segment does not fit `x`.
pub fn welch(x: &[f64], fs: f64, options: &Options) -> Result<Welch, RecordError> {
    let segments = plan(x.len(), options)?;
    let n_seg = options.segment;
    let step = n_seg - options.overlap;
    let mut transformer = Transformer::new(options);
    let power = transformer.power();
    let bins = n_seg / 2 + 1;
    let mut sum = vec![0.0; bins];
    for s in 0..segments {
        if cancel::charge(n_seg as u64) {
            return Err(RecordError::Stopped);
        }
        // Segment s starts at s·step and ends within x: S = (n − overlap)/step.
        let start = s * step;
        let output = transformer.transform(&x[start..start + n_seg])?;
        sum.iter_mut()
            .zip(output)
            .for_each(|(acc, c): (&mut f64, &Complex<f64>)| *acc += c.norm_sqr());
    }
    let scale = 1.0 / (fs * power * segments as f64);
    let density = sum
        .iter()
        .enumerate()
        .map(|(k, p)| p * scale * one_sided(k, bins, n_seg))
        .collect();
    let frequency_hz = (0..bins).map(|k| k as f64 * fs / n_seg as f64).collect();
    Ok(Welch {
        frequency_hz,
        density,
        segments,
    })
}

/// √(∫G df) with each bin a rectangle of width fs/N: √(Σ G_k · Δf).
pub fn rms_from_psd(density: &[f64], resolution_hz: f64) -> f64 {
    (density.iter().sum::<f64>() * resolution_hz).sqrt()
}

/// The rms of `x` with `detrend` applied to the whole record.
pub fn detrended_rms(x: &[f64], detrend: Detrend) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let mut y = x.to_vec();
    detrend.apply(&mut y);
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

/// The 90 % confidence factors of a PSD estimate with ν degrees of freedom: each value G
/// lies within [G·lower, G·upper] with 90 % confidence, lower = ν/χ²₀.₉₅(ν) and
/// upper = ν/χ²₀.₀₅(ν), χ²_p the p-quantile (Bendat & Piersol, eq. 8.159), by `statrs`'
/// inverse χ² distribution function; NaN without degrees of freedom.
pub fn confidence_90(dof: f64) -> (f64, f64) {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    match ChiSquared::new(dof) {
        Ok(chi2) => (dof / chi2.inverse_cdf(0.95), dof / chi2.inverse_cdf(0.05)),
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// Which bands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bands {
    /// Octaves: centres 1000·10^(3k/10) Hz, edges at centre·10^(∓3/20).
    Octave,
    /// Third octaves: centres 1000·10^(k/10) Hz, edges at centre·10^(∓1/20).
    ThirdOctave,
}

impl Bands {
    /// Both kinds, in the order of their names.
    pub const ALL: [Bands; 2] = [Bands::Octave, Bands::ThirdOctave];

    /// Its name.
    pub fn as_str(self) -> &'static str {
        match self {
            Bands::Octave => "octave",
            Bands::ThirdOctave => "third_octave",
        }
    }

    /// Tenths of a decade from one centre to the next.
    fn tenths(self) -> i32 {
        match self {
            Bands::Octave => 3,
            Bands::ThirdOctave => 1,
        }
    }
}

/// One band's level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandLevel {
    /// The exact base-10 centre, Hz.
    pub center_hz: f64,
    /// Its lower edge, Hz.
    pub lower_hz: f64,
    /// Its upper edge, Hz.
    pub upper_hz: f64,
    /// √(Σ G_k · |bin k ∩ band|): each bin a rectangle [f_k − Δf/2, f_k + Δf/2], a bin cut by
    /// an edge counted by the part inside.
    pub rms: f64,
}

/// The band levels of a PSD of resolution Δf from a record sampled at `fs`: every band wholly
/// inside (Δf/2, fs/2] (none in the DC bin, none past the Nyquist frequency), from the
/// lowest up, as IEC 61260-1 numbers them (base 10).
pub fn band_levels(density: &[f64], resolution_hz: f64, fs: f64, kind: Bands) -> Vec<BandLevel> {
    // The edges are compared with a relative tolerance, so that a band ending on fs/2 to the
    // last bit counts as inside.
    const EDGE: f64 = 1e-9;
    let tenths = kind.tenths();
    let half = 10f64.powf(f64::from(tenths) / 20.0);
    let center = |k: i32| 1000.0 * 10f64.powf(f64::from(tenths * k) / 10.0);
    let (lowest, highest) = (resolution_hz / 2.0, fs / 2.0);
    if !(lowest > 0.0 && highest > lowest) {
        return Vec::new();
    }
    // The first k whose lower edge is at or above Δf/2, from the logarithm, then exactly.
    let mut k = ((10.0 * (lowest * half / 1000.0).log10()) / f64::from(tenths)).floor() as i32 - 1;
    while center(k) / half < lowest * (1.0 - EDGE) {
        k += 1;
    }
    let mut out = Vec::new();
    // At most a few hundred bands: fs/Δf is the segment length, and each band spans a tenth
    // of a decade or more.
    while center(k) * half <= highest * (1.0 + EDGE) && out.len() < 1000 {
        let (c, lo, hi) = (center(k), center(k) / half, center(k) * half);
        let first = ((lo / resolution_hz) - 0.5).floor().max(0.0) as usize;
        let last = (((hi / resolution_hz) + 0.5).ceil() as usize).min(density.len());
        let power: f64 = (first..last)
            .map(|i| {
                let f = i as f64 * resolution_hz;
                let (a, b) = (f - resolution_hz / 2.0, f + resolution_hz / 2.0);
                let inside = (b.min(hi) - a.max(lo)).max(0.0);
                density[i] * inside
            })
            .sum();
        out.push(BandLevel {
            center_hz: c,
            lower_hz: lo,
            upper_hz: hi,
            rms: power.sqrt(),
        });
        k += 1;
    }
    out
}

/// `x`, evenly sampled, upsampled `factor` times by its FFT with zero padding: the
/// band-limited signal through the samples (the record taken as one period of it, as an FFT
/// takes it), at the `(n − 1)·factor + 1` instants from the first sample to the last.
///
/// ```text
/// X = rfft(x)  (n bins)      Y_k = X_k for k < n/2, Y_(n/2) = X_(n/2)/2 for even n (the
/// Nyquist bin split between ±fs/2), 0 above     y = irfft_(n·factor)(Y) · factor
/// ```
///
/// scipy's `signal.resample(x, n·factor)` up to the truncation; pyyeti's `srs(...,
/// rolloff="fft")` upsamples alike. `Err` when stopped (see [`cancel`]).
pub fn upsample(x: &[f64], factor: usize) -> Result<Vec<f64>, RecordError> {
    let n = x.len();
    if factor <= 1 || n < 2 {
        return Ok(x.to_vec());
    }
    let m = n.checked_mul(factor).ok_or(RecordError::TooLong)?;
    if cancel::charge(m as u64) {
        return Err(RecordError::Stopped);
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(n);
    let inverse = planner.plan_fft_inverse(m);
    let mut input = x.to_vec();
    let mut spectrum = forward.make_output_vec();
    forward.process(&mut input, &mut spectrum)?;
    let mut padded = inverse.make_input_vec();
    for (k, c) in spectrum.iter().enumerate() {
        padded[k] = *c;
    }
    if n.is_multiple_of(2) {
        padded[n / 2] = spectrum[n / 2] * 0.5;
    }
    let mut y = inverse.make_output_vec();
    inverse.process(&mut padded, &mut y)?;
    // realfft's inverse is unnormalised (a factor m); the samples are x's at every factor-th.
    let scale = 1.0 / n as f64;
    y.truncate((n - 1) * factor + 1);
    y.iter_mut().for_each(|v| *v *= scale);
    Ok(y)
}

/// The sample rate of evenly spaced `times`: (n − 1)/(t_last − t₀), or the first index whose
/// time is off the even grid t₀ + i·Δt by more than `tolerance`·Δt, with its offset in steps.
pub fn sample_rate_of(times: &[f64], tolerance: f64) -> Result<f64, (usize, f64)> {
    let n = times.len();
    if n < 2 {
        return Err((0, 0.0));
    }
    let (t0, span) = (times[0], times[n - 1] - times[0]);
    let step = span / (n - 1) as f64;
    if step.is_nan() || step <= 0.0 {
        return Err((1, 0.0));
    }
    for (i, t) in times.iter().enumerate() {
        let off = (t - (t0 + span * (i as f64 / (n - 1) as f64))) / step;
        if off.abs() > tolerance {
            return Err((i, off));
        }
    }
    Ok((n - 1) as f64 / span)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A discrete Fourier transform by its definition, O(N²): the FFT's independent check.
    fn dft_power(x: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, v) in x.iter().enumerate() {
                    let a = TAU * (j * k % n) as f64 / n as f64;
                    re += v * a.cos();
                    im -= v * a.sin();
                }
                re * re + im * im
            })
            .collect()
    }

    fn record(n: usize) -> Vec<f64> {
        // Deterministic, broadband: a few tones, a trend and a linear congruential noise.
        let mut state = 12345u64;
        (0..n)
            .map(|j| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let t = j as f64 / 1000.0;
                (TAU * 50.0 * t).sin() + 0.3 * (TAU * 133.0 * t).cos() + 0.2 * t + noise
            })
            .collect()
    }

    #[test]
    fn welch_equals_its_definition_with_a_plain_dft() {
        let x = record(1000);
        for window in Window::ALL {
            for detrend in Detrend::ALL {
                for (segment, overlap) in [(128, 64), (101, 0), (64, 48), (1000, 0)] {
                    let o = Options {
                        segment,
                        overlap,
                        window,
                        detrend,
                    };
                    let got = welch(&x, 1000.0, &o).expect("welch");
                    let w = window.values(segment);
                    let power: f64 = w.iter().map(|v| v * v).sum();
                    let step = segment - overlap;
                    let s = segment_count(x.len(), segment, overlap);
                    assert_eq!(got.segments, s);
                    let mut want = vec![0.0; segment / 2 + 1];
                    for i in 0..s {
                        let mut d = x[i * step..i * step + segment].to_vec();
                        detrend.apply(&mut d);
                        d.iter_mut().zip(&w).for_each(|(v, w)| *v *= w);
                        for (acc, p) in want.iter_mut().zip(dft_power(&d)) {
                            *acc += p;
                        }
                    }
                    let top = want.iter().cloned().fold(0.0, f64::max) / (1000.0 * power);
                    for (k, p) in want.iter().enumerate() {
                        let c = if k == 0 || (segment % 2 == 0 && k == segment / 2) {
                            1.0
                        } else {
                            2.0
                        };
                        let want = c * p / (1000.0 * power * s as f64);
                        assert!(
                            (got.density[k] - want).abs() <= 1e-12 * top,
                            "{window:?} {detrend:?} N={segment} k={k}: {} vs {want}",
                            got.density[k]
                        );
                    }
                    assert_eq!(got.frequency_hz[1], 1000.0 / segment as f64);
                }
            }
        }
    }

    #[test]
    fn parseval_holds_for_the_rectangular_window_without_overlap() {
        let x = record(4096);
        for (segment, detrend) in [(4096, Detrend::Constant), (512, Detrend::None)] {
            let o = Options {
                segment,
                overlap: 0,
                window: Window::Rectangular,
                detrend,
            };
            let w = welch(&x, 2000.0, &o).expect("welch");
            let from_psd = rms_from_psd(&w.density, 2000.0 / segment as f64);
            let rms = detrended_rms(&x, detrend);
            assert!((from_psd - rms).abs() <= 1e-12 * rms, "{from_psd} vs {rms}");
        }
    }

    #[test]
    fn a_tone_lands_in_its_bin_with_its_mean_square() {
        // A sine of amplitude A on a bin: its power A²/2 in that bin (rectangular window).
        let (fs, n, f) = (1024.0, 1024, 64.0);
        let x: Vec<f64> = (0..n)
            .map(|j| 3.0 * (TAU * f * j as f64 / fs).sin())
            .collect();
        let o = Options {
            segment: n,
            overlap: 0,
            window: Window::Rectangular,
            detrend: Detrend::Constant,
        };
        let w = welch(&x, fs, &o).expect("welch");
        let df = fs / n as f64;
        assert!((w.density[64] * df - 4.5).abs() < 1e-12);
        assert!(w.density[63] * df < 1e-20);
    }

    #[test]
    fn windows_are_scipys_periodic_ones() {
        // scipy.signal.get_window(name, 8), printed with repr.
        let hann = [0.0, 0.14644660940672624, 0.5, 0.8535533905932737, 1.0];
        let flattop4 = -0.000_421_051;
        for (j, want) in hann.iter().enumerate() {
            assert!((Window::Hann.values(8)[j] - want).abs() < 1e-15);
        }
        assert!((Window::Flattop.values(8)[0] - flattop4).abs() < 1e-9);
        assert_eq!(Window::Rectangular.values(3), [1.0, 1.0, 1.0]);
        assert!((Window::Blackman.values(8)[0]).abs() < 1e-15);
        assert!((Window::Hamming.values(8)[4] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn detrends_take_out_a_mean_and_a_line() {
        let mut x: Vec<f64> = (0..11).map(|j| 3.0 + 0.5 * j as f64).collect();
        Detrend::Linear.apply(&mut x);
        assert!(x.iter().all(|v| v.abs() < 1e-14), "{x:?}");
        let mut y = vec![1.0, 2.0, 3.0];
        Detrend::Constant.apply(&mut y);
        assert_eq!(y, [-1.0, 0.0, 1.0]);
        let mut z = vec![1.0, 2.0];
        Detrend::None.apply(&mut z);
        assert_eq!(z, [1.0, 2.0]);
    }

    #[test]
    fn the_default_segment_is_the_nearest_power_of_two_to_an_eighth() {
        assert_eq!(default_segment(1_000_000), 131_072);
        assert_eq!(default_segment(8192), 1024);
        assert_eq!(default_segment(12 * 1024), 2048); // 1536: a tie, the larger
        assert_eq!(default_segment(100), 16);
        assert_eq!(default_segment(10), 10);
        assert_eq!(segment_count(1000, 128, 64), 14);
        assert_eq!(segment_count(1000, 1000, 0), 1);
        assert_eq!(segment_count(99, 100, 0), 0);
    }

    #[test]
    fn confidence_factors_match_the_chi_square_table() {
        // ν = 10: χ²₀.₉₅ = 18.307038053275146, χ²₀.₀₅ = 3.9402991361190605 (scipy.stats.chi2).
        let (lower, upper) = confidence_90(10.0);
        assert!((lower - 10.0 / 18.307_038_053_275_146).abs() < 1e-14);
        assert!((upper - 10.0 / 3.940_299_136_119_060_5).abs() < 1e-14);
        let (lower, upper) = confidence_90(2000.0);
        assert!(lower < 1.0 && upper > 1.0 && upper - lower < 0.11);
    }

    #[test]
    fn band_levels_add_up_to_the_psd_they_cover() {
        // A flat PSD of 1 unit²/Hz: a band's mean square is its width.
        let (fs, segment) = (8192.0, 8192);
        let df = fs / segment as f64;
        let density = vec![1.0; segment / 2 + 1];
        let bands = band_levels(&density, df, fs, Bands::ThirdOctave);
        for b in &bands {
            let width = b.upper_hz - b.lower_hz;
            assert!((b.rms * b.rms - width).abs() < 1e-9 * width, "{b:?}");
            assert!(b.lower_hz >= df / 2.0 && b.upper_hz <= fs / 2.0);
        }
        assert!((bands[0].center_hz - 10f64.powf(-0.2)).abs() < 1e-12);
        assert!((bands.last().expect("bands").center_hz - 3_162.277_660_168_379_5).abs() < 1e-9);
        let octaves = band_levels(&density, df, fs, Bands::Octave);
        assert!(octaves.iter().any(|b| (b.center_hz - 1000.0).abs() < 1e-9));
    }

    #[test]
    fn upsampling_keeps_the_samples_and_draws_the_band_limited_signal_between() {
        // A sum of tones below fs/2, periodic over the record: exact between the samples.
        for n in [64, 63] {
            let f = |t: f64| (TAU * 3.0 * t).sin() + 0.5 * (TAU * 11.0 * t + 0.3).cos();
            let x: Vec<f64> = (0..n).map(|j| f(j as f64 / n as f64)).collect();
            let y = upsample(&x, 7).expect("upsampled");
            assert_eq!(y.len(), (n - 1) * 7 + 1);
            for (i, v) in y.iter().enumerate() {
                let want = f(i as f64 / (7 * n) as f64);
                assert!((v - want).abs() < 1e-12, "n={n} i={i}: {v} vs {want}");
            }
        }
        // A tone at the Nyquist frequency of an even record: cos(πj) is cos(π·fs·t) between.
        let x: Vec<f64> = (0..8)
            .map(|j| if j % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let y = upsample(&x, 4).expect("upsampled");
        for (i, v) in y.iter().enumerate() {
            let want = (std::f64::consts::PI * i as f64 / 4.0).cos();
            assert!((v - want).abs() < 1e-12, "{i}: {v} vs {want}");
        }
        assert_eq!(upsample(&[1.0, 2.0], 1), Ok(vec![1.0, 2.0]));
    }

    #[test]
    fn uneven_times_are_found_and_even_ones_give_the_rate() {
        let t: Vec<f64> = (0..101).map(|i| i as f64 * 0.001).collect();
        assert!((sample_rate_of(&t, 1e-9).expect("even") - 1000.0).abs() < 1e-9);
        let mut u = t.clone();
        u[40] += 1e-6;
        assert_eq!(sample_rate_of(&u, 1e-9).map_err(|e| e.0), Err(40));
    }
}
