//! `POST /v1/stability` and `POST /v1/root-locus`: roots of m·s² + c·s + k for any signs.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::system::{self, Properties, Root, SystemInput, require_translational};
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{path, request};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::csv::{Cells, Table};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::response::numbers::short;
use crate::api::response::plot::{Figure, Line, Panel, Values};
use crate::solver::harmonic::sweep_points;
use crate::solver::stability::{Characteristic, Parameter, breakaway, characteristic};
use crate::units::num;
use crate::units::{Dimension, Quantity};
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

/// The spec's enums of this module, named as the spec names them (beside the solver's own
/// `Parameter`).
mod spec_names {
    crate::api::request::declare::solver_names!(
        /// What a root locus varies.
        Parameter for crate::solver::stability::Parameter,
        "The coefficient a root locus varies: m, c or k."
    );
}

/// The coefficients of m·s² + c·s + k = 0 as plain numbers, any sign (m = 0: first order).
#[request(validate)]
#[derive(ToSchema, Clone, Copy)]
pub struct PolynomialInput {
    /// Coefficient of s² (a mass or inertia, in any consistent units).
    /// Example: `3`.
    #[field(
        quantity = DIMENSIONLESS,
        required = "a number",
        dimension = crate::api::request::schema::dimension_json(crate::units::Dimension::MASS)
    )]
    pub m: f64,
    /// Coefficient of s (a damping).
    /// Example: `0`.
    #[field(
        quantity = DIMENSIONLESS,
        required = "a number",
        dimension = crate::api::request::schema::dimension_json(crate::units::Dimension::DAMPING)
    )]
    pub c: f64,
    /// Coefficient of s⁰ (a stiffness).
    /// Example: `27`.
    #[field(
        quantity = DIMENSIONLESS,
        required = "a number",
        dimension = crate::api::request::schema::dimension_json(crate::units::Dimension::STIFFNESS)
    )]
    pub k: f64,
}

impl PolynomialInput {
    /// An equation of motion: not both m and c zero.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        if self.m == 0.0 && self.c == 0.0 {
            r.error(
                at,
                "m and c cannot both be 0: there is no equation of motion",
            );
        }
    }

    /// m, c, k of a system (as 1, 2ζωn, ωn² in the modal form, when the mass is unknown).
    fn of(system: &SystemInput) -> PolynomialInput {
        let sys = &system.sdof;
        let (m, c, k) = match (sys.mass(), sys.damping(), sys.stiffness()) {
            (Some(m), Some(c), Some(k)) => (m, c, k),
            _ => (1.0, 2.0 * sys.decay_rate(), sys.wn2()),
        };
        PolynomialInput { m, c, k }
    }
}

/// Request of `POST /v1/stability`: give `system` or `polynomial`.
#[request(into = StabilityInput, one_of(base = StabilityBase))]
#[derive(ToSchema)]
#[schema(example = json!({"polynomial": {"m": 1, "c": 0, "k": -4}}))]
pub struct StabilityRequest {
    /// A system (any sign of stiffness and damping).
    #[field(with = system::optional_any_sign, one_of = "base")]
    pub system: Option<SystemInput>,
    /// Or the characteristic polynomial's coefficients.
    #[field(one_of = "base")]
    pub polynomial: Option<PolynomialInput>,
}

/// A stability request as its answer takes it: the system (when one was given) and the
/// coefficients m, c, k of the one given.
pub struct StabilityInput {
    system: Option<SystemInput>,
    coefficients: PolynomialInput,
}

impl StabilityRequest {
    fn validate(self, _: &mut Reader, _: &str, _: &Ctx) -> Option<StabilityInput> {
        Some(match self.base {
            StabilityBase::System(s) => StabilityInput {
                coefficients: PolynomialInput::of(&s),
                system: Some(s),
            },
            StabilityBase::Polynomial(p) => StabilityInput {
                system: None,
                coefficients: p,
            },
        })
    }
}

/// One characteristic root s = re + i·im, 1/s.
pub type RootOutput = Root;

