//! `POST /v1/amplitude-conversions`: one amplitude of a sinusoidal vibration in every form.
//!
//! The request type is documented and read as one struct: the reader fills it, the answer
//! uses it (the shape every analysis is moving to).

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::required_frequency;
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, schema_fields};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::spec::names::name_set;
use crate::solver::harmonic::{
    ACCELERATION_REFERENCE, Kinematic, Measure, VELOCITY_REFERENCE, level_db, sinusoid_peaks,
};
use crate::units::{Dimension, STANDARD_GRAVITY};
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

name_set!(
    /// How an amplitude is stated.
    AmplitudeMeasure,
    "How the amplitude of a sinusoid is stated: its peak, peak to peak (2 × peak) or rms (peak/√2).",
    crate::api::spec::names::strings(Measure::ALL.map(Measure::as_str))
);

/// Request of `POST /v1/amplitude-conversions`: one amplitude of x = X·sin(Ωt) and Ω.
#[derive(ToSchema)]
#[schema(example = json!({"frequency": "50 Hz", "velocity": "4.5 mm/s", "measure": "rms"}))]
pub struct AmplitudeConversionRequest {
    /// Frequency of the vibration; a number is in Hz (or "3000 rpm"). Must be > 0.
    /// Example: `"50 Hz"`.
    #[schema(value_type = Qty, inline)]
    frequency: f64,
    /// A displacement amplitude, m; or "25 um", "1 mil". Give exactly one of displacement,
    /// velocity, acceleration. Must be ≥ 0.
    /// Example: `"0.02 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    displacement: Option<f64>,
    /// A velocity amplitude, m/s; or "4.5 mm/s", "0.2 in/s".
    /// Example: `"4.5 mm/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    velocity: Option<f64>,
    /// An acceleration amplitude, m/s²; or "0.5 g".
    /// Example: `"0.5 g"`.
    #[schema(value_type = Option<Qty>, inline)]
    acceleration: Option<f64>,
    /// How the given amplitude is stated: `peak` (the default), `peak_to_peak` or `rms`.
    #[schema(value_type = Option<AmplitudeMeasure>)]
    measure: Measure,
}

static REQUEST_FIELDS: LazyLock<Vec<String>> =
    LazyLock::new(schema_fields::<AmplitudeConversionRequest>);

/// One amplitude in its three measures.
#[derive(Debug, Serialize, ToSchema)]
pub struct Measures {
    /// The peak, in the unit of its quantity (SI, or g for `acceleration_g`).
    #[schema(example = 0.006_364)]
    pub peak: f64,
    /// Peak to peak, 2 × peak.
    #[schema(example = 0.012_728)]
    pub peak_to_peak: f64,
    /// Root mean square, peak/√2.
    #[schema(example = 0.0045)]
    pub rms: f64,
}

impl Measures {
    fn of(peak: f64) -> Measures {
        Measures {
            peak,
            peak_to_peak: Measure::PeakToPeak.of_peak(peak),
            rms: Measure::Rms.of_peak(peak),
        }
    }
}

/// Response of `POST /v1/amplitude-conversions`.
#[derive(Debug, Serialize, ToSchema)]
pub struct AmplitudeConversionResponse {
    /// The frequency, Hz.
    #[schema(example = 50.0)]
    pub frequency_hz: f64,
    /// Displacement X, m.
    pub displacement: Measures,
    /// Velocity Ω·X, m/s.
    pub velocity: Measures,
    /// Acceleration Ω²·X, m/s².
    pub acceleration: Measures,
    /// The acceleration in standard gravities (9.80665 m/s²).
    pub acceleration_g: Measures,
    /// Velocity level of the rms value, dB re 1e-9 m/s (ISO 1683); `null` for a zero
    /// amplitude.
    #[schema(example = 133.06)]
    pub velocity_db: Option<f64>,
    /// Acceleration level of the rms value, dB re 1e-6 m/s² (ISO 1683); `null` for a zero
    /// amplitude.
    #[schema(example = 123.03)]
    pub acceleration_db: Option<f64>,
}

