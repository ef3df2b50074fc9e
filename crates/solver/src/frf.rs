//! Frequency response functions from a measured input and output: the cross and auto spectra
//! of one Welch pass, the H1 and H2 estimators and the ordinary coherence.
//!
//! ```text
//! cross spectrum  G_xy,k = c_k·(1/S)·Σ_s conj(X_s,k)·Y_s,k / (fs·Σ_j w[j]²)
//!                 (scipy.signal.csd(x, y): the segments, windows, detrend and one-sided
//!                 factor c_k of spectral's `welch`; G_xx, G_yy are welch's densities)
//! H1_k = G_xy,k / G_xx,k          (noise on the output: unbiased by it)
//! H2_k = G_yy,k / G_yx,k,  G_yx = conj(G_xy)   (noise on the input)
//! γ²_k = |G_xy,k|² / (G_xx,k·G_yy,k) = H1_k/H2_k ∈ [0, 1]
//! ```
//!
//! A bin whose power is below [`FLOOR`] of the record's largest (240 dB: below any
//! instrument's range, above double precision's roundoff — the DC bin of a detrended
//! rectangular segment is such roundoff) has no power: H1, H2 or γ² there is `None`, not the
//! ratio of two roundoffs.
//!
//! With conj(X)·Y, H has the output's phase minus the input's: a receptance lags (its phase is
//! negative below resonance, −90° at it). Bendat & Piersol, *Random Data*, 4th ed., §9.1
//! (H1, H2 and the coherence) and §11.6 (their estimates from segment averages). One segment
//! makes γ² = 1 at every bin whatever the data: the average over segments is what lets noise
//! show.

use crate::cancel;
use crate::spectral::{Options, RecordError, Transformer, one_sided, plan};

/// A bin's power below this share of its spectrum's largest is no power.
pub const FLOOR: f64 = 1e-24;

/// Which estimator the FRF is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimator {
    /// G_xy/G_xx.
    H1,
    /// G_yy/G_yx.
    H2,
}

impl Estimator {
    /// Both, in the order of their names.
    pub const ALL: [Estimator; 2] = [Estimator::H1, Estimator::H2];

    /// Its name.
    pub fn as_str(self) -> &'static str {
        match self {
            Estimator::H1 => "h1",
            Estimator::H2 => "h2",
        }
    }
}

/// The spectra of an input x and an output y, one-sided, in their units squared (or their
/// product) per Hz.
#[derive(Debug, Clone, PartialEq)]
pub struct Cross {
    /// f_k = k·fs/N, Hz.
    pub frequency_hz: Vec<f64>,
    /// G_xx.
    pub gxx: Vec<f64>,
    /// G_yy.
    pub gyy: Vec<f64>,
    /// Re G_xy.
    pub gxy_re: Vec<f64>,
    /// Im G_xy.
    pub gxy_im: Vec<f64>,
    /// S, the segments averaged.
    pub segments: usize,
    /// The powers of G_xx and G_yy at or below which a bin has none: [`FLOOR`] of each's
    /// largest.
    pub floors: (f64, f64),
}

