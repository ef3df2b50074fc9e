//! `POST /v1/vibration-severity`: the ISO 10816-3 zone of a velocity reading.

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::Ctx;
use crate::api::inputs::named::name_set;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Column, check_pairs};
use crate::api::request::declare::{path, request, solver_names};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::severity::{self, Foundation, Group, Zone};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::{SQRT_2, TAU};
use utoipa::ToSchema;

name_set!(
    /// The zones.
    SeverityZone,
    "An ISO 10816-3 evaluation zone: A (new), B (long-term), C (limited), D (damage).",
    crate::api::inputs::named::strings(Zone::ALL.map(Zone::as_str))
);
solver_names!(
    /// The supports.
    FoundationKind for Foundation,
    "`rigid`: the lowest natural frequency of machine and support at least 25 % above the main excitation frequency; else `flexible`."
);

/// A velocity record: times and velocities, linear between the samples.
#[request(validate)]
#[derive(ToSchema)]
pub struct VelocityRecord {
    /// Times, s (numbers, or strings with a unit): at least two, not decreasing, the last
    /// after the first; up to 100,000.
    #[field(quantity = TIME, limit = max_table_pairs)]
    #[schema(example = json!([0, 0.005, 0.01, 0.015, 0.02]), value_type = Vec<Qty>)]
    pub times: Column,
    /// Velocities at those times, m/s (numbers, or strings such as "4 mm/s").
    #[field(quantity = VELOCITY, limit = max_table_pairs, record)]
    #[schema(example = json!([0, "6 mm/s", 0, "-6 mm/s", 0]), value_type = Vec<Qty>)]
    pub velocities: Column,
}

impl VelocityRecord {
    /// Pairs of (time, velocity); two times at least, the last after the first.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (t, v) = (&self.times.0, &self.velocities.0);
        if !check_pairs(r, at, (Self::KEYS.times, t), (Self::KEYS.velocities, v)) {
            return;
        }
        if t.len() < 2 || t[t.len() - 1] <= t[0] {
            r.error(
                pointer(at, Self::KEYS.times),
                "needs at least two times, the last after the first",
            );
        }
    }
}

/// Request of `POST /v1/vibration-severity`: one reading, the machine group and its support.
#[request(into = SeverityInput, one_of(reading = Reading), check(frequency_with_displacement: frequency, displacement_rms, displacement_peak_to_peak))]
#[derive(ToSchema)]
#[schema(example = json!({"velocity_rms": "3.2 mm/s", "machine_group": 2, "foundation": "rigid"}))]
pub struct SeverityRequest {
    /// Broadband rms velocity on a bearing housing, m/s; or "3.2 mm/s", "0.12 in/s". Give
    /// exactly one reading (velocity_rms, velocity_peak, displacement_rms,
    /// displacement_peak_to_peak or record).
    /// Example: `"3.2 mm/s"`.
    #[field(quantity = VELOCITY, min = 0, one_of = "reading")]
    pub velocity_rms: Option<f64>,
    /// Peak velocity of a sinusoidal vibration, m/s (rms = peak/√2).
    /// Example: `"4.5 mm/s"`.
    #[field(quantity = VELOCITY, min = 0, one_of = "reading")]
    pub velocity_peak: Option<f64>,
    /// rms displacement of a sinusoidal vibration at `frequency`, m (velocity rms = 2πf·x).
    /// Example: `"20 um"`.
    #[field(quantity = LENGTH, min = 0, one_of = "reading")]
    pub displacement_rms: Option<f64>,
    /// Peak-to-peak displacement of a sinusoidal vibration at `frequency`, m (velocity rms =
    /// 2πf·x_pp/(2√2)).
    /// Example: `"2 mil"`.
    #[field(quantity = LENGTH, min = 0, one_of = "reading")]
    pub displacement_peak_to_peak: Option<f64>,
    /// A velocity record, whose rms (the mean removed) is the reading.
    #[field(one_of = "reading")]
    pub record: Option<VelocityRecord>,
    /// The frequency of the vibration, to turn a displacement into a velocity (required with
    /// one); a number is in Hz (or "1500 rpm").
    /// Example: `"25 Hz"`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub frequency: Option<f64>,
    /// 1 (large machines, 300 kW – 50 MW, electrical machines of shaft height ≥ 315 mm) or 2
    /// (medium machines, 15 – 300 kW, shaft height 160 – 315 mm).
    #[field(
        min = 1,
        max = 2,
        required = "1 (large machines, 300 kW – 50 MW) or 2 (medium, 15 – 300 kW)"
    )]
    #[schema(example = 2, value_type = u64)]
    pub machine_group: u64,
    /// `rigid` or `flexible`.
    #[schema(example = "rigid", value_type = FoundationKind)]
    pub foundation: Foundation,
}

