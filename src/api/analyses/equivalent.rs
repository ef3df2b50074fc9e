//! `POST /v1/equivalent-system`: a system from its parts.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::sweep::required_positive;
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Qty, Reader, kind, pointer, present, schema_fields};
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::api::spec::names::name_set;
use crate::solver::equivalent::{
    Beam, beam_mass_fraction, beam_stiffness, compound_pendulum_stiffness, disc_inertia,
    helical_spring_stiffness, parallel, pendulum_frequency, pulley_stiffness, rod_stiffness,
    series, shaft_stiffness,
};
use crate::units::Dimension;
use axum::response::Response;
use serde::Serialize;
use serde_json::{Map, Value};
use std::f64::consts::TAU;
use std::sync::LazyLock;
use utoipa::ToSchema;

name_set!(
    /// The support of a beam whose mass is added.
    Support,
    "How the beam is supported (its share of the mass differs).",
    crate::api::spec::names::strings(SUPPORTS)
);

/// Deepest nesting of `series`/`parallel`.
pub const MAX_SPRING_DEPTH: usize = 8;
/// Most springs in one `series` or `parallel`.
pub const MAX_SPRINGS: usize = 100;

/// A beam loaded at one point.
#[derive(ToSchema)]
pub struct BeamInput {
    /// Young's modulus E, Pa; or "200 GPa", "29e6 psi".
    /// Example: `"200 GPa"`.
    #[schema(value_type = Qty, inline)]
    pub youngs_modulus: f64,
    /// Second moment of area I, m⁴; or "8333 mm^4", "0.02 in^4".
    /// Example: `"8333 mm^4"`.
    #[schema(value_type = Qty, inline)]
    pub second_moment: f64,
    /// Length L, m.
    /// Example: `"1 m"`.
    #[schema(value_type = Qty, inline)]
    pub length: f64,
}

/// A rod in tension or compression.
#[derive(ToSchema)]
pub struct RodInput {
    /// Young's modulus E, Pa.
    /// Example: `"70 GPa"`.
    #[schema(value_type = Qty, inline)]
    pub youngs_modulus: f64,
    /// Cross-section area A, m²; or "100 mm^2".
    /// Example: `"100 mm^2"`.
    #[schema(value_type = Qty, inline)]
    pub area: f64,
    /// Length L, m.
    /// Example: `"2 m"`.
    #[schema(value_type = Qty, inline)]
    pub length: f64,
}

/// A solid circular shaft in torsion.
#[derive(ToSchema)]
pub struct ShaftInput {
    /// Shear modulus G, Pa; or "80 GPa".
    /// Example: `"80 GPa"`.
    #[schema(value_type = Qty, inline)]
    pub shear_modulus: f64,
    /// Diameter d, m.
    /// Example: `"50 mm"`.
    #[schema(value_type = Qty, inline)]
    pub diameter: f64,
    /// Length l, m.
    /// Example: `"1 m"`.
    #[schema(value_type = Qty, inline)]
    pub length: f64,
}

/// A helical coil spring.
#[derive(ToSchema)]
pub struct HelicalInput {
    /// Shear modulus G of the wire, Pa.
    /// Example: `"79 GPa"`.
    #[schema(value_type = Qty, inline)]
    pub shear_modulus: f64,
    /// Wire diameter d, m.
    /// Example: `"3 mm"`.
    #[schema(value_type = Qty, inline)]
    pub wire_diameter: f64,
    /// Mean coil diameter D, m.
    /// Example: `"25 mm"`.
    #[schema(value_type = Qty, inline)]
    pub coil_diameter: f64,
    /// Number of active coils n (> 0).
    #[schema(example = 8.0)]
    pub active_coils: f64,
}

/// Rao Example 2.5: a mass hung from a pulley carried by two springs.
#[derive(ToSchema)]
pub struct PulleyInput {
    /// Stiffness of the first spring, N/m.
    /// Example: `"1000 N/m"`.
    #[schema(value_type = Qty, inline)]
    pub k1: f64,
    /// Stiffness of the second spring, N/m.
    /// Example: `"1500 N/m"`.
    #[schema(value_type = Qty, inline)]
    pub k2: f64,
}