/// [`FLOOR`] of the largest of `v`.
pub fn floor_of(v: &[f64]) -> f64 {
    FLOOR * v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The spectra of x and y (as many samples, sampled at `fs` Hz), cut as `options` says.
pub fn cross(x: &[f64], y: &[f64], fs: f64, options: &Options) -> Result<Cross, RecordError> {
    let n = x.len().min(y.len());
    let segments = plan(n, options)?;
    let n_seg = options.segment;
    let step = n_seg - options.overlap;
    let (mut tx, mut ty) = (Transformer::new(options), Transformer::new(options));
    let power = tx.power();
    let bins = n_seg / 2 + 1;
    let mut sums = [
        vec![0.0; bins],
        vec![0.0; bins],
        vec![0.0; bins],
        vec![0.0; bins],
    ];
    for s in 0..segments {
        if cancel::charge(2 * n_seg as u64) {
            return Err(RecordError::Stopped);
        }
        let start = s * step;
        let xs = tx.transform(&x[start..start + n_seg])?;
        let ys = ty.transform(&y[start..start + n_seg])?;
        let [gxx, gyy, re, im] = &mut sums;
        for k in 0..bins {
            let (a, b) = (xs[k], ys[k]);
            gxx[k] += a.norm_sqr();
            gyy[k] += b.norm_sqr();
            // conj(a)·b
            re[k] += a.re * b.re + a.im * b.im;
            im[k] += a.re * b.im - a.im * b.re;
        }
    }
    let scale = 1.0 / (fs * power * segments as f64);
    let [gxx, gyy, gxy_re, gxy_im] = sums.map(|v| {
        v.iter()
            .enumerate()
            .map(|(k, p)| p * scale * one_sided(k, bins, n_seg))
            .collect::<Vec<f64>>()
    });
    Ok(Cross {
        frequency_hz: (0..bins).map(|k| k as f64 * fs / n_seg as f64).collect(),
        floors: (floor_of(&gxx), floor_of(&gyy)),
        gxx,
        gyy,
        gxy_re,
        gxy_im,
        segments,
    })
}

/// A complex value of an FRF where it is defined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Value {
    /// |H|.
    pub fn magnitude(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// arg H, degrees in (−180, 180].
    pub fn phase_deg(self) -> f64 {
        self.im.atan2(self.re).to_degrees()
    }
}

impl Cross {
    /// Whether the input has power at bin k (above [`FLOOR`] of its largest).
    fn input_at(&self, k: usize) -> bool {
        self.gxx[k] > self.floors.0
    }

    /// Whether the output has power at bin k.
    fn output_at(&self, k: usize) -> bool {
        self.gyy[k] > self.floors.1
    }

    /// H1 at bin k: `None` where the input has no power.
    pub fn h1(&self, k: usize) -> Option<Value> {
        let gxx = self.gxx[k];
        self.input_at(k).then(|| Value {
            re: self.gxy_re[k] / gxx,
            im: self.gxy_im[k] / gxx,
        })
    }

    /// H2 at bin k = G_yy·G_xy/|G_xy|²: `None` where either record has no power or G_xy is
    /// 0.
    pub fn h2(&self, k: usize) -> Option<Value> {
        let (re, im) = (self.gxy_re[k], self.gxy_im[k]);
        let m = re.hypot(im);
        // G_yy/m · (G_xy/m): no square to overflow or underflow.
        (m > 0.0 && self.input_at(k) && self.output_at(k)).then(|| {
            let g = self.gyy[k] / m;
            Value {
                re: g * (re / m),
                im: g * (im / m),
            }
        })
    }

    /// The estimator's value at bin k.
    pub fn h(&self, estimator: Estimator, k: usize) -> Option<Value> {
        match estimator {
            Estimator::H1 => self.h1(k),
            Estimator::H2 => self.h2(k),
        }
    }

    /// γ² at bin k = (|G_xy|/G_xx)·(|G_xy|/G_yy), at most 1: `None` where either record has
    /// no power.
    pub fn coherence(&self, k: usize) -> Option<f64> {
        let (gxx, gyy) = (self.gxx[k], self.gyy[k]);
        let m = self.gxy_re[k].hypot(self.gxy_im[k]);
        (self.input_at(k) && self.output_at(k)).then(|| ((m / gxx) * (m / gyy)).min(1.0))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::spectral::{Detrend, Window, welch};

    fn options(segment: usize) -> Options {
        Options {
            segment,
            overlap: segment / 2,
            window: Window::Hann,
            detrend: Detrend::Constant,
        }
    }

    /// A reproducible white noise in [−1, 1) (xorshift64*); `fs` unused but for symmetry.
    fn signal(n: usize, _fs: f64) -> Vec<f64> {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        (0..n)
            .map(|_| {
                state ^= state >> 12;
                state ^= state << 25;
                state ^= state >> 27;
                let r = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
                (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    #[test]
    fn the_auto_spectra_are_welchs_and_the_cross_spectrum_of_x_with_itself_is_real() {
        let fs = 500.0;
        let x = signal(4096, fs);
        let c = cross(&x, &x, fs, &options(512)).unwrap();
        let w = welch(&x, fs, &options(512)).unwrap();
        assert_eq!(c.segments, w.segments);
        for k in 0..c.gxx.len() {
            assert_eq!(c.gxx[k], w.density[k]);
            assert!((c.gxy_re[k] - w.density[k]).abs() <= 1e-12 * w.density[k]);
            assert!(c.gxy_im[k].abs() <= 1e-12 * w.density[k].max(1e-300));
        }
    }

    #[test]
    fn a_delayed_and_scaled_output_gives_its_gain_and_phase_and_coherence_one() {
        // y[n] = 2.5·x[n − 3]: H = 2.5·e^(−iω·3/fs) exactly but for the segments' edges.
        let fs = 1000.0;
        let x = signal(20_000, fs);
        let y: Vec<f64> = (0..x.len())
            .map(|i| if i >= 3 { 2.5 * x[i - 3] } else { 0.0 })
            .collect();
        let c = cross(&x, &y, fs, &options(1024)).unwrap();
        for k in (20..400).step_by(37) {
            let h = c.h1(k).unwrap();
            let f = c.frequency_hz[k];
            assert!(
                (h.magnitude() / 2.5 - 1.0).abs() < 0.02,
                "{f} Hz: {}",
                h.magnitude()
            );
            let want = -(360.0 * f * 3.0 / fs) % 360.0;
            let mut d = h.phase_deg() - want;
            d -= 360.0 * (d / 360.0).round();
            assert!(d.abs() < 1.0, "{f} Hz: {} against {want}", h.phase_deg());
            assert!(c.coherence(k).unwrap() > 0.99);
            let h2 = c.h2(k).unwrap();
            assert!((h2.magnitude() / h.magnitude() - 1.0).abs() < 0.02);
        }
    }

    #[test]
    fn one_segment_has_coherence_one_everywhere_even_for_unrelated_records() {
        let fs = 100.0;
        let x = signal(256, fs);
        let y: Vec<f64> = (0..256).map(|i| ((i * 7919) % 101) as f64 - 50.0).collect();
        let one = Options {
            segment: 256,
            overlap: 0,
            window: Window::Hann,
            detrend: Detrend::Constant,
        };
        let c = cross(&x, &y, fs, &one).unwrap();
        assert_eq!(c.segments, 1);
        for k in 1..128 {
            if let Some(g) = c.coherence(k) {
                assert!((g - 1.0).abs() < 1e-9, "{k}: {g}");
            }
        }
        // Many segments of the same unrelated pair: far below 1.
        let x = signal(8192, fs);
        let y: Vec<f64> = (0..8192)
            .map(|i| ((i * 7919) % 101) as f64 - 50.0)
            .collect();
        let c = cross(&x, &y, fs, &options(256)).unwrap();
        let mean = (1..128).filter_map(|k| c.coherence(k)).sum::<f64>() / 127.0;
        assert!(mean < 0.3, "{mean}");
    }

    #[test]
    fn h1_over_h2_is_the_coherence_and_neither_divides_by_zero() {
        let c = Cross {
            frequency_hz: vec![0.0, 1.0],
            gxx: vec![0.0, 4.0],
            gyy: vec![0.0, 9.0],
            gxy_re: vec![0.0, 3.0],
            gxy_im: vec![0.0, -4.0],
            segments: 2,
            floors: (0.0, 0.0),
        };
        assert_eq!((c.h1(0), c.h2(0), c.coherence(0)), (None, None, None));
        let (h1, h2) = (c.h1(1).unwrap(), c.h2(1).unwrap());
        assert!((h1.magnitude() / h2.magnitude() - c.coherence(1).unwrap()).abs() < 1e-15);
        assert!((h1.phase_deg() - h2.phase_deg()).abs() < 1e-12);
        // A bin at roundoff, 1e-30 of the largest, has no power: no ratio of two roundoffs.
        let roundoff = Cross {
            gxx: vec![4e-30, 4.0],
            gyy: vec![9e-30, 9.0],
            gxy_re: vec![3e-30, 3.0],
            gxy_im: vec![0.0, -4.0],
            floors: (floor_of(&[4e-30, 4.0]), floor_of(&[9e-30, 9.0])),
            ..c.clone()
        };
        assert_eq!(
            (roundoff.h1(0), roundoff.h2(0), roundoff.coherence(0)),
            (None, None, None)
        );
        assert!(roundoff.h1(1).is_some() && roundoff.coherence(1).is_some());
        // Values far beyond a square's range stay finite.
        let big = Cross {
            gxx: vec![1e300, 1e300],
            gyy: vec![1e300, 1e300],
            gxy_re: vec![1e300, 1e300],
            gxy_im: vec![0.0, 0.0],
            floors: (1e276, 1e276),
            ..c
        };
        assert_eq!(big.coherence(1), Some(1.0));
        assert_eq!(big.h2(1).unwrap().magnitude(), 1.0);
    }
}
