//! `POST /v1/field-balancing`: a rotor balanced in place by the influence-coefficient method.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::grades::{grade_list, grade_name, parse_grade, text_of};
use crate::api::inputs::sweep::required_frequency;
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields, show};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::balancing::field::{self, polar_lag, polar_mass};
use crate::solver::balancing::iso_permissible_unbalance;
use crate::solver::divided::C;
use crate::units::{Dimension, Quantity};
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// A vibration reading at a sensor.
#[derive(ToSchema)]
pub struct BalanceReading {
    /// Amplitude of displacement, velocity or acceleration ("50 um", "4 mm/s", "0.3 g"), or
    /// a bare number in whatever unit the instrument shows; the same quantity in every reading
    /// of a request. Must be ≥ 0 (> 0 for the initial reading).
    /// Example: `"4.2 mm/s"`.
    #[schema(value_type = Qty, inline)]
    pub amplitude: f64,
    /// Phase lag, degrees (a number is in degrees; or "1.2 rad"), from the once-per-revolution mark to the positive
    /// peak of the vibration at the sensor, as a tachometer-referenced analyser shows it.
    /// Example: `40`.
    #[schema(value_type = Qty, inline)]
    pub phase: f64,
    /// amplitude·e^{−i·phase}.
    #[schema(ignore)]
    pub phasor: C,
}

/// The initial run: one reading (one plane), or `[sensor 1, sensor 2]` (two planes).
#[derive(ToSchema)]
#[serde(untagged)]
pub enum BalanceInitial {
    /// One plane.
    One(BalanceReading),
    /// Two planes: at sensor 1, at sensor 2.
    Two(Vec<BalanceReading>),
}

/// The runs with a trial: one reading (one plane), or `[[sensor 1, sensor 2] with trial 1,
/// [sensor 1, sensor 2] with trial 2]` (two planes).
#[derive(ToSchema)]
#[serde(untagged)]
pub enum BalanceWithTrial {
    /// One plane.
    One(BalanceReading),
    /// Two planes.
    Two(Vec<Vec<BalanceReading>>),
}

/// A mass at an angle on the rotor.
#[derive(ToSchema)]
pub struct TrialMass {
    /// The mass, kg; or "10 g". Must be > 0.
    /// Example: `"10 g"`.
    #[schema(value_type = Qty, inline)]
    pub mass: f64,
    /// Its angle from the reference mark **in the direction of rotation**, degrees (a number
    /// is in degrees; or "0.5 rad").
    /// Example: `0`.
    #[schema(value_type = Qty, inline)]
    pub angle: f64,
    /// Its radius, m (or "150 mm"); optional. Needed for the unbalance in kg·m and a grade check.
    /// Example: `"150 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub radius: Option<f64>,
    /// mass·e^{i·angle}, kg.
    #[schema(ignore)]
    pub phasor: C,
}

static READING_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BalanceReading>);
static MASS_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<TrialMass>);