/// A spring: exactly one of these fields. `series` and `parallel` nest springs (up to 8 deep,
/// 100 in each); all of a system's springs are translational, or all torsional.
#[derive(ToSchema)]
pub struct SpringInput {
    /// A translational spring, N/m.
    /// Example: `"1000 N/m"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub stiffness: Option<f64>,
    /// A torsional spring, N·m/rad.
    /// Example: `"500 N*m/rad"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub torsional_stiffness: Option<f64>,
    /// Springs end to end: 1/k = Σ 1/kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[schema(no_recursion)]
    pub series: Option<Vec<SpringInput>>,
    /// Springs side by side: k = Σ kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[schema(no_recursion)]
    pub parallel: Option<Vec<SpringInput>>,
    /// A cantilever loaded at its tip: 3EI/L³.
    pub cantilever: Option<BeamInput>,
    /// A simply supported beam loaded at mid-span: 48EI/L³.
    pub simply_supported: Option<BeamInput>,
    /// A beam fixed at both ends, loaded at mid-span: 192EI/L³.
    pub fixed_fixed: Option<BeamInput>,
    /// A rod along its axis: EA/L.
    pub axial_rod: Option<RodInput>,
    /// A shaft in torsion: G·π·d⁴/(32·l) (torsional).
    pub shaft: Option<ShaftInput>,
    /// A helical spring: G·d⁴/(8·D³·n).
    pub helical_spring: Option<HelicalInput>,
    /// The pulley of Rao Example 2.5: k₁k₂/(4(k₁ + k₂)).
    pub pulley: Option<PulleyInput>,
    /// Its stiffness (N/m, or N·m/rad when torsional), found while reading.
    #[schema(ignore)]
    pub k: f64,
    /// Whether it is a torsional spring.
    #[schema(ignore)]
    pub torsional: bool,
}

impl SpringInput {
    /// A spring given by one of its forms: `with` sets that form on an empty one.
    fn given(k: f64, torsional: bool, with: impl FnOnce(&mut SpringInput)) -> SpringInput {
        let mut spring = SpringInput {
            stiffness: None,
            torsional_stiffness: None,
            series: None,
            parallel: None,
            cantilever: None,
            simply_supported: None,
            fixed_fixed: None,
            axial_rod: None,
            shaft: None,
            helical_spring: None,
            pulley: None,
            k,
            torsional,
        };
        with(&mut spring);
        spring
    }
}

/// A beam's own mass, of which a share moves with the load point (Rayleigh).
#[derive(ToSchema)]
pub struct BeamMassInput {
    /// The beam's mass, kg.
    /// Example: `"5 kg"`.
    #[schema(value_type = Qty, inline)]
    pub mass: f64,
    /// `cantilever` (33/140 of it), `simply_supported` (17/35) or `fixed_fixed` (13/35).
    #[schema(example = "cantilever", value_type = Support)]
    pub support: String,
}

/// The supports of a beam whose mass is added.
pub const SUPPORTS: [&str; 3] = ["cantilever", "simply_supported", "fixed_fixed"];

/// A uniform disc on the shaft.
#[derive(ToSchema)]
pub struct DiscInput {
    /// The disc's mass, kg.
    /// Example: `"25 kg"`.
    #[schema(value_type = Qty, inline)]
    pub mass: f64,
    /// Its diameter, m: J = m·d²/8.
    /// Example: `"400 mm"`.
    #[schema(value_type = Qty, inline)]
    pub diameter: f64,
}

/// What moves: the parts given are added up.
#[derive(ToSchema)]
pub struct MassInput {
    /// A point mass, kg.
    /// Example: `"10 kg"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub mass: Option<f64>,
    /// A spring's own mass m_s, kg: adds m_s/3 (Rayleigh).
    /// Example: `"0.3 kg"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub spring_mass: Option<f64>,
    /// A beam's own mass.
    pub beam_mass: Option<BeamMassInput>,
    /// A moment of inertia, kg·m² (torsional).
    /// Example: `"25 kg*m^2"`.
    #[schema(value_type = Option<Qty>, inline)]
    pub moment_of_inertia: Option<f64>,
    /// A uniform disc (torsional).
    pub disc: Option<DiscInput>,
    /// The total m_eq (kg) or J_eq (kg·m²), found while reading.
    #[schema(ignore)]
    pub total: f64,
    /// Whether it is torsional.
    #[schema(ignore)]
    pub torsional: bool,
}

