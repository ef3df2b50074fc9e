//! `POST /v1/vibration-severity`: the ISO 10816-3 zone of a velocity reading.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::required_frequency;
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, present, read_columns, schema_fields, show};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::spec::names::name_set;
use crate::solver::severity::{self, Foundation, Group, Zone};
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::{SQRT_2, TAU};
use std::sync::LazyLock;
use utoipa::ToSchema;

name_set!(
    /// The zones.
    SeverityZone,
    "An ISO 10816-3 evaluation zone: A (new), B (long-term), C (limited), D (damage).",
    crate::api::spec::names::strings(Zone::ALL.map(Zone::as_str))
);
name_set!(
    /// The supports.
    FoundationKind,
    "`rigid`: the lowest natural frequency of machine and support at least 25 % above the main excitation frequency; else `flexible`.",
    crate::api::spec::names::strings(Foundation::ALL.map(Foundation::as_str))
);

/// The readings a request may give, one of them.
const READINGS: [&str; 5] = [
    "velocity_rms",
    "velocity_peak",
    "displacement_rms",
    "displacement_peak_to_peak",
    "record",
];

/// A velocity record: times and velocities, linear between the samples.
#[derive(ToSchema)]
pub struct VelocityRecord {
    /// Times, s (numbers, or strings with a unit): at least two, not decreasing, the last
    /// after the first; up to 100,000.
    #[schema(example = json!([0, 0.005, 0.01, 0.015, 0.02]), value_type = Vec<Qty>)]
    pub times: Vec<f64>,
    /// Velocities at those times, m/s (numbers, or strings such as "4 mm/s").
    #[schema(example = json!([0, "6 mm/s", 0, "-6 mm/s", 0]), value_type = Vec<Qty>)]
    pub velocities: Vec<f64>,
}

/// Request of `POST /v1/vibration-severity`: one reading, the machine group and its support.
#[derive(ToSchema)]
#[schema(example = json!({"velocity_rms": "3.2 mm/s", "machine_group": 2, "foundation": "rigid"}))]
pub struct SeverityRequest {
    /// Broadband rms velocity on a bearing housing, m/s; or "3.2 mm/s", "0.12 in/s". Give
    /// exactly one reading (velocity_rms, velocity_peak, displacement_rms,
    /// displacement_peak_to_peak or record). Must be ≥ 0.
    /// Example: `"3.2 mm/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub velocity_rms: Option<f64>,
    /// Peak velocity of a sinusoidal vibration, m/s (rms = peak/√2). Must be ≥ 0.
    /// Example: `"4.5 mm/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub velocity_peak: Option<f64>,
    /// rms displacement of a sinusoidal vibration at `frequency`, m (velocity rms = 2πf·x).
    /// Must be ≥ 0.
    /// Example: `"20 um"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub displacement_rms: Option<f64>,
    /// Peak-to-peak displacement of a sinusoidal vibration at `frequency`, m (velocity rms =
    /// 2πf·x_pp/(2√2)). Must be ≥ 0.
    /// Example: `"2 mil"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub displacement_peak_to_peak: Option<f64>,
    /// A velocity record, whose rms (the mean removed) is the reading.
    #[schema(value_type = Option<VelocityRecord>)]
    pub record: Option<(Vec<f64>, Vec<f64>)>,
    /// The frequency of the vibration, to turn a displacement into a velocity (required with
    /// one); a number is in Hz (or "1500 rpm").
    /// Example: `"25 Hz"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub frequency: Option<f64>,
    /// 1 (large machines, 300 kW – 50 MW, electrical machines of shaft height ≥ 315 mm) or 2
    /// (medium machines, 15 – 300 kW, shaft height 160 – 315 mm).
    #[schema(example = 2, minimum = 1, maximum = 2, value_type = u64)]
    pub machine_group: u64,
    /// `rigid` or `flexible`.
    #[schema(example = "rigid", value_type = FoundationKind)]
    pub foundation: &'static str,
    /// The reading as an rms velocity, mm/s, and the field it came from.
    #[schema(ignore)]
    pub found: (f64, &'static str),
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<SeverityRequest>);
static RECORD_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<VelocityRecord>);

/// The zone boundaries, mm/s rms.
#[derive(Debug, Serialize, ToSchema)]
pub struct Boundaries {
    /// Between zones A and B.
    #[schema(example = 1.4)]
    pub a_b: f64,
    /// Between zones B and C.
    #[schema(example = 2.8)]
    pub b_c: f64,
    /// Between zones C and D.
    #[schema(example = 4.5)]
    pub c_d: f64,
}