/// Response of `POST /v1/stability`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct StabilityResponse {
    /// The roots, the larger real part (or positive imaginary part) first; one root when m = 0.
    pub roots: Vec<RootOutput>,
    /// `asymptotically_stable`, `marginally_stable` or `unstable`.
    #[schema(example = "unstable", value_type = crate::api::inputs::named::Stability)]
    pub stability: &'static str,
    /// The free motion: `decaying_oscillation`, `steady_oscillation`, `growing_oscillation`,
    /// `exponential_decay`, `settles_to_offset`, `linear_drift` or `exponential_growth`.
    #[schema(example = "exponential_growth", value_type = crate::api::inputs::named::Motion)]
    pub motion: &'static str,
    /// Largest real part of the roots, 1/s: the rate of decay (< 0) or growth (> 0).
    #[schema(example = 2.0)]
    #[unit("1/s")]
    pub growth_rate: f64,
    /// Time for the motion — or the envelope of a growing oscillation — to double,
    /// ln 2/growth_rate, s; `null` unless it grows exponentially.
    #[schema(example = 0.3466)]
    #[unit("s")]
    pub doubling_time_s: Option<f64>,
    /// Oscillation frequency (imaginary part), rad/s; `null` when the roots are real.
    #[schema(example = json!(null))]
    #[unit("rad/s")]
    pub oscillation_frequency_rad_s: Option<f64>,
    /// Properties of the system; `null` when a polynomial was given.
    pub properties: Option<Properties>,
}

/// Roots, stability and kind of motion of m·s² + c·s + k = 0, for any signs (Rao §2.11,
/// Example 2.18: α² > 0 oscillation, α² = 0 linear drift, α² < 0 exponential growth).
#[utoipa::path(
    post,
    path = "/v1/stability",
    tag = "analyses",
    request_body(content = StabilityRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "Roots, stability and kind of motion.",
         body = StabilityResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn stability(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<Stability>(body).await
}

/// `/v1/stability`.
pub struct Stability;

impl Analysis for Stability {
    const NAME: &'static str = "stability";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/stability", "stability"),
        ("/motion", "motion"),
        ("/growth_rate", "growth rate [1/s]"),
        ("/doubling_time_s", "doubling time [s]"),
    ];
    const TABLES: bool = false;
    type Request = StabilityRequest;

    fn cost(_: &StabilityInput) -> u64 {
        1
    }

    type Answer = StabilityResponse;

    fn solve(request: StabilityInput) -> Result<StabilityResponse, ApiError> {
        let PolynomialInput { m, c, k } = request.coefficients;
        let sys = request.system.map(|s| s.sdof);
        let ch = characteristic(m, c, k).map_err(|e| {
            ApiError::field(path(&[StabilityRequest::KEYS.polynomial]), e.to_string())
        })?;
        let top = ch.roots[0];
        Ok(StabilityResponse {
            roots: ch.roots.iter().copied().map(Root::from).collect(),
            stability: ch.stability.as_str(),
            motion: ch.motion.as_str(),
            growth_rate: top.re,
            doubling_time_s: (top.re > 0.0).then(|| std::f64::consts::LN_2 / top.re),
            oscillation_frequency_rad_s: (top.im != 0.0).then_some(top.im.abs()),
            properties: sys.as_ref().map(Properties::from),
        })
    }
}

/// The dimension of a varied parameter (of a system's, and of the polynomial's coefficient in
/// consistent units).
fn dimension_of(parameter: Parameter) -> Dimension {
    match parameter {
        Parameter::Mass => Dimension::MASS,
        Parameter::Damping => Dimension::DAMPING,
        Parameter::Stiffness => Dimension::STIFFNESS,
    }
}

/// The spec's `x-dimension` of the varied values: the varied parameter's (`vary.parameter`
/// says which).
fn vary_dimension() -> serde_json::Value {
    let values: serde_json::Map<String, serde_json::Value> = Parameter::ALL
        .iter()
        .map(|&p| {
            (
                p.as_str().to_string(),
                crate::api::request::schema::dimension_json(dimension_of(p)),
            )
        })
        .collect();
    let by = path(&[RootLocusRequest::KEYS.vary, VaryInput::KEYS.parameter]);
    serde_json::json!({"by": by, "values": values})
}