/// A simple pendulum.
#[derive(ToSchema)]
pub struct PendulumInput {
    /// Length L from the pivot to the bob, m: ωn = √(g/L).
    /// Example: `"1 m"`.
    #[schema(value_type = Qty, inline)]
    pub length: f64,
}

/// A rigid body swinging about a pivot.
#[derive(ToSchema)]
pub struct CompoundPendulumInput {
    /// Its mass m, kg.
    /// Example: `"2 kg"`.
    #[schema(value_type = Qty, inline)]
    pub mass: f64,
    /// Distance d from the pivot to the centre of mass, m.
    /// Example: `"250 mm"`.
    #[schema(value_type = Qty, inline)]
    pub pivot_distance: f64,
    /// Moment of inertia J₀ about the pivot, kg·m²: ωn = √(m·g·d/J₀).
    /// Example: `"0.1667 kg*m^2"`.
    #[schema(value_type = Qty, inline)]
    pub moment_of_inertia: f64,
}

/// Request of `POST /v1/equivalent-system`: a `spring` with a `mass`, or a `pendulum`, or a
/// `compound_pendulum`.
#[derive(ToSchema)]
#[schema(example = json!({
    "spring": {"series": [{"stiffness": "2 kN/m"},
                          {"cantilever": {"youngs_modulus": "200 GPa", "second_moment": "8333 mm^4", "length": "1 m"}}]},
    "mass": {"mass": "10 kg", "spring_mass": "0.3 kg"}
}))]
pub struct EquivalentRequest {
    /// The spring.
    pub spring: Option<SpringInput>,
    /// What moves (with `spring`).
    pub mass: Option<MassInput>,
    /// Or a simple pendulum.
    pub pendulum: Option<PendulumInput>,
    /// Or a compound pendulum.
    pub compound_pendulum: Option<CompoundPendulumInput>,
    /// The system these parts make, found while reading.
    #[schema(ignore)]
    pub found: ValidEquivalent,
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<EquivalentRequest>);
static SPRING_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<SpringInput>);
static BEAM_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BeamInput>);
static ROD_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<RodInput>);
static SHAFT_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<ShaftInput>);
static HELICAL_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<HelicalInput>);
static PULLEY_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<PulleyInput>);
static MASS_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<MassInput>);
static BEAM_MASS_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<BeamMassInput>);
static DISC_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<DiscInput>);
static PENDULUM_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<PendulumInput>);
static COMPOUND_FIELDS: LazyLock<Vec<&'static str>> =
    LazyLock::new(schema_fields::<CompoundPendulumInput>);

/// The equivalent system, ready to be sent as `system` to the other analyses.
#[derive(Debug, Serialize, ToSchema)]
pub struct SystemOutput {
    /// m_eq, kg (translational).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 10.1)]
    pub mass: Option<f64>,
    /// k_eq, N/m (translational).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 1600.0)]
    pub stiffness: Option<f64>,
    /// J_eq, kg·m² (torsional).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    pub moment_of_inertia: Option<f64>,
    /// kt_eq, N·m/rad (torsional).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    pub torsional_stiffness: Option<f64>,
    /// fn, Hz (a simple pendulum, which has no mass in its frequency).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    pub natural_frequency: Option<f64>,
}

