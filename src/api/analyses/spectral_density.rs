//! `POST /v1/spectral-density`: the PSD of a measured record (Welch), JSON or CSV.

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::Ctx;
use crate::api::inputs::record;
use crate::api::request::body::JsonBody;
use crate::api::request::csv_input::{self, CsvTable};
use crate::api::request::declare::{Column, Samples, Unit, path, request, solver_names};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::body::json_response_sized;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::cancel::Stopped;
use crate::solver::spectral::{self, Bands, Detrend, Window};
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use utoipa::ToSchema;

/// The fewest samples a record may have.
pub const MIN_SAMPLES: usize = 16;

solver_names!(
    /// The band sets.
    BandsName for Bands,
    "Base-10 octave or third-octave bands (IEC 61260-1)."
);

/// An evenly sampled record: its values, and its clock as a sample rate or as the times.
#[request(into = Sampled)]
#[derive(ToSchema)]
pub struct SampledRecord {
    /// The sample rate fs; a number is in Hz (or "10 kHz"). Give it or `times`.
    /// Example: `400`.
    #[field(quantity = FREQUENCY, above = 0, one_of = "clock")]
    pub sample_rate: Option<f64>,
    /// The sample times, s (numbers, or strings with a unit): evenly spaced (each within
    /// 1e-9 of a step of the even grid from the first to the last). Give them or
    /// `sample_rate`.
    #[field(quantity = TIME, limit = max_series_points, one_of = "clock")]
    #[schema(example = json!([0, 0.0025, 0.005]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// The samples, plain numbers in the request's `unit`: at least 16, up to the service's
    /// `MAX_SERIES_POINTS` (1,000,000 unless configured).
    #[field(
        limit = max_series_points,
        required = "the record's samples",
        dimension = json!({"unit_of": path(&[SpectralDensityRequest::KEYS.unit]), "default": "m/s^2"})
    )]
    #[schema(example = json!([0.1683, 0.3734, 0.3137]), value_type = Vec<f64>)]
    pub values: Samples,
}

/// An evenly sampled record as the estimate takes it: its samples (in the request's unit, at
/// least [`MIN_SAMPLES`]) and its sample rate.
pub struct Sampled {
    /// The samples.
    values: Vec<f64>,
    /// fs, Hz (> 0), from `sample_rate` or the times.
    rate: f64,
}

impl SampledRecord {
    /// As many times as values, evenly spaced; enough samples; the rate.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<Sampled> {
        let (k, n) = (Self::KEYS, self.values.0.len());
        if n < MIN_SAMPLES {
            r.error(
                pointer(at, k.values),
                format!("needs at least {MIN_SAMPLES} samples for a spectrum, got {n}"),
            );
            return None;
        }
        let times = self.times.as_ref().map(|t| t.0.as_slice());
        let rate = record::clock(r, (at, k.times), self.sample_rate, times, n)?;
        Some(Sampled {
            values: self.values.0,
            rate,
        })
    }
}

/// Request of `POST /v1/spectral-density`. Also accepted as a `text/csv` body with a header
/// row: `time [s],acceleration [g]` (a time column, evenly sampled, then the values, their
/// unit in brackets or parentheses), or the values alone (`acceleration [g]`) with
/// `sample_rate` in the query; the other fields in the query string.
#[request(into = SpectralDensityInput)]
#[derive(ToSchema)]
#[schema(example = json!({
    "record": {"sample_rate": 400,
               "values": [0.1683, 0.3734, 0.3137, 0.5029, 0.0508, -0.549, -0.3733, -0.2732, -0.1997, 0.4544, 0.6081, 0.1545, 0.0726, -0.2205, -0.6934, -0.311, 0.1548, 0.1704, 0.5115, 0.5262, -0.1683, -0.3734, -0.3137, -0.5029, -0.0508, 0.549, 0.3733, 0.2732, 0.1997, -0.4544, -0.6081, -0.1545, -0.0726, 0.2205, 0.6934, 0.311, -0.1548, -0.1704, -0.5115, -0.5262, 0.1683, 0.3734, 0.3137, 0.5029, 0.0508, -0.549, -0.3733, -0.2732, -0.1997, 0.4544, 0.6081, 0.1545, 0.0726, -0.2205, -0.6934, -0.311, 0.1548, 0.1704, 0.5115, 0.5262, -0.1683, -0.3734, -0.3137, -0.5029]},
    "unit": "g",
    "bands": "third_octave"
}))]
pub struct SpectralDensityRequest {
    /// The measured record, evenly sampled.
    #[field(
        required = "{\"sample_rate\": …, \"values\": […]} or {\"times\": […], \"values\": […]}"
    )]
    pub record: Sampled,
    /// The unit of the values: any unit of the service's (`"m/s^2"`, `"g"` — standard
    /// gravity —, `"mm/s"`, `"um"`, `"MPa"`, `"N"`, `"%"`); the density is answered in SI and
    /// in this unit squared per Hz.
    #[field(default = "m/s^2")]
    #[schema(example = "g", value_type = Option<String>)]
    pub unit: Unit,
    /// N, the samples of a segment: from 4 to the record's length. Default: the power of two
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
    /// Band levels: `octave` or `third_octave` (base-10 centres); none when left out.
    #[schema(example = "third_octave", value_type = Option<BandsName>)]
    pub bands: Option<Bands>,
}