/// The parameter a root locus varies and its range.
#[request(validate)]
#[derive(ToSchema)]
pub struct VaryInput {
    /// `mass`, `damping` or `stiffness` (m, c or k of the polynomial).
    #[schema(example = "damping", value_type = spec_names::Parameter)]
    pub parameter: Parameter,
    /// First value: with a `system`, a quantity of the parameter's dimension ("10 N*s/m"; a
    /// number is SI); with a `polynomial`, a number.
    /// Example: `0`.
    #[field(required = "a value", dimension = vary_dimension())]
    pub from: Quantity,
    /// Last value (greater than `from`).
    /// Example: `40`.
    #[field(required = "a value", dimension = vary_dimension())]
    pub to: Quantity,
    /// Number of values, from 2 to the service's `MAX_SWEEP_POINTS` (100,000 unless
    /// configured).
    #[field(min = 2, limit = max_sweep_points, default = 200)]
    #[schema(example = 41, value_type = Option<u64>)]
    pub points: u64,
}

impl VaryInput {
    /// The range ends above its start.
    fn validate(&mut self, r: &mut Reader, at: &str, _: &Ctx) {
        let (from, to) = (self.from.si(), self.to.si());
        if to <= from {
            r.error(
                pointer(at, Self::KEYS.to),
                format!("must be greater than from ({}), got {}", num(from), num(to)),
            );
        }
    }

    /// The values of the varied parameter, evenly spaced.
    pub fn values(&self) -> Vec<f64> {
        sweep_points(self.from.si(), self.to.si(), self.points as usize, false)
    }
}

/// Request of `POST /v1/root-locus`: a base `system` or `polynomial`, and what to vary.
#[request(into = RootLocusInput, one_of(base = LocusBase), check(physical: system), check(units: ?system, vary))]
#[derive(ToSchema)]
#[schema(example = json!({"polynomial": {"m": 3, "c": 0, "k": 27},
                          "vary": {"parameter": "damping", "from": 0, "to": 40, "points": 5}}))]
pub struct RootLocusRequest {
    /// A system with mass and stiffness (the varied parameter's own value is ignored).
    #[field(with = system::optional_any_sign, one_of = "base")]
    pub system: Option<SystemInput>,
    /// Or the polynomial's coefficients.
    #[field(one_of = "base")]
    pub polynomial: Option<PolynomialInput>,
    /// The parameter to vary.
    #[field(required = "{\"parameter\": \"damping\", \"from\": …, \"to\": …}")]
    pub vary: VaryInput,
}

/// A root-locus request as its answer takes it: the base's coefficients m, c, k, whether the
/// base is a system, and what to vary.
pub struct RootLocusInput {
    coefficients: PolynomialInput,
    physical_base: bool,
    vary: VaryInput,
}

impl RootLocusRequest {
    /// A system base has its mass and stiffness, and is translational.
    fn physical(r: &mut Reader, _: &str, system: &Option<SystemInput>) {
        let Some(system) = system else {
            return;
        };
        let sys = &system.sdof;
        if sys.mass().is_none() || sys.stiffness().is_none() {
            r.error(
                path(&[Self::KEYS.system]),
                "a root locus needs the mass and the stiffness (not the modal form)",
            );
        }
        require_translational(r, system, RootLocus::NAME);
    }

    /// The range in the parameter's dimension with a system (a number is SI), a number with a
    /// polynomial.
    fn units(r: &mut Reader, _: &str, system: &bool, vary: &VaryInput) {
        let dimension = if *system {
            dimension_of(vary.parameter)
        } else {
            Dimension::DIMENSIONLESS
        };
        let k = VaryInput::KEYS;
        for (key, q) in [(k.from, &vary.from), (k.to, &vary.to)] {
            let d = q.dimension();
            if d != dimension && d != Dimension::DIMENSIONLESS {
                r.error(
                    path(&[Self::KEYS.vary, key]),
                    format!(
                        "expected {} ({}), got {}",
                        dimension.name(),
                        dimension.example_units(),
                        d.name()
                    ),
                );
            }
        }
    }

