//! `POST /v1/field-balancing`: a rotor balanced in place by the influence-coefficient method.

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::Ctx;
use crate::api::inputs::grades::{IsoGrade, grade_name};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Degrees, Field, Spec, path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::article;
use crate::solver::balancing::field::{self, polar_lag, polar_mass};
use crate::solver::balancing::iso_permissible_unbalance;
use crate::solver::divided::C;
use crate::units::{Dimension, Quantity};
use axum::response::Response;
use serde::Serialize;
use serde_json::Value;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// A vibration reading at a sensor.
#[request(validate)]
#[derive(ToSchema)]
pub struct BalanceReading {
    /// Amplitude of displacement, velocity or acceleration ("50 um", "4 mm/s", "0.3 g"), or
    /// a bare number in whatever unit the instrument shows; the same quantity in every reading
    /// of a request (> 0 for the initial reading).
    /// Example: `"4.2 mm/s"`.
    #[field(min = 0, required = "the vibration's amplitude", dimension = json!("unit"))]
    pub amplitude: Quantity,
    /// Phase lag, degrees (a number is in degrees; or "1.2 rad"), from the once-per-revolution mark to the positive
    /// peak of the vibration at the sensor, as a tachometer-referenced analyser shows it.
    /// Example: `40`.
    #[field(required = "the phase lag, degrees", dimension = json!({}))]
    pub phase: Degrees,
}

impl BalanceReading {
    /// A displacement, velocity or acceleration, or a bare number.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let d = self.amplitude.dimension();
        if ![
            Dimension::LENGTH,
            Dimension::VELOCITY,
            Dimension::ACCELERATION,
            Dimension::DIMENSIONLESS,
        ]
        .contains(&d)
        {
            r.error(
                pointer(at, Self::KEYS.amplitude),
                format!(
                    "expected a displacement, velocity or acceleration (\"50 um\", \"4 mm/s\", \"0.3 g\"), got {} {}",
                    article(d.name()),
                    d.name()
                ),
            );
        }
    }

    /// amplitude·e^{−i·phase}.
    fn phasor(&self) -> C {
        field::reading(self.amplitude.si(), self.phase.0)
    }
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