/// Response of `POST /v1/equivalent-system`.
#[derive(Debug, Serialize, ToSchema)]
pub struct EquivalentResponse {
    /// `translational` or `torsional`.
    #[schema(example = "translational", value_type = crate::api::spec::names::Kind)]
    pub kind: &'static str,
    /// k_eq (N/m) or kt_eq (N·m/rad); `null` for a simple pendulum.
    #[schema(example = 1600.0)]
    pub stiffness: Option<f64>,
    /// m_eq (kg) or J_eq (kg·m²); `null` for a simple pendulum.
    #[schema(example = 10.1)]
    pub mass: Option<f64>,
    /// kt_eq, N·m/rad, of a torsional system; `null` for a translational one. (`stiffness`
    /// holds kt_eq too, kept for the clients that read it there.)
    #[schema(example = json!(null))]
    pub torsional_stiffness: Option<f64>,
    /// J_eq, kg·m², of a torsional system; `null` for a translational one. (`mass` holds J_eq
    /// too.)
    #[schema(example = json!(null))]
    pub moment_of_inertia: Option<f64>,
    /// ωn = √(k_eq/m_eq), rad/s.
    #[schema(example = 12.59)]
    pub natural_frequency_rad_s: f64,
    /// fn, Hz.
    #[schema(example = 2.003)]
    pub natural_frequency_hz: f64,
    /// Tn, s.
    #[schema(example = 0.499)]
    pub natural_period_s: f64,
    /// The same system as a `system` object for the other analyses.
    pub system: SystemOutput,
}

/// An equivalent single-degree-of-freedom system from its parts.
///
/// Springs in series and parallel, beams (cantilever, simply supported, fixed–fixed), rods,
/// shafts in torsion, helical springs, the pulley of Rao Example 2.5; masses with a spring's
/// (m_s/3) or a beam's own mass (Rayleigh), discs; simple and compound pendulums.
#[utoipa::path(
    post,
    path = "/v1/equivalent-system",
    tag = "analyses",
    request_body(content = EquivalentRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "k_eq, m_eq (or J), ωn, and the system to pass on.",
         body = EquivalentResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn equivalent_system(body: JsonBody) -> Result<Response, ApiError> {
    analysis::post::<EquivalentSystem>(body).await
}

/// `/v1/equivalent-system`.
pub struct EquivalentSystem;

impl Analysis for EquivalentSystem {
    const NAME: &'static str = "equivalent-system";
    const SUMMARY: &'static [(&'static str, &'static str)] = &[
        ("/natural_frequency_hz", "natural frequency [Hz]"),
        ("/mass", "equivalent mass [kg]"),
        ("/stiffness", "equivalent stiffness [N/m]"),
        ("/kind", "kind"),
    ];
    const TABLES: bool = false;
    type Request = EquivalentRequest;

    fn fields() -> &'static [&'static str] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, _: &Ctx) -> Option<EquivalentRequest> {
        read_request(r, map)
    }

    fn cost(_: &EquivalentRequest) -> u64 {
        1
    }

    type Answer = EquivalentResponse;

    fn solve(request: EquivalentRequest) -> Result<EquivalentResponse, ApiError> {
        let ValidEquivalent {
            torsional,
            k,
            m,
            f_hz,
            wn,
        } = request.found;
        Ok(EquivalentResponse {
            kind: if torsional {
                "torsional"
            } else {
                "translational"
            },
            stiffness: k,
            mass: m,
            torsional_stiffness: k.filter(|_| torsional),
            moment_of_inertia: m.filter(|_| torsional),
            natural_frequency_rad_s: wn,
            natural_frequency_hz: wn / TAU,
            natural_period_s: TAU / wn,
            system: SystemOutput {
                mass: m.filter(|_| !torsional),
                stiffness: k.filter(|_| !torsional),
                moment_of_inertia: m.filter(|_| torsional),
                torsional_stiffness: k.filter(|_| torsional),
                natural_frequency: f_hz,
            },
        })
    }
}

/// An equivalent-system request, read: its kind, k_eq and m_eq (`None` for a simple
/// pendulum) and ωn.
pub struct ValidEquivalent {
    torsional: bool,
    k: Option<f64>,
    m: Option<f64>,
    /// fn, Hz, of a simple pendulum (which has no mass in its frequency).
    f_hz: Option<f64>,
    wn: f64,
}

