//! `POST /v1/balancing-limit`: how well must the rotor be balanced?

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::grades::{grade_list, grade_name, parse_grade, text_of};
use crate::api::inputs::sweep::{required_frequency, required_positive};
use crate::api::inputs::system::require_mass;
use crate::api::inputs::system::{
    Accept, Properties, SystemInput, natural_frequency_of, read_system_input, require_translational,
};
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, present, schema_fields, show};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::Param;
use crate::solver::balancing::{api_tolerance, iso_permissible_unbalance, required_grade};
use crate::solver::harmonic::steady_state;
use crate::units::Dimension;
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// The limit on the peak housing vibration at the operating speed: give exactly one.
#[derive(ToSchema)]
pub struct VibrationLimitInput {
    /// Peak displacement amplitude, m; or "25 um", "1 mil".
    /// Example: `"25 um"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub displacement: Option<f64>,
    /// Peak velocity amplitude, m/s; or "2.8 mm/s", "0.1 in/s".
    /// Example: `"2.8 mm/s"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub velocity: Option<f64>,
    /// Peak acceleration amplitude, m/s²; or "0.1 g".
    /// Example: `"0.1 g"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub acceleration: Option<f64>,
    /// Which one is given, and its value (SI).
    #[schema(ignore)]
    pub given: (&'static str, f64),
}

/// Request of `POST /v1/balancing-limit`.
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
    pub system: SystemInput,
    /// Operating speed Ω; a number is in Hz (or "3600 rpm"). Must be > 0.
    /// Example: `"3600 rpm"`.
    #[schema(value_type = Qty, inline)]
    pub frequency: f64,
    /// The vibration limit (peak amplitude of the housing).
    pub limit: VibrationLimitInput,
    /// Mass of the rotor m_r, kg (for the eccentricity, the ISO grade and the API tolerance).
    /// Example: `"114 kg"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub rotor_mass: Option<f64>,
    /// An ISO 21940-11 balance grade to check: G0.4, G1, G2.5, G6.3, G16, G40, G100, G250,
    /// G630, G1600 or G4000 (needs `rotor_mass`).
    #[schema(example = "G6.3", value_type = Option<String>)]
    pub balance_grade: Option<f64>,
    /// ωn, rad/s (> 0), and the total mass M, kg: found while reading.
    #[schema(ignore)]
    pub wn_and_total: (f64, f64),
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<BalancingLimitRequest>);
static LIMIT_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<VibrationLimitInput>);