/// Request of `POST /v1/field-balancing`.
///
/// One plane: `initial` (a reading), `trial` (a mass), `with_trial` (a reading). Two planes:
/// `initial` (the readings at sensors 1 and 2), `trials` (the trial in plane 1, in plane 2),
/// `with_trial` (`[[sensor 1, sensor 2] with trial 1], [[…] with trial 2]]`).
#[derive(ToSchema)]
#[schema(example = json!({
    "initial": {"amplitude": "6.2 mm/s", "phase": 40},
    "trial": {"mass": "20 g", "angle": 0, "radius": "150 mm"},
    "with_trial": {"amplitude": "3.9 mm/s", "phase": 115},
    "positions": 8
}))]
pub struct FieldBalancingRequest {
    /// 1 (default) or 2 correction planes.
    #[schema(example = 1, minimum = 1, maximum = 2, value_type = Option<u64>)]
    pub planes: u64,
    /// The reading before any trial: one reading (one plane), or `[sensor 1, sensor 2]`.
    pub initial: BalanceInitial,
    /// The trial mass (one plane).
    pub trial: Option<TrialMass>,
    /// The trial masses, `[in plane 1, in plane 2]` (two planes), each run alone.
    #[schema(example = json!([{"mass": "10 g", "angle": 0}, {"mass": "10 g", "angle": 90}]))]
    pub trials: Option<Vec<TrialMass>>,
    /// The reading with the trial (one plane), or `[[sensor 1, sensor 2] with trial 1,
    /// [sensor 1, sensor 2] with trial 2]`.
    pub with_trial: BalanceWithTrial,
    /// Correct only at N equally spaced positions (holes, blades), position k at k·360/N
    /// degrees from the mark with rotation, k = 0 … N−1: each correction is split onto the two
    /// nearest. 3 to 3600.
    #[schema(example = 8, minimum = 3, maximum = 3600, value_type = Option<u64>)]
    pub positions: Option<u64>,
    /// Radius of the corrections, m (default: the trials'); their masses scale as
    /// trial radius / correction radius.
    /// Example: `"120 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub correction_radius: Option<f64>,
    /// Rotor mass, kg, for the grade check (with `frequency` and `balance_grade`).
    /// Example: `"250 kg"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub rotor_mass: Option<f64>,
    /// Service speed, for the grade check; a number is in Hz (or "1480 rpm").
    /// Example: `"1480 rpm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub frequency: Option<f64>,
    /// An ISO 21940-11 grade to judge the unbalance found against (e.g. "G6.3").
    #[schema(example = "G6.3", value_type = Option<crate::api::inputs::grades::Grade>)]
    pub balance_grade: Option<f64>,
    /// The SI unit of the readings (`None`: bare numbers), found while reading.
    /// The run's phasors, as the solver takes them (one plane or two, whole).
    #[schema(ignore)]
    pub run: field::Run,
    #[schema(ignore)]
    pub unit: Option<&'static str>,
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<FieldBalancingRequest>);

/// An influence coefficient: how much the reading moves per kg of trial at the trial's radius.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct Coefficient {
    /// |H|, in the readings' SI unit (`reading_unit`) per kg.
    #[schema(example = 0.13)]
    pub amplitude_per_kg: f64,
    /// The lag of the response to a mass at the mark, degrees in [0, 360): a mass at angle θ
    /// adds a reading lagging by phase_deg − θ (H = amplitude_per_kg·e^{−i·phase_deg}).
    #[schema(example = 60.0)]
    pub phase_deg: f64,
}

impl Coefficient {
    fn of(h: C) -> Coefficient {
        let (amplitude_per_kg, phase_deg) = polar_lag(h);
        Coefficient {
            amplitude_per_kg,
            phase_deg,
        }
    }
}

/// The influence coefficients: one (one plane), or the 2×2 matrix `[[sensor 1 ← plane 1,
/// sensor 1 ← plane 2], [sensor 2 ← plane 1, sensor 2 ← plane 2]]`.
#[derive(Debug, Serialize, ToSchema)]
#[serde(untagged)]
pub enum Influence {
    /// One plane.
    One(Coefficient),
    /// Two planes.
    Two([[Coefficient; 2]; 2]),
}

/// A share of a correction at one of the fixed positions.
#[derive(Debug, Serialize, ToSchema)]
pub struct SplitMass {
    /// The position k (0 … N−1).
    #[schema(example = 1)]
    pub position: u64,
    /// Its angle, k·360/N degrees with rotation.
    #[schema(example = 45.0)]
    pub angle_deg: f64,
    /// The mass there, kg.
    #[schema(example = 0.012)]
    pub mass: f64,
}

