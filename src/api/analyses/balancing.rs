//! `POST /v1/balancing-limit`: how well must the rotor be balanced?

use crate::api::analysis::{self, Analysis, Scales};
use crate::api::ctx::Ctx;
use crate::api::inputs::grades::{IsoGrade, grade_name};
use crate::api::inputs::kinematic::Given;
use crate::api::inputs::system::{self, Properties, SystemInput, natural_frequency_of};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::Param;
use crate::solver::balancing::{api_tolerance, iso_permissible_unbalance, required_grade};
use crate::solver::harmonic::{Kinematic, sinusoid_peaks, steady_state};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// The limit on the peak housing vibration at the operating speed: give exactly one.
#[request(one_of(limit = Limit))]
#[derive(ToSchema)]
pub struct VibrationLimitInput {
    /// Peak displacement amplitude, m; or "25 um", "1 mil".
    /// Example: `"25 um"`.
    #[field(quantity = LENGTH, above = 0, one_of = "limit")]
    pub displacement: Option<f64>,
    /// Peak velocity amplitude, m/s; or "2.8 mm/s", "0.1 in/s".
    /// Example: `"2.8 mm/s"`.
    #[field(quantity = VELOCITY, above = 0, one_of = "limit")]
    pub velocity: Option<f64>,
    /// Peak acceleration amplitude, m/s²; or "0.1 g".
    /// Example: `"0.1 g"`.
    #[field(quantity = ACCELERATION, above = 0, one_of = "limit")]
    pub acceleration: Option<f64>,
}

impl VibrationLimitInput {
    /// The amplitude given, and which.
    fn amplitude(&self) -> Given {
        match self.limit {
            Limit::Displacement(x) => Given(Kinematic::Displacement, x),
            Limit::Velocity(v) => Given(Kinematic::Velocity, v),
            Limit::Acceleration(a) => Given(Kinematic::Acceleration, a),
        }
    }
}

/// Request of `POST /v1/balancing-limit`.
#[request(into = BalancingLimitInput, check(rotor_within: system, rotor_mass, balance_grade))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "181.92 kg", "natural_frequency": "10.4 Hz", "damping_ratio": 0.01},
    "frequency": "500 rpm",
    "limit": {"acceleration": "0.1 g"},
    "rotor_mass": "114 kg",
    "balance_grade": "G6.3"
}))]
pub struct BalancingLimitRequest {
    /// The system; `mass` is the total mass M, rotor included (required).
    #[field(with = system::translational(BalancingLimit::NAME, true))]
    pub system: SystemInput,
    /// Operating speed Ω; a number is in Hz (or "3600 rpm").
    /// Example: `"3600 rpm"`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub frequency: f64,
    /// The vibration limit (peak amplitude of the housing).
    #[field(required = "{\"displacement\" | \"velocity\" | \"acceleration\": …}")]
    pub limit: VibrationLimitInput,
    /// Mass of the rotor m_r, kg (for the eccentricity, the ISO grade and the API tolerance).
    /// Example: `"114 kg"`.
    #[field(quantity = MASS, above = 0)]
    pub rotor_mass: Option<f64>,
    /// An ISO 21940-11 balance grade to check: G0.4, G1, G2.5, G6.3, G16, G40, G100, G250,
    /// G630, G1600 or G4000 (needs `rotor_mass`).
    #[schema(example = "G6.3", value_type = Option<String>)]
    pub balance_grade: Option<IsoGrade>,
}

/// A balancing-limit request as its answer takes it: the request, ωn and the total mass.
pub struct BalancingLimitInput {
    request: BalancingLimitRequest,
    /// ωn, rad/s (> 0).
    wn: f64,
    /// The total mass M, kg.
    total_mass: f64,
}