/// A spectral-density request as its estimate takes it: the record, its unit, and Welch's
/// plan for it (a segment within the record, the samples shared, the segments).
pub struct SpectralDensityInput {
    record: Sampled,
    unit: Unit,
    options: spectral::Options,
    segments: usize,
    bands: Option<Bands>,
}

impl SpectralDensityRequest {
    /// A segment within the record, a unit that is not an angle or a rate, and work within
    /// the limit.
    fn validate(self, r: &mut Reader, _: &str, ctx: &Ctx) -> Option<SpectralDensityInput> {
        let k = Self::KEYS;
        let n = self.record.values.len();
        let values_at = path(&[k.record, SampledRecord::KEYS.values]);
        if !record::measured(
            r,
            (&path(&[k.unit]), &self.unit),
            (&values_at, &self.record.values),
        ) {
            return None;
        }
        let (segment_at, overlap_at) = (path(&[k.segment_points]), path(&[k.overlap]));
        let (options, segments) = record::segments(
            r,
            (&segment_at, &overlap_at),
            n,
            (self.segment_points, self.overlap),
            (self.window, self.detrend),
            ctx,
        )?;
        Some(SpectralDensityInput {
            record: self.record,
            unit: self.unit,
            options,
            segments,
            bands: self.bands,
        })
    }
}

/// The 90 % confidence factors of each PSD value.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Confidence {
    /// ν/χ²₀.₉₅(ν): the true density is above G·lower with 95 % confidence.
    #[schema(example = 0.66)]
    #[unit("1")]
    pub lower: f64,
    /// ν/χ²₀.₀₅(ν): the true density is below G·upper with 95 % confidence.
    #[schema(example = 1.75)]
    #[unit("1")]
    pub upper: f64,
}

/// The one-sided PSD.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct PsdSeries {
    /// f_k = k·fs/N, Hz, from 0 to fs/2.
    #[schema(example = json!([0, 25, 50]))]
    #[unit("Hz")]
    pub frequency_hz: Vec<f64>,
    /// G_k in SI² per Hz ((m/s²)²/Hz for an acceleration).
    #[schema(example = json!([0.0, 1.2, 45.0]))]
    #[unit("{/unit}^2/Hz")]
    pub density: Vec<f64>,
    /// G_k in the request's unit² per Hz (g²/Hz for a record in g).
    #[schema(example = json!([0.0, 1.2e-2, 0.47]))]
    #[unit("{/unit|given}^2/Hz")]
    pub density_in_unit: Vec<f64>,
}

/// Band levels, base-10 centres (IEC 61260-1), the bands wholly inside (Δf/2, fs/2].
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BandSeries {
    /// Exact centres: 1000·10^(k/10) Hz (third octaves) or 1000·10^(3k/10) (octaves).
    #[schema(example = json!([15.85, 19.95, 25.12]))]
    #[unit("Hz")]
    pub center_hz: Vec<f64>,
    /// Lower edges: centre·10^(−1/20) or 10^(−3/20), Hz.
    #[schema(example = json!([14.13, 17.78, 22.39]))]
    #[unit("Hz")]
    pub lower_hz: Vec<f64>,
    /// Upper edges: centre·10^(1/20) or 10^(3/20), Hz.
    #[schema(example = json!([17.78, 22.39, 28.18]))]
    #[unit("Hz")]
    pub upper_hz: Vec<f64>,
    /// The band's rms in SI: √(Σ G_k·|bin k ∩ band|), each bin a rectangle of width Δf
    /// centred on f_k, a bin cut by an edge counted by its part inside.
    #[schema(example = json!([0.02, 0.05, 1.1]))]
    #[unit("{/unit}")]
    pub rms: Vec<f64>,
    /// The same in the request's unit.
    #[schema(example = json!([0.002, 0.005, 0.11]))]
    #[unit("{/unit|given}")]
    pub rms_in_unit: Vec<f64>,
}