/// An array is two planes' readings, anything else one reading.
impl Field for BalanceInitial {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Self> {
        match value {
            Value::Array(_) => Field::read(r, value, here, spec, ctx).map(BalanceInitial::Two),
            _ => Field::read(r, value, here, spec, ctx).map(BalanceInitial::One),
        }
    }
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

/// An array is two planes' runs, anything else one reading.
impl Field for BalanceWithTrial {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Self> {
        match value {
            Value::Array(_) => Field::read(r, value, here, spec, ctx).map(BalanceWithTrial::Two),
            _ => Field::read(r, value, here, spec, ctx).map(BalanceWithTrial::One),
        }
    }
}

/// A mass at an angle on the rotor.
#[request]
#[derive(ToSchema)]
pub struct TrialMass {
    /// The mass, kg; or "10 g".
    /// Example: `"10 g"`.
    #[field(quantity = MASS, above = 0, required = "the trial mass")]
    pub mass: f64,
    /// Its angle from the reference mark **in the direction of rotation**, degrees (a number
    /// is in degrees; or "0.5 rad").
    /// Example: `0`.
    #[field(required = "the angle from the mark, with rotation", dimension = json!({}))]
    pub angle: Degrees,
    /// Its radius, m (or "150 mm"); optional. Needed for the unbalance in kg·m and a grade check.
    /// Example: `"150 mm"`.
    #[field(quantity = LENGTH, above = 0)]
    pub radius: Option<f64>,
}

impl TrialMass {
    /// mass·e^{i·angle}, kg.
    fn phasor(&self) -> C {
        field::mass(self.mass, self.angle.0)
    }
}

/// Request of `POST /v1/field-balancing`.
///
/// One plane: `initial` (a reading), `trial` (a mass), `with_trial` (a reading). Two planes:
/// `initial` (the readings at sensors 1 and 2), `trials` (the trial in plane 1, in plane 2),
/// `with_trial` (`[[sensor 1, sensor 2] with trial 1], [[…] with trial 2]]`).
#[request(
    into = FieldBalancingInput,
    check(shape: planes, initial, with_trial, ?trial, ?trials),
    check(one_quantity: initial, with_trial),
    check(grade_needs: balance_grade, ?rotor_mass, ?frequency),
    check(grade_radius: balance_grade, correction_radius, trial, trials)
)]
#[derive(ToSchema)]
#[schema(example = json!({
    "initial": {"amplitude": "6.2 mm/s", "phase": 40},
    "trial": {"mass": "20 g", "angle": 0, "radius": "150 mm"},
    "with_trial": {"amplitude": "3.9 mm/s", "phase": 115},
    "positions": 8
}))]
pub struct FieldBalancingRequest {
    /// Correction planes.
    #[field(min = 1, max = 2, default = 1)]
    #[schema(example = 1, value_type = Option<u64>)]
    pub planes: u64,
    /// The reading before any trial: one reading (one plane), or `[sensor 1, sensor 2]`.
    #[field(required = "the reading before any trial (one plane), or [sensor 1, sensor 2]")]
    pub initial: BalanceInitial,
    /// The trial mass (one plane).
    pub trial: Option<TrialMass>,
    /// The trial masses, `[in plane 1, in plane 2]` (two planes), each run alone.
    #[schema(example = json!([{"mass": "10 g", "angle": 0}, {"mass": "10 g", "angle": 90}]))]
    pub trials: Option<Vec<TrialMass>>,
    /// The reading with the trial (one plane), or `[[sensor 1, sensor 2] with trial 1,
    /// [sensor 1, sensor 2] with trial 2]`.
    #[field(required = "the reading with the trial (one plane), or the two runs of two planes")]
    pub with_trial: BalanceWithTrial,
    /// Correct only at N equally spaced positions (holes, blades), position k at k·360/N
    /// degrees from the mark with rotation, k = 0 … N−1: each correction is split onto the two
    /// nearest.
    #[field(min = 3, max = 3600)]
    #[schema(example = 8, value_type = Option<u64>)]
    pub positions: Option<u64>,
    /// Radius of the corrections, m (default: the trials'); their masses scale as
    /// trial radius / correction radius.
    /// Example: `"120 mm"`.
    #[field(quantity = LENGTH, above = 0)]
    pub correction_radius: Option<f64>,
    /// Rotor mass, kg, for the grade check (with `frequency` and `balance_grade`).
    /// Example: `"250 kg"`.
    #[field(quantity = MASS, above = 0)]
    pub rotor_mass: Option<f64>,
    /// Service speed, for the grade check; a number is in Hz (or "1480 rpm").
    /// Example: `"1480 rpm"`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub frequency: Option<f64>,
    /// An ISO 21940-11 grade to judge the unbalance found against (e.g. "G6.3").
    #[schema(example = "G6.3", value_type = Option<crate::api::inputs::grades::Grade>)]
    pub balance_grade: Option<IsoGrade>,
}

/// A field-balancing request as the solver takes it: the request, its run's phasors (one
/// plane or two, whole) and the SI unit of the readings (`None`: bare numbers).
pub struct FieldBalancingInput {
    request: FieldBalancingRequest,
    run: field::Run,
    unit: Option<&'static str>,
}