    fn validate(self, _: &mut Reader, _: &str, _: &Ctx) -> Option<RootLocusInput> {
        let (coefficients, physical_base) = match &self.base {
            LocusBase::System(s) => (PolynomialInput::of(s), true),
            LocusBase::Polynomial(p) => (*p, false),
        };
        Some(RootLocusInput {
            coefficients,
            physical_base,
            vary: self.vary,
        })
    }
}

/// The breakaway point, where the two roots meet on the real axis.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct Breakaway {
    /// Value of the parameter there (SI).
    #[schema(example = 18.0)]
    #[unit("{/vary/from}")]
    pub value: f64,
    /// The double root −c/(2m), 1/s.
    #[schema(example = -3.0)]
    #[unit("1/s")]
    pub root: f64,
    /// Whether `value` lies within the swept range (`vary.from` to `vary.to`); outside it, the
    /// breakaway is where the locus would meet, not a point of the swept locus.
    #[schema(example = true)]
    pub in_range: bool,
}

/// Response of `POST /v1/root-locus`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct RootLocusResponse {
    /// The varied parameter.
    #[schema(example = "damping", value_type = spec_names::Parameter)]
    pub parameter: &'static str,
    /// Its values (SI).
    #[schema(example = json!([0.0, 10.0, 20.0]))]
    #[unit("{/vary/from}")]
    pub values: Vec<f64>,
    /// The roots at each value, the larger real part first.
    #[schema(example = json!([[{"re": 0.0, "im": 3.0}, {"re": 0.0, "im": -3.0}],
                              [{"re": -3.0, "im": 0.0}, {"re": -3.0, "im": 0.0}]]))]
    pub roots: Vec<Vec<RootOutput>>,
    /// Stability at each value.
    #[schema(example = json!(["marginally_stable", "asymptotically_stable", "asymptotically_stable"]), value_type = Vec<crate::api::inputs::named::Stability>)]
    pub stability: Vec<&'static str>,
    /// Kind of motion at each value.
    #[schema(example = json!(["steady_oscillation", "decaying_oscillation", "exponential_decay"]), value_type = Vec<crate::api::inputs::named::Motion>)]
    pub motion: Vec<&'static str>,
    /// The breakaway (critical) point, c² = 4mk; `null` when the roots never meet.
    pub critical: Option<Breakaway>,
    /// For the table: whether the base was a system (the values then have units).
    #[serde(skip)]
    #[schema(ignore)]
    pub physical_base: bool,
    /// For the figure: the two branches in the complex plane, (re, im) each.
    #[serde(skip)]
    #[schema(ignore)]
    pub branches: [(Vec<f64>, Vec<f64>); 2],
}

/// The roots as one of m, c, k sweeps a range, with the breakaway (critical) point
/// (Rao §2.8, Example 2.13: 3s² + cs + 27 = 0 meets at c = 18, s = −3).
#[utoipa::path(
    post,
    path = "/v1/root-locus",
    tag = "analyses",
    request_body(content = RootLocusRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The roots along the range and the breakaway point. With `Accept: text/csv` (or `format=csv`): the roots per value as CSV, one header row with units; with `Accept: image/svg+xml` (or `format=svg`): the two branches in the complex plane as an SVG plot, the breakaway point and the stability boundary marked.",
         content((RootLocusResponse = "application/json"), (String = "text/csv"), (String = "image/svg+xml"))),
        ErrorResponses
    )
)]
pub async fn root_locus(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<RootLocus>(body).await
}

/// `/v1/root-locus`.
pub struct RootLocus;

