//! `POST /v1/frf`: frequency response functions, coherence and spectra from a measured input
//! and output, JSON or CSV.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::record;
use crate::api::request::body::JsonBody;
use crate::api::request::csv_input::{self, CsvTable};
use crate::api::request::declare::{Column, Samples, Unit, path, request, solver_names};
use crate::api::request::input::Reader;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::cancel::Stopped;
use crate::solver::frf::{self, Cross, Estimator};
use crate::solver::spectral::{self, Detrend, Window};
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The fewest samples a record may have (as the spectral density's).
pub const MIN_SAMPLES: usize = 16;

/// The coherence below which a peak of the FRF is named in a warning.
pub const LOW_COHERENCE: f64 = 0.8;

solver_names!(
    /// The estimators.
    EstimatorName for Estimator,
    "`h1` (default): G_xy/G_xx, unbiased by noise on the output; `h2`: G_yy/G_yx, unbiased by noise on the input."
);

/// The measured input (the excitation).
#[request]
#[derive(ToSchema)]
pub struct InputSignal {
    /// Its samples, plain numbers in `unit`: at least 16, as many as the output's, up to the
    /// service's `MAX_SERIES_POINTS`.
    #[field(
        limit = max_series_points,
        required = "the input's samples",
        dimension = json!({"unit_of": path(&[FrfRequest::KEYS.input, InputSignal::KEYS.unit]), "default": "N"})
    )]
    #[schema(example = json!([0.3, -1.2, 0.8]), value_type = Vec<f64>)]
    pub values: Samples,
    /// Their unit (`"N"`, `"lbf"`, `"m/s^2"`, `"g"`…).
    #[field(default = "N")]
    #[schema(example = "N", value_type = Option<String>)]
    pub unit: Unit,
}

/// The measured output (the response).
#[request]
#[derive(ToSchema)]
pub struct OutputSignal {
    /// Its samples, plain numbers in `unit`: as many as the input's.
    #[field(
        limit = max_series_points,
        required = "the output's samples",
        dimension = json!({"unit_of": path(&[FrfRequest::KEYS.output, OutputSignal::KEYS.unit]), "default": "m/s^2"})
    )]
    #[schema(example = json!([0.01, 0.04, -0.02]), value_type = Vec<f64>)]
    pub values: Samples,
    /// Their unit (`"m/s^2"`, `"g"`, `"mm/s"`, `"um"`…).
    #[field(default = "m/s^2")]
    #[schema(example = "g", value_type = Option<String>)]
    pub unit: Unit,
}