/// The correction in one plane.
#[derive(Debug, Serialize, ToSchema)]
pub struct Correction {
    /// The plane, 1 or 2.
    #[schema(example = 1)]
    pub plane: u64,
    /// The correction mass, kg, at the correction radius.
    #[schema(example = 0.0253)]
    pub mass: f64,
    /// Where to put it: degrees from the mark with rotation, in [0, 360).
    #[schema(example = 233.0)]
    pub angle_deg: f64,
    /// mass × radius, kg·m (the unbalance it cancels); `null` without a radius.
    #[schema(example = 0.0038)]
    pub unbalance: Option<f64>,
    /// With `positions`: the mass split onto the two nearest positions; else `null`.
    pub split: Option<Vec<SplitMass>>,
}

/// The unbalance found, against an ISO 21940-11 grade.
#[derive(Debug, Serialize, ToSchema)]
pub struct FieldGradeCheck {
    /// The grade.
    #[schema(example = "G6.3", value_type = crate::api::inputs::grades::Grade)]
    pub grade: String,
    /// U_per = G·m_r/Ω for the rotor, kg·m (for two planes, half in each, for a rotor
    /// symmetric about its centre of mass).
    #[schema(example = 0.0102)]
    pub permissible_unbalance: f64,
    /// The unbalance found (the corrections' mass × radius), kg·m, in all (two planes: the
    /// larger plane's, against half of U_per).
    #[schema(example = 0.0038)]
    pub unbalance_found: f64,
    /// unbalance_found / the permissible unbalance (of the plane): above 1, the rotor is out
    /// of its grade before correction.
    #[schema(example = 0.37)]
    pub ratio: f64,
    /// Whether the rotor was within the grade before the correction.
    #[schema(example = true)]
    pub within_grade: bool,
}

/// Response of `POST /v1/field-balancing`.
#[derive(Debug, Serialize, ToSchema)]
pub struct FieldBalancingResponse {
    /// 1 or 2.
    #[schema(example = 1)]
    pub planes: u64,
    /// The SI unit the readings were taken in and the coefficients are stated in: `m`, `m/s`
    /// or `m/s²`; `null` for bare numbers (the instrument's own unit).
    #[schema(example = "m/s")]
    pub reading_unit: Option<&'static str>,
    /// The influence coefficients.
    pub influence_coefficients: Influence,
    /// One correction per plane.
    pub corrections: Vec<Correction>,
    /// How far the weakest trial moved the readings: |R₁ − R₀|/|R₀| (the largest over the
    /// sensors, for two planes). Below 0.3 the influence coefficients are uncertain; below
    /// 0.02 the request is refused.
    #[schema(example = 1.05)]
    pub trial_effect_ratio: f64,
    /// σ_max/σ_min of the two-plane matrix (how much it can magnify a reading's error;
    /// refused above 100); `null` for one plane.
    #[schema(example = json!(null))]
    pub condition_number: Option<f64>,
    /// What a technician should know (a light trial, a correction far heavier than the trial).
    #[schema(example = json!([]))]
    pub warnings: Vec<String>,
    /// With `rotor_mass`, `frequency` and `balance_grade`: the unbalance found against the
    /// grade; else `null`.
    pub grade_check: Option<FieldGradeCheck>,
}

