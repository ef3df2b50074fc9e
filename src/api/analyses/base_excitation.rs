//! `POST /v1/base-excitation`: steady state under harmonic base motion y = Y·cos(Ωt).

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::{
    Spacing, Sweep, SweepInput, SweepPlot, read_sweep, required_frequency, required_positive,
};
use crate::api::inputs::system::{
    Accept, Properties, SystemInput, natural_frequency_of, read_system_input, require_translational,
};
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, schema_fields};
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::plot::{Curves, Figure, Values, short, system_caption};
use crate::solver::Param;
use crate::solver::Sdof;
use crate::solver::harmonic::{
    base_curves, base_phase_lag, base_resonance, damping_range_for_transmissibility,
    least_damping_for_relative, relative_ratios, steady_state,
};
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::{SQRT_2, TAU};
use std::sync::LazyLock;
use utoipa::ToSchema;

/// Harmonic base motion, by displacement or by acceleration amplitude.
#[derive(ToSchema)]
pub struct BaseInput {
    /// Base displacement amplitude Y, m; or "1 mm", "0.05 in". Give this or `acceleration`.
    /// Example: `"1 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub amplitude: Option<f64>,
    /// Base acceleration amplitude Ω²·Y, m/s²; or "0.25 g", "100 in/s^2".
    /// Example: `"0.25 g"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub acceleration: Option<f64>,
    /// Frequency of the motion; a number is in Hz (or "3600 rpm"). Must be > 0.
    /// Example: `"3600 rpm"`.
    #[schema(value_type = Qty, inline)]
    pub frequency: f64,
}

/// A sinusoidal road profile driven over at constant speed: frequency = speed / wavelength.
#[derive(ToSchema)]
pub struct RoadInput {
    /// Amplitude of the profile Y, m; or "30 mm".
    /// Example: `"30 mm"`.
    #[schema(value_type = Qty, inline)]
    pub amplitude: f64,
    /// Wavelength of the profile, m; or "6 m", "20 ft".
    /// Example: `"6 m"`.
    #[schema(value_type = Qty, inline)]
    pub wavelength: f64,
    /// Vehicle speed, m/s; or "60 km/h", "40 mph".
    /// Example: `"60 km/h"`.
    #[schema(value_type = Qty, inline)]
    pub speed: f64,
}

/// A limit on the mass's motion at the driving frequency: give exactly one.
#[derive(ToSchema)]
pub struct BaseLimitInput {
    /// Largest absolute acceleration amplitude of the mass, m/s²; or "0.5 g".
    /// Example: `"0.5 g"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub acceleration: Option<f64>,
    /// Largest absolute displacement amplitude of the mass, m; or "2 mm".
    /// Example: `"2 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub displacement: Option<f64>,
    /// Largest relative deflection amplitude |x − y| (across spring and damper), m.
    /// Example: `"5 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub relative_displacement: Option<f64>,
    /// The limit as the solver takes it.
    #[schema(ignore)]
    pub limit: Limit,
}

/// Request of `POST /v1/base-excitation`: give `base` or `road`.
#[derive(ToSchema)]
#[schema(example = json!({
    "system": {"mass": "0.5 kg", "stiffness": "1e5 N/m"},
    "base": {"acceleration": "0.25 g", "frequency": "3600 rpm"},
    "limit": {"acceleration": "0.5 g"}
}))]
pub struct BaseExcitationRequest {
    /// The system (k > 0, c ≥ 0).
    pub system: SystemInput,
    /// Base motion by amplitude or acceleration, and frequency.
    pub base: Option<BaseInput>,
    /// Or a road profile.
    pub road: Option<RoadInput>,
    /// A sweep; it holds the base displacement amplitude Y constant.
    pub sweep: Option<SweepInput>,
    /// A limit on the mass's motion (optional).
    pub limit: Option<BaseLimitInput>,
    /// ωn, rad/s (> 0); the base displacement amplitude Y, m, and the frequency, Hz: found
    /// while reading.
    #[schema(ignore)]
    pub found: (f64, f64, f64),
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<BaseExcitationRequest>);
static BASE_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BaseInput>);
static ROAD_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<RoadInput>);
static LIMIT_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BaseLimitInput>);

