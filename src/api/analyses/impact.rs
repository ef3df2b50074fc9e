//! `POST /v1/impact`: a mass arriving at speed v against a spring–damper buffer.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::{DEFAULT_SWEEP_POINTS, required_positive};
use crate::api::inputs::system::{
    Accept, Properties, SystemInput, read_system_input, require_translational,
};
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::harmonic::sweep_points;
use crate::solver::{Damper, Sdof, Spring};
use crate::units::Dimension;
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::sync::LazyLock;
use utoipa::ToSchema;

/// A range of damping ratios to repeat the impact over.
#[derive(ToSchema)]
pub struct DampingSweepInput {
    /// First ζ, ≥ 0.
    #[schema(example = 0.0)]
    pub from: f64,
    /// Last ζ, greater than `from`.
    #[schema(example = 2.0)]
    pub to: f64,
    /// Number of values, 2 to 100,000. Default 200.
    #[schema(example = 5, minimum = 2, maximum = 100_000, value_type = Option<u64>)]
    pub points: u64,
}

impl DampingSweepInput {
    /// The damping ratios, evenly spaced from `from` to `to`.
    pub fn ratios(&self) -> Vec<f64> {
        sweep_points(self.from, self.to, self.points as usize, false)
    }
}

/// Request of `POST /v1/impact`.
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "200 kg", "stiffness": "50 kN/m", "damping_ratio": 0.3},
    "speed": "5 km/h",
    "damping_sweep": {"from": 0, "to": 2, "points": 5}
}))]
pub struct ImpactRequest {
    /// The moving mass (`mass`) and the buffer (stiffness > 0, damping ≥ 0).
    pub system: SystemInput,
    /// Arrival speed v, m/s; or "5 km/h", "3 ft/s". Must be > 0.
    /// Example: `"2 m/s"`.
    #[schema(value_type = Qty, inline)]
    pub speed: f64,
    /// Repeat the impact over a range of ζ (same mass and stiffness), optional.
    pub damping_sweep: Option<DampingSweepInput>,
    /// The moving mass and the buffer's stiffness, found while reading.
    #[schema(ignore)]
    pub mass_and_stiffness: (f64, f64),
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<ImpactRequest>);
static SWEEP_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<DampingSweepInput>);

/// A value and when it occurs.
#[derive(Debug, Serialize, ToSchema)]
pub struct Timed {
    /// The value (m for a compression, N for a force).
    #[schema(example = 0.1)]
    pub value: f64,
    /// When, s after first contact.
    #[schema(example = 0.05)]
    pub time_s: f64,
}

/// The impact at each damping ratio of the sweep.
#[derive(Debug, Serialize, ToSchema)]
pub struct ImpactSweep {
    /// ζ.
    #[schema(example = json!([0.0, 0.5, 1.0]))]
    pub damping_ratio: Vec<f64>,
    /// Contact duration, s.
    #[schema(example = json!([0.2, 0.17, 0.12]))]
    pub contact_duration_s: Vec<f64>,
    /// Largest compression, m.
    #[schema(example = json!([0.1, 0.07, 0.05]))]
    pub max_compression: Vec<f64>,
    /// When the compression is largest (the mass stops), s: the stopping-time curve.
    #[schema(example = json!([0.1, 0.08, 0.06]))]
    pub max_compression_time_s: Vec<f64>,
    /// Largest buffer force, N.
    #[schema(example = json!([5000.0, 4600.0, 5600.0]))]
    pub max_force: Vec<f64>,
    /// Rebound speed, m/s.
    #[schema(example = json!([1.0, 0.2, 0.04]))]
    pub rebound_speed: Vec<f64>,
    /// Coefficient of restitution, rebound/arrival speed.
    #[schema(example = json!([1.0, 0.2, 0.04]))]
    pub coefficient_of_restitution: Vec<f64>,
}

/// Response of `POST /v1/impact`.
#[derive(Debug, Serialize, ToSchema)]
pub struct ImpactResponse {
    /// Properties of the mass on the buffer.
    pub properties: Properties,
    /// How long the mass stays in contact (until the buffer force k·x + c·ẋ is 0), s.
    #[schema(example = 0.193)]
    pub contact_duration_s: f64,
    /// Largest compression of the buffer (at the zero of the velocity), m.
    pub max_compression: Timed,
    /// Largest buffer force k·x + c·ẋ (c·v at first contact when the damper dominates), N.
    pub max_force: Timed,
    /// Speed at which the mass leaves the buffer, m/s.
    #[schema(example = 0.53)]
    pub rebound_speed: f64,
    /// Rebound over arrival speed (1 undamped).
    #[schema(example = 0.38)]
    pub coefficient_of_restitution: f64,
    /// The same at each ζ of `damping_sweep`; `null` without one.
    pub damping_sweep: Option<ImpactSweep>,
}

