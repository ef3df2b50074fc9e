//! `POST /v1/identify`: natural frequency and damping from a measured record (JSON or CSV).

use crate::api::analysis::{self, Analysis};
use crate::api::request::body::JsonBody;
use crate::api::request::csv_input::{self, CsvTable};
use crate::api::request::declare::{
    Column, Degrees, Named, Names, check_pairs, path, request, takes_only,
};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::request::schema::Qty;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::api::{ctx::Ctx, response::body::json_response_sized};
use crate::solver::identify::{self, FitError, Identified};
use crate::units::Dimension;
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// A measured record.
///
/// | type | fields |
/// | --- | --- |
/// | `free_decay` | `times`, `values` (displacement, velocity or acceleration; an offset is fitted) |
/// | `frequency_response` | `frequencies`, `amplitudes`, optionally `phases` (lags, degrees) |
#[request(into = Recorded)]
#[derive(ToSchema)]
pub struct RecordInput {
    /// `free_decay` or `frequency_response`.
    #[schema(example = "free_decay", value_type = RecordKind)]
    pub r#type: RecordKind,
    /// Times of a free decay, s (numbers, or strings with a unit): increasing, unevenly spaced
    /// allowed; at least 8 and two cycles; up to 100,000.
    #[field(quantity = TIME, limit = max_table_pairs)]
    #[schema(example = json!([0, 0.01, 0.02]), value_type = Option<Vec<Qty>>, inline)]
    pub times: Option<Column>,
    /// The decaying signal at those times: displacement, velocity or acceleration, in any one
    /// unit (numbers, or strings such as "0.3 mm/s").
    #[field(quantity = DIMENSIONLESS, limit = max_table_pairs, dimension = json!("unit"), record)]
    #[schema(example = json!([0.003, 0.0021, -0.0004]), value_type = Option<Vec<Qty>>, inline)]
    pub values: Option<Column>,
    /// Frequencies of a measured FRF, Hz (numbers, or strings with a unit): increasing; at
    /// least 8.
    #[field(quantity = FREQUENCY, limit = max_table_pairs)]
    #[schema(example = json!([70, 80, 90]), value_type = Option<Vec<Qty>>, inline)]
    pub frequencies: Option<Column>,
    /// Its amplitudes, in any one unit (a receptance in m/N, an accelerance, a ratio).
    #[field(quantity = DIMENSIONLESS, limit = max_table_pairs, dimension = json!("unit"), record)]
    #[schema(example = json!([0.0015, 0.0031, 0.0014]), value_type = Option<Vec<Qty>>, inline)]
    pub amplitudes: Option<Column>,
    /// Its phase lags, degrees (a number is in degrees; or "1.2 rad"); optional.
    #[schema(example = json!([20, 90, 160]), value_type = Option<Vec<Qty>>, inline)]
    pub phases: Option<Vec<Degrees>>,
}

/// A record as the fit takes it: its data, one kind, whole, and the unit its values were
/// given in (what a plot labels them with).
pub struct Recorded {
    measured: Measured,
    shown_in: (f64, Option<String>),
}

/// The kinds of record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "RecordType",
    description = "`free_decay`: a ring-down against time; `frequency_response`: a measured FRF."
)]
pub enum RecordKind {
    FreeDecay,
    FrequencyResponse,
}

/// The methods an answer may come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "IdentifyMethod",
    description = "How the answer was found: a least-squares fit of the free decay or of the SDOF receptance, or the half-power bandwidth alone."
)]
pub enum Method {
    /// A least-squares fit of the free decay.
    FreeDecayFit,
    /// A least-squares fit of the SDOF receptance.
    FrequencyResponseFit,
    /// The half-power bandwidth alone.
    HalfPowerBandwidth,
}

/// The fields of each kind, for the spec (`x-variants` on `RecordInput`).
pub fn variants() -> serde_json::Value {
    crate::api::request::declare::variants(RecordKind::takes)
}

