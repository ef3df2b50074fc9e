//! `POST /v1/equivalent-system`: a system from its parts.

use super::analysis::{self, Analysis};
use super::error::{ApiError, ErrorResponses};
use super::format::Format;
use super::input::{JsonBody, Qty, Reader, kind, pointer, present, schema_fields};
use super::json_response;
use super::sweep::required_positive;
use super::{Ctx, Slot};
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

/// Deepest nesting of `series`/`parallel`.
pub const MAX_SPRING_DEPTH: usize = 8;
/// Most springs in one `series` or `parallel`.
pub const MAX_SPRINGS: usize = 100;

/// A beam loaded at one point.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct BeamInput {
    /// Young's modulus E, Pa; or "200 GPa", "29e6 psi".
    /// Example: `"200 GPa"`.
    #[schema(inline)]
    youngs_modulus: Qty,
    /// Second moment of area I, m⁴; or "8333 mm^4", "0.02 in^4".
    /// Example: `"8333 mm^4"`.
    #[schema(inline)]
    second_moment: Qty,
    /// Length L, m.
    /// Example: `"1 m"`.
    #[schema(inline)]
    length: Qty,
}

/// A rod in tension or compression.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct RodInput {
    /// Young's modulus E, Pa.
    /// Example: `"70 GPa"`.
    #[schema(inline)]
    youngs_modulus: Qty,
    /// Cross-section area A, m²; or "100 mm^2".
    /// Example: `"100 mm^2"`.
    #[schema(inline)]
    area: Qty,
    /// Length L, m.
    /// Example: `"2 m"`.
    #[schema(inline)]
    length: Qty,
}

/// A solid circular shaft in torsion.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct ShaftInput {
    /// Shear modulus G, Pa; or "80 GPa".
    /// Example: `"80 GPa"`.
    #[schema(inline)]
    shear_modulus: Qty,
    /// Diameter d, m.
    /// Example: `"50 mm"`.
    #[schema(inline)]
    diameter: Qty,
    /// Length l, m.
    /// Example: `"1 m"`.
    #[schema(inline)]
    length: Qty,
}

/// A helical coil spring.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct HelicalInput {
    /// Shear modulus G of the wire, Pa.
    /// Example: `"79 GPa"`.
    #[schema(inline)]
    shear_modulus: Qty,
    /// Wire diameter d, m.
    /// Example: `"3 mm"`.
    #[schema(inline)]
    wire_diameter: Qty,
    /// Mean coil diameter D, m.
    /// Example: `"25 mm"`.
    #[schema(inline)]
    coil_diameter: Qty,
    /// Number of active coils n (> 0).
    #[schema(example = 8.0)]
    active_coils: f64,
}

/// Rao Example 2.5: a mass hung from a pulley carried by two springs.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct PulleyInput {
    /// Stiffness of the first spring, N/m.
    /// Example: `"1000 N/m"`.
    #[schema(inline)]
    k1: Qty,
    /// Stiffness of the second spring, N/m.
    /// Example: `"1500 N/m"`.
    #[schema(inline)]
    k2: Qty,
}

/// A spring: exactly one of these fields. `series` and `parallel` nest springs (up to 8 deep,
/// 100 in each); all of a system's springs are translational, or all torsional.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct SpringInput {
    /// A translational spring, N/m.
    /// Example: `"1000 N/m"`.
    #[schema(inline)]
    stiffness: Option<Qty>,
    /// A torsional spring, N·m/rad.
    /// Example: `"500 N*m/rad"`.
    #[schema(inline)]
    torsional_stiffness: Option<Qty>,
    /// Springs end to end: 1/k = Σ 1/kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[schema(no_recursion)]
    series: Option<Vec<SpringInput>>,
    /// Springs side by side: k = Σ kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[schema(no_recursion)]
    parallel: Option<Vec<SpringInput>>,
    /// A cantilever loaded at its tip: 3EI/L³.
    cantilever: Option<BeamInput>,
    /// A simply supported beam loaded at mid-span: 48EI/L³.
    simply_supported: Option<BeamInput>,
    /// A beam fixed at both ends, loaded at mid-span: 192EI/L³.
    fixed_fixed: Option<BeamInput>,
    /// A rod along its axis: EA/L.
    axial_rod: Option<RodInput>,
    /// A shaft in torsion: G·π·d⁴/(32·l) (torsional).
    shaft: Option<ShaftInput>,
    /// A helical spring: G·d⁴/(8·D³·n).
    helical_spring: Option<HelicalInput>,
    /// The pulley of Rao Example 2.5: k₁k₂/(4(k₁ + k₂)).
    pulley: Option<PulleyInput>,
}