/// The steady state at the driving frequency.
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseOutput {
    /// Frequency, Hz.
    #[schema(example = 60.0)]
    pub frequency_hz: f64,
    /// Frequency Ω, rad/s.
    #[schema(example = 376.99)]
    pub frequency_rad_s: f64,
    /// r = Ω/ωn.
    #[schema(example = 0.843)]
    pub frequency_ratio: f64,
    /// T = X/Y = √((1+(2ζr)²)/((1−r²)²+(2ζr)²)).
    #[schema(example = 2.0)]
    pub transmissibility: f64,
    /// Lag of the mass behind the base, atan2(2ζr³, 1−r²+(2ζr)²), degrees, 0..180.
    #[schema(example = 21.4)]
    pub phase_lag_deg: f64,
    /// Y, m.
    #[schema(example = 1.725e-5)]
    pub base_amplitude: f64,
    /// Ω²·Y, m/s².
    #[schema(example = 2.4517)]
    pub base_acceleration: f64,
    /// X = T·Y, m.
    #[schema(example = 3.45e-5)]
    pub absolute_amplitude: f64,
    /// Ω²·X, m/s².
    #[schema(example = 4.903)]
    pub absolute_acceleration: f64,
    /// Z = |x − y| amplitude = Y·r²·H, m.
    #[schema(example = 2.6e-5)]
    pub relative_amplitude: f64,
    /// Z/Y = r²·H.
    #[schema(example = 1.5)]
    pub relative_ratio: f64,
    /// Force through spring and damper, k·Z·√(1+(2ζr)²) = m·Ω²·X, N; `null` without the mass.
    #[schema(example = 2.45)]
    pub transmitted_force: Option<f64>,
}

/// The peak of the transmissibility.
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseResonance {
    /// r = √(√(1+8ζ²) − 1)/(2ζ) (→ 1 as ζ → 0).
    #[schema(example = 0.95)]
    pub frequency_ratio: f64,
    /// Frequency of the peak, Hz.
    #[schema(example = 67.6)]
    pub frequency_hz: f64,
    /// T at the peak; `null` when undamped (unbounded).
    #[schema(example = 2.1)]
    pub transmissibility: Option<f64>,
}

/// The response over the sweep, at constant base displacement Y.
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseSweep {
    /// Frequencies, Hz.
    #[schema(example = json!([10.0, 50.0, 100.0]))]
    pub frequency_hz: Vec<f64>,
    /// r.
    #[schema(example = json!([0.14, 0.7, 1.4]))]
    pub frequency_ratio: Vec<f64>,
    /// T; `null` where unbounded.
    #[schema(example = json!([1.02, 1.96, 1.0]))]
    pub transmissibility: Vec<Option<f64>>,
    /// X = T·Y, m; `null` where unbounded.
    #[schema(example = json!([1e-5, 2e-5, 1e-5]))]
    pub absolute_amplitude: Vec<Option<f64>>,
    /// Z = Y·r²·H, m; `null` where unbounded.
    #[schema(example = json!([2e-7, 1e-5, 2e-5]))]
    pub relative_amplitude: Vec<Option<f64>>,
    /// Lag of the mass behind the base, degrees.
    #[schema(example = json!([0.5, 10.0, 120.0]))]
    pub phase_lag_deg: Vec<f64>,
}

/// The damping that meets the limit at the driving frequency.
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseLimit {
    /// Whether some damping meets the limit at this frequency.
    #[schema(example = true)]
    pub achievable: bool,
    /// Whether the system as given meets it.
    #[schema(example = false)]
    pub met: bool,
    /// Least ζ that meets it (0 when any ζ up to the maximum does); `null` if not achievable.
    #[schema(example = 0.2793)]
    pub damping_ratio_min: Option<f64>,
    /// Greatest ζ that meets it; `null` if unbounded (below r = √2) or not achievable.
    #[schema(example = json!(null))]
    pub damping_ratio_max: Option<f64>,
    /// ζ_min·c_c, N·s/m; `null` without the mass.
    #[schema(example = 124.9)]
    pub damping_min: Option<f64>,
    /// ζ_max·c_c, N·s/m; `null` if unbounded or without the mass.
    #[schema(example = json!(null))]
    pub damping_max: Option<f64>,
}

