//! The `system` object every analysis takes, and the `properties` block every response has.

use crate::api::request::declare::{Named, Names};
use crate::api::request::input::{Reader, present};
use crate::api::request::pointer::pointer;
use crate::api::request::schema::{Qty, schema_fields};
use crate::api::response::answer;
use crate::solver::{Complex, Damper, Param, Sdof, Spring};
use crate::units::Dimension;
use serde::Serialize;
use serde_json::{Map, Value};
use std::borrow::Cow;
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

/// A single-degree-of-freedom mass–spring–damper. Give exactly one of `stiffness`,
/// `natural_frequency`, `static_deflection`, and at most one of `damping`, `damping_ratio`,
/// `loss_factor` (none: undamped). `mass` may be left out in the modal form
/// (`natural_frequency` or `static_deflection`, with `damping_ratio`) where the analysis needs
/// no force or mass. A torsional system uses `moment_of_inertia`, `torsional_stiffness` (or
/// `natural_frequency`) and `torsional_damping` instead (free-response and stability).
#[derive(ToSchema)]
#[schema(example = json!({"mass": "10 kg", "stiffness": "1000 N/m", "damping_ratio": 0.05}))]
pub struct SystemInput {
    /// Mass m, kg; or a string with a unit: kg, g, t, lb, slug, lbf*s^2/in. Must be > 0.
    /// Example: `"10 kg"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub mass: Option<f64>,
    /// Stiffness k, N/m; or N/mm, kN/m, lbf/in, lbf/ft. Must be > 0 (free-response also
    /// accepts k ≤ 0, an unstable or neutral system).
    /// Example: `"1000 N/m"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub stiffness: Option<f64>,
    /// Undamped natural frequency fn instead of the stiffness: a number is in Hz; or
    /// "62.8 rad/s", "600 rpm", "1 kHz". Must be > 0.
    /// Example: `1.5`.
    #[schema(value_type = Option<Qty>, inline)]
    pub natural_frequency: Option<f64>,
    /// Static deflection under the weight δst, m, instead of the stiffness: k = m·g/δst and
    /// ωn = √(g/δst), g = 9.80665 m/s². Must be > 0.
    /// Example: `"2 mm"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub static_deflection: Option<f64>,
    /// Viscous damping coefficient c, N·s/m; or N*s/mm, lbf*s/in, lbf*s/ft. Must be ≥ 0
    /// (free-response also accepts c < 0).
    /// Example: `"554 N*s/m"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub damping: Option<f64>,
    /// Damping ratio ζ = c/(2√(km)), dimensionless, instead of `damping`. Must be ≥ 0
    /// (free-response also accepts ζ < 0).
    #[schema(example = 0.05)]
    pub damping_ratio: Option<f64>,
    /// Hysteretic (structural) damping: the loss factor β, instead of `damping`, modelled by
    /// its equivalent viscous damping at resonance, ζ_eq = β/2, c_eq = β·√(km) (Rao §2.10).
    /// Must be ≥ 0.
    #[schema(example = 0.0125)]
    pub loss_factor: Option<f64>,
    /// Torsional system: mass moment of inertia J, kg·m² (or "25 kg*m^2", "3 lb*in^2"),
    /// instead of `mass`. The coordinate is then an angle (rad).
    /// Example: `"25 kg*m^2"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub moment_of_inertia: Option<f64>,
    /// Torsional stiffness kt, N·m/rad (or "49 kN*m/rad", "100 lbf*ft/rad"), instead of
    /// `stiffness`; 0 for a free rotor (the first-order J·ω̇ + ct·ω = 0).
    /// Example: `"49087.4 N*m/rad"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub torsional_stiffness: Option<f64>,
    /// Torsional viscous damping ct, N·m·s/rad, instead of `damping`.
    /// Example: `"0.5 N*m*s/rad"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub torsional_damping: Option<f64>,
    /// The system these fields make.
    #[schema(ignore)]
    pub sdof: Sdof,
    /// Where the system was given (`/system`): the pointer its fields' errors name (no
    /// allocation for a system at the root, where every analysis has it).
    #[schema(ignore)]
    pub at: Cow<'static, str>,
}

