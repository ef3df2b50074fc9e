//! `POST /v1/impact`: a mass arriving at speed v against a spring–damper buffer.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::system::{self, Properties, SystemInput};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::request;
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::harmonic::sweep_points;
use crate::solver::{Damper, Param, Sdof, Spring};
use crate::units::num;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

/// A range of damping ratios to repeat the impact over.
#[request(validate)]
#[derive(ToSchema)]
pub struct DampingSweepInput {
    /// First ζ.
    /// Example: `0`.
    #[field(quantity = DIMENSIONLESS, min = 0, required = "a damping ratio")]
    pub from: f64,
    /// Last ζ, greater than `from`.
    /// Example: `2`.
    #[field(quantity = DIMENSIONLESS, required = "a damping ratio")]
    pub to: f64,
    /// Number of values, from 2 to the service's `MAX_SWEEP_POINTS` (100,000 unless
    /// configured).
    #[field(min = 2, limit = max_sweep_points, default = 200)]
    #[schema(example = 5, value_type = Option<u64>)]
    pub points: u64,
}

impl DampingSweepInput {
    /// The range ends above its start.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        if self.to <= self.from {
            r.error(
                pointer(at, Self::KEYS.to),
                format!(
                    "must be greater than from ({}), got {}",
                    num(self.from),
                    num(self.to)
                ),
            );
        }
    }

    /// The damping ratios, evenly spaced from `from` to `to`.
    pub fn ratios(&self) -> Vec<f64> {
        sweep_points(self.from, self.to, self.points as usize, false)
    }
}

/// Request of `POST /v1/impact`.
#[request(into = ImpactInput, check(buffer: system))]
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "200 kg", "stiffness": "50 kN/m", "damping_ratio": 0.3},
    "speed": "5 km/h",
    "damping_sweep": {"from": 0, "to": 2, "points": 5}
}))]
pub struct ImpactRequest {
    /// The moving mass (`mass`) and the buffer (stiffness > 0, damping ≥ 0).
    #[field(with = system::translational(Impact::NAME, false))]
    pub system: SystemInput,
    /// Arrival speed v, m/s; or "5 km/h", "3 ft/s".
    /// Example: `"2 m/s"`.
    #[field(quantity = VELOCITY, above = 0, required = "the arrival speed")]
    pub speed: f64,
    /// Repeat the impact over a range of ζ (same mass and stiffness), optional.
    pub damping_sweep: Option<DampingSweepInput>,
}

/// An impact request as its answer takes it: the request, the moving mass and the buffer's
/// stiffness.
pub struct ImpactInput {
    request: ImpactRequest,
    mass_and_stiffness: (f64, f64),
}

impl ImpactRequest {
    /// The moving mass and the buffer's stiffness are needed.
    fn buffer(r: &mut Reader, _: &str, system: &SystemInput) {
        if system.sdof.mass().is_none() || system.sdof.stiffness().is_none() {
            r.error(
                system.pointer_of(Param::Mass),
                "required: the moving mass (and so the buffer's stiffness)",
            );
        }
    }

    /// The moving mass and the buffer's stiffness (which `buffer` has made sure of).
    fn validate(self, _: &mut Reader, _: &str, _: &Ctx) -> Option<ImpactInput> {
        let sys = &self.system.sdof;
        let mass_and_stiffness = (sys.mass()?, sys.stiffness()?);
        Some(ImpactInput {
            request: self,
            mass_and_stiffness,
        })
    }
}

/// A value and when it occurs: a type per quantity, so that the value's unit is in the spec.
macro_rules! timed {
    ($(#[$doc:meta])* $name:ident, $unit:literal, $example:literal) => {
        $(#[$doc])*
        #[answer]
        #[derive(Debug, Serialize, ToSchema)]
        pub struct $name {
            /// The value.
            #[unit($unit)]
            #[schema(example = $example)]
            pub value: f64,
            /// When, s after first contact.
            #[unit("s")]
            #[schema(example = 0.05)]
            pub time_s: f64,
        }
    };
}

timed!(
    /// The largest compression, m, and when it occurs.
    TimedCompression,
    "m",
    0.1
);
timed!(
    /// The largest buffer force, N, and when it occurs.
    TimedForce,
    "N",
    1.2e4
);

/// The impact at each damping ratio of the sweep.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ImpactSweep {
    /// ζ.
    #[schema(example = json!([0.0, 0.5, 1.0]))]
    #[unit("1")]
    pub damping_ratio: Vec<f64>,
    /// Contact duration, s.
    #[schema(example = json!([0.2, 0.17, 0.12]))]
    #[unit("s")]
    pub contact_duration_s: Vec<f64>,
    /// Largest compression, m.
    #[schema(example = json!([0.1, 0.07, 0.05]))]
    #[unit("m")]
    pub max_compression: Vec<f64>,
    /// When the compression is largest (the mass stops), s: the stopping-time curve.
    #[schema(example = json!([0.1, 0.08, 0.06]))]
    #[unit("s")]
    pub max_compression_time_s: Vec<f64>,
    /// Largest buffer force, N.
    #[schema(example = json!([5000.0, 4600.0, 5600.0]))]
    #[unit("N")]
    pub max_force: Vec<f64>,
    /// Rebound speed, m/s.
    #[schema(example = json!([1.0, 0.2, 0.04]))]
    #[unit("m/s")]
    pub rebound_speed: Vec<f64>,
    /// Coefficient of restitution, rebound/arrival speed.
    #[schema(example = json!([1.0, 0.2, 0.04]))]
    #[unit("1")]
    pub coefficient_of_restitution: Vec<f64>,
}

/// Response of `POST /v1/impact`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct ImpactResponse {
    /// Properties of the mass on the buffer.
    pub properties: Properties,
    /// How long the mass stays in contact (until the buffer force k·x + c·ẋ is 0), s.
    #[schema(example = 0.193)]
    #[unit("s")]
    pub contact_duration_s: f64,
    /// Largest compression of the buffer (at the zero of the velocity), m.
    pub max_compression: TimedCompression,
    /// Largest buffer force k·x + c·ẋ (c·v at first contact when the damper dominates), N.
    pub max_force: TimedForce,
    /// Speed at which the mass leaves the buffer, m/s.
    #[schema(example = 0.53)]
    #[unit("m/s")]
    pub rebound_speed: f64,
    /// Rebound over arrival speed (1 undamped).
    #[schema(example = 0.38)]
    #[unit("1")]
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

    fn cost(input: &ImpactInput) -> u64 {
        input.request.damping_sweep.as_ref().map_or(1, |z| z.points)
    }

    type Answer = ImpactResponse;

    fn solve(input: ImpactInput) -> Result<ImpactResponse, ApiError> {
        let ImpactInput {
            request:
                ImpactRequest {
                    system: SystemInput { sdof: sys, .. },
                    speed,
                    damping_sweep,
                },
            mass_and_stiffness,
        } = input;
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
        max_compression: TimedCompression {
            value: hit.max_compression.0,
            time_s: hit.max_compression.1,
        },
        max_force: TimedForce {
            value: hit.max_force.0,
            time_s: hit.max_force.1,
        },
        rebound_speed: hit.rebound_speed,
        coefficient_of_restitution: hit.rebound_speed / speed,
        damping_sweep,
    })
}