/// Response of `POST /v1/base-excitation`.
#[derive(Debug, Serialize, ToSchema)]
pub struct BaseExcitationResponse {
    /// Properties of the system.
    pub properties: Properties,
    /// The steady state at the driving frequency.
    pub response: BaseOutput,
    /// The peak of the transmissibility.
    pub resonance: BaseResonance,
    /// √2: above it, T < 1 (isolation) for every ζ, and damping raises T.
    #[schema(example = json!(std::f64::consts::SQRT_2))]
    pub isolation_frequency_ratio: f64,
    /// The sweep; `null` when none was asked for.
    pub sweep: Option<BaseSweep>,
    /// The damping range for the limit; `null` when none was given.
    pub limit: Option<BaseLimit>,
    /// What the figure needs besides the answer: the system and the sweep's spacing.
    #[serde(skip)]
    #[schema(ignore)]
    pub plot: SweepPlot,
}

/// A limit on the mass's motion as the solution takes it.
#[derive(Debug, Clone, Copy)]
pub enum Limit {
    /// On its absolute displacement amplitude, m (an acceleration limit divided by Ω²).
    Absolute(f64),
    /// On the relative deflection amplitude |x − y|, m.
    Relative(f64),
}

/// Steady-state response to harmonic base motion.
///
/// Transmissibility, phase, absolute and relative motion and the force transmitted, with the
/// base given by displacement, by acceleration (`"0.25 g"`) or as a road profile; the peak; the
/// isolation ratio √2; and for a limit on the mass's motion, the range of damping that meets it
/// (Childs, Lecture 11, Example 3.10).
#[utoipa::path(
    post,
    path = "/v1/base-excitation",
    tag = "analyses",
    request_body(content = BaseExcitationRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The steady state, resonance, sweep and damping range. With `Accept: text/csv` (or `format=csv`): the sweep as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): transmissibility and phase against frequency as an SVG plot, the resonance and the start of isolation marked.",
         content((BaseExcitationResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn base_excitation(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<BaseExcitation>(body).await
}

/// `/v1/base-excitation`.
pub struct BaseExcitation;

impl Analysis for BaseExcitation {
    const NAME: &'static str = "base-excitation";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/properties/natural_frequency_hz", "natural frequency [Hz]"),
        ("/properties/regime", "regime"),
        ("/response/transmissibility", "transmissibility"),
        ("/response/absolute_amplitude", "mass amplitude [m]"),
        ("/resonance/frequency_hz", "resonance [Hz]"),
    ];
    const TABLES: bool = true;
    const NO_TABLE: &'static str = "this request has no sweep";
    const PLOT_DEFAULTS: &'static [(&'static str, &'static str)] = &[
        ("sweep.from", "1 Hz"),
        ("sweep.to", "200 Hz"),
        ("sweep.spacing", "log"),
        ("sweep.points", "400"),
    ];
    type Request = BaseExcitationRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, ctx: &Ctx) -> Option<BaseExcitationRequest> {
        let system = read_system_input(r, map, Accept::Stable);
        let sys = system.as_ref().map(|s| s.sdof.clone());
        if let Some(s) = &sys {
            require_translational(r, s, "base-excitation");
        }
        let motion = read_motion(r, map);
        let sweep = read_sweep(r, map, ctx);
        let limit = read_limit(r, map, motion.as_ref().map(|m| m.hz));
        let motion = motion?;
        let sys = sys?;
        let wn = natural_frequency_of(r, &sys)?;
        Some(BaseExcitationRequest {
            system: system?,
            found: (wn, motion.y, motion.hz),
            base: motion.base,
            road: motion.road,
            sweep,
            limit,
        })
    }

    /// One evaluation and one row per frequency.
    fn cost(request: &BaseExcitationRequest) -> u64 {
        request.sweep.as_ref().map_or(1, |s| s.points)
    }

    type Answer = BaseExcitationResponse;

    fn solve(request: BaseExcitationRequest) -> Result<BaseExcitationResponse, ApiError> {
        // A log sweep is drawn on log axes.
        let log = request.sweep.is_some_and(|s| s.spacing == Spacing::Log);
        let BaseExcitationRequest {
            system: SystemInput { sdof: sys, .. },
            road,
            sweep,
            limit,
            found: (wn, y, hz),
            ..
        } = request;
        let frequency_field = if road.is_some() {
            "road/speed"
        } else {
            "base/frequency"
        };
        solve(
            SweepPlot { sys, log },
            wn,
            y,
            hz,
            frequency_field,
            sweep.map(|s| s.sweep()),
            limit.map(|l| l.limit),
        )
    }

    fn table(answer: BaseExcitationResponse) -> Option<Table> {
        let torsional = answer.plot.sys.is_torsional();
        let _ = torsional;
        let sw = answer.sweep?;
        Some(Table {
            header: vec![
                "frequency_hz",
                "frequency_ratio",
                "transmissibility",
                "absolute_amplitude_m",
                "relative_amplitude_m",
                "phase_lag_deg",
            ],
            columns: vec![
                Cells::Numbers(sw.frequency_hz),
                Cells::Numbers(sw.frequency_ratio),
                Cells::Optional(sw.transmissibility),
                Cells::Optional(sw.absolute_amplitude),
                Cells::Optional(sw.relative_amplitude),
                Cells::Numbers(sw.phase_lag_deg),
            ],
        })
    }

    fn figure(answer: &BaseExcitationResponse) -> Option<Figure<'_>> {
        let sw = answer.sweep.as_ref()?;
        Some(figure(&answer.plot.sys, answer, sw, answer.plot.log))
    }
}