impl SystemInput {
    /// The fields of a system as given (SI; a natural frequency in Hz), and the system.
    fn of(
        sdof: Sdof,
        mass: Option<f64>,
        spring: Spring,
        damper: Damper,
        at: Cow<'static, str>,
    ) -> SystemInput {
        // A torsional system's inertia, stiffness and damping have their own names.
        let split = |v: Option<f64>| {
            if sdof.is_torsional() {
                (None, v)
            } else {
                (v, None)
            }
        };
        let k = match spring {
            Spring::Stiffness(k) => Some(k),
            _ => None,
        };
        let c = match damper {
            Damper::Coefficient(c) => Some(c),
            _ => None,
        };
        let (mass, moment_of_inertia) = split(mass);
        let (stiffness, torsional_stiffness) = split(k);
        let (damping, torsional_damping) = split(c);
        SystemInput {
            mass,
            stiffness,
            natural_frequency: match spring {
                Spring::NaturalFrequency(wn) => Some(wn / std::f64::consts::TAU),
                _ => None,
            },
            static_deflection: match spring {
                Spring::StaticDeflection(d) => Some(d),
                _ => None,
            },
            damping,
            damping_ratio: match damper {
                Damper::Ratio(z) => Some(z),
                _ => None,
            },
            loss_factor: match damper {
                Damper::LossFactor(b) => Some(b),
                _ => None,
            },
            moment_of_inertia,
            torsional_stiffness,
            torsional_damping,
            sdof,
            at,
        }
    }

    /// The pointer of the field that gives `param` in this system, by its kind's names
    /// (`/system/moment_of_inertia` for a torsional system's mass).
    pub fn pointer_of(&self, param: Param) -> String {
        let names = names_of(self.sdof.is_torsional());
        let key = match param {
            Param::Mass => names.mass.0,
            Param::Stiffness => names.stiffness.0,
            Param::Damping => names.damping.0,
            Param::NaturalFrequency => "natural_frequency",
            Param::StaticDeflection => "static_deflection",
            Param::DampingRatio => "damping_ratio",
            Param::LossFactor => "loss_factor",
            _ => return self.at.to_string(),
        };
        pointer(&self.at, key).into()
    }
}

/// The names of a system's fields by its kind.
fn names_of(torsional: bool) -> &'static Names {
    if torsional {
        &TORSIONAL
    } else {
        &TRANSLATIONAL
    }
}

/// Whether the request's system (`body.system`) is torsional, from its fields' names alone: a
/// reader takes it before reading any field, so that a load or a displacement declared with a
/// torsional dimension reads as the system's kind says, wherever the system is in the body.
pub fn is_torsional(body: &Value) -> bool {
    body.get("system")
        .and_then(Value::as_object)
        .is_some_and(|map| TORSIONAL_ONLY.iter().any(|k| present(map, k)))
}

/// A system's kind: what its coordinate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Names)]
#[names(
    schema = "Kind",
    description = "A translational system (kg, N/m, m) or a torsional one (kg·m², N·m/rad, rad)."
)]
pub enum SystemKind {
    /// Mass, stiffness, damping: the coordinate is a displacement.
    Translational,
    /// Moment of inertia, torsional stiffness and damping: the coordinate is an angle.
    Torsional,
}

impl SystemKind {
    /// The kind of a system that is torsional or not.
    pub fn of(torsional: bool) -> SystemKind {
        if torsional {
            SystemKind::Torsional
        } else {
            SystemKind::Translational
        }
    }
}

static SYSTEM_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<SystemInput>);

/// Which systems an analysis accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accept {
    /// Any sign of k and c (free response: unstable systems are analysed).
    AnySign,
    /// k > 0 and c ≥ 0 (steady-state analyses).
    Stable,
}