impl FieldBalancingRequest {
    /// The readings of the runs, each with its pointer.
    fn readings<'a>(
        initial: &'a BalanceInitial,
        with_trial: &'a BalanceWithTrial,
    ) -> Vec<(String, &'a BalanceReading)> {
        let k = Self::KEYS;
        let mut out = Vec::new();
        match initial {
            BalanceInitial::One(i) => out.push((path(&[k.initial]), i)),
            BalanceInitial::Two(list) => out.extend(
                list.iter()
                    .enumerate()
                    .map(|(s, i)| (path(&[k.initial, &s.to_string()]), i)),
            ),
        }
        match with_trial {
            BalanceWithTrial::One(w) => out.push((path(&[k.with_trial]), w)),
            BalanceWithTrial::Two(runs) => {
                for (j, run) in runs.iter().enumerate() {
                    out.extend(
                        run.iter().enumerate().map(|(s, w)| {
                            (path(&[k.with_trial, &j.to_string(), &s.to_string()]), w)
                        }),
                    );
                }
            }
        }
        out
    }

    /// The runs of the number of planes: one reading, a trial and a reading; or two readings,
    /// two trials and two runs of two readings. The initial rotor vibrates.
    fn shape(
        r: &mut Reader,
        _: &str,
        planes: &u64,
        initial: &BalanceInitial,
        with_trial: &BalanceWithTrial,
        trial_given: &bool,
        trials_given: &bool,
    ) {
        let k = Self::KEYS;
        let two = |r: &mut Reader, key: &str, n: Option<usize>| {
            if n != Some(2) {
                let got = n.map_or("an object".to_string(), |n| format!("{n} items"));
                r.error(
                    path(&[key]),
                    format!("expected an array of 2 (two planes), got {got}"),
                );
            }
        };
        if *planes == 1 {
            if *trials_given {
                r.error(
                    path(&[k.trials]),
                    "applies with planes: 2; one plane takes trial",
                );
            }
            if !trial_given {
                r.error(path(&[k.trial]), "required for one plane");
            }
            for (key, many) in [
                (k.initial, matches!(initial, BalanceInitial::Two(_))),
                (k.with_trial, matches!(with_trial, BalanceWithTrial::Two(_))),
            ] {
                if many {
                    r.error(
                        path(&[key]),
                        "expected a JSON object (one plane's reading), got an array",
                    );
                }
            }
        } else {
            if *trial_given {
                r.error(
                    path(&[k.trial]),
                    "two planes take trials: [plane 1, plane 2]",
                );
            }
            if !trials_given {
                r.error(path(&[k.trials]), "required");
            }
            two(
                r,
                k.initial,
                match initial {
                    BalanceInitial::Two(list) => Some(list.len()),
                    BalanceInitial::One(_) => None,
                },
            );
            match with_trial {
                BalanceWithTrial::Two(runs) if runs.len() == 2 => {
                    for (j, run) in runs.iter().enumerate().filter(|(_, run)| run.len() != 2) {
                        r.error(
                            path(&[k.with_trial, &j.to_string()]),
                            format!(
                                "expected the two readings [sensor 1, sensor 2] with trial {}, \
                                 got {} items",
                                j + 1,
                                run.len()
                            ),
                        );
                    }
                }
                BalanceWithTrial::Two(runs) => two(r, k.with_trial, Some(runs.len())),
                BalanceWithTrial::One(_) => two(r, k.with_trial, None),
            }
        }
        let first = match initial {
            BalanceInitial::One(i) => vec![(path(&[k.initial]), i)],
            BalanceInitial::Two(list) => list
                .iter()
                .enumerate()
                .map(|(s, i)| (path(&[k.initial, &s.to_string()]), i))
                .collect(),
        };
        for (at, i) in first {
            let a = i.amplitude.si();
            if a <= 0.0 {
                r.error(
                    pointer(&at, BalanceReading::KEYS.amplitude),
                    format!(
                        "must be greater than 0 (a rotor that does not vibrate has nothing to \
                         correct), got {}",
                        crate::units::num(a)
                    ),
                );
            }
        }
    }

    /// One quantity in every reading.
    fn one_quantity(
        r: &mut Reader,
        _: &str,
        initial: &BalanceInitial,
        with_trial: &BalanceWithTrial,
    ) {
        let readings = Self::readings(initial, with_trial);
        let Some((first_at, first)) = readings.first() else {
            return;
        };
        let name = |d: Dimension| {
            if d == Dimension::DIMENSIONLESS {
                "a bare number"
            } else {
                d.name()
            }
        };
        let d0 = first.amplitude.dimension();
        for (at, reading) in &readings[1..] {
            let d = reading.amplitude.dimension();
            if d != d0 {
                r.error(
                    pointer(at, BalanceReading::KEYS.amplitude),
                    format!(
                        "every reading must be of one quantity: {first_at} is {}, this is {}",
                        name(d0),
                        name(d)
                    ),
                );
            }
        }
    }

    /// A grade check needs the speed and the rotor's mass.
    fn grade_needs(
        r: &mut Reader,
        _: &str,
        balance_grade: &Option<IsoGrade>,
        rotor_mass_given: &bool,
        frequency_given: &bool,
    ) {
        let k = Self::KEYS;
        if balance_grade.is_some() && !frequency_given {
            r.error(
                path(&[k.frequency]),
                "required: a frequency (a number is in Hz; or \"3600 rpm\")",
            );
        }
        if balance_grade.is_some() && !rotor_mass_given {
            r.error(
                path(&[k.rotor_mass]),
                "required with balance_grade: U_per = G·m_r/Ω",
            );
        }
    }

    /// A grade check needs the radius of the corrections (the unbalance is mass × radius).
    fn grade_radius(
        r: &mut Reader,
        _: &str,
        balance_grade: &Option<IsoGrade>,
        correction_radius: &Option<f64>,
        trial: &Option<TrialMass>,
        trials: &Option<Vec<TrialMass>>,
    ) {
        let no_radius = trial
            .iter()
            .chain(trials.iter().flatten())
            .any(|m| m.radius.is_none());
        if balance_grade.is_none() || correction_radius.is_some() || !no_radius {
            return;
        }
        let (k, radius) = (Self::KEYS, TrialMass::KEYS.radius);
        let here = match trial {
            Some(_) => path(&[k.trial, radius]),
            None => path(&[k.trials, "0", radius]),
        };
        r.error(
            here,
            "required with balance_grade (or give correction_radius): the unbalance is mass × radius",
        );
    }

    /// The run as the solver takes it, and the readings' unit.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<FieldBalancingInput> {
        let masses: Vec<&TrialMass> = self
            .trial
            .iter()
            .chain(self.trials.iter().flatten())
            .collect();
        let run = match (&self.initial, &self.with_trial, masses.as_slice()) {
            (BalanceInitial::One(i), BalanceWithTrial::One(w), [t]) => field::Run::One {
                initial: i.phasor(),
                trial: t.phasor(),
                with_trial: w.phasor(),
            },
            (BalanceInitial::Two(i), BalanceWithTrial::Two(w), [t0, t1])
                if let ([i0, i1], [w0, w1]) = (i.as_slice(), w.as_slice())
                    && let ([w00, w01], [w10, w11]) = (w0.as_slice(), w1.as_slice()) =>
            {
                field::Run::Two {
                    initial: [i0.phasor(), i1.phasor()],
                    trials: [t0.phasor(), t1.phasor()],
                    with_trial: [[w00.phasor(), w01.phasor()], [w10.phasor(), w11.phasor()]],
                }
            }
            _ => {
                return r.refused(
                    "",
                    format!(
                        "the readings and trials do not make one {}-plane run: give \
                         initial, trial(s) and with_trial of the same number of planes",
                        self.planes
                    ),
                );
            }
        };
        let unit = match Self::readings(&self.initial, &self.with_trial)
            .first()
            .map(|(_, reading)| reading.amplitude.dimension())
        {
            Some(Dimension::LENGTH) => Some("m"),
            Some(Dimension::VELOCITY) => Some("m/s"),
            Some(Dimension::ACCELERATION) => Some("m/s²"),
            _ => None,
        };
        Some(FieldBalancingInput {
            request: self,
            run,
            unit,
        })
    }
}

