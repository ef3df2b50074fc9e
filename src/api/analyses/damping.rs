//! `POST /v1/damping-conversions`: every measure of viscous damping from any one of them.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::system::{self, Properties, SystemInput, Undamped};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::damping::{Measure, damping_ratio, measures};
use crate::solver::{Damper, Param, Sdof, SolverError};
use crate::units::Quantity;
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

/// Two peak amplitudes of a decaying oscillation, `cycles` apart.
#[request(validate)]
#[derive(ToSchema)]
pub struct PeaksInput {
    /// The first peak amplitude: a number, or a string with a unit of any dimension
    /// ("18 mm", "0.5 g"), the same dimension as `later`.
    /// Example: `0.018`.
    #[field(above = 0, required = "a peak amplitude", dimension = json!("unit"))]
    pub first: Quantity,
    /// The later peak amplitude, at most `first`, in the same dimension.
    /// Example: `0.003`.
    #[field(above = 0, required = "a peak amplitude", dimension = json!("unit"))]
    pub later: Quantity,
    /// How many cycles separate the two peaks (the 1st and 4th peak are 3 apart).
    /// Example: `3`.
    #[field(quantity = DIMENSIONLESS, above = 0, required = "how many cycles apart the peaks are")]
    pub cycles: f64,
}

impl PeaksInput {
    /// Both peaks of one dimension.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        if self.first.dimension() != self.later.dimension() {
            r.error(
                pointer(at, Self::KEYS.later),
                format!(
                    "must be of the same dimension as first ({}), got {}",
                    self.first.dimension().name(),
                    self.later.dimension().name()
                ),
            );
        }
    }
}

/// Request of `POST /v1/damping-conversions`: exactly one measure, optionally a system.
#[request(into = DampingConversion, one_of(measure = GivenMeasure), check(needs: half_power_bandwidth, damping, natural_frequency, system))]
#[derive(ToSchema)]
#[schema(example = json!({"log_decrement": 0.5}))]
pub struct DampingConversionRequest {
    /// Damping ratio ζ = c/c_c.
    /// Example: `0.05`.
    #[field(quantity = DIMENSIONLESS, min = 0, one_of = "measure")]
    pub damping_ratio: Option<f64>,
    /// Percent of critical damping, 100·ζ.
    /// Example: `5`.
    #[field(quantity = DIMENSIONLESS, min = 0, one_of = "measure")]
    pub percent_critical: Option<f64>,
    /// Logarithmic decrement δ = ln(x_n/x_{n+1}).
    /// Example: `0.5`.
    #[field(quantity = DIMENSIONLESS, min = 0, one_of = "measure")]
    pub log_decrement: Option<f64>,
    /// Quality factor Q = 1/(2ζ).
    /// Example: `10`.
    #[field(quantity = DIMENSIONLESS, above = 0, one_of = "measure")]
    pub q_factor: Option<f64>,
    /// Loss factor η = 2ζ.
    /// Example: `0.02`.
    #[field(quantity = DIMENSIONLESS, min = 0, one_of = "measure")]
    pub loss_factor: Option<f64>,
    /// Specific damping capacity ψ = ΔW/W = 1 − e^(−2δ), the fraction of energy lost per
    /// cycle.
    /// Example: `0.3`.
    #[field(quantity = DIMENSIONLESS, min = 0, below = 1, one_of = "measure")]
    pub specific_damping_capacity: Option<f64>,
    /// Half-power bandwidth Δf = f₂ − f₁ of the displacement amplitude curve (the two
    /// frequencies where it is the peak over √2); a number is in Hz. Needs
    /// `natural_frequency` (here or in `system`). At most 2^(1/4)·fn ≈ 1.1892·fn.
    /// Example: `"0.2 Hz"`.
    #[field(quantity = FREQUENCY, min = 0, one_of = "measure")]
    pub half_power_bandwidth: Option<f64>,
    /// Undamped natural frequency fn, for `half_power_bandwidth` and for the bandwidth in Hz
    /// in the answer; a number is in Hz.
    /// Example: `2.0`.
    #[field(quantity = FREQUENCY, above = 0)]
    pub natural_frequency: Option<f64>,
    /// Two peak amplitudes and how many cycles apart they are.
    #[field(one_of = "measure")]
    pub peaks: Option<PeaksInput>,
    /// Viscous coefficient c, N·s/m (or "554 N*s/m"); needs `system` with mass and a
    /// spring.
    /// Example: `"554 N*s/m"`.
    #[field(quantity = DAMPING, min = 0, one_of = "measure")]
    pub damping: Option<f64>,
    /// A system without damping (mass and one of stiffness, natural_frequency,
    /// static_deflection): the answer then also has the coefficients and `properties`.
    #[field(with = system::undamped(DampingConversions::NAME))]
    #[schema(value_type = Option<SystemInput>)]
    pub system: Option<Undamped>,
}