/// The names and dimensions of the fields of one kind of system.
struct Names {
    mass: (&'static str, Dimension),
    stiffness: (&'static str, Dimension),
    damping: (&'static str, Dimension),
    springs: &'static [&'static str],
}

const TRANSLATIONAL: Names = Names {
    mass: ("mass", Dimension::MASS),
    stiffness: ("stiffness", Dimension::STIFFNESS),
    damping: ("damping", Dimension::DAMPING),
    springs: &["stiffness", "natural_frequency", "static_deflection"],
};

const TORSIONAL: Names = Names {
    mass: ("moment_of_inertia", Dimension::INERTIA),
    stiffness: ("torsional_stiffness", Dimension::TORSIONAL_STIFFNESS),
    damping: ("torsional_damping", Dimension::TORSIONAL_DAMPING),
    springs: &["torsional_stiffness", "natural_frequency"],
};

const TRANSLATIONAL_ONLY: [&str; 4] = ["mass", "stiffness", "damping", "static_deflection"];
const TORSIONAL_ONLY: [&str; 3] = [
    "moment_of_inertia",
    "torsional_stiffness",
    "torsional_damping",
];

/// The dimension of each quantity field of the system object, from the tables its reader
/// uses: the spec's `x-dimension` on them.
pub fn field_dimensions() -> Vec<(&'static str, Dimension)> {
    let mut out = Vec::new();
    for names in [&TRANSLATIONAL, &TORSIONAL] {
        out.extend([names.mass, names.stiffness, names.damping]);
    }
    out.extend([
        ("natural_frequency", Dimension::FREQUENCY),
        ("static_deflection", Dimension::LENGTH),
    ]);
    out
}

/// The system as a person fills it in, for the playground's form (the spec's `x-form` on the
/// system object): per kind, the inertia field, the ways to give the spring (exactly one), and
/// those to give the damper (at most one), in textbook order — from the tables the reader
/// itself uses, so that the form cannot offer a name the service does not take.
pub fn form_model() -> serde_json::Value {
    let kind = |name: &str, names: &Names| {
        serde_json::json!({
            "kind": name,
            "mass": names.mass.0,
            "springs": names.springs,
            "dampers": [names.damping.0, "damping_ratio", "loss_factor"],
        })
    };
    serde_json::json!({
        "kinds": [
            kind(SystemKind::Translational.name(), &TRANSLATIONAL),
            kind(SystemKind::Torsional.name(), &TORSIONAL)
        ]
    })
}

/// A declared request's `system` (`#[field(with = system::stable)]`): k > 0, c ≥ 0.
pub fn stable(
    r: &mut Reader,
    body: &Map<String, Value>,
    at: &str,
    _: &crate::api::ctx::Ctx,
) -> Option<SystemInput> {
    read_system_input(r, body, at, Accept::Stable)
}

/// A declared request's `system` of any sign of k and c (free response).
pub fn any_sign(
    r: &mut Reader,
    body: &Map<String, Value>,
    at: &str,
    _: &crate::api::ctx::Ctx,
) -> Option<SystemInput> {
    read_system_input(r, body, at, Accept::AnySign)
}

/// A declared request's `system` for an analysis of translational systems only (k > 0,
/// c ≥ 0), its mass required too when `needs_mass` (`#[field(with =
/// system::translational(Self::NAME, false))]`): a torsional one is refused naming the
/// analyses that take one.
pub fn translational(
    analysis: &'static str,
    needs_mass: bool,
) -> impl Fn(&mut Reader, &Map<String, Value>, &str, &crate::api::ctx::Ctx) -> Option<SystemInput> {
    move |r, body, at, _| {
        let system = read_system_input(r, body, at, Accept::Stable)?;
        let before = r.error_count();
        require_translational(r, &system, analysis);
        if needs_mass {
            require_mass(r, &system);
        }
        (r.error_count() == before).then_some(system)
    }
}

/// An undamped system as given: its mass (if given) and its spring.
pub type Undamped = (Option<f64>, Spring);

/// A declared request's optional `system` that must carry no damping of its own (a
/// conversion of damping measures): its mass (if given) and its spring.
pub fn undamped(
    analysis: &'static str,
) -> impl Fn(&mut Reader, &Map<String, Value>, &str, &crate::api::ctx::Ctx) -> Option<Option<Undamped>>
{
    move |r, body, at, _| {
        let Some(value) = body.get("system").filter(|v| !v.is_null()) else {
            return Some(None);
        };
        if let Value::Object(s) = value {
            for key in [
                "damping",
                "damping_ratio",
                "loss_factor",
                "torsional_damping",
            ] {
                if present(s, key) {
                    r.error(
                        pointer(&system_pointer(at), key),
                        "the system of a conversion carries no damping: give the measure at \
                         the top level",
                    );
                    return None;
                }
            }
        }
        let system = read_system_input(r, body, at, Accept::Stable)?;
        let before = r.error_count();
        require_translational(r, &system, analysis);
        let sys = system.sdof;
        let spring = match (sys.stiffness(), sys.mass()) {
            (Some(k), Some(_)) => Spring::Stiffness(k),
            _ => Spring::NaturalFrequency(sys.natural_frequency()?),
        };
        (r.error_count() == before).then_some(Some((sys.mass(), spring)))
    }
}

/// A declared request's optional `system` of any sign of k and c (stability, root locus):
/// `Some(None)` when not given.
pub fn optional_any_sign(
    r: &mut Reader,
    body: &Map<String, Value>,
    at: &str,
    _: &crate::api::ctx::Ctx,
) -> Option<Option<SystemInput>> {
    if !present(body, "system") {
        return Some(None);
    }
    read_system_input(r, body, at, Accept::AnySign).map(Some)
}

/// A declared request's `system` whose damping may be given as `q_factor` (Q = 1/(2ζ))
/// instead of `damping_ratio`: a translational one, k > 0, c ≥ 0 (random vibration; its
/// schema is [`schema_with_q_factor`]).
pub fn with_q_factor(
    analysis: &'static str,
) -> impl Fn(&mut Reader, &Map<String, Value>, &str, &crate::api::ctx::Ctx) -> Option<SystemInput> {
    move |r, map, at, ctx| {
        let body = q_factor_as_ratio(r, map, at);
        translational(analysis, false)(r, body.as_ref().unwrap_or(map), at, ctx)
    }
}

/// `system` with a `q_factor` read as its `damping_ratio` (1/(2Q)); `None` when there is
/// none. An invalid one is recorded, and the rest of the system read without it.
fn q_factor_as_ratio(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
) -> Option<Map<String, Value>> {
    let system = map.get("system")?.as_object()?;
    if !present(system, "q_factor") {
        return None;
    }
    let here = system_pointer(at);
    let q_at = pointer(&here, "q_factor");
    let mut copy = system.clone();
    copy.remove("q_factor");
    let q = r
        .quantity(system, &here, "q_factor", Dimension::DIMENSIONLESS)
        .map(|q| q.si());
    if present(system, "damping_ratio") {
        r.error(
            q_at,
            "give only one of damping_ratio, q_factor; damping_ratio is given too",
        );
    } else if let Some(q) = q
        && r.check(&q_at, q > 0.0, "must be greater than 0", q)
    {
        copy.insert("damping_ratio".into(), Value::from(1.0 / (2.0 * q)));
    }
    let mut body = map.clone();
    body.insert("system".into(), Value::Object(copy));
    Some(body)
}

/// The system object's schema with `q_factor` beside `damping_ratio`: the one system whose
/// damping may be given as Q (the spec inlines it, so that a generated client's type has it).
pub fn schema_with_q_factor() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
    use utoipa::openapi::RefOr;
    use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};
    let mut schema = <SystemInput as utoipa::PartialSchema>::schema();
    if let RefOr::T(Schema::Object(object)) = &mut schema {
        object.properties.insert(
            "q_factor".into(),
            ObjectBuilder::new()
                .schema_type(utoipa::openapi::schema::SchemaType::from_iter([
                    Type::Number,
                    Type::Null,
                ]))
                .description(Some(
                    "Q = 1/(2ζ) instead of damping_ratio (random vibration only); > 0.",
                ))
                .examples([serde_json::json!(10)])
                .into(),
        );
        object.example = Some(serde_json::json!({"natural_frequency": "200 Hz", "q_factor": 10}));
    }
    schema
}