impl RecordKind {
    /// The columns a record of this kind takes (the abscissa first).
    pub(crate) fn takes(self) -> &'static [&'static str] {
        const K: RecordInputKeys = RecordInput::KEYS;
        match self {
            RecordKind::FreeDecay => &[K.times, K.values],
            RecordKind::FrequencyResponse => &[K.frequencies, K.amplitudes, K.phases],
        }
    }
}

impl RecordInput {
    /// The columns of its kind, as many in each, at least 8, the abscissa increasing (an
    /// FRF's from above 0, its amplitudes magnitudes).
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<Recorded> {
        let (kind, k) = (self.r#type, Self::KEYS);
        let takes = kind.takes();
        // An FRF's phases may be left out.
        let ok = takes_only(
            r,
            at,
            (kind.name(), takes, &[k.phases]),
            &self.given(),
            |_| "required for a table: an array of numbers (or strings with a unit)".to_string(),
        );
        let free = kind == RecordKind::FreeDecay;
        let (x_name, y_name) = (takes[0], takes[1]);
        let (x, y) = if free {
            (&self.times, &self.values)
        } else {
            (&self.frequencies, &self.amplitudes)
        };
        let (Some(Column(x, _)), Some(Column(y, _)), true) = (x.as_ref(), y.as_ref(), ok) else {
            // `takes_only` has said what is missing.
            return None;
        };
        if !check_pairs(r, at, (x_name, x), (y_name, y)) {
            return None;
        }
        if !free && let Some(i) = y.iter().position(|a| *a < 0.0) {
            return r.refused(
                pointer(&pointer(at, y_name), &i.to_string()),
                format!(
                    "must not be negative, got {}: an amplitude is a magnitude (give the sign \
                     as a phase of 180°)",
                    num(y[i])
                ),
            );
        }
        let phases: Option<Vec<f64>> = self
            .phases
            .as_ref()
            .map(|p| p.iter().map(|d| d.0).collect());
        if let Some(p) = &phases
            && p.len() != x.len()
        {
            return r.refused(
                pointer(at, k.phases),
                format!(
                    "must have as many values as frequencies ({}), got {}",
                    x.len(),
                    p.len()
                ),
            );
        }
        if x.len() < 8 {
            return r.refused(
                pointer(at, x_name),
                format!("needs at least 8 points to fit, got {}", x.len()),
            );
        }
        if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
            return r.refused(
                pointer(&pointer(at, x_name), &(i + 1).to_string()),
                format!(
                    "{x_name} must increase: {} after {}",
                    num(x[i + 1]),
                    num(x[i])
                ),
            );
        }
        if !free && x[0] <= 0.0 {
            return r.refused(
                pointer(&pointer(at, x_name), "0"),
                format!("must be greater than 0, got {}", num(x[0])),
            );
        }
        let shown_in = match kind {
            RecordKind::FreeDecay => self.values.as_ref(),
            RecordKind::FrequencyResponse => self.amplitudes.as_ref(),
        }
        .map_or((1.0, None), Column::as_given);
        let measured = if free {
            Measured::Decay(x.clone(), y.clone())
        } else {
            Measured::Response(x.clone(), y.clone(), phases)
        };
        Some(Recorded { measured, shown_in })
    }
}

/// Request of `POST /v1/identify`. Also accepted as a `text/csv` body with a header row,
/// the first column `time` or `frequency` (a unit in brackets: `time [ms]`,
/// `velocity (mm/s)`), then the values (and, for an FRF, `phase`); the other fields (`mass`)
/// in the query string.
#[request]
#[derive(ToSchema)]
#[schema(example = json!({
    "record": {"type": "free_decay",
               "times": [0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.14, 0.16, 0.18, 0.2, 0.22, 0.24, 0.26, 0.28, 0.3, 0.32, 0.34, 0.36, 0.38, 0.4, 0.42, 0.44, 0.46, 0.48, 0.5],
               "values": [1.0, 0.577, -0.2972, -0.8986, -0.7507, -0.0009, 0.7219, 0.8339, 0.267, -0.4949, -0.8282, -0.4791, 0.2447, 0.7438, 0.6226, 0.0021, -0.5971, -0.691, -0.2224, 0.4088, 0.6859, 0.3978, -0.2015, -0.6156, -0.5163, -0.0029]},
    "mass": "2 kg"
}))]
pub struct IdentifyRequest {
    /// The measured record.
    #[field(
        required = "{\"type\": \"free_decay\", \"times\": […], \"values\": […]} or {\"type\": \"frequency_response\", \"frequencies\": […], \"amplitudes\": […]}"
    )]
    pub record: Recorded,
    /// The system's mass, kg (or "2 kg"); with it the answer gives k and c.
    /// Example: `"2 kg"`.
    #[field(quantity = MASS, above = 0)]
    pub mass: Option<f64>,
}