/// Response of `POST /v1/spectral-density`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SpectralDensityResponse {
    /// fs, Hz.
    #[schema(example = 400.0)]
    #[unit("Hz")]
    pub sample_rate_hz: f64,
    /// Δf = fs/N, Hz.
    #[schema(example = 25.0)]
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
    /// S, the segments averaged: ⌊(n − overlap_points)/(N − overlap_points)⌋.
    #[schema(example = 7)]
    #[unit("1")]
    pub segments: u64,
    /// The samples at the record's end that no segment reaches (scipy leaves them out too).
    #[schema(example = 0)]
    #[unit("1")]
    pub samples_unused: u64,
    /// ν = 2S (the overlap's correlation ignored: conservative).
    #[schema(example = 14)]
    #[unit("1")]
    pub degrees_of_freedom: u64,
    /// The 90 % confidence factors on each value of the density.
    pub confidence_90: Confidence,
    /// The unit of the values, as given.
    #[schema(example = "g")]
    pub unit: String,
    /// The rms of the record with the detrend applied to the whole record, SI.
    #[schema(example = 3.6)]
    #[unit("{/unit}")]
    pub rms: f64,
    /// The same in the request's unit.
    #[schema(example = 0.37)]
    #[unit("{/unit|given}")]
    pub rms_in_unit: f64,
    /// √(Σ G_k·Δf), SI: the rms the PSD holds (equal to `rms` for a rectangular window, one
    /// segment or no overlap with no detrend; a window's edges and the detrend of each
    /// segment make it differ).
    #[schema(example = 3.5)]
    #[unit("{/unit}")]
    pub rms_from_psd: f64,
    /// The same in the request's unit.
    #[schema(example = 0.36)]
    #[unit("{/unit|given}")]
    pub rms_from_psd_in_unit: f64,
    /// The PSD.
    pub psd: PsdSeries,
    /// With `bands`: each band's rms; else `null`.
    pub bands: Option<BandSeries>,
    /// What to know before using the result: bands narrower than the resolution (their levels
    /// are shares of one or two bins), samples no segment reaches. Empty when there is
    /// nothing to say.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// For the figure: each band's mean density (rms²/width, the unit²/Hz) at its centre.
    #[serde(skip)]
    #[schema(ignore)]
    #[unit("{/unit|given}^2/Hz")]
    pub band_density: Vec<f64>,
}

