//! `POST /v1/shock-response-spectrum`: the exact peak responses of a family of oscillators to
//! a base-acceleration shock.

use crate::api::analysis::{self, Analysis};
use crate::api::inputs::frequencies::{Frequencies, SpectrumFrequencies};
use crate::api::inputs::record::EVEN_TIMES;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, Named, Names, check_pairs, path, request, takes_only};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::api::{ctx::Ctx, response::body::json_response_sized};
use crate::solver::cancel::Stopped;
use crate::solver::grid::Spacing;
use crate::solver::shock::{self, Pulse, Shock};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// How a table is read between its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "ReconstructionName",
    description = "`linear`: straight lines between the samples (the table as given); `band_limited`: an evenly sampled table taken as band-limited data, upsampled by FFT, then solved exactly."
)]
pub enum Reconstruction {
    /// Straight lines between the samples.
    Linear,
    /// The band-limited signal through the samples (FFT upsampling).
    BandLimited,
}

/// Below this many samples per cycle of the highest natural frequency, a table read as
/// straight lines is warned about: against the band-limited signal through the same samples,
/// its SRS reads 8–45 % low near the top at 2 samples per cycle (pyyeti's comparison), some
/// 3 % at 10.
pub const WARN_BELOW_POINTS_PER_CYCLE: f64 = 10.0;

/// The points per cycle of the highest natural frequency a band-limited table is upsampled
/// to (at least): straight lines between them then read the band-limited signal's SRS to
/// within about (π/64)²/3 ≈ 8e-4 at the top, less below (the triangle's sinc² at 1/64 of the
/// sample rate).
pub const BAND_LIMITED_POINTS_PER_CYCLE: f64 = 64.0;

/// The most points a band-limited table is upsampled to: the FFT holds three buffers of them
/// (some 200 MB at this size), so the reading is bounded before it is made.
pub const MAX_UPSAMPLED_POINTS: f64 = 4e6;

/// The Q of the spectrum when neither `damping_ratio` nor `q_factor` is given.
pub const DEFAULT_Q: f64 = 10.0;

/// Evaluations of the closed form one spectrum may take: about 5 s of one core (some 50 ns
/// each, measured: 2.2e8 in 11.8 s).
pub const MAX_EVALUATIONS: f64 = 1e8;

/// The lowest natural frequency the closed form answers, as a fraction of 1/duration: below it
/// the shock is an impulse to the oscillator, the closed form would lose digits to
/// cancellation (about 1e-16/(ωn·T)² of the answer), and the impulse expansion answers
/// (`solver::shock::impulse_peaks`; for ζ ≤ 1).
pub const LOWEST_FN_TIMES_DURATION: f64 = 1e-3;

/// The base-acceleration shock.
///
/// | type | fields | base acceleration ÿ(t) |
/// | --- | --- | --- |
/// | `half_sine` | `peak`, `duration` | A·sin(πt/T) on [0, T] |
/// | `haversine` | `peak`, `duration` | A·sin²(πt/T) on [0, T] |
/// | `terminal_peak_sawtooth` | `peak`, `duration` | A·t/T on [0, T] |
/// | `initial_peak_sawtooth` | `peak`, `duration` | A·(1 − t/T) on [0, T] |
/// | `rectangular` | `peak`, `duration` | A on [0, T] |
/// | `trapezoidal` | `peak`, `duration`, `rise_time` | rises to A over `rise_time`, holds, falls over `rise_time`; T is the whole pulse |
/// | `table` | `times`, `accelerations` | linear between the points, 0 before the first time and after the last |
#[request(into = Excitation)]
#[derive(ToSchema)]
pub struct ShockInput {
    /// One of `half_sine`, `haversine`, `terminal_peak_sawtooth`, `initial_peak_sawtooth`,
    /// `rectangular`, `trapezoidal`, `table`.
    #[schema(example = "half_sine", value_type = ShockKind)]
    pub r#type: ShockKind,
    /// Peak base acceleration A of a named pulse, m/s²; or "50 g". May be negative.
    /// Example: `"50 g"`.
    #[field(quantity = ACCELERATION)]
    pub peak: Option<f64>,
    /// Duration T of a named pulse, s; or "11 ms".
    /// Example: `"11 ms"`.
    #[field(quantity = TIME, above = 0)]
    pub duration: Option<f64>,
    /// Rise (and fall) time of a trapezoidal pulse, s; at most duration/2 (a triangle at
    /// duration/2).
    /// Example: `"1 ms"`.
    #[field(quantity = TIME, above = 0)]
    pub rise_time: Option<f64>,
    /// Times of a table, s (numbers, or strings with a unit): at least two, not decreasing (a
    /// repeated time is a jump), the last after the first; any start; up to 100,000.
    #[field(quantity = TIME, limit = max_table_pairs)]
    #[schema(example = json!([0, "5.5 ms", "11 ms"]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// Base accelerations at those times, m/s² (numbers, or strings with a unit such as
    /// "50 g").
    #[field(quantity = ACCELERATION, limit = max_table_pairs, record)]
    #[schema(example = json!([0, "50 g", 0]), value_type = Option<Vec<Qty>>, inline)]
    pub accelerations: Option<Column>,
}