impl Analysis for RootLocus {
    const NAME: &'static str = "root-locus";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/parameter", "parameter varied"),
        ("/critical/value", "critical value"),
        ("/critical/in_range", "in the range swept"),
    ];
    const TABLES: bool = true;
    const PLOT_DEFAULTS: &'static [analysis::PlotDefault] = &[(
        &[RootLocusRequest::KEYS.vary, VaryInput::KEYS.points],
        "200",
    )];
    type Request = RootLocusRequest;

    /// One characteristic equation and one row per value.
    fn cost(request: &RootLocusInput) -> u64 {
        request.vary.points
    }

    type Answer = RootLocusResponse;

    fn solve(request: RootLocusInput) -> Result<RootLocusResponse, ApiError> {
        let PolynomialInput { m, c, k } = request.coefficients;
        let physical_base = request.physical_base;
        let parameter = request.vary.parameter;
        let values = request.vary.values();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let within = move |v: f64| lo <= v && v <= hi;
        let mut roots = Vec::with_capacity(values.len());
        let mut stability = Vec::with_capacity(values.len());
        let mut motion = Vec::with_capacity(values.len());
        for &v in &values {
            let (mm, cc, kk) = match parameter {
                Parameter::Mass => (v, c, k),
                Parameter::Damping => (m, v, k),
                Parameter::Stiffness => (m, c, v),
            };
            let ch: Characteristic = characteristic(mm, cc, kk).map_err(|e| {
                ApiError::field(
                    path(&[RootLocusRequest::KEYS.vary, VaryInput::KEYS.from]),
                    format!("at {v}: {e}"),
                )
            })?;
            roots.push(ch.roots.iter().copied().map(Root::from).collect());
            stability.push(ch.stability.as_str());
            motion.push(ch.motion.as_str());
        }
        let branch = |i: usize| -> (Vec<f64>, Vec<f64>) {
            roots
                .iter()
                .filter_map(|r: &Vec<Root>| r.get(i).map(|x| (x.re, x.im)))
                .unzip()
        };
        let branches = [branch(0), branch(1)];
        Ok(RootLocusResponse {
            physical_base,
            branches,
            parameter: match parameter {
                Parameter::Mass => "mass",
                Parameter::Damping => "damping",
                Parameter::Stiffness => "stiffness",
            },
            critical: breakaway(m, c, k, parameter).map(|(value, root)| Breakaway {
                value,
                root,
                in_range: within(value),
            }),
            values,
            roots,
            stability,
            motion,
        })
    }

    fn figure(answer: &RootLocusResponse) -> Option<Figure<'_>> {
        let name = answer.parameter;
        let mut verticals = vec![(0.0, "stability boundary Re s = 0".to_string())];
        if let Some(b) = answer.critical.as_ref().filter(|b| b.in_range) {
            verticals.push((
                b.root,
                format!(
                    "breakaway s = {} at {name} = {}",
                    short(b.root),
                    short(b.value)
                ),
            ));
        }
        let [(re1, im1), (re2, im2)] = &answer.branches;
        Some(Figure {
            title: format!(
                "Root locus: {name} from {} to {}",
                short(answer.values.first().copied().unwrap_or(0.0)),
                short(answer.values.last().copied().unwrap_or(0.0))
            ),
            x_label: "real part [1/s]",
            x_log: false,
            panels: vec![Panel {
                y_label: "imaginary part [rad/s]".into(),
                y_log: false,
                lines: vec![
                    Line {
                        name: "root 1",
                        x: re1,
                        y: Values::Numbers(im1),
                    },
                    Line {
                        name: "root 2",
                        x: re2,
                        y: Values::Numbers(im2),
                    },
                ],
                verticals,
                horizontals: Vec::new(),
            }],
        })
    }

    fn table(answer: RootLocusResponse) -> Option<Table> {
        let value = match (answer.physical_base, answer.parameter) {
            (true, "mass") => "mass_kg",
            (true, "damping") => "damping_n_s_m",
            (true, _) => "stiffness_n_m",
            (false, "mass") => "m",
            (false, "damping") => "c",
            (false, _) => "k",
        };
        let root = |i: usize, im: bool| -> Vec<Option<f64>> {
            answer
                .roots
                .iter()
                .map(|r| r.get(i).map(|x| if im { x.im } else { x.re }))
                .collect()
        };
        let roots = [root(0, false), root(0, true), root(1, false), root(1, true)];
        let [r1re, r1im, r2re, r2im] = roots;
        Some(Table {
            header: vec![
                value,
                "root1_re_1_s",
                "root1_im_rad_s",
                "root2_re_1_s",
                "root2_im_rad_s",
                "stability",
                "motion",
            ],
            columns: vec![
                Cells::Numbers(answer.values),
                Cells::Optional(r1re),
                Cells::Optional(r1im),
                Cells::Optional(r2re),
                Cells::Optional(r2im),
                Cells::Words(answer.stability),
                Cells::Words(answer.motion),
            ],
        })
    }
}