/// The sweep's plot: transmissibility and phase, with the resonance and the frequency above
/// which the mount isolates (r = √2) marked.
fn figure<'a>(
    sys: &Sdof,
    answer: &BaseExcitationResponse,
    sw: &'a BaseSweep,
    x_log: bool,
) -> Figure<'a> {
    let fn_hz = sys.natural_frequency().map(|w| w / TAU);
    let mut figure = Curves {
        title: format!(
            "Base excitation ({})",
            system_caption(sys.damping_ratio(), fn_hz)
        ),
        frequency_hz: &sw.frequency_hz,
        x_log,
        magnitude: (
            "transmissibility X/Y",
            "transmissibility",
            Values::Optional(&sw.transmissibility),
        ),
        phase_deg: &sw.phase_lag_deg,
        resonance_hz: Some(answer.resonance.frequency_hz),
        limit: None,
    }
    .figure();
    if let Some(f) = fn_hz {
        let isolation = answer.isolation_frequency_ratio * f;
        figure.panels[0].verticals.push((
            isolation,
            format!("isolation above {} Hz", short(isolation)),
        ));
    }
    figure
}

/// (Y in m, frequency in Hz) from `base` or `road`.
/// The base motion or road, and (Y, Hz).
fn read_motion(r: &mut Reader, map: &Map<String, Value>) -> Option<Motion> {
    match r.one_of(map, "", &["base", "road"])? {
        "base" => {
            let base = r.child(map, "", "base", &BASE_FIELDS)?;
            let hz = required_frequency(r, base, "/base", "frequency", false);
            let which = r.one_of(base, "/base", &["amplitude", "acceleration"]);
            let value = match which? {
                "amplitude" => {
                    required_positive(r, base, "/base", "amplitude", Dimension::LENGTH, "Y")
                }
                _ => required_positive(
                    r,
                    base,
                    "/base",
                    "acceleration",
                    Dimension::ACCELERATION,
                    "Ω²Y",
                ),
            };
            let (value, hz) = (value?, hz?);
            let w = TAU * hz;
            let given = |name| Some(value).filter(|_| which == Some(name));
            Some(Motion {
                base: Some(BaseInput {
                    amplitude: given("amplitude"),
                    acceleration: given("acceleration"),
                    frequency: hz,
                }),
                road: None,
                y: if which == Some("amplitude") {
                    value
                } else {
                    value / (w * w)
                },
                hz,
            })
        }
        _ => {
            let road = r.child(map, "", "road", &ROAD_FIELDS)?;
            let y = required_positive(
                r,
                road,
                "/road",
                "amplitude",
                Dimension::LENGTH,
                "the profile amplitude",
            );
            let wl = required_positive(
                r,
                road,
                "/road",
                "wavelength",
                Dimension::LENGTH,
                "the wavelength",
            );
            let v = required_positive(r, road, "/road", "speed", Dimension::VELOCITY, "the speed");
            let (y, wavelength, speed) = (y?, wl?, v?);
            Some(Motion {
                base: None,
                road: Some(RoadInput {
                    amplitude: y,
                    wavelength,
                    speed,
                }),
                y,
                hz: speed / wavelength,
            })
        }
    }
}