/// The kinds of shock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "ShockType",
    description = "A named pulse of `peak` and `duration` (`trapezoidal` adds `rise_time`), or a `table` of base accelerations."
)]
pub enum ShockKind {
    HalfSine,
    Haversine,
    TerminalPeakSawtooth,
    InitialPeakSawtooth,
    Rectangular,
    Trapezoidal,
    Table,
}

/// The fields of each kind, for the spec (`x-variants` on `ShockInput`).
pub fn variants() -> serde_json::Value {
    crate::api::request::declare::variants(ShockKind::takes)
}

impl ShockKind {
    /// The fields this kind takes.
    pub(crate) fn takes(self) -> &'static [&'static str] {
        const K: ShockInputKeys = ShockInput::KEYS;
        match self {
            ShockKind::Table => &[K.times, K.accelerations],
            ShockKind::Trapezoidal => &[K.peak, K.duration, K.rise_time],
            _ => &[K.peak, K.duration],
        }
    }
}

/// A shock as given, and as the solver takes it (made once, when it is read).
pub struct Excitation {
    /// The fields as given (a table's columns, a pulse's peak and duration).
    pub given: ShockInput,
    /// The shock they make.
    pub shock: Shock,
}

impl ShockInput {
    /// Exactly the fields its type takes; a table lasts; a trapezoid's rise fits twice: the
    /// shock.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<Excitation> {
        let before = r.error_count();
        let (kind, k) = (self.r#type, Self::KEYS);
        takes_only(
            r,
            at,
            (kind.name(), kind.takes(), &[]),
            &self.given(),
            |_| {
                if kind == ShockKind::Table {
                    "required for a table: an array of numbers (or strings with a unit)".to_string()
                } else {
                    format!("required for type {}", kind.name())
                }
            },
        );
        if let (Some(Column(t, _)), Some(Column(a, _))) = (&self.times, &self.accelerations)
            && check_pairs(r, at, (k.times, t), (k.accelerations, a))
            && t[t.len() - 1] <= t[0]
        {
            r.error(
                pointer(at, k.times),
                format!(
                    "needs at least two times, the last after the first (a shock lasts), got \
                     {} from {} to {} s",
                    t.len(),
                    t[0],
                    t[t.len() - 1]
                ),
            );
        }
        if let (Some(rise), Some(d)) = (self.rise_time, self.duration)
            && kind == ShockKind::Trapezoidal
            && rise > d / 2.0
        {
            r.error(
                pointer(at, k.rise_time),
                format!(
                    "must be greater than 0 and at most duration/2 = {}, got {}",
                    d / 2.0,
                    crate::units::num(rise)
                ),
            );
        }
        if r.error_count() > before {
            return None;
        }
        let shock = self.shock(r, at)?;
        Some(Excitation { given: self, shock })
    }