/// The pointer of the system in the object at `parent`: `/system` at the root without an
/// allocation (every analysis's system is there; a request is read once per call).
fn system_pointer(parent: &str) -> Cow<'static, str> {
    if parent.is_empty() {
        Cow::Borrowed("/system")
    } else {
        Cow::Owned(pointer(parent, "system").into())
    }
}

/// Reads `body.system` (at `parent`'s pointer); every problem is recorded in `r` with its
/// pointer.
///
/// A system is translational (mass, stiffness, damping) or torsional (moment_of_inertia,
/// torsional_stiffness, torsional_damping: the coordinate is then an angle); natural_frequency,
/// damping_ratio and loss_factor serve both.
pub fn read_system_input(
    r: &mut Reader,
    body: &Map<String, Value>,
    parent: &str,
    accept: Accept,
) -> Option<SystemInput> {
    let here = system_pointer(parent);
    let at: &str = &here;
    let Some(value) = body.get("system").filter(|v| !v.is_null()) else {
        r.error(
            at,
            "required: the system, e.g. {\"mass\": 10, \"stiffness\": 1000}",
        );
        return None;
    };
    let map = r.object(value, at, &SYSTEM_FIELDS)?;
    let errors_before = r.has_errors();
    let torsional = TORSIONAL_ONLY.iter().any(|k| present(map, k));
    let names = names_of(torsional);
    let mut ok = true;
    if torsional {
        for key in TRANSLATIONAL_ONLY.iter().filter(|k| present(map, k)) {
            r.error(
                pointer(at, key),
                "a torsional system (moment_of_inertia, torsional_stiffness, torsional_damping) \
                 takes no translational field",
            );
            ok = false;
        }
    }

    let (mass_key, mass_dim) = names.mass;
    let mass = r.quantity(map, at, mass_key, mass_dim).map(|q| q.si());
    if let Some(m) = mass {
        ok &= r.check_field(at, mass_key, m > 0.0, "must be greater than 0", m);
    }

    let spring = r
        .one_of(map, at, names.springs)
        .and_then(|which| read_spring(r, map, at, which, names, accept, mass.is_some()));
    ok &= spring.is_some();

    let damper = match r.at_most_one(map, at, &[names.damping.0, "damping_ratio", "loss_factor"]) {
        Err(_) => {
            ok = false;
            None
        }
        Ok(None) => Some(Damper::None),
        Ok(Some(key)) if key == names.damping.0 => {
            let c = r.quantity(map, at, key, names.damping.1).map(|q| q.si());
            if let Some(c) = c {
                if accept == Accept::Stable {
                    ok &= r.check_field(at, key, c >= 0.0, "must not be negative", c);
                }
                if mass.is_none() && !present(map, mass_key) {
                    r.error(
                        pointer(at, mass_key),
                        format!(
                            "required with {key}: ζ = c/(2·m·ωn) needs the {} (or give damping_ratio)",
                            mass_key.replace('_', " ")
                        ),
                    );
                    ok = false;
                }
            }
            c.map(Damper::Coefficient)
        }
        Ok(Some(key)) => {
            // Hysteretic damping of loss factor β is the viscous ζ = β/2 at resonance (Rao §2.10).
            let hysteretic = key == "loss_factor";
            let z = r
                .quantity(map, at, key, Dimension::DIMENSIONLESS)
                .map(|q| q.si());
            if let Some(z) = z
                && (accept == Accept::Stable || key == "loss_factor")
            {
                ok &= r.check_field(at, key, z >= 0.0, "must not be negative", z);
            }
            z.map(|z| {
                if hysteretic {
                    Damper::LossFactor(z)
                } else {
                    Damper::Ratio(z)
                }
            })
        }
    };

    if !ok || errors_before || r.has_errors() {
        return None;
    }
    let (spring, damper) = (spring?, damper?);
    match Sdof::new(mass, spring, damper) {
        Ok(sys) => {
            let sys = if torsional { sys.torsional() } else { sys };
            Some(SystemInput::of(sys, mass, spring, damper, here))
        }
        Err(e) => {
            let here = match e.param() {
                Param::Mass => pointer(at, names.mass.0).into(),
                Param::Stiffness => pointer(at, names.stiffness.0).into(),
                Param::Damping => pointer(at, names.damping.0).into(),
                param => super::pointer_of(param).to_string(),
            };
            r.error(here, e.to_string());
            None
        }
    }
}