/// Request of `POST /v1/frf` (the example: a response of 2 mm/N now and 0.5 mm/N a sample
/// later, H = 2 + 0.5·e^(−iω/fs) mm/N). Also accepted as a `text/csv` body with a header row:
/// `time [s],force [N],acceleration [g]` (a time column, evenly sampled, then the input and
/// the output, their units in brackets or parentheses), or the input and output alone with
/// `sample_rate` in the query; the other fields in the query string.
#[request(into = FrfInput)]
#[derive(ToSchema)]
#[schema(example = json!({
    "input": {"values": [0.42, -1.13, 0.87, 0.05, -0.66, 1.21, -0.34, 0.92, -1.05, 0.18, 0.61, -0.77, 1.02, -0.29, -0.48, 0.83,
                         -0.91, 0.37, 0.74, -1.18, 0.26, 0.55, -0.62, 0.99, -0.15, -0.86, 1.09, -0.41, 0.33, -0.7, 0.58, -0.24],
              "unit": "N"},
    "output": {"values": [0.84, -2.05, 1.175, 0.535, -1.295, 2.09, -0.075, 1.67, -1.64, -0.165, 1.31, -1.235, 1.655, -0.07, -1.105, 1.42,
                          -1.405, 0.285, 1.665, -1.99, -0.07, 1.23, -0.965, 1.67, 0.195, -1.795, 1.75, -0.275, 0.455, -1.235, 0.81, -0.19],
               "unit": "mm"},
    "sample_rate": 200,
    "segment_points": 16
}))]
pub struct FrfRequest {
    /// The input (excitation) record.
    #[field(required = "{\"values\": [...], \"unit\": \"N\"}, the input record")]
    pub input: InputSignal,
    /// The output (response) record, on the input's clock.
    #[field(required = "{\"values\": [...], \"unit\": \"g\"}, the output record")]
    pub output: OutputSignal,
    /// The sample rate fs of both; a number is in Hz (or "10 kHz"). Give it or `times`.
    /// Example: `200`.
    #[field(quantity = FREQUENCY, above = 0, one_of = "clock")]
    pub sample_rate: Option<f64>,
    /// The sample times of both, s: evenly spaced (each within 1e-9 of a step of the even grid
    /// from the first to the last). Give them or `sample_rate`.
    #[field(quantity = TIME, limit = max_series_points, one_of = "clock")]
    #[schema(example = json!([0, 0.005, 0.01]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// N, the samples of a segment: from 4 to the records' length. Default: the power of two
    /// nearest n/8 (the larger on a tie), at least 16 and at most n.
    #[field(min = 4, limit = max_series_points)]
    #[schema(example = 16)]
    pub segment_points: Option<u64>,
    /// The fraction of a segment its neighbour overlaps, in [0, 1): scipy's
    /// `noverlap = floor(overlap·N)`.
    #[field(min = 0, below = 1, default = 0.5)]
    #[schema(example = 0.5, value_type = Option<f64>)]
    pub overlap: f64,
    /// The window of each segment: `hann`, `hamming`, `blackman`, `rectangular`, `flattop`
    /// (scipy's periodic forms).
    #[field(default = "hann")]
    #[schema(example = "hann", value_type = Option<record::WindowName>)]
    pub window: Window,
    /// What each segment loses before its window: `constant` (its mean), `linear` (its
    /// least-squares line), `none`.
    #[field(default = "constant")]
    #[schema(example = "constant", value_type = Option<record::DetrendName>)]
    pub detrend: Detrend,
    /// `h1` (default: G_xy/G_xx, noise on the output) or `h2` (G_yy/G_yx, noise on the input).
    #[field(default = "h1")]
    #[schema(example = "h1", value_type = Option<EstimatorName>)]
    pub estimator: Estimator,
}

/// What the output is, when the input is a force: which of receptance, mobility and
/// accelerance it measures directly (the power of jω between it and a displacement).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Motion {
    Displacement,
    Velocity,
    Acceleration,
}

/// An FRF request as the estimate takes it.
pub struct FrfInput {
    x: Vec<f64>,
    y: Vec<f64>,
    units: (Unit, Unit),
    rate: f64,
    options: spectral::Options,
    segments: usize,
    estimator: Estimator,
    motion: Option<Motion>,
}

impl FrfRequest {
    /// As many samples in both (at least 16), units of signals with values in range, one
    /// clock, a segment within the records and work within the limit.
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<FrfInput> {
        let k = Self::KEYS;
        let (x, y) = (self.input.values.0, self.output.values.0);
        let (n, m) = (x.len(), y.len());
        let values_at = |side: &str| path(&[side, InputSignal::KEYS.values]);
        if n != m {
            return r.refused(
                values_at(k.output),
                format!(
                    "has {m} samples and the input {n}: input and output are one record, on \
                     one clock, as many samples each"
                ),
            );
        }
        if n < MIN_SAMPLES {
            return r.refused(
                values_at(k.input),
                format!("needs at least {MIN_SAMPLES} samples for a spectrum, got {n}"),
            );
        }
        let unit_at = |side: &str| path(&[side, InputSignal::KEYS.unit]);
        let (ui, uo) = (self.input.unit, self.output.unit);
        let input_ok = record::measured(r, (&unit_at(k.input), &ui), (&values_at(k.input), &x));
        let output_ok = record::measured(r, (&unit_at(k.output), &uo), (&values_at(k.output), &y));
        if !(input_ok && output_ok) {
            return None;
        }
        let times = self.times.as_ref().map(|t| t.0.as_slice());
        let rate = record::clock(r, ("", k.times), self.sample_rate, times, n)?;
        let (segment_at, overlap_at) = (path(&[k.segment_points]), path(&[k.overlap]));
        let (options, segments) = record::segments(
            r,
            (&segment_at, &overlap_at),
            n,
            (self.segment_points, self.overlap),
            (self.window, self.detrend),
            ctx,
        )?;
        let motion = (ui.dimension == Dimension::FORCE)
            .then(|| match uo.dimension {
                d if d == Dimension::LENGTH => Some(Motion::Displacement),
                d if d == Dimension::VELOCITY => Some(Motion::Velocity),
                d if d == Dimension::ACCELERATION => Some(Motion::Acceleration),
                _ => None,
            })
            .flatten();
        Some(FrfInput {
            x,
            y,
            units: (ui, uo),
            rate,
            options,
            segments,
            estimator: self.estimator,
            motion,
        })
    }
}