/// Field balancing: one or two planes by influence coefficients.
///
/// From a reading before, a trial mass and a reading with it (one plane), or three runs at two
/// sensors (two planes): the influence coefficients, the correction mass and angle per plane,
/// split onto fixed positions on request, how much the trial moved the readings, and the
/// unbalance found against an ISO 21940-11 grade. Conventions: a reading's phase is the lag
/// from the once-per-revolution mark to the positive peak; a mass's angle is from the mark in
/// the direction of rotation (so a mass moved by +Δ moves the phase by −Δ).
#[utoipa::path(
    post,
    path = "/v1/field-balancing",
    tag = "analyses",
    request_body(content = FieldBalancingRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Influence coefficients, corrections, the trial's effect and warnings.",
         body = FieldBalancingResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn field_balancing(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<FieldBalancing>(body).await
}

/// `/v1/field-balancing`.
pub struct FieldBalancing;

/// Reads a reading at `at`: its phasor and its amplitude's dimension (`None`: a bare number).
fn read_reading(
    r: &mut Reader,
    value: &Value,
    at: &str,
    initial: bool,
) -> Option<(BalanceReading, Option<Dimension>)> {
    let map = r.object(value, at, &READING_FIELDS)?;
    let amplitude = match map.get("amplitude") {
        Some(Value::Number(n)) => n
            .as_f64()
            .and_then(|a| r.computable(pointer(at, "amplitude"), a))
            .map(|a| (a, None)),
        Some(Value::String(s)) => match Quantity::parse_any(s) {
            Ok(q)
                if [
                    Dimension::LENGTH,
                    Dimension::VELOCITY,
                    Dimension::ACCELERATION,
                ]
                .contains(&q.dimension()) =>
            {
                Some((q.si(), Some(q.dimension())))
            }
            Ok(q) if q.dimension() == Dimension::DIMENSIONLESS => Some((q.si(), None)),
            Ok(_) => {
                r.error(
                    pointer(at, "amplitude"),
                    format!(
                        "expected a displacement, velocity or acceleration (\"50 um\", \"4 mm/s\", \"0.3 g\"), got {}",
                        show(&map["amplitude"])
                    ),
                );
                return None;
            }
            Err(e) => {
                r.error(pointer(at, "amplitude"), e.to_string());
                return None;
            }
        },
        None | Some(Value::Null) => {
            r.error(
                pointer(at, "amplitude"),
                "required: the vibration's amplitude",
            );
            return None;
        }
        Some(other) => {
            r.error(
                pointer(at, "amplitude"),
                format!(
                    "expected a number or \"<number> <unit>\", got {}",
                    show(other)
                ),
            );
            return None;
        }
    };
    let phase = degrees(r, map, at, "phase");
    if phase.is_none() && !present(map, "phase") {
        r.error(pointer(at, "phase"), "required: the phase lag, degrees");
    }
    let (a, dim) = amplitude?;
    let ok = if initial {
        r.check(
            &pointer(at, "amplitude"),
            a > 0.0,
            "must be greater than 0 (a rotor that does not vibrate has nothing to correct)",
            a,
        )
    } else {
        r.check(
            &pointer(at, "amplitude"),
            a >= 0.0,
            "must not be negative",
            a,
        )
    };
    let phase = phase?;
    ok.then(|| {
        let reading = BalanceReading {
            amplitude: a,
            phase,
            phasor: field::reading(a, phase),
        };
        (reading, dim)
    })
}

/// An angle in degrees: a number is in degrees (as analysers and drawings give them), a
/// string may carry a unit ("0.5 rad", "40 deg").
fn degrees(r: &mut Reader, map: &Map<String, Value>, at: &str, key: &str) -> Option<f64> {
    let deg = match map.get(key)? {
        Value::Number(n) => n.as_f64(),
        Value::String(s) if s.trim().parse::<f64>().is_ok_and(f64::is_finite) => {
            s.trim().parse().ok()
        }
        _ => r
            .quantity(map, at, key, Dimension::ANGLE)
            .map(|q| q.si().to_degrees()),
    }?;
    r.degrees(pointer(at, key), deg)
}

/// Reads a mass at `at`: its phasor (kg) and radius.
fn read_mass(r: &mut Reader, value: &Value, at: &str) -> Option<TrialMass> {
    let map = r.object(value, at, &MASS_FIELDS)?;
    let m = crate::api::inputs::sweep::required_positive(
        r,
        map,
        at,
        "mass",
        Dimension::MASS,
        "the trial mass",
    );
    let angle = degrees(r, map, at, "angle");
    if angle.is_none() && !present(map, "angle") {
        r.error(
            pointer(at, "angle"),
            "required: the angle from the mark, with rotation",
        );
    }
    let radius = r
        .quantity(map, at, "radius", Dimension::LENGTH)
        .map(|q| q.si());
    if let Some(rad) = radius {
        r.check(
            &pointer(at, "radius"),
            rad > 0.0,
            "must be greater than 0",
            rad,
        );
    }
    let (mass, angle) = (m?, angle?);
    Some(TrialMass {
        mass,
        angle,
        radius,
        phasor: field::mass(mass, angle),
    })
}

/// `map[key]` as an array of `n` items (or, for `n` = 0, not an array).
fn items<'v>(
    r: &mut Reader,
    map: &'v Map<String, Value>,
    key: &str,
    n: usize,
) -> Option<&'v [Value]> {
    match map.get(key) {
        Some(Value::Array(list)) if list.len() == n => Some(list),
        Some(other) => {
            r.error(
                pointer("", key),
                format!("expected an array of {n} (two planes), got {}", show(other)),
            );
            None
        }
        None => {
            r.error(pointer("", key), "required");
            None
        }
    }
}