/// A conversion as the solver takes it: the one measure, the system, the natural frequency.
pub struct DampingConversion {
    measure: Measure,
    system: Option<Undamped>,
    natural_frequency: Option<f64>,
}

impl DampingConversionRequest {
    /// The natural frequency the bandwidth is of: given, or the system's.
    fn natural_frequency_hz(
        natural_frequency: Option<f64>,
        system: &Option<Undamped>,
    ) -> Option<f64> {
        natural_frequency.or_else(|| {
            system
                .as_ref()
                .and_then(|(mass, spring)| Sdof::new(*mass, *spring, Damper::None).ok())
                .and_then(|s| s.natural_frequency())
                .map(|w| w / TAU)
        })
    }

    /// A bandwidth needs a natural frequency; a coefficient a system with mass and spring.
    fn needs(
        r: &mut Reader,
        _: &str,
        half_power_bandwidth: &Option<f64>,
        damping: &Option<f64>,
        natural_frequency: &Option<f64>,
        system: &Option<Undamped>,
    ) {
        let k = Self::KEYS;
        if half_power_bandwidth.is_some()
            && Self::natural_frequency_hz(*natural_frequency, system).is_none()
        {
            r.error(
                path(&[k.natural_frequency]),
                "required with half_power_bandwidth (or give a system)",
            );
        }
        if damping.is_some() {
            match system {
                None => r.error(
                    path(&[k.system]),
                    "required with damping: ζ = c/(2√(km)) needs the mass and the stiffness",
                ),
                Some((None, _)) => r.error(
                    pointer(&path(&[k.system]), "mass"),
                    "required with damping: ζ = c/(2√(km))",
                ),
                Some(_) => {}
            }
        }
    }

    /// The measure given, as the solver takes it (a bandwidth with its natural frequency, a
    /// coefficient with the system's mass and stiffness, which `needs` has made sure of).
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<DampingConversion> {
        let k = Self::KEYS;
        let measure = match self.measure {
            GivenMeasure::DampingRatio(z) => Measure::DampingRatio(z),
            GivenMeasure::PercentCritical(p) => Measure::PercentCritical(p),
            GivenMeasure::LogDecrement(d) => Measure::LogDecrement(d),
            GivenMeasure::QFactor(q) => Measure::QFactor(q),
            GivenMeasure::LossFactor(e) => Measure::LossFactor(e),
            GivenMeasure::SpecificDampingCapacity(psi) => Measure::SpecificDampingCapacity(psi),
            GivenMeasure::HalfPowerBandwidth(bandwidth) => {
                let Some(natural_frequency) =
                    Self::natural_frequency_hz(self.natural_frequency, &self.system)
                else {
                    r.error(
                        path(&[k.natural_frequency]),
                        "required with half_power_bandwidth (or give a system)",
                    );
                    return None;
                };
                Measure::HalfPowerBandwidth {
                    bandwidth,
                    natural_frequency,
                }
            }
            GivenMeasure::Peaks(p) => Measure::Peaks {
                first: p.first.si(),
                later: p.later.si(),
                cycles: p.cycles,
            },
            GivenMeasure::Damping(c) => {
                let sys = self
                    .system
                    .and_then(|(mass, spring)| Sdof::new(mass, spring, Damper::None).ok());
                let Some((mass, stiffness)) = sys.and_then(|s| Some((s.mass()?, s.stiffness()?)))
                else {
                    r.error(
                        path(&[k.system]),
                        "required with damping: ζ = c/(2√(km)) needs the mass and the stiffness",
                    );
                    return None;
                };
                Measure::Coefficient {
                    damping: c,
                    mass,
                    stiffness,
                }
            }
        };
        Some(DampingConversion {
            measure,
            system: self.system,
            natural_frequency: self.natural_frequency,
        })
    }
}