fn read_request(r: &mut Reader, map: &Map<String, Value>) -> Option<EquivalentRequest> {
    let mut request = EquivalentRequest {
        spring: None,
        mass: None,
        pendulum: None,
        compound_pendulum: None,
        found: ValidEquivalent {
            torsional: false,
            k: None,
            m: None,
            f_hz: None,
            wn: 0.0,
        },
    };
    let found = match r.one_of(map, "", &["spring", "pendulum", "compound_pendulum"])? {
        "pendulum" => {
            let p = r.child(map, "", "pendulum", &PENDULUM_FIELDS)?;
            let length =
                required_positive(r, p, "/pendulum", "length", Dimension::LENGTH, "the length")?;
            request.pendulum = Some(PendulumInput { length });
            (false, None, None, Some(pendulum_frequency(length) / TAU))
        }
        "compound_pendulum" => {
            let p = r.child(map, "", "compound_pendulum", &COMPOUND_FIELDS)?;
            let at = "/compound_pendulum";
            let m = required_positive(r, p, at, "mass", Dimension::MASS, "the mass");
            let d = required_positive(
                r,
                p,
                at,
                "pivot_distance",
                Dimension::LENGTH,
                "the pivot distance",
            );
            let j = required_positive(
                r,
                p,
                at,
                "moment_of_inertia",
                Dimension::INERTIA,
                "J₀ about the pivot",
            );
            let input = CompoundPendulumInput {
                mass: m?,
                pivot_distance: d?,
                moment_of_inertia: j?,
            };
            let k = compound_pendulum_stiffness(input.mass, input.pivot_distance);
            let j = input.moment_of_inertia;
            request.compound_pendulum = Some(input);
            (true, Some(k), Some(j), None)
        }
        _ => {
            let spring = map
                .get("spring")
                .and_then(|v| read_spring(r, v, "/spring", 0));
            if !present(map, "mass") {
                r.error(
                    "/mass",
                    "required with spring: what moves, e.g. {\"mass\": \"10 kg\"}",
                );
                return None;
            }
            let mass = r
                .child(map, "", "mass", &MASS_FIELDS)
                .and_then(|m| read_mass(r, m));
            let (spring, mass) = (spring?, mass?);
            if spring.torsional != mass.torsional {
                let (spring_kind, mass_kind) = if spring.torsional {
                    ("torsional", "translational")
                } else {
                    ("translational", "torsional")
                };
                r.error(
                    "/mass",
                    format!("the spring is {spring_kind} but the mass is {mass_kind}"),
                );
                return None;
            }
            let found = (spring.torsional, Some(spring.k), Some(mass.total), None);
            request.spring = Some(spring);
            request.mass = Some(mass);
            found
        }
    };
    let (torsional, k, m, f_hz) = found;
    let wn = match (k, m, f_hz) {
        (Some(k), Some(m), _) => (k / m).sqrt(),
        (_, _, Some(f)) => TAU * f,
        _ => {
            r.error("", "give a spring with a mass, or a pendulum");
            return None;
        }
    };
    request.found = ValidEquivalent {
        torsional,
        k,
        m,
        f_hz,
        wn,
    };
    Some(request)
}