/// A beam's own mass, of which a share moves with the load point (Rayleigh).
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct BeamMassInput {
    /// The beam's mass, kg.
    /// Example: `"5 kg"`.
    #[schema(inline)]
    mass: Qty,
    /// `cantilever` (33/140 of it), `simply_supported` (17/35) or `fixed_fixed` (13/35).
    #[schema(example = "cantilever", value_type = super::names::Support)]
    support: String,
}

/// The supports of a beam whose mass is added.
pub const SUPPORTS: [&str; 3] = ["cantilever", "simply_supported", "fixed_fixed"];

/// A uniform disc on the shaft.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct DiscInput {
    /// The disc's mass, kg.
    /// Example: `"25 kg"`.
    #[schema(inline)]
    mass: Qty,
    /// Its diameter, m: J = m·d²/8.
    /// Example: `"400 mm"`.
    #[schema(inline)]
    diameter: Qty,
}

/// What moves: the parts given are added up.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct MassInput {
    /// A point mass, kg.
    /// Example: `"10 kg"`.
    #[schema(inline)]
    mass: Option<Qty>,
    /// A spring's own mass m_s, kg: adds m_s/3 (Rayleigh).
    /// Example: `"0.3 kg"`.
    #[schema(inline)]
    spring_mass: Option<Qty>,
    /// A beam's own mass.
    beam_mass: Option<BeamMassInput>,
    /// A moment of inertia, kg·m² (torsional).
    /// Example: `"25 kg*m^2"`.
    #[schema(inline)]
    moment_of_inertia: Option<Qty>,
    /// A uniform disc (torsional).
    disc: Option<DiscInput>,
}

/// A simple pendulum.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct PendulumInput {
    /// Length L from the pivot to the bob, m: ωn = √(g/L).
    /// Example: `"1 m"`.
    #[schema(inline)]
    length: Qty,
}

/// A rigid body swinging about a pivot.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct CompoundPendulumInput {
    /// Its mass m, kg.
    /// Example: `"2 kg"`.
    #[schema(inline)]
    mass: Qty,
    /// Distance d from the pivot to the centre of mass, m.
    /// Example: `"250 mm"`.
    #[schema(inline)]
    pivot_distance: Qty,
    /// Moment of inertia J₀ about the pivot, kg·m²: ωn = √(m·g·d/J₀).
    /// Example: `"0.1667 kg*m^2"`.
    #[schema(inline)]
    moment_of_inertia: Qty,
}

/// Request of `POST /v1/equivalent-system`: a `spring` with a `mass`, or a `pendulum`, or a
/// `compound_pendulum`.
#[derive(ToSchema)]
#[schema(example = json!({
    "spring": {"series": [{"stiffness": "2 kN/m"},
                          {"cantilever": {"youngs_modulus": "200 GPa", "second_moment": "8333 mm^4", "length": "1 m"}}]},
    "mass": {"mass": "10 kg", "spring_mass": "0.3 kg"}
}))]
#[allow(dead_code)]
pub struct EquivalentRequest {
    /// The spring.
    spring: Option<SpringInput>,
    /// What moves (with `spring`).
    mass: Option<MassInput>,
    /// Or a simple pendulum.
    pendulum: Option<PendulumInput>,
    /// Or a compound pendulum.
    compound_pendulum: Option<CompoundPendulumInput>,
}