/// A record's data by kind, as read.
pub enum Measured {
    /// A free decay: times, s, and values.
    Decay(Vec<f64>, Vec<f64>),
    /// A frequency response: frequencies, Hz, amplitudes, and phase lags in degrees if given.
    Response(Vec<f64>, Vec<f64>, Option<Vec<f64>>),
}

/// Standard errors of the fit, from its covariance (`null` when the record leaves too few
/// degrees of freedom, or for the half-power estimate).
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct StandardErrors {
    /// Of the natural frequency, Hz.
    #[schema(example = 0.0004)]
    #[unit("Hz")]
    pub natural_frequency_hz: Option<f64>,
    /// Of ζ.
    #[schema(example = 0.00002)]
    #[unit("1")]
    pub damping_ratio: Option<f64>,
    /// Of the damped natural frequency, Hz.
    #[schema(example = 0.0004)]
    #[unit("Hz")]
    pub damped_natural_frequency_hz: Option<f64>,
    /// Of the logarithmic decrement.
    #[schema(example = 0.0001)]
    #[unit("1")]
    pub log_decrement: Option<f64>,
}

/// How well the model fits the record.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FitQuality {
    /// √(Σ residual²/n), in the record's SI unit (values given with a unit are converted;
    /// bare numbers stay as given).
    #[schema(example = 0.0012)]
    #[unit("{/record/values}")]
    pub rms_residual: f64,
    /// 1 − Σ residual²/Σ (y − ȳ)²; `null` for a constant record.
    #[schema(example = 0.9999)]
    #[unit("1")]
    pub r_squared: Option<f64>,
    /// The points fitted.
    #[schema(example = 21)]
    #[unit("1")]
    pub points_used: u64,
}

/// The half-power estimate of an FRF.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct HalfPower {
    /// The peak's frequency, Hz.
    #[schema(example = 80.0)]
    #[unit("Hz")]
    pub natural_frequency_hz: f64,
    /// (f₂ − f₁)/(2·fn).
    #[schema(example = 0.04)]
    #[unit("1")]
    pub damping_ratio: f64,
}

/// The system with the mass given.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct IdentifiedSystem {
    /// m, kg.
    #[schema(example = 2.0)]
    #[unit("kg")]
    pub mass: f64,
    /// k = m·ωn², N/m.
    #[schema(example = 1974.0)]
    #[unit("N/m")]
    pub stiffness: f64,
    /// c = 2ζ·√(k·m), N·s/m.
    #[schema(example = 2.5)]
    #[unit("N*s/m")]
    pub damping: f64,
}