/// An unbalance checked against the vibration limit.
#[derive(Debug, Serialize, ToSchema)]
pub struct UnbalanceCheck {
    /// The permissible residual unbalance, kg·m.
    #[schema(example = 1.14e-4)]
    pub permissible_unbalance: f64,
    /// The same, g·mm.
    #[schema(example = 114.0)]
    pub permissible_unbalance_g_mm: f64,
    /// The housing vibration amplitude that unbalance causes at the operating speed, m.
    #[schema(example = 2.1e-5)]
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
#[derive(Debug, Serialize, ToSchema)]
pub struct BalancingLimitResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// r = Ω/ωn at the operating speed.
    #[schema(example = 0.8)]
    pub frequency_ratio: f64,
    /// r²·H(r): housing amplitude over U/M.
    #[schema(example = 1.777)]
    pub amplification: f64,
    /// The limit as a displacement amplitude, m (velocity/Ω, acceleration/Ω²).
    #[schema(example = 3.58e-4)]
    pub allowed_amplitude: f64,
    /// The largest unbalance U = X_allowed·M/(r²H) that keeps the vibration within the limit, kg·m.
    #[schema(example = 0.0366)]
    pub max_unbalance: f64,
    /// The same, g·mm.
    #[schema(example = 36_600.0)]
    pub max_unbalance_g_mm: f64,
    /// U_max/m_r, m (with `rotor_mass`).
    #[schema(example = 3.2e-4)]
    pub max_eccentricity: Option<f64>,
    /// The same, µm.
    #[schema(example = 321.0)]
    pub max_eccentricity_um: Option<f64>,
    /// Balance quality e·Ω, mm/s (with `rotor_mass`).
    #[schema(example = 16.8)]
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
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/max_unbalance_g_mm", "largest unbalance [g·mm]"),
        ("/balance_quality_mm_s", "balance quality [mm/s]"),
        ("/required_grade", "required grade"),
    ];
    const TABLES: bool = false;
    type Request = BalancingLimitRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, _: &Ctx) -> Option<BalancingLimitRequest> {
        let system = read_system_input(r, map, Accept::Stable);
        let sys = system.as_ref().map(|s| s.sdof.clone());
        if let Some(s) = &sys {
            require_translational(r, s, "balancing-limit");
        }
        if let Some(s) = &sys {
            require_mass(r, s);
        }
        let hz = required_frequency(r, map, "", "frequency", false);
        let limit = if present(map, "limit") {
            r.child(map, "", "limit", &LIMIT_FIELDS).and_then(|l| {
                let which = r.one_of(l, "/limit", &["displacement", "velocity", "acceleration"])?;
                let dim = match which {
                    "displacement" => Dimension::LENGTH,
                    "velocity" => Dimension::VELOCITY,
                    _ => Dimension::ACCELERATION,
                };
                let value = required_positive(r, l, "/limit", which, dim, "the limit")?;
                let given = |name| Some(value).filter(|_| which == name);
                Some(VibrationLimitInput {
                    displacement: given("displacement"),
                    velocity: given("velocity"),
                    acceleration: given("acceleration"),
                    given: (which, value),
                })
            })
        } else {
            r.error(
                "/limit",
                "required: {\"displacement\" | \"velocity\" | \"acceleration\": …}",
            );
            None
        };
        let rotor = r
            .quantity(map, "", "rotor_mass", Dimension::MASS)
            .map(|q| q.si());
        if let Some(m) = rotor
            && r.check("/rotor_mass", m > 0.0, "must be greater than 0", m)
            && let Some(total) = sys.as_ref().and_then(|s| s.mass())
            && m > total
        {
            r.error(
                "/rotor_mass",
                format!(
                    "must not exceed the total mass system.mass ({} kg), got {}",
                    num(total),
                    num(m)
                ),
            );
        }
        let grade = match map.get("balance_grade") {
            None | Some(Value::Null) => None,
            // A number is a grade too (`6.3`, as a query gives it).
            Some(g @ (Value::String(_) | Value::Number(_))) => match parse_grade(&text_of(g)) {
                Some(g) => Some(g),
                None => {
                    r.error(
                        "/balance_grade",
                        format!(
                            "unknown ISO 21940-11 grade {g:?}; expected one of: {}",
                            grade_list()
                        ),
                    );
                    None
                }
            },
            Some(other) => {
                r.error(
                    "/balance_grade",
                    format!("expected a grade such as \"G6.3\", got {}", show(other)),
                );
                None
            }
        };
        if grade.is_some() && !present(map, "rotor_mass") {
            r.error(
                "/rotor_mass",
                "required with balance_grade: U_per = G·m_r/Ω needs the rotor mass",
            );
        }
        let sys = sys?;
        let wn = natural_frequency_of(r, &sys)?;
        Some(BalancingLimitRequest {
            wn_and_total: (wn, sys.mass()?),
            system: system?,
            frequency: hz?,
            limit: limit?,
            rotor_mass: rotor,
            balance_grade: grade,
        })
    }

    fn cost(_: &BalancingLimitRequest) -> u64 {
        1
    }

    type Answer = BalancingLimitResponse;

    fn solve(request: BalancingLimitRequest) -> Result<BalancingLimitResponse, ApiError> {
        let BalancingLimitRequest {
            system: SystemInput { sdof: sys, .. },
            frequency: hz,
            limit,
            rotor_mass: rotor,
            balance_grade: grade,
            wn_and_total: (wn, total),
        } = request;
        let (kind, value) = limit.given;

        let zeta = sys.damping_ratio().unwrap_or(0.0);
        let w = TAU * hz;
        let ratio = w / wn;
        let gain =
            ratio * ratio * steady_state(ratio, zeta, Param::Request("frequency"))?.amplification;
        let allowed = match kind {
            "displacement" => value,
            "velocity" => value / w,
            _ => value / (w * w),
        };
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
            grade_check: grade.zip(rotor).map(|(g, m)| GradeCheck {
                grade: grade_name(g),
                check: check(iso_permissible_unbalance(g, m, w)),
            }),
            api_tolerance: rotor.map(|m| check(api_tolerance(m, 60.0 * hz))),
        })
    }
}