/// ωn of a system whose steady state is asked for (k > 0, so it has one), or an error at
/// the system.
pub fn natural_frequency_of(r: &mut Reader, system: &SystemInput) -> Option<f64> {
    let wn = system.sdof.natural_frequency().filter(|w| *w > 0.0);
    if wn.is_none() {
        r.error(
            system.at.as_ref(),
            "a steady state needs a positive stiffness (a natural frequency above 0)",
        );
    }
    wn
}

/// Records an error when the system is torsional and the analysis is not made for it.
pub fn require_translational(r: &mut Reader, system: &SystemInput, analysis: &str) {
    if system.sdof.is_torsional() {
        let (last, rest) = TORSIONAL_ANALYSES
            .split_last()
            .map_or(("", &[][..]), |(l, r)| (*l, r));
        r.error(
            system.pointer_of(Param::Mass),
            format!(
                "{analysis} is for translational systems (mass, stiffness, damping); torsional \
                 systems are analysed by {} and {last}",
                rest.join(", ")
            ),
        );
    }
}

/// The analyses that take a torsional system; the others that take a system refuse one,
/// naming these (a test holds each to it).
pub const TORSIONAL_ANALYSES: [&str; 4] = [
    "free-response",
    "transient-response",
    "forced-response",
    "stability",
];