    /// The shock as the solver takes it, once the fields its type takes are given (a table's
    /// refusal recorded at its times).
    fn shock(&self, r: &mut Reader, at: &str) -> Option<Shock> {
        fn column(c: &Option<Column>) -> &[f64] {
            c.as_ref().map_or(&[][..], |c| c.0.as_slice())
        }
        let pulse = match self.r#type {
            ShockKind::Table => {
                return Shock::table(column(&self.times), column(&self.accelerations))
                    .map_err(|e| r.error(pointer(at, Self::KEYS.times), e.to_string()))
                    .ok();
            }
            ShockKind::HalfSine => Pulse::HalfSine,
            ShockKind::Haversine => Pulse::Haversine,
            ShockKind::TerminalPeakSawtooth => Pulse::TerminalPeakSawtooth,
            ShockKind::InitialPeakSawtooth => Pulse::InitialPeakSawtooth,
            ShockKind::Rectangular => Pulse::Rectangular,
            ShockKind::Trapezoidal => Pulse::Trapezoidal {
                rise_time: self.rise_time.unwrap_or_default(),
            },
        };
        Some(Shock::pulse(
            pulse,
            self.peak.unwrap_or_default(),
            self.duration.unwrap_or_default(),
        ))
    }
}

/// Request of `POST /v1/shock-response-spectrum`.
#[request(into = ShockSpectrum, check(spectrum: excitation, frequencies, reconstruction, ?frequencies))]
#[derive(ToSchema)]
#[schema(example = json!({
    "excitation": {"type": "half_sine", "peak": "50 g", "duration": "11 ms"},
    "q_factor": 10,
    "frequencies": {"from": 10, "to": 2000, "points_per_octave": 3}
}))]
pub struct ShockSpectrumRequest {
    /// The shock: a named pulse or a table of base accelerations.
    #[field(required = "{\"type\": …} and the fields its type takes")]
    pub excitation: Excitation,
    /// Damping ratio ζ of every oscillator; give this or `q_factor`.
    /// Example: `0.05`.
    #[field(quantity = DIMENSIONLESS, min = 0, max = 100, at_most_one = "damping")]
    pub damping_ratio: Option<f64>,
    /// Q = 1/(2ζ); default 10 (ζ = 0.05).
    /// Example: `10`.
    #[field(quantity = DIMENSIONLESS, min = 0.005, at_most_one = "damping")]
    pub q_factor: Option<f64>,
    /// The natural frequencies (default 10 Hz to 10 kHz, 12 to the octave).
    #[field(default = json!({"from": 10, "to": 10000}))]
    #[schema(value_type = Option<SpectrumFrequencies>)]
    pub frequencies: Frequencies,
    /// How a table is read between its samples: `linear` (straight lines, the table as
    /// given) or `band_limited` (an evenly sampled table taken as band-limited data: upsampled
    /// by FFT, zero padding, to at least 64 points per cycle of the highest natural frequency,
    /// then solved exactly piece by piece; the record is taken as one period, as an FFT takes
    /// it, so it should start and end at rest).
    #[field(default = "linear")]
    #[schema(example = "linear", value_type = Option<Reconstruction>)]
    pub reconstruction: Reconstruction,
}

/// A shock-spectrum request as its answer takes it.
pub struct ShockSpectrum {
    /// The shock.
    excitation: Excitation,
    /// The natural frequencies.
    frequencies: Frequencies,
    /// How a table is read.
    reconstruction: Reconstruction,
    /// ζ, from whichever was given.
    zeta: f64,
    /// The evaluations it takes.
    cost: u64,
    /// A band-limited table's upsampling factor (1: none).
    factor: usize,
}