/// The FRF of the estimator chosen, in SI (the output's SI unit per the input's); `null`
/// where it is not defined (no input power for H1, no cross power for H2).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FrfSeries {
    /// f_k = k·fs/N, Hz, from 0 to fs/2.
    #[schema(example = json!([0.0, 12.5, 25.0]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// Re H.
    #[schema(example = json!([0.001, 0.0012, -0.0004]))]
    #[unit("{/output/unit}/{/input/unit}")]
    pub real: Vec<Option<f64>>,
    /// Im H.
    #[schema(example = json!([0.0, -0.0003, -0.002]))]
    #[unit("{/output/unit}/{/input/unit}")]
    pub imag: Vec<Option<f64>>,
    /// |H|.
    #[schema(example = json!([0.001, 0.00124, 0.00204]))]
    #[unit("{/output/unit}/{/input/unit}")]
    pub magnitude: Vec<Option<f64>>,
    /// arg H, degrees in (−180, 180]: the output's phase minus the input's (a lag is
    /// negative).
    #[schema(example = json!([0.0, -14.0, -101.3]))]
    #[unit("1")]
    pub phase_deg: Vec<Option<f64>>,
}

/// Response of `POST /v1/frf`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FrfResponse {
    /// The estimator of `frf`: `h1` or `h2`.
    #[schema(example = "h1")]
    pub estimator: &'static str,
    /// fs, Hz.
    #[schema(example = 200.0)]
    #[unit("Hz")]
    pub sample_rate_hz: f64,
    /// Δf = fs/N, Hz.
    #[schema(example = 12.5)]
    #[unit("Hz")]
    pub resolution_hz: f64,
    /// N, the samples of a segment.
    #[schema(example = 16)]
    #[unit("1")]
    pub segment_points: u64,
    /// ⌊overlap·N⌋, the samples two neighbouring segments share.
    #[schema(example = 8)]
    #[unit("1")]
    pub overlap_points: u64,
    /// S, the segments averaged (with one, the coherence is 1 whatever the records).
    #[schema(example = 3)]
    #[unit("1")]
    pub segments: u64,
    /// The FRF.
    pub frf: FrfSeries,
    /// γ² = |G_xy|²/(G_xx·G_yy) at each frequency, in [0, 1]; `null` where either record has
    /// no power.
    #[schema(example = json!([0.95, 0.99, 0.98]))]
    #[unit("1")]
    pub coherence: Vec<Option<f64>>,
    /// |H1| = |G_xy|/G_xx, SI.
    #[schema(example = json!([0.001, 0.00124, 0.00204]))]
    #[unit("{/output/unit}/{/input/unit}")]
    pub h1_magnitude: Vec<Option<f64>>,
    /// |H2| = G_yy/|G_xy|, SI (≥ |H1|: their ratio is the coherence).
    #[schema(example = json!([0.00105, 0.00125, 0.00208]))]
    #[unit("{/output/unit}/{/input/unit}")]
    pub h2_magnitude: Vec<Option<f64>>,
    /// G_xx, the input's one-sided PSD, SI² per Hz (N²/Hz for a force), as spectral-density's.
    #[schema(example = json!([0.01, 0.02, 0.02]))]
    #[unit("{/input/unit}^2/Hz")]
    pub input_psd: Vec<f64>,
    /// G_yy, the output's, SI² per Hz.
    #[schema(example = json!([1e-8, 3e-8, 8e-8]))]
    #[unit("{/output/unit}^2/Hz")]
    pub output_psd: Vec<f64>,
    /// |X/F| in m/N, from the FRF (|H| divided by ω or ω² for a velocity or an acceleration
    /// output), where the input is a force and the output a motion; else `null`. `null` at
    /// 0 Hz when it divides by ω. What `identify`'s `frequency_response` takes.
    #[schema(example = json!([null, 2.0e-4, 8.3e-5]))]
    #[unit("m/N")]
    pub receptance: Option<Vec<Option<f64>>>,
    /// |V/F| in m/(N·s), likewise.
    #[schema(example = json!([null, 0.0157, 0.013]))]
    #[unit("m/N/s")]
    pub mobility: Option<Vec<Option<f64>>>,
    /// |A/F| in m/(N·s²) (1/kg), likewise.
    #[schema(example = json!([null, 1.24, 2.04]))]
    #[unit("m/N/s^2")]
    pub accelerance: Option<Vec<Option<f64>>>,
    /// What to watch, in words: one segment, low coherence at a peak, samples no segment
    /// holds, no receptance for these units.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure: the units' names.
    #[serde(skip)]
    #[schema(ignore)]
    pub units: (String, String),
}