/// The power spectral density of a measured record (Welch).
///
/// An evenly sampled record (a sample rate or its times, JSON or a `text/csv` body) cut into
/// overlapping segments, each detrended, windowed and transformed; the one-sided PSD is the
/// mean of their periodograms, exactly as `scipy.signal.welch(values, fs, window,
/// nperseg, noverlap, detrend, scaling="density")` computes it. With the resolution, the
/// degrees of freedom and the 90 % confidence factors, the record's rms beside the PSD's, the
/// density in SI and in the request's unit (g²/Hz for a record in g), and octave or
/// third-octave band levels.
#[utoipa::path(
    post,
    path = "/v1/spectral-density",
    tag = "analyses",
    request_body(content(
        (SpectralDensityRequest = "application/json"),
        (String = "text/csv", example = "time [s],acceleration [g]\n0,0.1683\n0.0025,0.3734\n...")
    )),
    responses(
        (status = 200, description = "The PSD with its resolution, segments, degrees of freedom, confidence factors, rms and band levels. With `Accept: text/csv` (or `format=csv`): the PSD as CSV; with `Accept: image/svg+xml` (or `format=svg`): the PSD on log-log axes.",
         content((SpectralDensityResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn spectral_density(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<SpectralDensity>(body).await
}

/// `/v1/spectral-density`.
pub struct SpectralDensity;

/// A `text/csv` body as the JSON request: a time column (or none, with `sample_rate` in the
/// query) and one column of values, whose header's unit becomes `unit`.
fn from_csv(
    bytes: &[u8],
    max_rows: usize,
    mut fields: Map<String, Value>,
) -> Result<Value, ApiError> {
    let (k, rk) = (SpectralDensityRequest::KEYS, SampledRecord::KEYS);
    let at = |key: &str| path(&[k.record, key]);
    // The header decides the columns; it is read first, for the cells' pointers.
    let timed = csv_input::first_column(bytes).is_some_and(|c| record::is_time(&c));
    let names = if timed {
        [rk.times, rk.values]
    } else {
        [rk.values, rk.values]
    };
    let table: CsvTable =
        csv_input::parse(bytes, max_rows, |j| at(names.get(j).copied().unwrap_or("")))?;
    let width = if timed { 2 } else { 1 };
    if table.header.len() != width {
        return Err(ApiError::field(
            path(&[k.record]),
            format!(
                "line 1: a record is {} column{}, got {}",
                if timed {
                    "a time column and one of values: 2"
                } else {
                    "one column of values (after a time column, if any): 1"
                },
                if timed { "s" } else { "" },
                table.header.len()
            ),
        ));
    }
    // The query may give the record's sample rate (`record.sample_rate=500`), nothing else
    // of it.
    let mut record = match fields.remove(k.record) {
        None => Map::new(),
        Some(Value::Object(given)) if given.keys().all(|key| key == rk.sample_rate) => given,
        Some(_) => {
            return Err(ApiError::field(
                path(&[k.record]),
                format!(
                    "its {} and {} are given by the CSV body: leave them out of the query                      (record.{} may be given there)",
                    rk.times, rk.values, rk.sample_rate
                ),
            ));
        }
    };
    if timed {
        let unit = table.header[0].1.as_deref();
        record.insert(
            rk.times.into(),
            csv_input::column_json(&table.columns[0], unit, Dimension::TIME, 0, &at(rk.times))?,
        );
    }
    let (values, unit) = (&table.columns[width - 1], &table.header[width - 1].1);
    if let Some(unit) = unit {
        if fields.contains_key(k.unit) {
            return Err(ApiError::field(
                path(&[k.unit]),
                format!("given by the CSV header ({unit:?}): leave it out of the query"),
            ));
        }
        fields.insert(k.unit.into(), Value::from(unit.as_str()));
    }
    record.insert(
        rk.values.into(),
        Value::Array(values.iter().map(|&v| Value::from(v)).collect()),
    );
    fields.insert(k.record.into(), Value::Object(record));
    Ok(Value::Object(fields))
}

impl Analysis for SpectralDensity {
    const NAME: &'static str = "spectral-density";
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M", "L"],
        fields: &[SpectralDensityRequest::KEYS.bands],
        why: "the bands' centres are IEC 61260's base-10 frequencies in Hz (1000·10^(k/10)): \
              with `bands`, which bands there are and their levels follow the mass and the \
              length, not the time",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/rms", "rms [SI]"),
        ("/rms_from_psd", "rms from the PSD [SI]"),
        ("/resolution_hz", "resolution [Hz]"),
        ("/segments", "segments"),
        ("/degrees_of_freedom", "degrees of freedom"),
    ];
    const TABLES: bool = true;
    const MIN_BODY_BYTES: usize = crate::api::config::RECORD_MAX_BODY_BYTES;
    const FROM_CSV: Option<csv_input::FromCsv> = Some(from_csv);
    const CSV_ROWS: fn(&crate::api::config::Limits) -> usize = |l| l.max_series_points as usize;
    type Request = SpectralDensityRequest;

    fn cost(request: &SpectralDensityInput) -> u64 {
        (request.record.values.len() as u64).saturating_add(
            (request.segments as u64).saturating_mul(request.options.segment as u64),
        )
    }

    type Answer = SpectralDensityResponse;

    fn solve(request: SpectralDensityInput) -> Result<SpectralDensityResponse, ApiError> {
        let (options, segments) = (request.options, request.segments);
        let (segment, overlap) = (options.segment, options.overlap);
        let fs = request.record.rate;
        let x = &request.record.values;
        let psd = spectral::welch(x, fs, &options).map_err(|e| match e {
            spectral::RecordError::Stopped => Stopped.into(),
            e => ApiError::field(
                path(&[SpectralDensityRequest::KEYS.segment_points]),
                e.to_string(),
            ),
        })?;
        let si = request.unit.si;
        let resolution = fs / segment as f64;
        let dof = 2 * segments as u64;
        let (lower, upper) = spectral::confidence_90(dof as f64);
        let rms = spectral::detrended_rms(x, options.detrend);
        let from_psd = spectral::rms_from_psd(&psd.density, resolution);
        let bands = request.bands.map(|kind| {
            let levels = spectral::band_levels(&psd.density, resolution, fs, kind);
            BandSeries {
                center_hz: levels.iter().map(|b| b.center_hz).collect(),
                lower_hz: levels.iter().map(|b| b.lower_hz).collect(),
                upper_hz: levels.iter().map(|b| b.upper_hz).collect(),
                rms: levels.iter().map(|b| b.rms * si).collect(),
                rms_in_unit: levels.iter().map(|b| b.rms).collect(),
            }
        });
        let step = segment - overlap;
        let used = (segments - 1) * step + segment;
        let mut warnings = Vec::new();
        if let Some(b) = &bands
            && let Some(last) = (0..b.center_hz.len())
                .rev()
                .find(|&i| b.upper_hz[i] - b.lower_hz[i] < resolution)
        {
            warnings.push(format!(
                "the bands up to {} Hz are narrower than the resolution ({} Hz): their levels \
                 are shares of one or two bins, not resolved; longer segments (segment_points) \
                 resolve them",
                short(b.center_hz[last]),
                short(resolution)
            ));
        }
        if used < x.len() {
            warnings.push(format!(
                "the last {} of the {} samples are in no segment and not in the PSD (as in \
                 scipy); a segment_points or overlap that divides the record uses them all",
                x.len() - used,
                x.len()
            ));
        }
        Ok(SpectralDensityResponse {
            sample_rate_hz: fs,
            resolution_hz: resolution,
            segment_points: segment as u64,
            overlap_points: overlap as u64,
            segments: segments as u64,
            samples_unused: (x.len() - used) as u64,
            degrees_of_freedom: dof,
            confidence_90: Confidence { lower, upper },
            unit: request.unit.text,
            rms: rms * si,
            rms_in_unit: rms,
            rms_from_psd: from_psd * si,
            rms_from_psd_in_unit: from_psd,
            psd: PsdSeries {
                frequency_hz: psd.frequency_hz,
                density: psd.density.iter().map(|g| g * si * si).collect(),
                density_in_unit: psd.density,
            },
            band_density: bands.as_ref().map_or_else(Vec::new, |b| {
                (0..b.center_hz.len())
                    .map(|i| b.rms_in_unit[i].powi(2) / (b.upper_hz[i] - b.lower_hz[i]))
                    .collect()
            }),
            bands,
            warnings,
        })
    }

    fn json(
        answer: SpectralDensityResponse,
        _: crate::api::ctx::Slot,
    ) -> Result<Response, ApiError> {
        let floats = 3 * answer.psd.frequency_hz.len();
        json_response_sized(&answer, floats)
    }

    fn figure(answer: &SpectralDensityResponse) -> Option<Figure<'_>> {
        // From the first bin above 0 (a log axis), in the request's unit.
        let (f, g) = (
            &answer.psd.frequency_hz[1..],
            &answer.psd.density_in_unit[1..],
        );
        let mut lines = vec![Line {
            name: "density",
            x: f,
            y: Values::Numbers(g),
        }];
        if let Some(b) = &answer.bands {
            lines.push(Line {
                name: "band level (rms²/bandwidth)",
                x: &b.center_hz,
                y: Values::Numbers(&answer.band_density),
            });
        }
        Some(Figure {
            title: format!(
                "PSD (Welch): {} {} rms, Δf = {} Hz, {} segments",
                short(answer.rms_in_unit),
                answer.unit,
                short(answer.resolution_hz),
                answer.segments
            ),
            x_label: "frequency [Hz]",
            x_log: true,
            panels: vec![Panel {
                y_label: format!("PSD [{}²/Hz]", answer.unit).into(),
                y_log: true,
                lines,
                verticals: Vec::new(),
                horizontals: Vec::new(),
            }],
        })
    }

    fn table(answer: SpectralDensityResponse) -> Option<Table> {
        Some(Table {
            header: vec!["frequency_hz", "density", "density_in_unit"],
            columns: vec![
                Cells::Numbers(answer.psd.frequency_hz),
                Cells::Numbers(answer.psd.density),
                Cells::Numbers(answer.psd.density_in_unit),
            ],
        })
    }
}