/// A severity request as its answer takes it: the request, and its reading as an rms
/// velocity with the field it came from.
pub struct SeverityInput {
    request: SeverityRequest,
    /// The reading as an rms velocity, mm/s.
    velocity_rms_mm_s: f64,
    /// The field it came from.
    reading: &'static str,
}

impl SeverityRequest {
    /// A frequency with a displacement, and only with one.
    fn frequency_with_displacement(
        r: &mut Reader,
        _: &str,
        frequency: &Option<f64>,
        displacement_rms: &Option<f64>,
        displacement_peak_to_peak: &Option<f64>,
    ) {
        let displacement = displacement_rms.is_some() || displacement_peak_to_peak.is_some();
        let here = path(&[Self::KEYS.frequency]);
        if displacement && frequency.is_none() {
            r.error(
                here,
                "required: a frequency (a number is in Hz; or \"3600 rpm\")",
            );
        } else if frequency.is_some() && !displacement {
            r.error(
                here,
                "applies with a displacement (to turn it into a velocity)",
            );
        }
    }

    /// The reading as an rms velocity (a displacement with its frequency, which
    /// `frequency_with_displacement` has made sure of).
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<SeverityInput> {
        let k = Self::KEYS;
        let mut w = || {
            let f = self.frequency;
            if f.is_none() {
                r.error(
                    path(&[k.frequency]),
                    "required: a frequency (a number is in Hz; or \"3600 rpm\")",
                );
            }
            f.map(|f| TAU * f)
        };
        let (v, reading) = match &self.reading {
            Reading::VelocityRms(v) => (*v, k.velocity_rms),
            Reading::VelocityPeak(v) => (v / SQRT_2, k.velocity_peak),
            Reading::DisplacementRms(x) => (w()? * x, k.displacement_rms),
            Reading::DisplacementPeakToPeak(x) => {
                (w()? * x / (2.0 * SQRT_2), k.displacement_peak_to_peak)
            }
            Reading::Record(rec) => (
                severity::record_rms(&rec.times.0, &rec.velocities.0),
                k.record,
            ),
        };
        Some(SeverityInput {
            request: self,
            velocity_rms_mm_s: v * 1000.0,
            reading,
        })
    }
}

/// The zone boundaries, mm/s rms.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Boundaries {
    /// Between zones A and B.
    #[schema(example = 1.4)]
    #[unit("mm/s")]
    pub a_b: f64,
    /// Between zones B and C.
    #[schema(example = 2.8)]
    #[unit("mm/s")]
    pub b_c: f64,
    /// Between zones C and D.
    #[schema(example = 4.5)]
    #[unit("mm/s")]
    pub c_d: f64,
}