impl ShockSpectrumRequest {
    /// The evaluations of the closed form the spectrum takes, or why it cannot be had: the
    /// frequencies above 0.001/duration, and the work within one request's.
    fn evaluations(
        shock: &Shock,
        frequencies: &Frequencies,
        given: bool,
        factor: usize,
        zeta: f64,
    ) -> Result<f64, (String, String)> {
        let (k, f) = (Self::KEYS, SpectrumFrequencies::KEYS);
        let lowest = LOWEST_FN_TIMES_DURATION / shock.duration();
        if !lowest.is_finite() {
            return Err((
                path(&[k.excitation, ShockInput::KEYS.duration]),
                format!(
                    "a shock of {} s is too short for any oscillator: 0.001/duration, the \
                     lowest natural frequency it can be told from an impulse, is beyond doubles",
                    short(shock.duration())
                ),
            ));
        }
        if zeta > 1.0 && frequencies.from < lowest * (1.0 - 1e-12) {
            let here = if given {
                path(&[k.frequencies, f.from])
            } else {
                path(&[k.frequencies])
            };
            return Err((
                here,
                format!(
                    "must be at least 0.001/duration = {} Hz for this {} s shock when ζ > 1 \
                     (here {}), got {} Hz: far below 1/duration the shock is an impulse, whose \
                     spectrum is answered by its expansion for ζ ≤ 1 only",
                    short(lowest),
                    short(shock.duration()),
                    short(zeta),
                    short(frequencies.from),
                ),
            ));
        }
        // An upsampled table has `factor` times the pieces.
        let extra = 2.0 * shock.pieces() as f64 * (factor.max(1) - 1) as f64;
        let evaluations: f64 = frequencies
            .values
            .iter()
            .map(|f| shock.cost_at(TAU * f) + extra)
            .sum();
        if evaluations > MAX_EVALUATIONS {
            return Err((
                path(&[k.frequencies]),
                format!(
                    "this spectrum would take about {evaluations:.3e} evaluations of the exact \
                     solution ({} frequencies over {} pieces of the shock), more than the \
                     {MAX_EVALUATIONS:.0e} one request may take: fewer frequencies, a lower `to`, \
                     or fewer table points",
                    frequencies.values.len(),
                    shock.pieces() * factor.max(1)
                ),
            ));
        }
        Ok(evaluations)
    }

    /// A band-limited reading's upsampling factor: 1 for straight lines; else the table must
    /// be evenly sampled, and is upsampled to at least [`BAND_LIMITED_POINTS_PER_CYCLE`] points
    /// a cycle of the highest natural frequency.
    fn factor(
        excitation: &ShockInput,
        frequencies: &Frequencies,
        reconstruction: Reconstruction,
    ) -> Result<usize, (String, String)> {
        let (k, e) = (Self::KEYS, ShockInput::KEYS);
        if reconstruction == Reconstruction::Linear {
            return Ok(1);
        }
        let Some(Column(t, _)) = &excitation.times else {
            return Err((
                path(&[k.reconstruction]),
                format!(
                    "band_limited reads a table's samples; a {} pulse is solved exactly as it \
                     is: leave reconstruction out (or \"linear\")",
                    excitation.r#type.name()
                ),
            ));
        };
        if let Err((i, off)) = crate::solver::spectral::sample_rate_of(t, EVEN_TIMES) {
            return Err((
                crate::api::request::pointer::index(&path(&[k.excitation, e.times]), i).into(),
                format!(
                    "band_limited needs evenly sampled times (within {EVEN_TIMES:e} of a step, no \
                     jumps): time {} s is {} steps off the even grid; resample the table, or \
                     read it as straight lines (reconstruction \"linear\")",
                    crate::units::num(t[i]),
                    short(off)
                ),
            ));
        }
        let step = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        let top = frequencies.values.iter().cloned().fold(0.0, f64::max);
        let per_cycle = 1.0 / (top * step);
        // In doubles until it is known to be small: a factor of 1e100 is no integer.
        let factor = (BAND_LIMITED_POINTS_PER_CYCLE / per_cycle).ceil().max(1.0);
        let points = factor * (t.len() - 1) as f64 + 1.0;
        if points.is_nan() || points > MAX_UPSAMPLED_POINTS {
            return Err((
                path(&[k.frequencies, SpectrumFrequencies::KEYS.to]),
                format!(
                    "band_limited would upsample the table {} times, to about {} points ({} a \
                     cycle of {} Hz, the highest natural frequency), more than the {} a request \
                     may take: a lower `to`, or reconstruction \"linear\"",
                    short(factor),
                    short(points),
                    short(BAND_LIMITED_POINTS_PER_CYCLE),
                    short(top),
                    short(MAX_UPSAMPLED_POINTS)
                ),
            ));
        }
        Ok(factor as usize)
    }