/// Response of `POST /v1/identify`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct IdentifyResponse {
    /// fn, Hz.
    #[schema(example = 5.0)]
    #[unit("Hz")]
    pub natural_frequency_hz: f64,
    /// ζ.
    #[schema(example = 0.02)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// fd = fn·√(1 − ζ²), Hz; `null` for ζ ≥ 1.
    #[schema(example = 4.999)]
    #[unit("Hz")]
    pub damped_natural_frequency_hz: Option<f64>,
    /// δ = 2πζ/√(1 − ζ²); `null` for ζ ≥ 1.
    #[schema(example = 0.1257)]
    #[unit("1")]
    pub log_decrement: Option<f64>,
    /// Standard errors of the four.
    pub standard_errors: StandardErrors,
    /// The fit's residual, R² and points.
    pub fit: FitQuality,
    /// `free_decay_fit`, `frequency_response_fit` or `half_power_bandwidth`.
    #[schema(example = "free_decay_fit", value_type = Method)]
    pub method: &'static str,
    /// Why that method.
    #[schema(
        example = "a least-squares fit of the exact damped free response, started from the zero crossings and the log decrement of the peaks"
    )]
    pub method_reason: String,
    /// For an FRF, the half-power estimate (the fit's start); `null` for a free decay or when
    /// the half-power points are outside the record.
    pub half_power: Option<HalfPower>,
    /// What to know before using the result: a poor fit (R² below 0.9), a value the record
    /// does not determine (a standard error over half of it), a record that grows (negative
    /// damping). Empty when there is nothing to say. A record the model explains less than
    /// half of (R² < 0.5) is refused instead.
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// With `mass`: k and c, ready for the other analyses' `system`; else `null`.
    pub system: Option<IdentifiedSystem>,
    /// For the table and the figure: x, the record, the model.
    #[serde(skip)]
    #[schema(ignore)]
    pub curves: (bool, Vec<f64>, Vec<f64>, Vec<f64>),
    /// For the figure: one of the unit the record was given in (SI), and its name, when every
    /// value named the same one (`"0.3 mm"`, a CSV header's `[mm]`).
    #[serde(skip)]
    #[schema(ignore)]
    pub shown_in: (f64, Option<String>),
}