/// Impact of a moving mass on a spring–damper buffer: contact duration, largest compression and
/// force, rebound speed and restitution, and how they change with ζ (Childs, Lecture 8,
/// Example XP3.2, the cart).
#[utoipa::path(
    post,
    path = "/v1/impact",
    tag = "analyses",
    request_body(content = ImpactRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Contact duration, compression, force, rebound.",
         body = ImpactResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn impact(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<Impact>(body).await
}

/// `/v1/impact`.
pub struct Impact;

impl Analysis for Impact {
    const NAME: &'static str = "impact";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/max_compression/value", "largest compression [m]"),
        ("/max_force/value", "largest force [N]"),
        ("/contact_duration_s", "contact [s]"),
        ("/coefficient_of_restitution", "restitution"),
    ];
    const TABLES: bool = false;
    type Request = ImpactRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, ctx: &Ctx) -> Option<ImpactRequest> {
        let system = read_system_input(r, map, Accept::Stable);
        let sys = system.as_ref().map(|s| s.sdof.clone());
        if let Some(s) = &sys {
            require_translational(r, s, "impact");
            if s.mass().is_none() || s.stiffness().is_none() {
                r.error(
                    "/system/mass",
                    "required: the moving mass (and so the buffer's stiffness)",
                );
            }
        }
        let speed = required_positive(
            r,
            map,
            "",
            "speed",
            Dimension::VELOCITY,
            "the arrival speed",
        );
        let sweep = read_damping_sweep(r, map, ctx.limits.max_sweep_points);
        let sys = sys?;
        Some(ImpactRequest {
            mass_and_stiffness: (sys.mass()?, sys.stiffness()?),
            system: system?,
            speed: speed?,
            damping_sweep: sweep,
        })
    }

    fn cost(request: &ImpactRequest) -> u64 {
        request.damping_sweep.as_ref().map_or(1, |z| z.points)
    }

    type Answer = ImpactResponse;

    fn solve(request: ImpactRequest) -> Result<ImpactResponse, ApiError> {
        let ImpactRequest {
            system: SystemInput { sdof: sys, .. },
            speed,
            damping_sweep,
            mass_and_stiffness,
        } = request;
        let sweep = damping_sweep.map(|s| s.ratios());
        impacts(&sys, mass_and_stiffness, speed, sweep)
    }
}

/// The impact, and the same impact over the damping sweep.
fn impacts(
    sys: &Sdof,
    (m, k): (f64, f64),
    speed: f64,
    sweep: Option<Vec<f64>>,
) -> Result<ImpactResponse, ApiError> {
    let hit = sys.impact(speed)?;
    let damping_sweep = match sweep {
        Some(zetas) => {
            let mut out = ImpactSweep {
                damping_ratio: Vec::new(),
                contact_duration_s: Vec::new(),
                max_compression: Vec::new(),
                max_compression_time_s: Vec::new(),
                max_force: Vec::new(),
                rebound_speed: Vec::new(),
                coefficient_of_restitution: Vec::new(),
            };
            for z in zetas {
                let h =
                    Sdof::new(Some(m), Spring::Stiffness(k), Damper::Ratio(z))?.impact(speed)?;
                out.damping_ratio.push(z);
                out.contact_duration_s.push(h.contact_duration);
                out.max_compression.push(h.max_compression.0);
                out.max_compression_time_s.push(h.max_compression.1);
                out.max_force.push(h.max_force.0);
                out.rebound_speed.push(h.rebound_speed);
                out.coefficient_of_restitution.push(h.rebound_speed / speed);
            }
            Some(out)
        }
        None => None,
    };
    Ok(ImpactResponse {
        properties: Properties::from(sys),
        contact_duration_s: hit.contact_duration,
        max_compression: Timed {
            value: hit.max_compression.0,
            time_s: hit.max_compression.1,
        },
        max_force: Timed {
            value: hit.max_force.0,
            time_s: hit.max_force.1,
        },
        rebound_speed: hit.rebound_speed,
        coefficient_of_restitution: hit.rebound_speed / speed,
        damping_sweep,
    })
}

fn read_damping_sweep(
    r: &mut Reader,
    map: &Map<String, Value>,
    max_points: u64,
) -> Option<DampingSweepInput> {
    let s = r.child(map, "", "damping_sweep", &SWEEP_FIELDS)?;
    let at = "/damping_sweep";
    let mut bound = |key: &str| {
        let q = r
            .quantity(s, at, key, Dimension::DIMENSIONLESS)
            .map(|q| q.si());
        if q.is_none() && !present(s, key) {
            r.error(pointer(at, key), "required: a damping ratio");
        }
        q
    };
    let (from, to) = (bound("from"), bound("to"));
    let points = r
        .count(s, at, "points", 2, max_points)
        .unwrap_or(DEFAULT_SWEEP_POINTS);
    let (from, to) = (from?, to?);
    if !r.check(
        "/damping_sweep/from",
        from >= 0.0,
        "must not be negative",
        from,
    ) {
        return None;
    }
    if to <= from {
        r.error(
            "/damping_sweep/to",
            format!("must be greater than from ({}), got {}", num(from), num(to)),
        );
        return None;
    }
    Some(DampingSweepInput { from, to, points })
}