static REQUEST_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<EquivalentRequest>);
static SPRING_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<SpringInput>);
static BEAM_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<BeamInput>);
static ROD_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<RodInput>);
static SHAFT_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<ShaftInput>);
static HELICAL_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<HelicalInput>);
static PULLEY_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<PulleyInput>);
static MASS_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<MassInput>);
static BEAM_MASS_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<BeamMassInput>);
static DISC_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<DiscInput>);
static PENDULUM_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<PendulumInput>);
static COMPOUND_FIELDS: LazyLock<Vec<String>> =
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
    #[schema(example = "translational", value_type = super::names::Kind)]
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
    const TABLES: bool = false;
    type Request = ValidEquivalent;

    fn fields() -> &'static [String] {
        &REQUEST_FIELDS
    }

    fn read(r: &mut Reader, map: &Map<String, Value>, _: &Ctx) -> Option<ValidEquivalent> {
        let (torsional, k, m, f_hz) = read_request(r, map)?;
        let wn = match (k, m, f_hz) {
            (Some(k), Some(m), _) => (k / m).sqrt(),
            (_, _, Some(f)) => TAU * f,
            _ => {
                r.error("", "give a spring with a mass, or a pendulum");
                return None;
            }
        };
        Some(ValidEquivalent {
            torsional,
            k,
            m,
            f_hz,
            wn,
        })
    }

    fn cost(_: &ValidEquivalent) -> u64 {
        1
    }

    fn answer(request: ValidEquivalent, _: Format, _: Slot) -> Result<Response, ApiError> {
        let ValidEquivalent {
            torsional,
            k,
            m,
            f_hz,
            wn,
        } = request;
        json_response(&EquivalentResponse {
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

type Parsed = (bool, Option<f64>, Option<f64>, Option<f64>);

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

fn read_request(r: &mut Reader, map: &Map<String, Value>) -> Option<Parsed> {
    match r.one_of(map, "", &["spring", "pendulum", "compound_pendulum"])? {
        "pendulum" => {
            let p = r.child(map, "", "pendulum", &PENDULUM_FIELDS)?;
            let l =
                required_positive(r, p, "/pendulum", "length", Dimension::LENGTH, "the length")?;
            Some((false, None, None, Some(pendulum_frequency(l) / TAU)))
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
            Some((
                true,
                Some(compound_pendulum_stiffness(m?, d?)),
                Some(j?),
                None,
            ))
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
            let ((k, k_torsional), (m, m_torsional)) = (spring?, mass?);
            if k_torsional != m_torsional {
                let (spring_kind, mass_kind) = if k_torsional {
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
            Some((k_torsional, Some(k), Some(m), None))
        }
    }
}

/// A spring: (stiffness, torsional?).
fn read_spring(r: &mut Reader, value: &Value, at: &str, depth: usize) -> Option<(f64, bool)> {
    let map = r.object(value, at, &SPRING_FIELDS)?;
    let keys: Vec<&str> = SPRING_FIELDS.iter().map(String::as_str).collect();
    let which = r.one_of(map, at, &keys)?;
    let here = pointer(at, which);
    let positive = |r: &mut Reader, m: &Map<String, Value>, key: &str, dim: Dimension| {
        required_positive(r, m, &here, key, dim, "a positive value")
    };
    match which {
        "stiffness" | "torsional_stiffness" => {
            let dim = if which == "stiffness" {
                Dimension::STIFFNESS
            } else {
                Dimension::TORSIONAL_STIFFNESS
            };
            let k = r.quantity(map, at, which, dim)?.si();
            r.check(&here, k >= 0.0, "must not be negative", k)
                .then_some((k, which != "stiffness"))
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
            let parts: Vec<Option<(f64, bool)>> = items
                .iter()
                .enumerate()
                .map(|(i, item)| read_spring(r, item, &pointer(&here, &i.to_string()), depth + 1))
                .collect();
            let parts: Option<Vec<(f64, bool)>> = parts.into_iter().collect();
            let parts = parts?;
            let torsional = parts[0].1;
            if let Some(i) = parts.iter().position(|p| p.1 != torsional) {
                r.error(
                    pointer(&here, &i.to_string()),
                    "translational and torsional springs cannot be combined",
                );
                return None;
            }
            let ks: Vec<f64> = parts.iter().map(|p| p.0).collect();
            Some((
                if which == "series" {
                    series(&ks)
                } else {
                    parallel(&ks)
                },
                torsional,
            ))
        }
        "cantilever" | "simply_supported" | "fixed_fixed" => {
            let b = r.child(map, at, which, &BEAM_FIELDS)?;
            let e = positive(r, b, "youngs_modulus", Dimension::PRESSURE);
            let i = positive(r, b, "second_moment", Dimension::SECOND_MOMENT);
            let l = positive(r, b, "length", Dimension::LENGTH);
            let beam = match which {
                "cantilever" => Beam::Cantilever,
                "simply_supported" => Beam::SimplySupported,
                _ => Beam::FixedFixed,
            };
            Some((beam_stiffness(beam, e?, i?, l?), false))
        }
        "axial_rod" => {
            let b = r.child(map, at, which, &ROD_FIELDS)?;
            let e = positive(r, b, "youngs_modulus", Dimension::PRESSURE);
            let a = positive(r, b, "area", Dimension::AREA);
            let l = positive(r, b, "length", Dimension::LENGTH);
            Some((rod_stiffness(e?, a?, l?), false))
        }
        "shaft" => {
            let b = r.child(map, at, which, &SHAFT_FIELDS)?;
            let g = positive(r, b, "shear_modulus", Dimension::PRESSURE);
            let d = positive(r, b, "diameter", Dimension::LENGTH);
            let l = positive(r, b, "length", Dimension::LENGTH);
            Some((shaft_stiffness(g?, d?, l?), true))
        }
        "helical_spring" => {
            let b = r.child(map, at, which, &HELICAL_FIELDS)?;
            let g = positive(r, b, "shear_modulus", Dimension::PRESSURE);
            let d = positive(r, b, "wire_diameter", Dimension::LENGTH);
            let big_d = positive(r, b, "coil_diameter", Dimension::LENGTH);
            let n = positive(r, b, "active_coils", Dimension::DIMENSIONLESS);
            Some((helical_spring_stiffness(g?, d?, big_d?, n?), false))
        }
        _ => {
            let b = r.child(map, at, which, &PULLEY_FIELDS)?;
            let k1 = positive(r, b, "k1", Dimension::STIFFNESS);
            let k2 = positive(r, b, "k2", Dimension::STIFFNESS);
            Some((pulley_stiffness(k1?, k2?), false))
        }
    }
}

/// What moves: (m_eq or J_eq, torsional?).
fn read_mass(r: &mut Reader, m: &Map<String, Value>) -> Option<(f64, bool)> {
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
        if present(m, key) {
            match required_positive(r, m, at, key, dim, "a positive value") {
                Some(v) => total += share * v,
                None => ok = false,
            }
        }
    };
    add(r, "mass", Dimension::MASS, 1.0);
    add(r, "spring_mass", Dimension::MASS, 1.0 / 3.0);
    add(r, "moment_of_inertia", Dimension::INERTIA, 1.0);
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
            (Some(mb), Some(s)) => total += beam_mass_fraction(s) * mb,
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
            (Some(md), Some(dd)) => total += disc_inertia(md, dd),
            _ => ok = false,
        }
    }
    ok.then_some((total, torsional))
}