impl BalancingLimitRequest {
    /// The rotor within the total mass, and given with a grade.
    fn rotor_within(
        r: &mut Reader,
        _: &str,
        system: &SystemInput,
        rotor_mass: &Option<f64>,
        balance_grade: &Option<IsoGrade>,
    ) {
        if let (Some(m), Some(total)) = (*rotor_mass, system.sdof.mass())
            && m > total
        {
            r.error(
                path(&[Self::KEYS.rotor_mass]),
                format!(
                    "must not exceed the total mass system.mass ({} kg), got {}",
                    num(total),
                    num(m)
                ),
            );
        }
        if balance_grade.is_some() && rotor_mass.is_none() {
            r.error(
                path(&[Self::KEYS.rotor_mass]),
                "required with balance_grade: U_per = G·m_r/Ω needs the rotor mass",
            );
        }
    }

    /// ωn and the total mass.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<BalancingLimitInput> {
        let wn = natural_frequency_of(r, &self.system);
        let Some(total_mass) = self.system.sdof.mass() else {
            r.error(
                path(&[Self::KEYS.system]),
                "required: the system's mass, the total mass M (rotor included)",
            );
            return None;
        };
        Some(BalancingLimitInput {
            wn: wn?,
            total_mass,
            request: self,
        })
    }
}

/// An unbalance checked against the vibration limit.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct UnbalanceCheck {
    /// The permissible residual unbalance, kg·m.
    #[schema(example = 1.14e-4)]
    #[unit("kg*m")]
    pub permissible_unbalance: f64,
    /// The same, g·mm.
    #[schema(example = 114.0)]
    #[unit("g*mm")]
    pub permissible_unbalance_g_mm: f64,
    /// The housing vibration amplitude that unbalance causes at the operating speed, m.
    #[schema(example = 2.1e-5)]
    #[unit("m")]
    pub resulting_amplitude: f64,
    /// Whether that amplitude is within the limit.
    #[schema(example = true)]
    pub meets_limit: bool,
}

/// An ISO 21940-11 grade checked against the limit.
#[derive(Debug, Serialize, ToSchema)]
pub struct GradeCheck {
    /// The grade, e.g. `G6.3` (e·Ω ≤ 6.3 mm/s).
    #[schema(example = "G6.3", value_type = crate::api::inputs::grades::Grade)]
    pub grade: String,
    /// Its permissible residual unbalance U_per = G·m_r/Ω (1000·G·m/Ω g·mm with G in mm/s,
    /// m in kg, Ω in rad/s), checked.
    #[serde(flatten)]
    pub check: UnbalanceCheck,
}

/// Response of `POST /v1/balancing-limit`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BalancingLimitResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// r = Ω/ωn at the operating speed.
    #[schema(example = 0.8)]
    #[unit("1")]
    pub frequency_ratio: f64,
    /// r²·H(r): housing amplitude over U/M.
    #[schema(example = 1.777)]
    #[unit("1")]
    pub amplification: f64,
    /// The limit as a displacement amplitude, m (velocity/Ω, acceleration/Ω²).
    #[schema(example = 3.58e-4)]
    #[unit("m")]
    pub allowed_amplitude: f64,
    /// The largest unbalance U = X_allowed·M/(r²H) that keeps the vibration within the limit, kg·m.
    #[schema(example = 0.0366)]
    #[unit("kg*m")]
    pub max_unbalance: f64,
    /// The same, g·mm.
    #[schema(example = 36_600.0)]
    #[unit("g*mm")]
    pub max_unbalance_g_mm: f64,
    /// U_max/m_r, m (with `rotor_mass`).
    #[schema(example = 3.2e-4)]
    #[unit("m")]
    pub max_eccentricity: Option<f64>,
    /// The same, µm.
    #[schema(example = 321.0)]
    #[unit("um")]
    pub max_eccentricity_um: Option<f64>,
    /// Balance quality e·Ω, mm/s (with `rotor_mass`).
    #[schema(example = 16.8)]
    #[unit("mm/s")]
    pub balance_quality_mm_s: Option<f64>,
    /// The coarsest ISO 21940-11 grade whose e·Ω does not exceed the allowed one (with
    /// `rotor_mass`); `null` when even G0.4 is too coarse.
    #[schema(example = "G16", value_type = Option<crate::api::inputs::grades::Grade>)]
    pub required_grade: Option<String>,
    /// The `balance_grade` asked for, checked; `null` when none was given.
    pub grade_check: Option<GradeCheck>,
    /// The API 610/617 tolerance U = 6350·W/N g·mm (W = rotor mass, kg; N = speed, rpm), checked;
    /// `null` without `rotor_mass`.
    pub api_tolerance: Option<UnbalanceCheck>,
}