/// Every measure of the damping. `null` where a measure does not exist for this ζ.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct DampingConversionResponse {
    /// Damping ratio ζ.
    #[schema(example = 0.079_28)]
    #[unit("1")]
    pub damping_ratio: f64,
    /// 100·ζ.
    #[schema(example = 7.928)]
    #[unit("1")]
    pub percent_critical: f64,
    /// Logarithmic decrement δ = 2πζ/√(1−ζ²); `null` for ζ ≥ 1.
    #[schema(example = 0.5)]
    #[unit("1")]
    pub log_decrement: Option<f64>,
    /// Quality factor Q = 1/(2ζ); `null` for ζ = 0.
    #[schema(example = 6.307)]
    #[unit("1")]
    pub q_factor: Option<f64>,
    /// Loss factor η = 2ζ.
    #[schema(example = 0.158_56)]
    #[unit("1")]
    pub loss_factor: f64,
    /// Specific damping capacity ψ = 1 − e^(−2δ); `null` for ζ ≥ 1.
    #[schema(example = 0.632_12)]
    #[unit("1")]
    pub specific_damping_capacity: Option<f64>,
    /// `undamped`, `underdamped`, `critically_damped` or `overdamped`.
    #[schema(example = "underdamped", value_type = crate::api::inputs::named::Regime)]
    pub regime: &'static str,
    /// Half-power bandwidth over the natural frequency, (f₂ − f₁)/fn = r₂ − r₁ with
    /// r₁,₂² = 1 − 2ζ² ∓ 2ζ√(1−ζ²); `null` for ζ > sin(π/8) ≈ 0.3827.
    #[schema(example = 0.158_1)]
    #[unit("1")]
    pub half_power_bandwidth_ratio: Option<f64>,
    /// Half-power bandwidth f₂ − f₁, Hz; `null` without a natural frequency.
    #[schema(example = 0.316_2)]
    #[unit("Hz")]
    pub half_power_bandwidth_hz: Option<f64>,
    /// Viscous coefficient c = ζ·c_c, N·s/m; `null` without a system with mass.
    #[schema(example = 158.6)]
    #[unit("N*s/m")]
    pub damping: Option<f64>,
    /// Critical damping c_c = 2√(km), N·s/m; `null` without a system with mass.
    #[schema(example = 2000.0)]
    #[unit("N*s/m")]
    pub critical_damping: Option<f64>,
    /// Properties of the system with this damping; `null` without a system.
    pub properties: Option<Properties>,
}

/// Converts one measure of damping into all the others.
///
/// Exact relations, not small-damping approximations: δ = 2πζ/√(1−ζ²), Q = 1/(2ζ), η = 2ζ,
/// ψ = 1 − e^(−2δ), δ = ln(x₁/x_{1+N})/N, ζ = c/(2√(km)), and the half-power bandwidth of the
/// displacement amplitude curve.
#[utoipa::path(
    post,
    path = "/v1/damping-conversions",
    tag = "analyses",
    request_body(content = DampingConversionRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Every measure of the damping.",
         body = DampingConversionResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn damping_conversions(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<DampingConversions>(body).await
}

/// `/v1/damping-conversions`.
pub struct DampingConversions;

impl Analysis for DampingConversions {
    const NAME: &'static str = "damping-conversions";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/damping_ratio", "damping ratio ζ"),
        ("/q_factor", "Q"),
        ("/log_decrement", "log decrement δ"),
        ("/loss_factor", "loss factor η"),
        ("/regime", "regime"),
    ];
    const TABLES: bool = false;
    type Request = DampingConversionRequest;

    fn cost(_: &DampingConversion) -> u64 {
        1
    }

    type Answer = DampingConversionResponse;

    fn solve(request: DampingConversion) -> Result<DampingConversionResponse, ApiError> {
        let DampingConversion {
            measure,
            system,
            natural_frequency,
        } = request;

        let zeta =
            damping_ratio(measure).map_err(|e| ApiError::from_solver(&e, measure_pointer(&e)))?;
        let m = measures(zeta)?;
        let system = system
            .map(|(mass, spring)| Sdof::new(mass, spring, Damper::Ratio(zeta)))
            .transpose()?;
        let natural_frequency_hz = natural_frequency.or_else(|| {
            system
                .as_ref()
                .and_then(|s| s.natural_frequency())
                .map(|w| w / TAU)
        });
        Ok(DampingConversionResponse {
            damping_ratio: m.damping_ratio,
            percent_critical: m.percent_critical,
            log_decrement: m.log_decrement,
            q_factor: m.q_factor,
            loss_factor: m.loss_factor,
            specific_damping_capacity: m.specific_damping_capacity,
            regime: m.regime.as_str(),
            half_power_bandwidth_ratio: m.half_power_bandwidth_ratio,
            half_power_bandwidth_hz: m
                .half_power_bandwidth_ratio
                .zip(natural_frequency_hz)
                .map(|(r, f)| r * f),
            damping: system.as_ref().and_then(Sdof::damping),
            critical_damping: system.as_ref().and_then(Sdof::critical_damping),
            properties: system.as_ref().map(Properties::from),
        })
    }
}

/// The pointer of the field a conversion error is about (`peaks/first` → `/peaks/first`).
fn measure_pointer(e: &SolverError) -> String {
    match e.param() {
        // The coefficient's mass and stiffness are the system's, as a whole.
        Param::Mass | Param::Stiffness => path(&[DampingConversionRequest::KEYS.system]),
        param => crate::api::inputs::pointer_of(param).to_string(),
    }
}
