//! `POST /v1/damping-conversions`: every measure of viscous damping from any one of them.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::system::{
    Accept, Properties, SystemInput, read_system, require_translational,
};
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, pointer, present, schema_fields, show};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::damping::{Measure, damping_ratio, measures};
use crate::solver::{Damper, Sdof, Spring};
use crate::units::{Dimension, Quantity};
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// Two peak amplitudes of a decaying oscillation, `cycles` apart.
#[derive(ToSchema)]
pub struct PeaksInput {
    /// The first peak amplitude (> 0): a number, or a string with a unit of any dimension
    /// ("18 mm", "0.5 g"), the same dimension as `later`.
    /// Example: `0.018`.
    #[schema(value_type = Qty, inline)]
    pub first: f64,
    /// The later peak amplitude, 0 < later ≤ first, in the same dimension.
    /// Example: `0.003`.
    #[schema(value_type = Qty, inline)]
    pub later: f64,
    /// How many cycles separate the two peaks (> 0; the 1st and 4th peak are 3 apart).
    #[schema(example = 3)]
    pub cycles: f64,
}

/// Request of `POST /v1/damping-conversions`: exactly one measure, optionally a system.
#[derive(ToSchema)]
#[schema(example = json!({"log_decrement": 0.5}))]
pub struct DampingConversionRequest {
    /// Damping ratio ζ = c/c_c, ≥ 0.
    #[schema(example = 0.05)]
    pub damping_ratio: Option<f64>,
    /// Percent of critical damping, 100·ζ, ≥ 0.
    #[schema(example = 5.0)]
    pub percent_critical: Option<f64>,
    /// Logarithmic decrement δ = ln(x_n/x_{n+1}), ≥ 0.
    #[schema(example = 0.5)]
    pub log_decrement: Option<f64>,
    /// Quality factor Q = 1/(2ζ), > 0.
    #[schema(example = 10.0)]
    pub q_factor: Option<f64>,
    /// Loss factor η = 2ζ, ≥ 0.
    #[schema(example = 0.02)]
    pub loss_factor: Option<f64>,
    /// Specific damping capacity ψ = ΔW/W = 1 − e^(−2δ), the fraction of energy lost per
    /// cycle, 0 ≤ ψ < 1.
    #[schema(example = 0.3)]
    pub specific_damping_capacity: Option<f64>,
    /// Half-power bandwidth Δf = f₂ − f₁ of the displacement amplitude curve (the two
    /// frequencies where it is the peak over √2); a number is in Hz. Needs
    /// `natural_frequency` (here or in `system`). At most 2^(1/4)·fn ≈ 1.1892·fn.
    /// Example: `"0.2 Hz"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub half_power_bandwidth: Option<f64>,
    /// Undamped natural frequency fn, for `half_power_bandwidth` and for the bandwidth in Hz
    /// in the answer; a number is in Hz.
    /// Example: `2.0`.
    #[schema(value_type = Option<Qty>, inline)]
    pub natural_frequency: Option<f64>,
    /// Two peak amplitudes and how many cycles apart they are.
    pub peaks: Option<PeaksInput>,
    /// Viscous coefficient c, N·s/m (or "554 N*s/m"), ≥ 0; needs `system` with mass and a
    /// spring.
    /// Example: `"554 N*s/m"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub damping: Option<f64>,
    /// A system without damping (mass and one of stiffness, natural_frequency,
    /// static_deflection): the answer then also has the coefficients and `properties`.
    #[schema(value_type = Option<SystemInput>)]
    pub system: Option<(Option<f64>, Spring)>,
    /// The one measure given, as the solver takes it.
    #[schema(ignore)]
    pub measure: Measure,
}

impl DampingConversionRequest {
    /// The request of one measure (and its system and natural frequency, if given): each
    /// documented field holds what was given of it.
    fn of(
        measure: Measure,
        system: Option<(Option<f64>, Spring)>,
        natural_frequency: Option<f64>,
    ) -> DampingConversionRequest {
        let mut request = DampingConversionRequest {
            damping_ratio: None,
            percent_critical: None,
            log_decrement: None,
            q_factor: None,
            loss_factor: None,
            specific_damping_capacity: None,
            half_power_bandwidth: None,
            natural_frequency,
            peaks: None,
            damping: None,
            system,
            measure,
        };
        let (given, v) = match measure {
            Measure::DampingRatio(v) => (&mut request.damping_ratio, v),
            Measure::PercentCritical(v) => (&mut request.percent_critical, v),
            Measure::LogDecrement(v) => (&mut request.log_decrement, v),
            Measure::QFactor(v) => (&mut request.q_factor, v),
            Measure::LossFactor(v) => (&mut request.loss_factor, v),
            Measure::SpecificDampingCapacity(v) => (&mut request.specific_damping_capacity, v),
            Measure::HalfPowerBandwidth { bandwidth: v, .. } => {
                (&mut request.half_power_bandwidth, v)
            }
            Measure::Coefficient { damping: v, .. } => (&mut request.damping, v),
            Measure::Peaks {
                first,
                later,
                cycles,
            } => {
                request.peaks = Some(PeaksInput {
                    first,
                    later,
                    cycles,
                });
                return request;
            }
        };
        *given = Some(v);
        request
    }
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<DampingConversionRequest>);
static PEAKS_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<PeaksInput>);