    /// The spectrum can be had.
    fn spectrum(
        r: &mut Reader,
        _: &str,
        excitation: &Excitation,
        frequencies: &Frequencies,
        reconstruction: &Reconstruction,
        frequencies_given: &bool,
    ) {
        let factor = match Self::factor(&excitation.given, frequencies, *reconstruction) {
            Ok(f) => f,
            Err((here, why)) => return r.error(here, why),
        };
        // ζ > 1 below 0.001/T is refused by `validate`, which knows ζ.
        if let Err((here, why)) = Self::evaluations(
            &excitation.shock,
            frequencies,
            *frequencies_given,
            factor,
            0.0,
        ) {
            let here =
                if excitation.given.times.is_some() && here.ends_with(ShockInput::KEYS.duration) {
                    path(&[Self::KEYS.excitation, ShockInput::KEYS.times])
                } else {
                    here
                };
            r.error(here, why);
        }
    }

    /// ζ, the cost, and the upsampling factor (its samples within the service's limit).
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<ShockSpectrum> {
        let zeta = match (self.damping_ratio, self.q_factor) {
            (Some(z), _) => z,
            (None, Some(q)) => 1.0 / (2.0 * q),
            (None, None) => 1.0 / (2.0 * DEFAULT_Q),
        };
        let factor = Self::factor(
            &self.excitation.given,
            &self.frequencies,
            self.reconstruction,
        )
        .unwrap_or(1);
        let n = self
            .excitation
            .given
            .times
            .as_ref()
            .map_or(0, |t| t.0.len());
        let points = (n.saturating_sub(1) as u64).saturating_mul(factor as u64) + 1;
        if factor > 1 && points > ctx.limits.max_series_points {
            r.error(
                path(&[Self::KEYS.reconstruction]),
                format!(
                    "band_limited would upsample the {n} samples {factor} times, to {points} \
                     points, more than the {} one request may have (MAX_SERIES_POINTS): a lower \
                     `to`, or a shorter table",
                    ctx.limits.max_series_points
                ),
            );
            return None;
        }
        let evaluations = match Self::evaluations(
            &self.excitation.shock,
            &self.frequencies,
            true,
            factor,
            zeta,
        ) {
            Ok(e) => e,
            Err((here, why)) => {
                r.error(here, why);
                return None;
            }
        };
        Some(ShockSpectrum {
            excitation: self.excitation,
            frequencies: self.frequencies,
            reconstruction: self.reconstruction,
            zeta,
            cost: evaluations as u64,
            factor,
        })
    }
}

impl ShockSpectrum {
    /// The shock as it is solved: the table upsampled when it is read as band-limited data.
    fn solved_shock(&self) -> Result<Shock, ApiError> {
        let (k, e) = (ShockSpectrumRequest::KEYS, ShockInput::KEYS);
        match (
            &self.excitation.given.times,
            &self.excitation.given.accelerations,
        ) {
            (Some(Column(t, _)), Some(Column(a, _))) if self.factor > 1 => {
                let a = crate::solver::spectral::upsample(a, self.factor).map_err(|e| match e {
                    crate::solver::spectral::RecordError::Stopped => Stopped.into(),
                    e => ApiError::field(path(&[k.reconstruction]), e.to_string()),
                })?;
                let (t0, span, m) = (t[0], t[t.len() - 1] - t[0], a.len());
                let times: Vec<f64> = (0..m)
                    .map(|i| crate::solver::grid::point(t0, t0 + span, i, m, Spacing::Linear))
                    .collect();
                Shock::table(&times, &a)
                    .map_err(|why| ApiError::field(path(&[k.excitation, e.times]), why.to_string()))
            }
            _ => Ok(self.excitation.shock.clone()),
        }
    }
}