/// An influence coefficient: how much the reading moves per kg of trial at the trial's radius.
#[answer]
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct Coefficient {
    /// |H|, in the readings' SI unit (`reading_unit`) per kg.
    #[schema(example = 0.13)]
    #[unit("{reading_unit}/kg")]
    pub amplitude_per_kg: f64,
    /// The lag of the response to a mass at the mark, degrees in [0, 360): a mass at angle θ
    /// adds a reading lagging by phase_deg − θ (H = amplitude_per_kg·e^{−i·phase_deg}).
    #[schema(example = 60.0)]
    #[unit("deg")]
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
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SplitMass {
    /// The position k (0 … N−1).
    #[schema(example = 1)]
    #[unit("1")]
    pub position: u64,
    /// Its angle, k·360/N degrees with rotation.
    #[schema(example = 45.0)]
    #[unit("deg")]
    pub angle_deg: f64,
    /// The mass there, kg.
    #[schema(example = 0.012)]
    #[unit("kg")]
    pub mass: f64,
}

/// The correction in one plane.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Correction {
    /// The plane, 1 or 2.
    #[schema(example = 1)]
    #[unit("1")]
    pub plane: u64,
    /// The correction mass, kg, at the correction radius.
    #[schema(example = 0.0253)]
    #[unit("kg")]
    pub mass: f64,
    /// Where to put it: degrees from the mark with rotation, in [0, 360).
    #[schema(example = 233.0)]
    #[unit("deg")]
    pub angle_deg: f64,
    /// mass × radius, kg·m (the unbalance it cancels); `null` without a radius.
    #[schema(example = 0.0038)]
    #[unit("kg*m")]
    pub unbalance: Option<f64>,
    /// With `positions`: the mass split onto the two nearest positions; else `null`.
    pub split: Option<Vec<SplitMass>>,
}