/// Response of `POST /v1/vibration-severity`.
#[derive(Debug, Serialize, ToSchema)]
pub struct SeverityResponse {
    /// The zone: `A` … `D` (a value on a boundary belongs to the higher zone).
    #[schema(example = "C", value_type = SeverityZone)]
    pub zone: &'static str,
    /// The reading as a broadband rms velocity, mm/s.
    #[schema(example = 3.2)]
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
    pub margin_to_next_mm_s: Option<f64>,
    /// The machine group, 1 or 2.
    #[schema(example = 2)]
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
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/zone", "zone"),
        ("/velocity_rms_mm_s", "velocity, rms [mm/s]"),
        ("/margin_to_next_mm_s", "margin to the next zone [mm/s]"),
        ("/meaning", "meaning"),
    ];
    const TABLES: bool = false;
    const MIN_BODY_BYTES: usize = crate::api::config::TABLE_MAX_BODY_BYTES;
    type Request = SeverityRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, ctx: &Ctx) -> Option<SeverityRequest> {
        let which = r.one_of(map, "", &READINGS);
        let group = match map.get("machine_group") {
            None | Some(Value::Null) => {
                r.error(
                    "/machine_group",
                    "required: 1 (large machines, 300 kW – 50 MW) or 2 (medium, 15 – 300 kW)",
                );
                None
            }
            Some(_) => r.count(map, "", "machine_group", 1, 2),
        };
        let foundation = match map.get("foundation") {
            Some(Value::String(s)) => Foundation::ALL.into_iter().find(|f| f.as_str() == s),
            _ => None,
        };
        if foundation.is_none() {
            r.error(
                "/foundation",
                format!(
                    "required: \"rigid\" or \"flexible\", got {}",
                    map.get("foundation").map_or("nothing".into(), show)
                ),
            );
        }
        let needs_frequency = matches!(
            which,
            Some("displacement_rms" | "displacement_peak_to_peak")
        );
        let frequency = if needs_frequency || present(map, "frequency") {
            required_frequency(r, map, "", "frequency", false)
        } else {
            None
        };
        if present(map, "frequency") && !needs_frequency && which.is_some() {
            r.error(
                "/frequency",
                "applies with a displacement (to turn it into a velocity)",
            );
        }
        let mut scalar = |key: &str, dim: Dimension| {
            let v = r.quantity(map, "", key, dim)?.si();
            r.check(&format!("/{key}"), v >= 0.0, "must not be negative", v)
                .then_some(v)
        };
        let velocity_rms = scalar("velocity_rms", Dimension::VELOCITY);
        let velocity_peak = scalar("velocity_peak", Dimension::VELOCITY);
        let displacement_rms = scalar("displacement_rms", Dimension::LENGTH);
        let displacement_pp = scalar("displacement_peak_to_peak", Dimension::LENGTH);
        let record = match r.child(map, "", "record", &RECORD_FIELDS) {
            Some(rec) => {
                let (t, v) = read_columns(
                    r,
                    rec,
                    "/record",
                    ("times", Dimension::TIME),
                    ("velocities", Dimension::VELOCITY),
                    ctx.limits.max_table_pairs,
                )?;
                if t.len() < 2 || t[t.len() - 1] <= t[0] {
                    r.error(
                        "/record/times",
                        "needs at least two times, the last after the first",
                    );
                    return None;
                }
                Some((t, v))
            }
            None => None,
        };
        let which = which?;
        let (group, foundation) = (group?, foundation?);
        let si = match which {
            "velocity_rms" => velocity_rms?,
            "velocity_peak" => velocity_peak? / SQRT_2,
            "displacement_rms" => TAU * frequency? * displacement_rms?,
            "displacement_peak_to_peak" => TAU * frequency? * displacement_pp? / (2.0 * SQRT_2),
            _ => {
                let (t, v) = record.as_ref()?;
                severity::record_rms(t, v)
            }
        };
        let reading = READINGS.iter().copied().find(|k| *k == which)?;
        Some(SeverityRequest {
            velocity_rms,
            velocity_peak,
            displacement_rms,
            displacement_peak_to_peak: displacement_pp,
            record,
            frequency,
            machine_group: group,
            foundation: foundation.as_str(),
            found: (si * 1000.0, reading),
        })
    }

    fn cost(request: &SeverityRequest) -> u64 {
        request.record.as_ref().map_or(1, |(t, _)| t.len() as u64)
    }

    type Answer = SeverityResponse;

    fn solve(request: SeverityRequest) -> Result<SeverityResponse, ApiError> {
        let group = if request.machine_group == 1 {
            Group::One
        } else {
            Group::Two
        };
        let foundation = if request.foundation == Foundation::Rigid.as_str() {
            Foundation::Rigid
        } else {
            Foundation::Flexible
        };
        let bounds = severity::boundaries(group, foundation);
        let (v, reading) = request.found;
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