/// What the shock is.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ShockSummary {
    /// max|ÿ|, m/s².
    #[schema(example = 490.3325)]
    #[unit("m/s^2")]
    pub peak_acceleration: f64,
    /// Last time − first time, s.
    #[schema(example = 0.011)]
    #[unit("s")]
    pub duration_s: f64,
    /// ∫ÿ dt over the shock, m/s (exact): a shock measured with a drifting accelerometer, or
    /// cut short, shows a velocity change where none is physical.
    #[schema(example = 3.4335)]
    #[unit("m/s")]
    pub velocity_change: f64,
}

/// The spectrum: one value per natural frequency in every array.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Spectrum {
    /// Natural frequencies, Hz.
    #[schema(example = json!([10.0, 20.0, 40.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// The largest |ẍ| of the mass over all time (the larger of primary and residual), m/s².
    #[schema(example = json!([21.4, 42.6, 84.4]))]
    #[unit("m/s^2")]
    pub maximax: Vec<f64>,
    /// Largest ẍ during the shock ([first, last time]), m/s².
    #[schema(example = json!([7.5, 29.0, 102.0]))]
    #[unit("m/s^2")]
    pub positive_primary: Vec<f64>,
    /// Largest −ẍ during the shock, as a magnitude, m/s².
    #[schema(example = json!([0.0, 0.0, 0.0]))]
    #[unit("m/s^2")]
    pub negative_primary: Vec<f64>,
    /// Largest ẍ after the shock (over all time, from the state it left), m/s².
    #[schema(example = json!([21.4, 42.6, 84.4]))]
    #[unit("m/s^2")]
    pub positive_residual: Vec<f64>,
    /// Largest −ẍ after the shock, as a magnitude, m/s².
    #[schema(example = json!([21.4, 42.6, 84.4]))]
    #[unit("m/s^2")]
    pub negative_residual: Vec<f64>,
    /// Pseudo velocity ωn·max|z|, m/s.
    #[schema(example = json!([0.34, 0.34, 0.34]))]
    #[unit("m/s")]
    pub pseudo_velocity: Vec<f64>,
    /// max|z| over all time, the displacement of the mass relative to the base, m.
    #[schema(example = json!([0.0054, 0.0027, 0.0013]))]
    #[unit("m")]
    pub max_relative_displacement: Vec<f64>,
    /// Pseudo acceleration ωn²·max|z|, m/s².
    #[schema(example = json!([21.3, 42.6, 84.0]))]
    #[unit("m/s^2")]
    pub pseudo_acceleration: Vec<f64>,
}

/// Response of `POST /v1/shock-response-spectrum`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ShockSpectrumResponse {
    /// ζ of every oscillator.
    #[schema(example = 0.05)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// Q = 1/(2ζ); `null` when undamped.
    #[schema(example = 10.0)]
    #[unit("1")]
    pub q_factor: Option<f64>,
    /// The shock.
    pub input: ShockSummary,
    /// The spectrum.
    pub spectrum: Spectrum,
    /// How the table was read between its samples (`linear` for a named pulse).
    #[schema(example = "linear", value_type = Reconstruction)]
    pub reconstruction: &'static str,
    /// What to know before using the spectrum: a table with fewer than 10 samples per cycle
    /// of the highest natural frequency read as straight lines (it reads low there against
    /// the band-limited signal), how a band-limited table was upsampled, a band-limited record
    /// that does not start and end at rest. Empty when there is nothing to say.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure: what the shock is, in words.
    #[serde(skip)]
    #[schema(ignore)]
    pub caption: String,
}