/// The base motion (or road) as given, and the displacement amplitude Y, m, and frequency,
/// Hz, it means.
struct Motion {
    base: Option<BaseInput>,
    road: Option<RoadInput>,
    y: f64,
    hz: f64,
}

fn read_limit(r: &mut Reader, map: &Map<String, Value>, hz: Option<f64>) -> Option<BaseLimitInput> {
    let known = &LIMIT_FIELDS;
    let limit = r.child(map, "", "limit", known)?;
    let which = r.one_of(
        limit,
        "/limit",
        &["acceleration", "displacement", "relative_displacement"],
    )?;
    let (dim, what) = match which {
        "acceleration" => (Dimension::ACCELERATION, "the acceleration limit"),
        _ => (Dimension::LENGTH, "the displacement limit"),
    };
    let value = required_positive(r, limit, "/limit", which, dim, what)?;
    let w = TAU * hz?;
    let given = |name| Some(value).filter(|_| which == name);
    Some(BaseLimitInput {
        acceleration: given("acceleration"),
        displacement: given("displacement"),
        relative_displacement: given("relative_displacement"),
        limit: match which {
            "acceleration" => Limit::Absolute(value / (w * w)),
            "displacement" => Limit::Absolute(value),
            _ => Limit::Relative(value),
        },
    })
}

fn solve(
    plot: SweepPlot,
    wn: f64,
    y: f64,
    hz: f64,
    frequency_field: &'static str,
    sweep: Option<Sweep>,
    limit: Option<Limit>,
) -> Result<BaseExcitationResponse, ApiError> {
    let sys = &plot.sys;
    let zeta = sys.damping_ratio().unwrap_or(0.0);
    let w = TAU * hz;
    let r = w / wn;
    let state = steady_state(r, zeta, Param::Request(frequency_field))?;
    let t = state.transmissibility;
    let rel = r * r * state.amplification;
    let x = t * y;
    let response = BaseOutput {
        frequency_hz: hz,
        frequency_rad_s: w,
        frequency_ratio: r,
        transmissibility: t,
        phase_lag_deg: base_phase_lag(r, zeta).to_degrees(),
        base_amplitude: y,
        base_acceleration: w * w * y,
        absolute_amplitude: x,
        absolute_acceleration: w * w * x,
        relative_amplitude: rel * y,
        relative_ratio: rel,
        transmitted_force: sys.mass().map(|m| m * w * w * x),
    };
    let (rr, tr) = base_resonance(zeta);
    let sweep = sweep.map(|s| {
        let c = base_curves(&s.values, wn, zeta);
        BaseSweep {
            absolute_amplitude: c.magnitude.iter().map(|t| t.map(|t| t * y)).collect(),
            relative_amplitude: relative_ratios(&c.ratio, zeta)
                .into_iter()
                .map(|q| q.map(|q| q * y))
                .collect(),
            transmissibility: c.magnitude,
            phase_lag_deg: c.phase_lag_deg,
            frequency_ratio: c.ratio,
            frequency_hz: s.values,
        }
    });
    let limit = limit.map(|l| {
        let (range, met) = match l {
            Limit::Absolute(x_lim) => {
                (damping_range_for_transmissibility(r, x_lim / y), x <= x_lim)
            }
            Limit::Relative(z_lim) => (
                Some((least_damping_for_relative(r, z_lim / y), None)),
                rel * y <= z_lim,
            ),
        };
        let cc = sys.critical_damping();
        BaseLimit {
            achievable: range.is_some(),
            met,
            damping_ratio_min: range.map(|(lo, _)| lo),
            damping_ratio_max: range.and_then(|(_, hi)| hi),
            damping_min: range.zip(cc).map(|((lo, _), cc)| lo * cc),
            damping_max: range.and_then(|(_, hi)| hi).zip(cc).map(|(hi, cc)| hi * cc),
        }
    });
    let properties = Properties::from(sys);
    Ok(BaseExcitationResponse {
        properties,
        response,
        resonance: BaseResonance {
            frequency_ratio: rr,
            frequency_hz: rr * wn / TAU,
            transmissibility: tr,
        },
        isolation_frequency_ratio: SQRT_2,
        sweep,
        limit,
        plot,
    })
}