/// System identification from measured data.
///
/// Natural frequency and damping from a free decay (a least-squares fit of the exact damped
/// free response with an offset, uneven sampling allowed) or from a measured frequency response
/// (half-power bandwidth, then a least-squares fit of the SDOF receptance), with standard
/// errors from the fit's covariance, R², and with a `mass` the stiffness and damping. The
/// record comes as JSON arrays or as a `text/csv` body (a header row; other fields in the
/// query).
#[utoipa::path(
    post,
    path = "/v1/identify",
    tag = "analyses",
    request_body(content(
        (IdentifyRequest = "application/json"),
        (String = "text/csv", example = "time [s],displacement [mm]\n0,3.0\n0.01,2.1\n...")
    )),
    responses(
        (status = 200, description = "fn, ζ, fd, δ with standard errors, the fit's quality, the method, and with a mass k and c. With `Accept: text/csv` (or `format=csv`): the record, the fitted model and the residual; with `Accept: image/svg+xml` (or `format=svg`): the fit drawn over the data.",
         content((IdentifyResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn identify(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<Identify>(body).await
}

/// `/v1/identify`.
pub struct Identify;

/// What the first column of a CSV says the record is.
fn csv_kind(name: &str) -> Option<RecordKind> {
    match name {
        "time" | "t" | "time_s" | "seconds" | "sec" => Some(RecordKind::FreeDecay),
        "frequency" | "freq" | "f" | "frequency_hz" | "hz" => Some(RecordKind::FrequencyResponse),
        _ => None,
    }
}

/// The pointer of the record, and of one of its fields.
fn at_record(key: &str) -> String {
    let record = path(&[IdentifyRequest::KEYS.record]);
    if key.is_empty() {
        record
    } else {
        pointer(&record, key).into()
    }
}

/// A `text/csv` body as the JSON request.
fn from_csv(
    bytes: &[u8],
    max_rows: usize,
    mut fields: Map<String, Value>,
) -> Result<Value, ApiError> {
    // The header decides the fields; it is read first, for the cells' pointers.
    let name = csv_input::first_column(bytes).unwrap_or_default();
    let kind = csv_kind(&name).unwrap_or(RecordKind::FreeDecay);
    let names = kind.takes();
    let table: CsvTable = csv_input::parse(bytes, max_rows, |j| {
        at_record(names.get(j).copied().unwrap_or(""))
    })?;
    let (column0, unit0) = &table.header[0];
    if csv_kind(column0).is_none() {
        return Err(ApiError::field(
            at_record(""),
            format!(
                "line 1, column 1: the first column must be time (a free decay) or frequency (a \
                 frequency response), got {column0:?}"
            ),
        ));
    }
    let most = names.len();
    if table.header.len() < 2 || table.header.len() > most {
        return Err(ApiError::field(
            at_record(""),
            format!(
                "line 1: a {} table has {} columns ({}), got {}",
                kind.name(),
                if most == 2 { "2" } else { "2 or 3" },
                names[..most].join(", "),
                table.header.len()
            ),
        ));
    }
    if fields.contains_key(IdentifyRequest::KEYS.record) {
        return Err(ApiError::field(
            at_record(""),
            "given by the CSV body: leave it out of the query",
        ));
    }
    let mut record = Map::new();
    record.insert(RecordInput::KEYS.r#type.into(), Value::from(kind.name()));
    for (j, values) in table.columns.iter().enumerate() {
        let unit = if j == 0 { unit0 } else { &table.header[j].1 };
        let dim = match (j, kind) {
            (0, RecordKind::FreeDecay) => Dimension::TIME,
            (0, RecordKind::FrequencyResponse) => Dimension::FREQUENCY,
            (2, _) => Dimension::ANGLE,
            _ => Dimension::DIMENSIONLESS,
        };
        let field = at_record(names[j]);
        let column = if dim == Dimension::ANGLE {
            // Phases are read in degrees: the column's unit, if any, is applied per degree.
            match unit.as_deref() {
                None => csv_input::column_json(values, None, dim, j, &field)?,
                Some(u) => degrees_column(values, u, j, &field)?,
            }
        } else if let (1, Some(u)) = (j, unit.as_deref()) {
            // The record's values with their unit, as `"3.1 mm"` would be given: the answer's
            // plot shows them in it. The unit is checked once first, with the header's line.
            csv_input::column_json(&values[..values.len().min(1)], Some(u), dim, j, &field)?;
            Value::Array(
                values
                    .iter()
                    .map(|v| Value::from(format!("{v:e} {u}")))
                    .collect(),
            )
        } else {
            csv_input::column_json(values, unit.as_deref(), dim, j, &field)?
        };
        record.insert(names[j].into(), column);
    }
    fields.insert(IdentifyRequest::KEYS.record.into(), Value::Object(record));
    Ok(Value::Object(fields))
}

/// A CSV column of phase lags whose header gives a unit (`phase [rad]`): the degrees each
/// cell reads as with that unit, the unit read once.
fn degrees_column(values: &[f64], unit: &str, j: usize, field: &str) -> Result<Value, ApiError> {
    let Value::Array(radians) =
        csv_input::column_json(values, Some(unit), Dimension::ANGLE, j, field)?
    else {
        return Ok(Value::Array(Vec::new()));
    };
    Ok(Value::Array(
        radians
            .iter()
            .map(|r| Value::from(r.as_f64().unwrap_or(f64::NAN).to_degrees()))
            .collect(),
    ))
}

impl Analysis for Identify {
    const NAME: &'static str = "identify";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/natural_frequency_hz", "natural frequency [Hz]"),
        (
            "/standard_errors/natural_frequency_hz",
            "± natural frequency [Hz]",
        ),
        ("/damping_ratio", "damping ratio ζ"),
        ("/standard_errors/damping_ratio", "± damping ratio"),
        ("/system/stiffness", "stiffness k [N/m]"),
        ("/system/damping", "damping c [N·s/m]"),
        ("/fit/r_squared", "R²"),
        ("/method", "method"),
    ];
    const TABLES: bool = true;
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    const FROM_CSV: Option<csv_input::FromCsv> = Some(from_csv);
    type Request = IdentifyRequest;

    fn cost(request: &IdentifyRequest) -> u64 {
        let n = match &request.record.measured {
            Measured::Decay(x, _) | Measured::Response(x, ..) => x.len() as u64,
        };
        n.saturating_mul(identify::MAX_ITERATIONS as u64 / 10)
    }

    type Answer = IdentifyResponse;

    fn solve(request: IdentifyRequest) -> Result<IdentifyResponse, ApiError> {
        let model = if matches!(request.record.measured, Measured::Decay(..)) {
            "a free vibration of one mode"
        } else {
            "the frequency response of one mode"
        };
        let refuse = |e: FitError, at: &str| match e {
            FitError::TooShort { crossings } => ApiError::field(
                at,
                format!(
                    "the record crosses its mean {crossings} times (about {} cycles): a fit needs \
                     at least two cycles (four crossings); record longer",
                    crossings / 2
                ),
            ),
            FitError::NotOscillating(why) | FitError::NoFit(why) => ApiError::field(
                at_record(""),
                format!("the record cannot be fitted as {model}: {why}"),
            ),
            FitError::Unexplained { r_squared } => ApiError::field(
                at_record(""),
                format!(
                    "the record is not {model}: the best fit explains R² = {r_squared:.3} of its \
                     variance (at least {} is needed); it is noise, several modes or another \
                     signal, and no fn or ζ describes it",
                    identify::MIN_R_SQUARED
                ),
            ),
        };
        let shown_in = request.record.shown_in;
        let (fit, method, reason, half, curves) = match request.record.measured {
            Measured::Decay(t, y) => {
                let fit = identify::free_decay(&t, &y)
                    .map_err(|e| refuse(e, &at_record(RecordInput::KEYS.times)))?;
                let model = identify::decay_curve(&t, &y, &fit);
                (
                    fit,
                    Method::FreeDecayFit.name(),
                    "a least-squares fit of the exact damped free response with an offset, \
                     started from the zero crossings and the log decrement of the peaks"
                        .to_string(),
                    None,
                    (false, t, y, model),
                )
            }
            Measured::Response(f, a, phases) => {
                let phases = phases.as_deref();
                match identify::frequency_response(&f, &a, phases) {
                    Ok((fit, half)) => {
                        let g = fit_gain(&f, &a, &fit);
                        let model = f
                            .iter()
                            .map(|x| {
                                let (re, im) =
                                    identify::receptance(g, fit.omega_n, fit.zeta, TAU * x);
                                re.hypot(im)
                            })
                            .collect();
                        let reason = format!(
                            "a least-squares fit of the SDOF receptance to the {}, started from the \
                             half-power bandwidth",
                            if phases.is_some() {
                                "complex values (amplitudes and phases)"
                            } else {
                                "amplitudes (no phases given)"
                            }
                        );
                        (
                            fit,
                            Method::FrequencyResponseFit.name(),
                            reason,
                            half,
                            (true, f, a, model),
                        )
                    }
                    Err(e) => match identify::half_power(&f, &a) {
                        Some((fp, z)) if z > 0.0 => {
                            let fit = Identified {
                                omega_n: TAU * fp,
                                zeta: z,
                                errors: [f64::NAN; 4],
                                rms_residual: f64::NAN,
                                r_squared: f64::NAN,
                                points: f.len(),
                            };
                            let why = match e {
                                FitError::NoFit(w) | FitError::NotOscillating(w) => w.to_string(),
                                FitError::TooShort { .. } => "too short".to_string(),
                                FitError::Unexplained { r_squared } => {
                                    format!("the fit explains only R² = {r_squared:.3}")
                                }
                            };
                            (
                                fit,
                                Method::HalfPowerBandwidth.name(),
                                format!("the half-power bandwidth alone: {why}"),
                                Some((fp, z)),
                                (true, f.clone(), a, vec![f64::NAN; f.len()]),
                            )
                        }
                        _ => return Err(refuse(e, &at_record(RecordInput::KEYS.frequencies))),
                    },
                }
            }
        };
        let warnings = identify::judge(&fit).map_err(|e| refuse(e, &at_record("")))?;
        let finite = |v: f64| v.is_finite().then_some(v);
        let under = fit.zeta < 1.0;
        let rms = if fit.rms_residual.is_finite() {
            fit.rms_residual
        } else {
            0.0
        };
        Ok(IdentifyResponse {
            natural_frequency_hz: fit.omega_n / TAU,
            damping_ratio: fit.zeta,
            damped_natural_frequency_hz: under.then(|| fit.omega_d() / TAU),
            log_decrement: under.then(|| fit.log_decrement()),
            standard_errors: StandardErrors {
                natural_frequency_hz: finite(fit.errors[0]),
                damping_ratio: finite(fit.errors[1]),
                damped_natural_frequency_hz: finite(fit.errors[2]).filter(|_| under),
                log_decrement: finite(fit.errors[3]).filter(|_| under),
            },
            fit: FitQuality {
                rms_residual: rms,
                r_squared: finite(fit.r_squared),
                points_used: fit.points as u64,
            },
            method,
            method_reason: reason,
            half_power: half.map(|(fp, z)| HalfPower {
                natural_frequency_hz: fp,
                damping_ratio: z,
            }),
            warnings,
            system: request.mass.map(|m| {
                let k = m * fit.omega_n * fit.omega_n;
                IdentifiedSystem {
                    mass: m,
                    stiffness: k,
                    damping: 2.0 * fit.zeta * (k * m).sqrt(),
                }
            }),
            curves,
            shown_in,
        })
    }

    fn json(answer: IdentifyResponse, _: crate::api::ctx::Slot) -> Result<Response, ApiError> {
        json_response_sized(&answer, 16)
    }

    fn figure(answer: &IdentifyResponse) -> Option<Figure<'_>> {
        let (frf, x, data, model) = &answer.curves;
        let (by, unit) = &answer.shown_in;
        let name = if *frf { "amplitude" } else { "record" };
        Some(Figure {
            title: format!(
                "Identified: fn = {} Hz, ζ = {} ({})",
                short(answer.natural_frequency_hz),
                short(answer.damping_ratio),
                answer.method.replace('_', " ")
            ),
            x_label: if *frf { "frequency [Hz]" } else { "time [s]" },
            x_log: false,
            panels: vec![Panel {
                y_label: match unit {
                    Some(unit) => format!("{name} [{unit}]").into(),
                    None => name.into(),
                },
                y_log: false,
                lines: vec![
                    Line {
                        name: "measured",
                        x,
                        y: Values::Divided {
                            values: data,
                            by: *by,
                            points: true,
                        },
                    },
                    Line {
                        name: "fitted",
                        x,
                        y: Values::Divided {
                            values: model,
                            by: *by,
                            points: false,
                        },
                    },
                ],
                verticals: if *frf {
                    vec![(
                        answer.natural_frequency_hz,
                        format!("fn {} Hz", short(answer.natural_frequency_hz)),
                    )]
                } else {
                    Vec::new()
                },
                horizontals: Vec::new(),
            }],
        })
    }

    fn table(answer: IdentifyResponse) -> Option<Table> {
        let (frf, x, data, model) = answer.curves;
        let residual = data.iter().zip(&model).map(|(d, m)| d - m).collect();
        Some(Table {
            header: if frf {
                vec!["frequency_hz", "measured", "fitted", "residual"]
            } else {
                vec!["time_s", "measured", "fitted", "residual"]
            },
            columns: vec![
                Cells::Numbers(x),
                Cells::Numbers(data),
                Cells::Numbers(model),
                Cells::Numbers(residual),
            ],
        })
    }
}

/// The receptance's gain G that matches the fit to the amplitudes (least squares, for the
/// plotted curve).
fn fit_gain(f: &[f64], a: &[f64], fit: &Identified) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (x, y) in f.iter().zip(a) {
        let (re, im) = identify::receptance(1.0, fit.omega_n, fit.zeta, TAU * x);
        let m = re.hypot(im);
        num += m * y;
        den += m * m;
    }
    if den > 0.0 { num / den } else { 0.0 }
}