/// Shock response spectrum (SRS) of a base-acceleration shock.
///
/// The peak absolute acceleration of a family of single-degree-of-freedom oscillators (one per
/// natural frequency, all with the same damping) on a base that undergoes the shock: primary
/// (during it), residual (after it, over all time) and maximax, the pseudo velocity and the
/// largest relative displacement. Exact: the response to a piecewise-linear base acceleration
/// in closed form per piece (no sampling rate, unlike the Smallwood recursion), harmonic
/// pulses by divided differences, peaks located exactly, the residual from the state at the
/// shock's end in closed form. ISO 18431-4; Smallwood (1981).
#[utoipa::path(
    post,
    path = "/v1/shock-response-spectrum",
    tag = "analyses",
    request_body(content = ShockSpectrumRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The shock's peak, duration and velocity change, and the spectrum. With `Accept: text/csv` (or `format=csv`): the spectrum as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): maximax, primary and residual, and the pseudo velocity, on log-log axes.",
         content((ShockSpectrumResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn shock_response_spectrum(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<ShockResponseSpectrum>(body).await
}

/// `/v1/shock-response-spectrum`.
pub struct ShockResponseSpectrum;

impl Analysis for ShockResponseSpectrum {
    const NAME: &'static str = "shock-response-spectrum";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/input/peak_acceleration", "input peak [m/s²]"),
        ("/input/duration_s", "duration [s]"),
        ("/input/velocity_change", "velocity change [m/s]"),
        ("/q_factor", "Q"),
    ];
    const TABLES: bool = true;
    // A 100,000-pair table is about 2 MB of JSON.
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = ShockSpectrumRequest;

    fn cost(request: &ShockSpectrum) -> u64 {
        request.cost
    }

    type Answer = ShockSpectrumResponse;

    fn solve(request: ShockSpectrum) -> Result<ShockSpectrumResponse, ApiError> {
        let solved = request.solved_shock()?;
        let given = &request.excitation.shock;
        let (shock, zeta, factor) = (&solved, request.zeta, request.factor);
        let warnings = warnings(&request, factor);
        let f = request.frequencies.values;
        let n = f.len();
        let mut s = Spectrum {
            frequency_hz: Vec::with_capacity(n),
            maximax: Vec::with_capacity(n),
            positive_primary: Vec::with_capacity(n),
            negative_primary: Vec::with_capacity(n),
            positive_residual: Vec::with_capacity(n),
            negative_residual: Vec::with_capacity(n),
            pseudo_velocity: Vec::with_capacity(n),
            max_relative_displacement: Vec::with_capacity(n),
            pseudo_acceleration: Vec::with_capacity(n),
        };
        let omegas: Vec<f64> = f.iter().map(|hz| TAU * hz).collect();
        let spectrum = shock::spectrum(shock, &omegas, zeta);
        for ((&hz, &w), p) in f.iter().zip(&omegas).zip(spectrum) {
            s.frequency_hz.push(hz);
            s.maximax.push(p.maximax());
            s.positive_primary.push(p.positive_primary);
            s.negative_primary.push(p.negative_primary);
            s.positive_residual.push(p.positive_residual);
            s.negative_residual.push(p.negative_residual);
            s.pseudo_velocity.push(w * p.max_relative_displacement);
            s.max_relative_displacement
                .push(p.max_relative_displacement);
            s.pseudo_acceleration
                .push(w * w * p.max_relative_displacement);
        }
        let ex = &request.excitation.given;
        let caption = match (ex.peak, ex.duration) {
            (Some(a), Some(t)) => format!(
                "{} {} m/s², {} s",
                ex.r#type.name().replace('_', "-"),
                short(a),
                short(t)
            ),
            _ => format!(
                "table of {} points",
                ex.times.as_ref().map_or(0, |t| t.0.len())
            ),
        };
        Ok(ShockSpectrumResponse {
            damping_ratio: zeta,
            q_factor: (zeta > 0.0).then(|| 1.0 / (2.0 * zeta)),
            // The input as given: a band-limited table's peak and Δv are its samples'.
            input: ShockSummary {
                peak_acceleration: given.peak_acceleration(),
                duration_s: given.duration(),
                velocity_change: given.velocity_change(),
            },
            spectrum: s,
            reconstruction: request.reconstruction.name(),
            warnings,
            caption,
        })
    }

    fn json(answer: ShockSpectrumResponse, _: crate::api::ctx::Slot) -> Result<Response, ApiError> {
        let floats = 8 * answer.spectrum.frequency_hz.len();
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &ShockSpectrumResponse) -> Option<Figure<'_>> {
        let s = &answer.spectrum;
        let q = answer
            .q_factor
            .map_or("undamped".to_string(), |q| format!("Q = {}", short(q)));
        Some(Figure {
            title: format!("Shock response spectrum ({}; {q})", answer.caption),
            x_label: "natural frequency [Hz]",
            x_log: true,
            panels: vec![
                Panel {
                    y_label: "peak acceleration [m/s²]".into(),
                    y_log: true,
                    lines: vec![
                        Line {
                            name: "maximax",
                            x: &s.frequency_hz,
                            y: Values::Numbers(&s.maximax),
                        },
                        Line {
                            name: "positive primary",
                            x: &s.frequency_hz,
                            y: Values::Numbers(&s.positive_primary),
                        },
                        Line {
                            name: "negative residual",
                            x: &s.frequency_hz,
                            y: Values::Numbers(&s.negative_residual),
                        },
                    ],
                    verticals: Vec::new(),
                    // The shock's own peak: the spectrum's limit at high frequency.
                    horizontals: vec![(
                        answer.input.peak_acceleration,
                        format!("input peak {} m/s²", short(answer.input.peak_acceleration)),
                    )],
                },
                Panel::single(
                    "pseudo velocity [m/s]",
                    true,
                    Line {
                        name: "pseudo velocity",
                        x: &s.frequency_hz,
                        y: Values::Numbers(&s.pseudo_velocity),
                    },
                ),
            ],
        })
    }

    fn table(answer: ShockSpectrumResponse) -> Option<Table> {
        let s = answer.spectrum;
        Some(Table {
            header: vec![
                "frequency_hz",
                "maximax_m_s2",
                "positive_primary_m_s2",
                "negative_primary_m_s2",
                "positive_residual_m_s2",
                "negative_residual_m_s2",
                "pseudo_velocity_m_s",
                "max_relative_displacement_m",
                "pseudo_acceleration_m_s2",
            ],
            columns: vec![
                Cells::Numbers(s.frequency_hz),
                Cells::Numbers(s.maximax),
                Cells::Numbers(s.positive_primary),
                Cells::Numbers(s.negative_primary),
                Cells::Numbers(s.positive_residual),
                Cells::Numbers(s.negative_residual),
                Cells::Numbers(s.pseudo_velocity),
                Cells::Numbers(s.max_relative_displacement),
                Cells::Numbers(s.pseudo_acceleration),
            ],
        })
    }
}

/// What to know about how a table was read: too few samples per cycle as straight lines, the
/// upsampling of a band-limited one, a band-limited record that does not end at rest.
fn warnings(request: &ShockSpectrum, factor: usize) -> Vec<String> {
    let mut out = Vec::new();
    let (Some(Column(t, _)), Some(Column(a, _))) = (
        &request.excitation.given.times,
        &request.excitation.given.accelerations,
    ) else {
        return out;
    };
    let top = request
        .frequencies
        .values
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let step = t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let per_cycle = 1.0 / (top * step);
    match request.reconstruction {
        Reconstruction::Linear if per_cycle < WARN_BELOW_POINTS_PER_CYCLE => out.push(format!(
            "the table has {} samples per cycle of the highest natural frequency ({} Hz; its \
             longest step is {} s): read as straight lines between samples it can read 8–45 % \
             low there against the band-limited signal through them; an evenly sampled record \
             can be read as band-limited data (reconstruction \"band_limited\"), or the \
             spectrum stopped below {} Hz",
            short(per_cycle),
            short(top),
            short(step),
            short(1.0 / (WARN_BELOW_POINTS_PER_CYCLE * step))
        )),
        Reconstruction::BandLimited => {
            out.push(format!(
                "read as band-limited data: the {} samples ({} per cycle of {} Hz) upsampled \
                 {factor} times by FFT to {} points, then solved exactly",
                t.len(),
                short(per_cycle),
                short(top),
                (t.len() - 1) * factor + 1
            ));
            let peak = a.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let ends = a[0].abs().max(a[a.len() - 1].abs());
            if ends > 1e-3 * peak {
                out.push(format!(
                    "the record does not start and end at rest (|ÿ| = {} m/s² at an end, {} % \
                     of its peak): an FFT takes it as one period, so the band-limited signal \
                     rings near its ends; pad it with zeros",
                    short(ends),
                    short(100.0 * ends / peak)
                ));
            }
        }
        Reconstruction::Linear => {}
    }
    out
}