impl Analysis for FieldBalancing {
    const NAME: &'static str = "field-balancing";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/corrections/0/mass", "correction, plane 1 [kg]"),
        ("/corrections/0/angle_deg", "at angle [deg]"),
        ("/corrections/1/mass", "correction, plane 2 [kg]"),
        ("/corrections/1/angle_deg", "at angle [deg]"),
        ("/trial_effect_ratio", "trial effect"),
    ];
    const TABLES: bool = false;
    type Request = FieldBalancingRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, _: &Ctx) -> Option<FieldBalancingRequest> {
        let planes = r.count(map, "", "planes", 1, 2).unwrap_or(1);
        let mut dims: Vec<(String, Option<Dimension>)> = Vec::new();
        let keep = |dims: &mut Vec<(String, Option<Dimension>)>,
                    at: String,
                    x: Option<(BalanceReading, Option<Dimension>)>| {
            x.map(|(z, d)| {
                dims.push((at, d));
                z
            })
        };
        let (initial, with_trial, trial, trials) = if planes == 1 {
            if present(map, "trials") {
                r.error("/trials", "applies with planes: 2; one plane takes trial");
            }
            let i = map
                .get("initial")
                .map(|v| read_reading(r, v, "/initial", true));
            let w = map
                .get("with_trial")
                .map(|v| read_reading(r, v, "/with_trial", false));
            let t = map.get("trial").map(|v| read_mass(r, v, "/trial"));
            for (key, got) in [
                ("initial", i.is_some()),
                ("with_trial", w.is_some()),
                ("trial", t.is_some()),
            ] {
                if !got {
                    r.error(pointer("", key), "required for one plane");
                }
            }
            let i = keep(&mut dims, "/initial".into(), i.flatten());
            let w = keep(&mut dims, "/with_trial".into(), w.flatten());
            (
                i.map(BalanceInitial::One),
                w.map(BalanceWithTrial::One),
                t.flatten().map(Some),
                Some(None),
            )
        } else {
            if present(map, "trial") {
                r.error("/trial", "two planes take trials: [plane 1, plane 2]");
            }
            let i = items(r, map, "initial", 2).map(|list| {
                list.iter()
                    .enumerate()
                    .map(|(s, v)| {
                        let at = format!("/initial/{s}");
                        let x = read_reading(r, v, &at, true);
                        keep(&mut dims, at, x)
                    })
                    .collect::<Vec<_>>()
            });
            let t = items(r, map, "trials", 2).map(|list| {
                list.iter()
                    .enumerate()
                    .map(|(j, v)| read_mass(r, v, &format!("/trials/{j}")))
                    .collect::<Vec<_>>()
            });
            let w = items(r, map, "with_trial", 2).map(|runs| {
                runs.iter()
                    .enumerate()
                    .map(|(j, run)| match run {
                        Value::Array(list) if list.len() == 2 => list
                            .iter()
                            .enumerate()
                            .map(|(s, v)| {
                                let at = format!("/with_trial/{j}/{s}");
                                let x = read_reading(r, v, &at, false);
                                keep(&mut dims, at, x)
                            })
                            .collect::<Option<Vec<_>>>(),
                        other => {
                            r.error(
                                format!("/with_trial/{j}"),
                                format!(
                                    "expected the two readings [sensor 1, sensor 2] with trial \
                                     {}, got {}",
                                    j + 1,
                                    show(other)
                                ),
                            );
                            None
                        }
                    })
                    .collect::<Vec<_>>()
            });
            // Every item read (and its errors recorded) before any is found missing.
            let i = i.and_then(|v| v.into_iter().collect::<Option<Vec<_>>>());
            let t = t.and_then(|v| v.into_iter().collect::<Option<Vec<_>>>());
            let w = w.and_then(|v| v.into_iter().collect::<Option<Vec<_>>>());
            (
                i.map(BalanceInitial::Two),
                w.map(BalanceWithTrial::Two),
                Some(None),
                t.map(Some),
            )
        };
        // One quantity in every reading.
        if let Some((first_at, first)) = dims.first().cloned() {
            for (at, d) in &dims[1..] {
                if *d != first {
                    let name = |d: &Option<Dimension>| d.map_or("a bare number", |d| d.name());
                    r.error(
                        pointer(at, "amplitude"),
                        format!(
                            "every reading must be of one quantity: {first_at} is {}, this is {}",
                            name(&first),
                            name(d)
                        ),
                    );
                }
            }
        }
        let positions = r.count(map, "", "positions", 3, 3600);
        let correction_radius = r
            .quantity(map, "", "correction_radius", Dimension::LENGTH)
            .map(|q| q.si());
        if let Some(cr) = correction_radius {
            r.check("/correction_radius", cr > 0.0, "must be greater than 0", cr);
        }
        let rotor_mass = r
            .quantity(map, "", "rotor_mass", Dimension::MASS)
            .map(|q| q.si());
        if let Some(m) = rotor_mass {
            r.check("/rotor_mass", m > 0.0, "must be greater than 0", m);
        }
        let grade = match map.get("balance_grade") {
            None | Some(Value::Null) => None,
            Some(g) => {
                let parsed = parse_grade(&text_of(g));
                if parsed.is_none() {
                    r.error(
                        "/balance_grade",
                        format!(
                            "unknown ISO 21940-11 grade {}; expected one of: {}",
                            show(g),
                            grade_list()
                        ),
                    );
                }
                parsed
            }
        };
        let frequency = if present(map, "frequency") || grade.is_some() {
            required_frequency(r, map, "", "frequency", false)
        } else {
            None
        };
        if grade.is_some() && rotor_mass.is_none() && !present(map, "rotor_mass") {
            r.error(
                "/rotor_mass",
                "required with balance_grade: U_per = G·m_r/Ω",
            );
        }
        let (trial, trials) = (trial?, trials?);
        let no_radius = trial
            .iter()
            .chain(trials.iter().flatten())
            .any(|m| m.radius.is_none());
        if grade.is_some() && correction_radius.is_none() && no_radius {
            r.error(
                if planes == 1 { "/trial/radius" } else { "/trials/0/radius" },
                "required with balance_grade (or give correction_radius): the unbalance is mass × radius",
            );
        }
        if r.has_errors() {
            return None;
        }
        let (initial, with_trial) = (initial?, with_trial?);
        let masses: Vec<&TrialMass> = trial.iter().chain(trials.iter().flatten()).collect();
        let run = match (&initial, &with_trial, masses.as_slice()) {
            (BalanceInitial::One(i), BalanceWithTrial::One(w), [t]) => field::Run::One {
                initial: i.phasor,
                trial: t.phasor,
                with_trial: w.phasor,
            },
            (BalanceInitial::Two(i), BalanceWithTrial::Two(w), [t0, t1])
                if let ([i0, i1], [w0, w1]) = (i.as_slice(), w.as_slice())
                    && let ([w00, w01], [w10, w11]) = (w0.as_slice(), w1.as_slice()) =>
            {
                field::Run::Two {
                    initial: [i0.phasor, i1.phasor],
                    trials: [t0.phasor, t1.phasor],
                    with_trial: [[w00.phasor, w01.phasor], [w10.phasor, w11.phasor]],
                }
            }
            _ => {
                r.error(
                    "",
                    format!(
                        "the readings and trials do not make one {planes}-plane run: give \
                         initial, trial(s) and with_trial of the same number of planes"
                    ),
                );
                return None;
            }
        };
        Some(FieldBalancingRequest {
            run,
            planes,
            initial,
            trial,
            trials,
            with_trial,
            positions,
            correction_radius,
            rotor_mass,
            frequency,
            balance_grade: grade,
            unit: dims.first().and_then(|(_, d)| *d).map(|d| match d {
                Dimension::LENGTH => "m",
                Dimension::VELOCITY => "m/s",
                _ => "m/s²",
            }),
        })
    }

    fn cost(_: &FieldBalancingRequest) -> u64 {
        1
    }

    type Answer = FieldBalancingResponse;

    fn solve(q: FieldBalancingRequest) -> Result<FieldBalancingResponse, ApiError> {
        let masses: Vec<&TrialMass> = q.trial.iter().chain(q.trials.iter().flatten()).collect();
        let balance = field::balance(&q.run).map_err(|refusal| {
            let at = match refusal {
                field::Refusal::NoEffect { trial: Some(j), .. } => format!("/with_trial/{j}"),
                _ => "/with_trial".to_string(),
            };
            ApiError::field(at, refusal.to_string())
        })?;
        let influence = match balance.influence {
            field::Influence::One(h) => Influence::One(Coefficient::of(h)),
            field::Influence::Two(h) => Influence::Two(h.map(|row| row.map(Coefficient::of))),
        };
        let (raw, ratio, condition) = (
            &balance.corrections,
            balance.trial_effect,
            balance.condition,
        );
        let mut corrections = Vec::new();
        let mut found = Vec::new();
        let mut sizes = Vec::new();
        for (p, (c, trial)) in raw.iter().zip(&masses).enumerate() {
            let trial_radius = &trial.radius;
            let (m, angle) = polar_mass(*c);
            // At another radius the same unbalance takes mass × r_trial/r_correction.
            let (mass, radius) = match (q.correction_radius, trial_radius) {
                (Some(rc), Some(rt)) => (m * rt / rc, Some(rc)),
                (Some(rc), None) => (m, Some(rc)),
                (None, rt) => (m, *rt),
            };
            sizes.push((mass, trial.mass));
            let unbalance = radius.map(|r| mass * r);
            found.push(unbalance);
            corrections.push(Correction {
                plane: p as u64 + 1,
                mass,
                angle_deg: angle,
                unbalance,
                split: q.positions.map(|n| {
                    field::split(mass, angle, n)
                        .into_iter()
                        .map(|(position, angle_deg, mass)| SplitMass {
                            position,
                            angle_deg,
                            mass,
                        })
                        .collect()
                }),
            });
        }
        let warnings = field::warnings(&balance, &sizes);
        let grade_check = match (q.balance_grade, q.rotor_mass, q.frequency) {
            (Some(g), Some(m), Some(hz)) => {
                let share = if q.planes == 2 { 0.5 } else { 1.0 };
                let permissible = iso_permissible_unbalance(g, m, TAU * hz) * share;
                let worst = found.iter().flatten().copied().fold(0.0, f64::max);
                Some(FieldGradeCheck {
                    grade: grade_name(g),
                    permissible_unbalance: permissible,
                    unbalance_found: worst,
                    ratio: worst / permissible,
                    within_grade: worst <= permissible,
                })
            }
            _ => None,
        };
        Ok(FieldBalancingResponse {
            planes: q.planes,
            reading_unit: q.unit,
            influence_coefficients: influence,
            corrections,
            trial_effect_ratio: ratio,
            condition_number: condition,
            warnings,
            grade_check,
        })
    }
}