/// A spring: (stiffness, torsional?).
fn read_spring(r: &mut Reader, value: &Value, at: &str, depth: usize) -> Option<SpringInput> {
    let map = r.object(value, at, &SPRING_FIELDS)?;
    let keys: Vec<&str> = SPRING_FIELDS.to_vec();
    let which = r.one_of(map, at, &keys)?;
    let here = pointer(at, which);
    let positive = |r: &mut Reader, m: &Map<String, Value>, key: &str, dim: Dimension| {
        required_positive(r, m, &here, key, dim, "a positive value")
    };
    match which {
        "stiffness" | "torsional_stiffness" => {
            let torsional = which != "stiffness";
            let dim = if torsional {
                Dimension::TORSIONAL_STIFFNESS
            } else {
                Dimension::STIFFNESS
            };
            let k = r.quantity(map, at, which, dim)?.si();
            r.check(&here, k >= 0.0, "must not be negative", k)
                .then(|| {
                    SpringInput::given(k, torsional, |s| {
                        *if torsional {
                            &mut s.torsional_stiffness
                        } else {
                            &mut s.stiffness
                        } = Some(k)
                    })
                })
        }
        "series" | "parallel" => {
            let Some(Value::Array(items)) = map.get(which) else {
                r.error(
                    here,
                    format!("expected an array of springs, got {}", kind(&map[which])),
                );
                return None;
            };
            if items.is_empty() || items.len() > MAX_SPRINGS || depth >= MAX_SPRING_DEPTH {
                r.error(here, format!("must hold 1 to {MAX_SPRINGS} springs, nested at most {MAX_SPRING_DEPTH} deep"));
                return None;
            }
            let parts: Vec<Option<SpringInput>> = items
                .iter()
                .enumerate()
                .map(|(i, item)| read_spring(r, item, &pointer(&here, &i.to_string()), depth + 1))
                .collect();
            let parts: Vec<SpringInput> = parts.into_iter().collect::<Option<_>>()?;
            let torsional = parts[0].torsional;
            if let Some(i) = parts.iter().position(|p| p.torsional != torsional) {
                r.error(
                    pointer(&here, &i.to_string()),
                    "translational and torsional springs cannot be combined",
                );
                return None;
            }
            let ks: Vec<f64> = parts.iter().map(|p| p.k).collect();
            Some(if which == "series" {
                SpringInput::given(series(&ks), torsional, |s| s.series = Some(parts))
            } else {
                SpringInput::given(parallel(&ks), torsional, |s| s.parallel = Some(parts))
            })
        }
        "cantilever" | "simply_supported" | "fixed_fixed" => {
            let b = r.child(map, at, which, &BEAM_FIELDS)?;
            let e = positive(r, b, "youngs_modulus", Dimension::PRESSURE);
            let i = positive(r, b, "second_moment", Dimension::SECOND_MOMENT);
            let l = positive(r, b, "length", Dimension::LENGTH);
            let input = BeamInput {
                youngs_modulus: e?,
                second_moment: i?,
                length: l?,
            };
            let (beam, slot): (Beam, fn(&mut SpringInput) -> &mut Option<BeamInput>) = match which {
                "cantilever" => (Beam::Cantilever, |s| &mut s.cantilever),
                "simply_supported" => (Beam::SimplySupported, |s| &mut s.simply_supported),
                _ => (Beam::FixedFixed, |s| &mut s.fixed_fixed),
            };
            let k = beam_stiffness(
                beam,
                input.youngs_modulus,
                input.second_moment,
                input.length,
            );
            Some(SpringInput::given(k, false, |s| *slot(s) = Some(input)))
        }
        "axial_rod" => {
            let b = r.child(map, at, which, &ROD_FIELDS)?;
            let e = positive(r, b, "youngs_modulus", Dimension::PRESSURE);
            let a = positive(r, b, "area", Dimension::AREA);
            let l = positive(r, b, "length", Dimension::LENGTH);
            let rod = RodInput {
                youngs_modulus: e?,
                area: a?,
                length: l?,
            };
            let k = rod_stiffness(rod.youngs_modulus, rod.area, rod.length);
            Some(SpringInput::given(k, false, |s| s.axial_rod = Some(rod)))
        }
        "shaft" => {
            let b = r.child(map, at, which, &SHAFT_FIELDS)?;
            let g = positive(r, b, "shear_modulus", Dimension::PRESSURE);
            let d = positive(r, b, "diameter", Dimension::LENGTH);
            let l = positive(r, b, "length", Dimension::LENGTH);
            let shaft = ShaftInput {
                shear_modulus: g?,
                diameter: d?,
                length: l?,
            };
            let k = shaft_stiffness(shaft.shear_modulus, shaft.diameter, shaft.length);
            Some(SpringInput::given(k, true, |s| s.shaft = Some(shaft)))
        }
        "helical_spring" => {
            let b = r.child(map, at, which, &HELICAL_FIELDS)?;
            let g = positive(r, b, "shear_modulus", Dimension::PRESSURE);
            let d = positive(r, b, "wire_diameter", Dimension::LENGTH);
            let big_d = positive(r, b, "coil_diameter", Dimension::LENGTH);
            let n = positive(r, b, "active_coils", Dimension::DIMENSIONLESS);
            let coil = HelicalInput {
                shear_modulus: g?,
                wire_diameter: d?,
                coil_diameter: big_d?,
                active_coils: n?,
            };
            let k = helical_spring_stiffness(
                coil.shear_modulus,
                coil.wire_diameter,
                coil.coil_diameter,
                coil.active_coils,
            );
            Some(SpringInput::given(k, false, |s| {
                s.helical_spring = Some(coil)
            }))
        }
        _ => {
            let b = r.child(map, at, which, &PULLEY_FIELDS)?;
            let k1 = positive(r, b, "k1", Dimension::STIFFNESS);
            let k2 = positive(r, b, "k2", Dimension::STIFFNESS);
            let pulley = PulleyInput { k1: k1?, k2: k2? };
            let k = pulley_stiffness(pulley.k1, pulley.k2);
            Some(SpringInput::given(k, false, |s| s.pulley = Some(pulley)))
        }
    }
}