/// The unbalance found, against an ISO 21940-11 grade.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FieldGradeCheck {
    /// The grade.
    #[schema(example = "G6.3", value_type = crate::api::inputs::grades::Grade)]
    pub grade: String,
    /// U_per = G·m_r/Ω for the rotor, kg·m (for two planes, half in each, for a rotor
    /// symmetric about its centre of mass).
    #[schema(example = 0.0102)]
    #[unit("kg*m")]
    pub permissible_unbalance: f64,
    /// The unbalance found (the corrections' mass × radius), kg·m, in all (two planes: the
    /// larger plane's, against half of U_per).
    #[schema(example = 0.0038)]
    #[unit("kg*m")]
    pub unbalance_found: f64,
    /// unbalance_found / the permissible unbalance (of the plane): above 1, the rotor is out
    /// of its grade before correction.
    #[schema(example = 0.37)]
    #[unit("1")]
    pub ratio: f64,
    /// Whether the rotor was within the grade before the correction.
    #[schema(example = true)]
    pub within_grade: bool,
}

/// Response of `POST /v1/field-balancing`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct FieldBalancingResponse {
    /// 1 or 2.
    #[schema(example = 1)]
    #[unit("1")]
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
    #[unit("1")]
    pub trial_effect_ratio: f64,
    /// σ_max/σ_min of the two-plane matrix (how much it can magnify a reading's error;
    /// refused above 100); `null` for one plane.
    #[schema(example = json!(null))]
    #[unit("1")]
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

impl Analysis for FieldBalancing {
    const NAME: &'static str = "field-balancing";
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M"],
        fields: &[FieldBalancingRequest::KEYS.balance_grade],
        why: "ISO 21940-11's grades are velocities in mm/s: with a grade, the grade check \
              follows the mass alone",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/corrections/0/mass", "correction, plane 1 [kg]"),
        ("/corrections/0/angle_deg", "at angle [deg]"),
        ("/corrections/1/mass", "correction, plane 2 [kg]"),
        ("/corrections/1/angle_deg", "at angle [deg]"),
        ("/trial_effect_ratio", "trial effect"),
    ];
    const TABLES: bool = false;
    type Request = FieldBalancingRequest;

    fn cost(_: &FieldBalancingInput) -> u64 {
        1
    }

    type Answer = FieldBalancingResponse;

    fn solve(input: FieldBalancingInput) -> Result<FieldBalancingResponse, ApiError> {
        let FieldBalancingInput {
            request: q,
            run,
            unit,
        } = input;
        let unit = &unit;
        let masses: Vec<&TrialMass> = q.trial.iter().chain(q.trials.iter().flatten()).collect();
        let with_trial = FieldBalancingRequest::KEYS.with_trial;
        let balance = field::balance(&run).map_err(|refusal| {
            let at = match refusal {
                field::Refusal::NoEffect { trial: Some(j), .. } => {
                    path(&[with_trial, &j.to_string()])
                }
                _ => path(&[with_trial]),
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
        let grade_check = match (q.balance_grade.map(|g| g.0), q.rotor_mass, q.frequency) {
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
            reading_unit: *unit,
            influence_coefficients: influence,
            corrections,
            trial_effect_ratio: ratio,
            condition_number: condition,
            warnings,
            grade_check,
        })
    }
}