const MEASURES: [&str; 9] = [
    "damping_ratio",
    "percent_critical",
    "log_decrement",
    "q_factor",
    "loss_factor",
    "specific_damping_capacity",
    "half_power_bandwidth",
    "peaks",
    "damping",
];

/// Every measure of the damping. `null` where a measure does not exist for this ζ.
#[derive(Debug, Serialize, ToSchema)]
pub struct DampingConversionResponse {
    /// Damping ratio ζ.
    #[schema(example = 0.079_28)]
    pub damping_ratio: f64,
    /// 100·ζ.
    #[schema(example = 7.928)]
    pub percent_critical: f64,
    /// Logarithmic decrement δ = 2πζ/√(1−ζ²); `null` for ζ ≥ 1.
    #[schema(example = 0.5)]
    pub log_decrement: Option<f64>,
    /// Quality factor Q = 1/(2ζ); `null` for ζ = 0.
    #[schema(example = 6.307)]
    pub q_factor: Option<f64>,
    /// Loss factor η = 2ζ.
    #[schema(example = 0.158_56)]
    pub loss_factor: f64,
    /// Specific damping capacity ψ = 1 − e^(−2δ); `null` for ζ ≥ 1.
    #[schema(example = 0.632_12)]
    pub specific_damping_capacity: Option<f64>,
    /// `undamped`, `underdamped`, `critically_damped` or `overdamped`.
    #[schema(example = "underdamped", value_type = crate::api::spec::names::Regime)]
    pub regime: &'static str,
    /// Half-power bandwidth over the natural frequency, (f₂ − f₁)/fn = r₂ − r₁ with
    /// r₁,₂² = 1 − 2ζ² ∓ 2ζ√(1−ζ²); `null` for ζ > sin(π/8) ≈ 0.3827.
    #[schema(example = 0.158_1)]
    pub half_power_bandwidth_ratio: Option<f64>,
    /// Half-power bandwidth f₂ − f₁, Hz; `null` without a natural frequency.
    #[schema(example = 0.316_2)]
    pub half_power_bandwidth_hz: Option<f64>,
    /// Viscous coefficient c = ζ·c_c, N·s/m; `null` without a system with mass.
    #[schema(example = 158.6)]
    pub damping: Option<f64>,
    /// Critical damping c_c = 2√(km), N·s/m; `null` without a system with mass.
    #[schema(example = 2000.0)]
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

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, _: &Ctx) -> Option<DampingConversionRequest> {
        let (measure, system, natural_frequency) = read_request(r, map)?;
        Some(DampingConversionRequest::of(
            measure,
            system,
            natural_frequency,
        ))
    }

    fn cost(_: &DampingConversionRequest) -> u64 {
        1
    }

    type Answer = DampingConversionResponse;

    fn solve(request: DampingConversionRequest) -> Result<DampingConversionResponse, ApiError> {
        let DampingConversionRequest {
            measure,
            system,
            natural_frequency,
            ..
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
fn measure_pointer(e: &crate::solver::SolverError) -> String {
    match e.param() {
        crate::solver::Param::Request("system/mass" | "system/stiffness") => "/system".to_string(),
        param => crate::api::response::error::pointer_of(param),
    }
}

type Parsed = (Measure, Option<(Option<f64>, Spring)>, Option<f64>);

fn read_request(r: &mut Reader, map: &Map<String, Value>) -> Option<Parsed> {
    let which = r.one_of(map, "", &MEASURES);

    let natural_frequency = r
        .quantity(map, "", "natural_frequency", Dimension::FREQUENCY)
        .map(|q| q.hz());
    if let Some(f) = natural_frequency {
        r.check("/natural_frequency", f > 0.0, "must be greater than 0", f);
    }

    let system = if present(map, "system") {
        read_undamped_system(r, map)
    } else {
        None
    };

    let measure = match which? {
        "half_power_bandwidth" => {
            let bw = r.quantity(map, "", "half_power_bandwidth", Dimension::FREQUENCY)?;
            let fn_hz = natural_frequency.or_else(|| {
                system
                    .as_ref()
                    .and_then(|(mass, spring)| Sdof::new(*mass, *spring, Damper::None).ok())
                    .and_then(|s| s.natural_frequency())
                    .map(|w| w / TAU)
            });
            let Some(fn_hz) = fn_hz else {
                if !present(map, "natural_frequency") {
                    r.error(
                        "/natural_frequency",
                        "required with half_power_bandwidth (or give a system)",
                    );
                }
                return None;
            };
            Measure::HalfPowerBandwidth {
                bandwidth: bw.hz(),
                natural_frequency: fn_hz,
            }
        }
        "peaks" => read_peaks(r, map)?,
        "damping" => {
            let c = r.quantity(map, "", "damping", Dimension::DAMPING)?.si();
            let Some((mass, spring)) = system else {
                if !present(map, "system") {
                    r.error(
                        "/system",
                        "required with damping: ζ = c/(2√(km)) needs the mass and the stiffness",
                    );
                }
                return None;
            };
            let sys = Sdof::new(mass, spring, Damper::None).ok()?;
            match (sys.mass(), sys.stiffness()) {
                (Some(m), Some(k)) => Measure::Coefficient {
                    damping: c,
                    mass: m,
                    stiffness: k,
                },
                _ => {
                    r.error("/system/mass", "required with damping: ζ = c/(2√(km))");
                    return None;
                }
            }
        }
        name => {
            let value = r.quantity(map, "", name, Dimension::DIMENSIONLESS)?.si();
            match name {
                "damping_ratio" => Measure::DampingRatio(value),
                "percent_critical" => Measure::PercentCritical(value),
                "log_decrement" => Measure::LogDecrement(value),
                "q_factor" => Measure::QFactor(value),
                "loss_factor" => Measure::LossFactor(value),
                _ => Measure::SpecificDampingCapacity(value),
            }
        }
    };
    if r.has_errors() {
        return None;
    }
    Some((measure, system, natural_frequency))
}

/// The system of a conversion: it must carry no damping of its own.
fn read_undamped_system(r: &mut Reader, map: &Map<String, Value>) -> Option<(Option<f64>, Spring)> {
    if let Some(Value::Object(s)) = map.get("system") {
        for key in ["damping", "damping_ratio"] {
            if present(s, key) {
                r.error(
                    pointer("/system", key),
                    "the system of a conversion carries no damping: give the measure at the top level",
                );
                return None;
            }
        }
    }
    let sys = read_system(r, map, Accept::Stable)?;
    require_translational(r, &sys, "damping-conversions");
    let spring = match (sys.stiffness(), sys.mass()) {
        (Some(k), Some(_)) => Spring::Stiffness(k),
        _ => Spring::NaturalFrequency(sys.natural_frequency()?),
    };
    Some((sys.mass(), spring))
}

fn read_peaks(r: &mut Reader, map: &Map<String, Value>) -> Option<Measure> {
    let peaks = r.child(map, "", "peaks", &PEAKS_FIELDS)?;
    let mut amplitude = |key: &str| -> Option<Quantity> {
        let here = pointer("/peaks", key);
        match peaks.get(key) {
            None | Some(Value::Null) => {
                r.error(here, "required: a peak amplitude");
                None
            }
            Some(Value::Number(n)) => {
                match Quantity::from_number(
                    n.as_f64().unwrap_or(f64::NAN),
                    Dimension::DIMENSIONLESS,
                ) {
                    Ok(q) => Some(q),
                    Err(e) => {
                        r.error(here, e.to_string());
                        None
                    }
                }
            }
            Some(Value::String(s)) => match Quantity::parse_any(s) {
                Ok(q) => Some(q),
                Err(e) => {
                    r.error(here, e.to_string());
                    None
                }
            },
            Some(other) => {
                r.error(
                    here,
                    format!(
                        "expected a number or a string \"<number> <unit>\", got {}",
                        show(other)
                    ),
                );
                None
            }
        }
    };
    let first = amplitude("first");
    let later = amplitude("later");
    let cycles = match peaks.get("cycles") {
        None | Some(Value::Null) => {
            r.error(
                "/peaks/cycles",
                "required: how many cycles apart the peaks are",
            );
            None
        }
        Some(v) => match v.as_f64() {
            Some(n) => r.computable("/peaks/cycles", n),
            None => {
                r.error(
                    "/peaks/cycles",
                    format!("expected a number, got {}", show(v)),
                );
                None
            }
        },
    };
    let (first, later, cycles) = (first?, later?, cycles?);
    if first.dimension() != later.dimension() {
        r.error(
            "/peaks/later",
            format!(
                "must be of the same dimension as first ({}), got {}",
                first.dimension().name(),
                later.dimension().name()
            ),
        );
        return None;
    }
    Some(Measure::Peaks {
        first: first.si(),
        later: later.si(),
        cycles,
    })
}