/// What moves: (m_eq or J_eq, torsional?).
fn read_mass(r: &mut Reader, m: &Map<String, Value>) -> Option<MassInput> {
    let at = "/mass";
    let translational = ["mass", "spring_mass", "beam_mass"]
        .iter()
        .any(|k| present(m, k));
    let torsional = ["moment_of_inertia", "disc"].iter().any(|k| present(m, k));
    if !translational && !torsional {
        r.error(at, "give mass, spring_mass, beam_mass (translational) or moment_of_inertia, disc (torsional)");
        return None;
    }
    if translational && torsional {
        r.error(at, "translational parts (mass, spring_mass, beam_mass) and torsional ones (moment_of_inertia, disc) cannot be added");
        return None;
    }
    let mut total = 0.0;
    let mut ok = true;
    let mut add = |r: &mut Reader, key: &str, dim: Dimension, share: f64| {
        if !present(m, key) {
            return None;
        }
        let v = required_positive(r, m, at, key, dim, "a positive value");
        match v {
            Some(v) => total += share * v,
            None => ok = false,
        }
        v
    };
    let mut input = MassInput {
        mass: add(r, "mass", Dimension::MASS, 1.0),
        spring_mass: add(r, "spring_mass", Dimension::MASS, 1.0 / 3.0),
        beam_mass: None,
        moment_of_inertia: add(r, "moment_of_inertia", Dimension::INERTIA, 1.0),
        disc: None,
        total: 0.0,
        torsional,
    };
    if let Some(b) = r.child(m, at, "beam_mass", &BEAM_MASS_FIELDS) {
        let mb = required_positive(
            r,
            b,
            "/mass/beam_mass",
            "mass",
            Dimension::MASS,
            "the beam's mass",
        );
        // The names of SUPPORTS, in its order.
        let support = match b.get("support").and_then(Value::as_str) {
            Some("cantilever") => Some(Beam::Cantilever),
            Some("simply_supported") => Some(Beam::SimplySupported),
            Some("fixed_fixed") => Some(Beam::FixedFixed),
            _ => {
                r.error(
                    "/mass/beam_mass/support",
                    "expected \"cantilever\", \"simply_supported\" or \"fixed_fixed\"",
                );
                None
            }
        };
        match (mb, support) {
            (Some(mb), Some(s)) => {
                total += beam_mass_fraction(s) * mb;
                input.beam_mass = Some(BeamMassInput {
                    mass: mb,
                    support: SUPPORTS[s as usize].to_string(),
                });
            }
            _ => ok = false,
        }
    }
    if let Some(d) = r.child(m, at, "disc", &DISC_FIELDS) {
        let md = required_positive(
            r,
            d,
            "/mass/disc",
            "mass",
            Dimension::MASS,
            "the disc's mass",
        );
        let dd = required_positive(
            r,
            d,
            "/mass/disc",
            "diameter",
            Dimension::LENGTH,
            "its diameter",
        );
        match (md, dd) {
            (Some(md), Some(dd)) => {
                total += disc_inertia(md, dd);
                input.disc = Some(DiscInput {
                    mass: md,
                    diameter: dd,
                });
            }
            _ => ok = false,
        }
    }
    input.total = total;
    ok.then_some(input)
}