fn read_spring(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    which: &str,
    names: &Names,
    accept: Accept,
    has_mass: bool,
) -> Option<Spring> {
    let here = pointer(at, which);
    let (mass_key, _) = names.mass;
    match which {
        "stiffness" | "torsional_stiffness" => {
            let k = r.quantity(map, at, which, names.stiffness.1)?.si();
            if accept == Accept::Stable && !r.check(&here, k > 0.0, "must be greater than 0", k) {
                return None;
            }
            if !has_mass && !present(map, mass_key) {
                r.error(
                    pointer(at, mass_key),
                    format!(
                        "required with {which}: ωn = √(k/m) needs the {} (or give natural_frequency)",
                        mass_key.replace('_', " ")
                    ),
                );
                return None;
            }
            Some(Spring::Stiffness(k))
        }
        "natural_frequency" => {
            let f = r.quantity(map, at, which, Dimension::FREQUENCY)?;
            r.check(&here, f.si() > 0.0, "must be greater than 0", f.hz())
                .then(|| Spring::NaturalFrequency(f.si()))
        }
        _ => {
            let d = r.quantity(map, at, which, Dimension::LENGTH)?.si();
            r.check(&here, d > 0.0, "must be greater than 0", d)
                .then_some(Spring::StaticDeflection(d))
        }
    }
}

/// A characteristic root s = re + i·im.
#[answer]
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
pub struct Root {
    /// Real part, 1/s (negative: decaying).
    #[schema(example = -0.5)]
    #[unit("1/s")]
    pub re: f64,
    /// Imaginary part, rad/s (the damped natural frequency when oscillatory).
    #[schema(example = 9.987)]
    #[unit("rad/s")]
    pub im: f64,
}

impl From<Complex> for Root {
    fn from(c: Complex) -> Self {
        Root { re: c.re, im: c.im }
    }
}