/// Frequency response functions from a measured input and output (Welch).
///
/// One Welch pass over both records (spectral-density's segments, windows, overlap and
/// detrend): the input's and output's PSDs G_xx and G_yy, the cross spectrum G_xy =
/// conj(X)·Y as `scipy.signal.csd(x, y)`, H1 = G_xy/G_xx (noise on the output), H2 = G_yy/G_yx
/// (noise on the input) and the ordinary coherence γ² = |G_xy|²/(G_xx·G_yy), as
/// `scipy.signal.coherence`. With a force in and a motion out, the receptance, mobility and
/// accelerance magnitudes in SI, which `identify` takes as they stand.
#[utoipa::path(
    post,
    path = "/v1/frf",
    tag = "analyses",
    request_body(content(
        (FrfRequest = "application/json"),
        (String = "text/csv", example = "time [s],force [N],acceleration [g]\n0,0.42,0\n0.005,-1.13,0.0002\n...")
    )),
    responses(
        (status = 200, description = "The FRF, coherence, both estimators' magnitudes and both PSDs. With `Accept: text/csv` (or `format=csv`): them as CSV; with `Accept: image/svg+xml` (or `format=svg`): magnitude on log-log axes, phase and coherence.",
         content((FrfResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn frf(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<FrfAnalysis>(body).await
}

/// `/v1/frf`.
pub struct FrfAnalysis;

/// A `text/csv` body as the JSON request: a time column (or none, with `sample_rate` in the
/// query), then the input and the output, whose headers' units become their `unit`.
fn from_csv(
    bytes: &[u8],
    max_rows: usize,
    mut fields: Map<String, Value>,
) -> Result<Value, ApiError> {
    let (k, sk) = (FrfRequest::KEYS, InputSignal::KEYS);
    let timed = csv_input::first_column(bytes).is_some_and(|c| record::is_time(&c));
    let names: Vec<String> = if timed {
        vec![path(&[k.times])]
    } else {
        Vec::new()
    }
    .into_iter()
    .chain([k.input, k.output].map(|side| path(&[side, sk.values])))
    .collect();
    let table: CsvTable = csv_input::parse(bytes, max_rows, |j| {
        names.get(j).cloned().unwrap_or_default()
    })?;
    let width = if timed { 3 } else { 2 };
    if table.header.len() != width {
        return Err(ApiError::field(
            "",
            format!(
                "line 1: an FRF's CSV is {}, got {} columns",
                if timed {
                    "a time column, the input and the output: 3 columns"
                } else {
                    "the input and the output (after a time column, if any): 2 columns"
                },
                table.header.len()
            ),
        ));
    }
    for key in [k.input, k.output, k.times] {
        if fields.contains_key(key) {
            return Err(ApiError::field(
                path(&[key]),
                "given by the CSV body: leave it out of the query".to_string(),
            ));
        }
    }
    if timed {
        let unit = table.header[0].1.as_deref();
        fields.insert(
            k.times.into(),
            csv_input::column_json(&table.columns[0], unit, Dimension::TIME, 0, &names[0])?,
        );
    }
    for (j, side) in [k.input, k.output].into_iter().enumerate() {
        let column = width - 2 + j;
        let mut signal = Map::new();
        signal.insert(
            sk.values.into(),
            Value::Array(
                table.columns[column]
                    .iter()
                    .map(|&v| Value::from(v))
                    .collect(),
            ),
        );
        if let Some(unit) = &table.header[column].1 {
            signal.insert(sk.unit.into(), Value::from(unit.as_str()));
        }
        fields.insert(side.into(), Value::Object(signal));
    }
    Ok(Value::Object(fields))
}

/// The peaks of |H| (local maxima of at least a tenth of the largest) where γ² is below
/// [`LOW_COHERENCE`]: (frequency, γ²).
fn incoherent_peaks(c: &Cross, magnitude: &[Option<f64>]) -> Vec<(f64, f64)> {
    let largest = magnitude.iter().flatten().fold(0.0f64, |m, v| m.max(*v));
    let at = |k: usize| magnitude.get(k).copied().flatten().unwrap_or(0.0);
    (1..magnitude.len())
        .filter(|&k| {
            let h = at(k);
            h >= 0.1 * largest && h > 0.0 && h >= at(k - 1) && h >= at(k + 1)
        })
        .filter_map(|k| {
            let g = c.coherence(k)?;
            (g < LOW_COHERENCE).then_some((c.frequency_hz[k], g))
        })
        .collect()
}

impl Analysis for FrfAnalysis {
    const NAME: &'static str = "frf";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/estimator", "estimator"),
        ("/resolution_hz", "resolution [Hz]"),
        ("/segments", "segments"),
    ];
    const TABLES: bool = true;
    const MIN_BODY_BYTES: usize = crate::api::config::PAIRED_RECORD_MAX_BODY_BYTES;
    const FROM_CSV: Option<csv_input::FromCsv> = Some(from_csv);
    const CSV_ROWS: fn(&crate::api::config::Limits) -> usize = |l| l.max_series_points as usize;
    type Request = FrfRequest;

    fn cost(request: &FrfInput) -> u64 {
        (2 * request.x.len() as u64).saturating_add(
            2 * (request.segments as u64).saturating_mul(request.options.segment as u64),
        )
    }

    type Answer = FrfResponse;

    fn solve(request: FrfInput) -> Result<FrfResponse, ApiError> {
        let (options, fs) = (request.options, request.rate);
        let c = frf::cross(&request.x, &request.y, fs, &options).map_err(|e| match e {
            spectral::RecordError::Stopped => Stopped.into(),
            e => ApiError::field(path(&[FrfRequest::KEYS.segment_points]), e.to_string()),
        })?;
        let (ui, uo) = &request.units;
        // H in SI: the records were read in their units.
        let gain = uo.si / ui.si;
        let bins = c.frequency_hz.len();
        let h: Vec<Option<frf::Value>> = (0..bins).map(|k| c.h(request.estimator, k)).collect();
        let part = |f: fn(frf::Value) -> f64, scale: f64| -> Vec<Option<f64>> {
            h.iter().map(|v| v.map(|v| f(v) * scale)).collect()
        };
        let magnitude = part(frf::Value::magnitude, gain);
        let mag_of = |e: Estimator| -> Vec<Option<f64>> {
            (0..bins)
                .map(|k| c.h(e, k).map(|v| v.magnitude() * gain))
                .collect()
        };
        let by_omega = |power: i32| -> Vec<Option<f64>> {
            c.frequency_hz
                .iter()
                .zip(&magnitude)
                .map(|(f, m)| {
                    let w = TAU * f;
                    let v = (*m)? * w.powi(power);
                    (power >= 0 || w > 0.0).then_some(v)
                })
                .collect()
        };
        // The powers of ω from the output to a displacement, a velocity, an acceleration.
        let powers = request.motion.map(|m| match m {
            Motion::Displacement => [0, 1, 2],
            Motion::Velocity => [-1, 0, 1],
            Motion::Acceleration => [-2, -1, 0],
        });
        let mut warnings = Vec::new();
        if c.segments == 1 {
            warnings.push(
                "one segment: the coherence is 1 at every frequency by construction, whatever \
                 the noise; shorter segments (segment_points) or overlap average several"
                    .to_string(),
            );
        } else {
            let low = incoherent_peaks(&c, &magnitude);
            if !low.is_empty() {
                let named: Vec<String> = low
                    .iter()
                    .take(5)
                    .map(|(f, g)| format!("{} Hz (γ² = {})", short(*f), short(*g)))
                    .collect();
                warnings.push(format!(
                    "coherence below {LOW_COHERENCE} at a peak of the FRF: {}: noise, a \
                     nonlinearity, leakage (a resolution too coarse for the peak) or an \
                     unmeasured input is in it there",
                    named.join(", ")
                ));
            }
        }
        let step = options.segment - options.overlap;
        let used = (c.segments - 1) * step + options.segment;
        if used < request.x.len() {
            warnings.push(format!(
                "the last {} of the {} samples are in no segment (as in scipy)",
                request.x.len() - used,
                request.x.len()
            ));
        }
        if request.motion.is_none() {
            warnings.push(format!(
                "no receptance, mobility or accelerance: they take a force in and a motion \
                 (a displacement, velocity or acceleration) out, got {} ({}) and {} ({})",
                ui.dimension.name(),
                ui.text,
                uo.dimension.name(),
                uo.text
            ));
        }
        Ok(FrfResponse {
            estimator: request.estimator.as_str(),
            sample_rate_hz: fs,
            resolution_hz: fs / options.segment as f64,
            segment_points: options.segment as u64,
            overlap_points: options.overlap as u64,
            segments: c.segments as u64,
            coherence: (0..bins).map(|k| c.coherence(k)).collect(),
            h1_magnitude: mag_of(Estimator::H1),
            h2_magnitude: mag_of(Estimator::H2),
            input_psd: c.gxx.iter().map(|g| g * ui.si * ui.si).collect(),
            output_psd: c.gyy.iter().map(|g| g * uo.si * uo.si).collect(),
            receptance: powers.map(|p| by_omega(p[0])),
            mobility: powers.map(|p| by_omega(p[1])),
            accelerance: powers.map(|p| by_omega(p[2])),
            warnings,
            units: (ui.text.clone(), uo.text.clone()),
            frf: FrfSeries {
                real: part(|v| v.re, gain),
                imag: part(|v| v.im, gain),
                phase_deg: part(frf::Value::phase_deg, 1.0),
                magnitude,
                frequency_hz: c.frequency_hz,
            },
        })
    }

    fn json(answer: FrfResponse, _: crate::api::ctx::Slot) -> Result<Response, ApiError> {
        let floats = 14 * answer.frf.frequency_hz.len();
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &FrfResponse) -> Option<Figure<'_>> {
        fn from(v: &[Option<f64>]) -> &[Option<f64>] {
            v.get(1..).unwrap_or(&[])
        }
        // From the first bin above 0 (a log axis).
        let f = answer.frf.frequency_hz.get(1..)?;
        let (input, output) = (&answer.units.0, &answer.units.1);
        Some(Figure {
            title: format!(
                "FRF ({}): Δf = {} Hz, {} segments",
                answer.estimator.to_uppercase(),
                short(answer.resolution_hz),
                answer.segments
            ),
            x_label: "frequency [Hz]",
            x_log: true,
            panels: vec![
                Panel {
                    y_label: format!("|H| [SI: {output} / {input}]").into(),
                    y_log: true,
                    lines: vec![
                        Line {
                            name: "H1",
                            x: f,
                            y: Values::Optional(from(&answer.h1_magnitude)),
                        },
                        Line {
                            name: "H2",
                            x: f,
                            y: Values::Optional(from(&answer.h2_magnitude)),
                        },
                    ],
                    verticals: Vec::new(),
                    horizontals: Vec::new(),
                },
                Panel::single(
                    "phase [deg]",
                    false,
                    Line {
                        name: "phase",
                        x: f,
                        y: Values::Optional(from(&answer.frf.phase_deg)),
                    },
                ),
                Panel {
                    y_label: "coherence γ²".into(),
                    y_log: false,
                    lines: vec![Line {
                        name: "coherence",
                        x: f,
                        y: Values::Optional(from(&answer.coherence)),
                    }],
                    verticals: Vec::new(),
                    horizontals: vec![(LOW_COHERENCE, format!("{LOW_COHERENCE}"))],
                },
            ],
        })
    }

    fn table(answer: FrfResponse) -> Option<Table> {
        let a = answer;
        Some(Table {
            header: vec![
                "frequency_hz",
                "real",
                "imag",
                "magnitude",
                "phase_deg",
                "coherence",
                "h1_magnitude",
                "h2_magnitude",
                "input_psd",
                "output_psd",
            ],
            columns: vec![
                Cells::Numbers(a.frf.frequency_hz),
                Cells::Optional(a.frf.real),
                Cells::Optional(a.frf.imag),
                Cells::Optional(a.frf.magnitude),
                Cells::Optional(a.frf.phase_deg),
                Cells::Optional(a.coherence),
                Cells::Optional(a.h1_magnitude),
                Cells::Optional(a.h2_magnitude),
                Cells::Numbers(a.input_psd),
                Cells::Numbers(a.output_psd),
            ],
        })
    }
}