/// How well must the rotor be balanced to keep the housing vibration under a limit?
///
/// The largest unbalance for a displacement, velocity or acceleration limit at the operating
/// speed (Childs, Lecture 12, the industrial blower), side by side with the ISO 21940-11 grade it
/// takes and the API 610/617 tolerance.
#[utoipa::path(
    post,
    path = "/v1/balancing-limit",
    tag = "analyses",
    request_body(content = BalancingLimitRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The largest unbalance, the ISO grade and the API tolerance.",
         body = BalancingLimitResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn balancing_limit(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<BalancingLimit>(body).await
}

/// `/v1/balancing-limit`.
pub struct BalancingLimit;

impl Analysis for BalancingLimit {
    const NAME: &'static str = "balancing-limit";
    const SCALES: Option<Scales> = Some(Scales {
        axes: &["M"],
        fields: &[
            BalancingLimitRequest::KEYS.rotor_mass,
            BalancingLimitRequest::KEYS.balance_grade,
        ],
        why: "ISO 21940-11's grades are velocities in mm/s and API 610/617's tolerance \
              6350·W/N g·mm takes W in kg and N in rpm: with a rotor mass or a grade, the \
              required grade, the grade's and the API tolerance's permissible unbalance and \
              whether they meet the limit follow the mass alone",
    });
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/max_unbalance_g_mm", "largest unbalance [g·mm]"),
        ("/balance_quality_mm_s", "balance quality [mm/s]"),
        ("/required_grade", "required grade"),
    ];
    const TABLES: bool = false;
    type Request = BalancingLimitRequest;

    fn cost(_: &BalancingLimitInput) -> u64 {
        1
    }

    type Answer = BalancingLimitResponse;

    fn solve(input: BalancingLimitInput) -> Result<BalancingLimitResponse, ApiError> {
        let BalancingLimitInput {
            request:
                BalancingLimitRequest {
                    system: SystemInput { sdof: sys, .. },
                    frequency: hz,
                    limit,
                    rotor_mass: rotor,
                    balance_grade,
                },
            wn,
            total_mass: total,
        } = input;
        let Given(kind, value) = limit.amplitude();

        let zeta = sys.damping_ratio().unwrap_or(0.0);
        let w = TAU * hz;
        let ratio = w / wn;
        let gain =
            ratio * ratio * steady_state(ratio, zeta, Param::DrivingFrequency)?.amplification;
        let [allowed, _, _] = sinusoid_peaks(w, kind, value);
        let max_u = allowed * total / gain;
        let amplitude_of = |u: f64| u / total * gain;
        let check = |u: f64| UnbalanceCheck {
            permissible_unbalance: u,
            permissible_unbalance_g_mm: u * 1e6,
            resulting_amplitude: amplitude_of(u),
            meets_limit: u <= max_u,
        };
        let quality = rotor.map(|m| max_u / m * w * 1e3);
        Ok(BalancingLimitResponse {
            properties: Properties::from(&sys),
            frequency_ratio: ratio,
            amplification: gain,
            allowed_amplitude: allowed,
            max_unbalance: max_u,
            max_unbalance_g_mm: max_u * 1e6,
            max_eccentricity: rotor.map(|m| max_u / m),
            max_eccentricity_um: rotor.map(|m| max_u / m * 1e6),
            balance_quality_mm_s: quality,
            required_grade: quality.and_then(required_grade).map(grade_name),
            grade_check: balance_grade
                .map(|g| g.0)
                .zip(rotor)
                .map(|(g, m)| GradeCheck {
                    grade: grade_name(g),
                    check: check(iso_permissible_unbalance(g, m, w)),
                }),
            api_tolerance: rotor.map(|m| check(api_tolerance(m, 60.0 * hz))),
        })
    }
}