/// Response of `POST /v1/vibration-severity`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SeverityResponse {
    /// The zone: `A` … `D` (a value on a boundary belongs to the higher zone).
    #[schema(example = "C", value_type = SeverityZone)]
    pub zone: &'static str,
    /// The reading as a broadband rms velocity, mm/s.
    #[schema(example = 3.2)]
    #[unit("mm/s")]
    pub velocity_rms_mm_s: f64,
    /// Which reading it came from: `velocity_rms`, `velocity_peak`, `displacement_rms`,
    /// `displacement_peak_to_peak` or `record`.
    #[schema(example = "velocity_rms")]
    pub reading: &'static str,
    /// The boundaries for this group and support, mm/s rms.
    pub boundaries_mm_s: Boundaries,
    /// What the zone means for the machine.
    #[schema(
        example = "Zone C: normally unsatisfactory for long-term continuous operation; the machine may run for a limited period until remedial action can be taken."
    )]
    pub meaning: &'static str,
    /// How far below the next boundary the reading is, mm/s; `null` in zone D.
    #[schema(example = 1.3)]
    #[unit("mm/s")]
    pub margin_to_next_mm_s: Option<f64>,
    /// The machine group, 1 or 2.
    #[schema(example = 2)]
    #[unit("1")]
    pub machine_group: u64,
    /// The support.
    #[schema(example = "rigid", value_type = FoundationKind)]
    pub foundation: &'static str,
    /// The edition whose boundary values are used.
    #[schema(example = "ISO 10816-3:2009, Annex A (Tables A.1, A.2: rms velocity, 10-1000 Hz)")]
    pub standard: &'static str,
}

/// Vibration severity: the ISO 10816-3 zone of a reading.
///
/// The evaluation zone A–D of a broadband rms velocity measured on a bearing housing of an
/// industrial machine (15 kW – 50 MW, 120 – 15,000 r/min), for machine group 1 or 2 on a rigid
/// or flexible support, with the boundaries of ISO 10816-3:2009 Annex A. A peak velocity, a
/// displacement at a frequency (a sinusoid), or a velocity record (its rms, the mean removed)
/// are turned into that rms velocity first. The displacement boundaries of the standard (for
/// low-speed machines) are not used: a displacement is judged by the velocity it is.
#[utoipa::path(
    post,
    path = "/v1/vibration-severity",
    tag = "analyses",
    request_body(content = SeverityRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The zone, the boundaries, the margin and what the zone means.",
         body = SeverityResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn vibration_severity(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<VibrationSeverity>(body).await
}

/// `/v1/vibration-severity`.
pub struct VibrationSeverity;

impl Analysis for VibrationSeverity {
    const NAME: &'static str = "vibration-severity";
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M"],
        fields: &[],
        why: "ISO 10816-3's zone boundaries are velocities in mm/s: the zone, the boundaries \
              and the margin are read against them",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/zone", "zone"),
        ("/velocity_rms_mm_s", "velocity, rms [mm/s]"),
        ("/margin_to_next_mm_s", "margin to the next zone [mm/s]"),
        ("/meaning", "meaning"),
    ];
    const TABLES: bool = false;
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = SeverityRequest;

    fn cost(input: &SeverityInput) -> u64 {
        match &input.request.reading {
            Reading::Record(rec) => rec.times.0.len() as u64,
            _ => 1,
        }
    }

    type Answer = SeverityResponse;

    fn solve(input: SeverityInput) -> Result<SeverityResponse, ApiError> {
        let (v, reading, request) = (input.velocity_rms_mm_s, input.reading, input.request);
        let group = if request.machine_group == 1 {
            Group::One
        } else {
            Group::Two
        };
        let foundation = request.foundation;
        let bounds = severity::boundaries(group, foundation);
        let (zone, margin) = severity::zone(v, bounds);
        Ok(SeverityResponse {
            zone: zone.as_str(),
            velocity_rms_mm_s: v,
            reading,
            boundaries_mm_s: Boundaries {
                a_b: bounds[0],
                b_c: bounds[1],
                c_d: bounds[2],
            },
            meaning: zone.meaning(),
            margin_to_next_mm_s: margin,
            machine_group: request.machine_group,
            foundation: foundation.as_str(),
            standard: severity::STANDARD,
        })
    }
}