/// Derived properties of the system. A value that does not exist is `null` (the damped
/// frequency of an overdamped system, the Q of an undamped one, the mass in the modal form).
#[answer]
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Properties {
    /// Mass m, kg (`null` in the modal form).
    #[schema(example = 10.0)]
    #[unit("kg", torsional = "kg*m^2")]
    pub mass: Option<f64>,
    /// Stiffness k, N/m (`null` in the modal form).
    #[schema(example = 1000.0)]
    #[unit("N/m", torsional = "N*m/rad")]
    pub stiffness: Option<f64>,
    /// Viscous damping coefficient c, N·s/m (`null` in the modal form).
    #[schema(example = 10.0)]
    #[unit("N*s/m", torsional = "N*m*s/rad")]
    pub damping: Option<f64>,
    /// Moment of inertia J, kg·m², of a torsional system; `null` for a translational one.
    /// (`mass` holds J too, kept for the clients that read it there.)
    #[schema(example = json!(null))]
    #[unit("kg*m^2")]
    pub moment_of_inertia: Option<f64>,
    /// Torsional stiffness kt, N·m/rad, of a torsional system; `null` for a translational one.
    /// (`stiffness` holds kt too.)
    #[schema(example = json!(null))]
    #[unit("N*m/rad")]
    pub torsional_stiffness: Option<f64>,
    /// Torsional damping ct, N·m·s/rad, of a torsional system; `null` for a translational one
    /// (and in the modal form). (`damping` holds ct too.)
    #[schema(example = json!(null))]
    #[unit("N*m*s/rad")]
    pub torsional_damping: Option<f64>,
    /// Undamped natural frequency ωn = √(k/m), rad/s (`null` when k < 0).
    #[schema(example = 10.0)]
    #[unit("rad/s")]
    pub natural_frequency_rad_s: Option<f64>,
    /// Undamped natural frequency fn = ωn/2π, Hz.
    #[schema(example = 1.5915)]
    #[unit("Hz")]
    pub natural_frequency_hz: Option<f64>,
    /// Undamped natural period Tn = 1/fn, s (`null` when k ≤ 0).
    #[schema(example = 0.6283)]
    #[unit("s")]
    pub natural_period_s: Option<f64>,
    /// Damping ratio ζ = c/(2√(km)) (`null` when k ≤ 0).
    #[schema(example = 0.05)]
    #[unit("1")]
    pub damping_ratio: Option<f64>,
    /// Critical damping c_c = 2√(km), N·s/m (`null` without mass or when k ≤ 0).
    #[schema(example = 200.0)]
    #[unit("N*s/m", torsional = "N*m*s/rad")]
    pub critical_damping: Option<f64>,
    /// Damped natural frequency ωd = ωn·√(1−ζ²), rad/s (`null` when the motion does not
    /// oscillate: ζ ≥ 1 or k ≤ 0).
    #[schema(example = 9.9875)]
    #[unit("rad/s")]
    pub damped_natural_frequency_rad_s: Option<f64>,
    /// Damped natural frequency fd = ωd/2π, Hz.
    #[schema(example = 1.5896)]
    #[unit("Hz")]
    pub damped_natural_frequency_hz: Option<f64>,
    /// Damped period Td = 2π/ωd, s.
    #[schema(example = 0.6291)]
    #[unit("s")]
    pub damped_period_s: Option<f64>,
    /// Logarithmic decrement δ = 2πζ/√(1−ζ²) (`null` when the motion does not oscillate;
    /// negative for a growing oscillation).
    #[schema(example = 0.3146)]
    #[unit("1")]
    pub log_decrement: Option<f64>,
    /// Quality factor Q = 1/(2ζ) (`null` for ζ ≤ 0).
    #[schema(example = 10.0)]
    #[unit("1")]
    pub q_factor: Option<f64>,
    /// Time constant of the envelope of the motion τ = 1/(ζ·ωn) = 2m/c, s (`null` when c ≤ 0:
    /// nothing decays; and when k = 0: a free mass or rotor has no envelope, its velocity decays
    /// with m/c, the free response's `first_order_time_constant_s`).
    #[schema(example = 2.0)]
    #[unit("s")]
    pub time_constant_s: Option<f64>,
    /// `undamped`, `underdamped`, `critically_damped`, `overdamped` (by ζ), or
    /// `non_oscillatory` when k ≤ 0.
    #[schema(example = "underdamped", value_type = crate::api::inputs::named::Regime)]
    pub regime: &'static str,
    /// `asymptotically_stable` (all roots in the left half plane), `marginally_stable`
    /// (bounded, not decaying) or `unstable`.
    #[schema(example = "asymptotically_stable", value_type = crate::api::inputs::named::Stability)]
    pub stability: &'static str,
    /// The two roots of m·s² + c·s + k = 0, 1/s; the one with the larger real part (or the
    /// positive imaginary part) first.
    pub roots: [Root; 2],
    /// `translational`, or `torsional`: then mass, stiffness, damping and critical_damping are
    /// J (kg·m²), kt (N·m/rad), ct and c_c (N·m·s/rad), and displacements are angles (rad).
    #[schema(example = "translational", value_type = SystemKind)]
    pub kind: &'static str,
    /// What the answer assumes that its inputs do not say, in words (empty when nothing): with
    /// a `loss_factor` β, that the hysteretic damping is modelled as the viscous ζ = β/2, which
    /// dissipates as much only in harmonic motion at resonance.
    #[schema(example = json!([]))]
    pub notes: Vec<&'static str>,
}