/// The amplitudes of a sinusoidal vibration from any one of them.
///
/// Displacement, velocity and acceleration of x = X·sin(Ωt) (V = Ω·X, A = Ω²·X), each as peak,
/// peak to peak and rms, the acceleration in g too, and the ISO 1683 levels in dB: what a
/// velocity reading on a machine (mm/s rms) means as a displacement, and the other way round.
#[utoipa::path(
    post,
    path = "/v1/amplitude-conversions",
    tag = "analyses",
    request_body(content = AmplitudeConversionRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The three amplitudes in every measure, and the levels.",
         body = AmplitudeConversionResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn amplitude_conversions(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<AmplitudeConversions>(body).await
}

/// `/v1/amplitude-conversions`.
pub struct AmplitudeConversions;

const GIVEN: [&str; 3] = ["displacement", "velocity", "acceleration"];

impl Analysis for AmplitudeConversions {
    const NAME: &'static str = "amplitude-conversions";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/displacement/peak", "displacement, peak [m]"),
        ("/velocity/rms", "velocity, rms [m/s]"),
        ("/acceleration_g/peak", "acceleration, peak [g]"),
        ("/velocity_db", "velocity level [dB re 1e-9 m/s]"),
    ];
    const TABLES: bool = false;
    type Request = AmplitudeConversionRequest;

    fn fields() -> &'static [String] {
        &REQUEST_FIELDS
    }

    fn read(
        r: &mut Reader,
        map: &Map<String, Value>,
        _: &Ctx,
    ) -> Option<AmplitudeConversionRequest> {
        let frequency = required_frequency(r, map, "", "frequency", false);
        let measure = match map.get("measure") {
            None | Some(Value::Null) => Some(Measure::Peak),
            Some(Value::String(m)) => Measure::ALL.into_iter().find(|n| n.as_str() == m),
            Some(_) => None,
        };
        if measure.is_none() {
            r.error(
                "/measure",
                format!(
                    "expected \"peak\", \"peak_to_peak\" or \"rms\", got {}",
                    crate::api::request::input::show(&map["measure"])
                ),
            );
        }
        let amplitude = |r: &mut Reader, key: &str, dimension: Dimension| {
            let value = r.quantity(map, "", key, dimension)?.si();
            r.check(
                &format!("/{key}"),
                value >= 0.0,
                "must not be negative",
                value,
            )
            .then_some(value)
        };
        // Every field read (and its errors recorded) before any is found missing.
        let which = r.one_of(map, "", &GIVEN);
        let displacement = amplitude(r, "displacement", Dimension::LENGTH);
        let velocity = amplitude(r, "velocity", Dimension::VELOCITY);
        let acceleration = amplitude(r, "acceleration", Dimension::ACCELERATION);
        which?;
        Some(AmplitudeConversionRequest {
            frequency: frequency?,
            displacement,
            velocity,
            acceleration,
            measure: measure?,
        })
    }

    fn cost(_: &AmplitudeConversionRequest) -> u64 {
        1
    }

    type Answer = AmplitudeConversionResponse;

    fn solve(request: AmplitudeConversionRequest) -> Result<AmplitudeConversionResponse, ApiError> {
        // The one amplitude given (the reader has checked that there is exactly one).
        let given = [
            (Kinematic::Displacement, request.displacement),
            (Kinematic::Velocity, request.velocity),
            (Kinematic::Acceleration, request.acceleration),
        ]
        .into_iter()
        .find_map(|(which, value)| Some((which, value?)));
        let Some((which, value)) = given else {
            return Err(ApiError::field(
                "",
                format!("give one of: {}", GIVEN.join(", ")),
            ));
        };
        let omega = TAU * request.frequency;
        let [x, v, a] = sinusoid_peaks(omega, which, request.measure.peak_of(value));
        Ok(AmplitudeConversionResponse {
            frequency_hz: request.frequency,
            displacement: Measures::of(x),
            velocity: Measures::of(v),
            acceleration: Measures::of(a),
            acceleration_g: Measures::of(a / STANDARD_GRAVITY),
            velocity_db: level_db(Measure::Rms.of_peak(v), VELOCITY_REFERENCE),
            acceleration_db: level_db(Measure::Rms.of_peak(a), ACCELERATION_REFERENCE),
        })
    }
}