/// The note of a system whose damping was given as a loss factor.
pub const LOSS_FACTOR_NOTE: &str = "loss_factor β is modelled as viscous damping with ζ = β/2, \
    which dissipates the same energy per cycle only in harmonic motion at the natural frequency; \
    away from resonance and in transients it is an approximation (hysteretic damping has no \
    time-domain model of its own)";

impl From<&Sdof> for Properties {
    fn from(s: &Sdof) -> Self {
        let wn = s.natural_frequency();
        let wd = s.damped_natural_frequency();
        let [r1, r2] = s.roots();
        let torsional = |v: Option<f64>| v.filter(|_| s.is_torsional());
        Properties {
            mass: s.mass(),
            stiffness: s.stiffness(),
            damping: s.damping(),
            moment_of_inertia: torsional(s.mass()),
            torsional_stiffness: torsional(s.stiffness()),
            torsional_damping: torsional(s.damping()),
            natural_frequency_rad_s: wn,
            natural_frequency_hz: wn.map(|w| w / TAU),
            natural_period_s: wn.filter(|w| *w > 0.0).map(|w| TAU / w),
            damping_ratio: s.damping_ratio(),
            critical_damping: s.critical_damping(),
            damped_natural_frequency_rad_s: wd,
            damped_natural_frequency_hz: wd.map(|w| w / TAU),
            damped_period_s: wd.map(|w| TAU / w),
            log_decrement: s.log_decrement(),
            q_factor: s.q_factor(),
            time_constant_s: s.time_constant(),
            regime: s.regime().as_str(),
            stability: s.stability().as_str(),
            roots: [r1.into(), r2.into()],
            kind: SystemKind::of(s.is_torsional()).name(),
            notes: s
                .loss_factor()
                .map_or_else(Vec::new, |_| vec![LOSS_FACTOR_NOTE]),
        }
    }
}

/// The total mass is required where the analysis divides by it.
pub fn require_mass(r: &mut Reader, system: &SystemInput) {
    if system.sdof.mass().is_none() {
        r.error(
            system.pointer_of(Param::Mass),
            "required: the total mass M (rotor included)",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn read(body: Value, parent: &str) -> (Option<SystemInput>, Vec<String>) {
        let mut r = Reader::new().of_system(is_torsional(&body));
        let system = read_system_input(&mut r, body.as_object().unwrap(), parent, Accept::Stable);
        let pointers = match r.finish() {
            Ok(()) => Vec::new(),
            Err(e) => (e.problem().errors.clone().unwrap_or_default())
                .into_iter()
                .map(|e| e.pointer)
                .collect(),
        };
        (system, pointers)
    }

    #[test]
    fn the_kind_is_the_bodys_whatever_the_order_of_its_fields() {
        assert!(is_torsional(
            &json!({"force": "1 N*m", "system": {"moment_of_inertia": 1}})
        ));
        assert!(is_torsional(
            &json!({"system": {"natural_frequency": 2, "torsional_damping": 0.1}})
        ));
        assert!(!is_torsional(
            &json!({"system": {"mass": 1, "stiffness": 4}})
        ));
        assert!(!is_torsional(&json!({"system": {"natural_frequency": 2}})));
        assert!(!is_torsional(&json!({"system": 3})));
        assert!(!is_torsional(&json!({})));
    }

    #[test]
    fn pointers_follow_where_the_system_is() {
        let (system, pointers) = read(json!({"system": {"mass": -1, "stiffness": 4}}), "/items/3");
        assert!(system.is_none());
        assert_eq!(pointers, ["/items/3/system/mass"]);
        let (system, _) = read(
            json!({"system": {"moment_of_inertia": 2, "torsional_stiffness": 8}}),
            "",
        );
        let system = system.unwrap();
        assert_eq!(system.at, "/system");
        assert_eq!(system.pointer_of(Param::Mass), "/system/moment_of_inertia");
        assert_eq!(
            system.pointer_of(Param::DampingRatio),
            "/system/damping_ratio"
        );
        let (_, pointers) = read(json!({"system": {"mass": 1}}), "/items/0");
        assert_eq!(pointers, ["/items/0/system"]);
    }
}
