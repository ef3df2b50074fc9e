//! `POST /v1/equivalent-system`: a system from its parts.

use crate::api::analysis::{self, Analysis};
use crate::api::ctx::Ctx;
use crate::api::inputs::system::SystemKind;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::{Named, path, request, solver_names};
use crate::api::request::input::Reader;
use crate::api::request::pointer::pointer;
use crate::api::response::answer;
use crate::api::response::error::{ApiError, ErrorResponses};
use crate::solver::equivalent::{
    Beam, beam_mass_fraction, beam_stiffness, compound_pendulum_stiffness, disc_inertia,
    helical_spring_stiffness, parallel, pendulum_frequency, pulley_stiffness, rod_stiffness,
    series, shaft_stiffness,
};
use axum::response::Response;
use serde::Serialize;
use std::f64::consts::TAU;
use utoipa::ToSchema;

solver_names!(
    /// The support of a beam whose mass is added.
    Support for Beam,
    "How the beam is supported (its share of the mass differs)."
);

/// A beam loaded at one point.
#[request]
#[derive(ToSchema)]
pub struct BeamInput {
    /// Young's modulus E, Pa; or "200 GPa", "29e6 psi".
    /// Example: `"200 GPa"`.
    #[field(quantity = PRESSURE, above = 0, required = "a positive value")]
    pub youngs_modulus: f64,
    /// Second moment of area I, m⁴; or "8333 mm^4", "0.02 in^4".
    /// Example: `"8333 mm^4"`.
    #[field(quantity = SECOND_MOMENT, above = 0, required = "a positive value")]
    pub second_moment: f64,
    /// Length L, m.
    /// Example: `"1 m"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub length: f64,
}

/// A rod in tension or compression.
#[request]
#[derive(ToSchema)]
pub struct RodInput {
    /// Young's modulus E, Pa.
    /// Example: `"70 GPa"`.
    #[field(quantity = PRESSURE, above = 0, required = "a positive value")]
    pub youngs_modulus: f64,
    /// Cross-section area A, m²; or "100 mm^2".
    /// Example: `"100 mm^2"`.
    #[field(quantity = AREA, above = 0, required = "a positive value")]
    pub area: f64,
    /// Length L, m.
    /// Example: `"2 m"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub length: f64,
}

/// A solid circular shaft in torsion.
#[request]
#[derive(ToSchema)]
pub struct ShaftInput {
    /// Shear modulus G, Pa; or "80 GPa".
    /// Example: `"80 GPa"`.
    #[field(quantity = PRESSURE, above = 0, required = "a positive value")]
    pub shear_modulus: f64,
    /// Diameter d, m.
    /// Example: `"50 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub diameter: f64,
    /// Length l, m.
    /// Example: `"1 m"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub length: f64,
}

/// A helical coil spring.
#[request]
#[derive(ToSchema)]
pub struct HelicalInput {
    /// Shear modulus G of the wire, Pa.
    /// Example: `"79 GPa"`.
    #[field(quantity = PRESSURE, above = 0, required = "a positive value")]
    pub shear_modulus: f64,
    /// Wire diameter d, m.
    /// Example: `"3 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub wire_diameter: f64,
    /// Mean coil diameter D, m.
    /// Example: `"25 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "a positive value")]
    pub coil_diameter: f64,
    /// Number of active coils n.
    /// Example: `8`.
    #[field(quantity = DIMENSIONLESS, above = 0, required = "a positive value")]
    pub active_coils: f64,
}

/// Rao Example 2.5: a mass hung from a pulley carried by two springs.
#[request]
#[derive(ToSchema)]
pub struct PulleyInput {
    /// Stiffness of the first spring, N/m.
    /// Example: `"1000 N/m"`.
    #[field(quantity = STIFFNESS, above = 0, required = "a positive value")]
    pub k1: f64,
    /// Stiffness of the second spring, N/m.
    /// Example: `"1500 N/m"`.
    #[field(quantity = STIFFNESS, above = 0, required = "a positive value")]
    pub k2: f64,
}

/// A spring: exactly one of these fields. `series` and `parallel` nest springs (up to 8 deep,
/// 100 in each); all of a system's springs are translational, or all torsional.
#[request(into = SpringRate, one_of(spring = SpringKind))]
#[derive(ToSchema)]
pub struct SpringInput {
    /// A rod along its axis: EA/L.
    #[field(one_of = "spring")]
    pub axial_rod: Option<RodInput>,
    /// A cantilever loaded at its tip: 3EI/L³.
    #[field(one_of = "spring")]
    pub cantilever: Option<BeamInput>,
    /// A beam fixed at both ends, loaded at mid-span: 192EI/L³.
    #[field(one_of = "spring")]
    pub fixed_fixed: Option<BeamInput>,
    /// A helical spring: G·d⁴/(8·D³·n).
    #[field(one_of = "spring")]
    pub helical_spring: Option<HelicalInput>,
    /// Springs side by side: k = Σ kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[field(min_items = 1, max_items = 100, max_depth = 8, one_of = "spring")]
    #[schema(no_recursion)]
    pub parallel: Option<Vec<SpringRate>>,
    /// The pulley of Rao Example 2.5: k₁k₂/(4(k₁ + k₂)).
    #[field(one_of = "spring")]
    pub pulley: Option<PulleyInput>,
    /// Springs end to end: 1/k = Σ 1/kᵢ.
    /// Example: `[{"stiffness": "2 kN/m"}, {"stiffness": "3 kN/m"}]`.
    #[field(min_items = 1, max_items = 100, max_depth = 8, one_of = "spring")]
    #[schema(no_recursion)]
    pub series: Option<Vec<SpringRate>>,
    /// A shaft in torsion: G·π·d⁴/(32·l) (torsional).
    #[field(one_of = "spring")]
    pub shaft: Option<ShaftInput>,
    /// A simply supported beam loaded at mid-span: 48EI/L³.
    #[field(one_of = "spring")]
    pub simply_supported: Option<BeamInput>,
    /// A translational spring, N/m.
    /// Example: `"1000 N/m"`.
    #[field(quantity = STIFFNESS, min = 0, one_of = "spring")]
    pub stiffness: Option<f64>,
    /// A torsional spring, N·m/rad.
    /// Example: `"500 N*m/rad"`.
    #[field(quantity = TORSIONAL_STIFFNESS, min = 0, one_of = "spring")]
    pub torsional_stiffness: Option<f64>,
}

/// A spring as the system takes it: its stiffness (N/m, or N·m/rad when torsional), and
/// whether it is torsional.
#[derive(Debug, Clone, Copy)]
pub struct SpringRate {
    k: f64,
    torsional: bool,
}

impl SpringInput {
    /// Its stiffness, and whether it is torsional; the springs of a combination all of one
    /// kind.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<SpringRate> {
        let beam =
            |b: &BeamInput, kind| beam_stiffness(kind, b.youngs_modulus, b.second_moment, b.length);
        let translational = |k| {
            Some(SpringRate {
                k,
                torsional: false,
            })
        };
        let combined = |key: &str, parts: &[SpringRate], combine: fn(&[f64]) -> f64| {
            let torsional = parts.first().is_some_and(|p| p.torsional);
            if let Some(i) = parts.iter().position(|p| p.torsional != torsional) {
                return Err((
                    pointer(&pointer(at, key), &i.to_string()),
                    "translational and torsional springs cannot be combined",
                ));
            }
            let ks: Vec<f64> = parts.iter().map(|p| p.k).collect();
            Ok(SpringRate {
                k: combine(&ks),
                torsional,
            })
        };
        let k = Self::KEYS;
        let rate = match &self.spring {
            SpringKind::Series(parts) => combined(k.series, parts, series),
            SpringKind::Parallel(parts) => combined(k.parallel, parts, parallel),
            SpringKind::Stiffness(k) => return translational(*k),
            SpringKind::TorsionalStiffness(k) => {
                return Some(SpringRate {
                    k: *k,
                    torsional: true,
                });
            }
            SpringKind::Cantilever(b) => return translational(beam(b, Beam::Cantilever)),
            SpringKind::SimplySupported(b) => {
                return translational(beam(b, Beam::SimplySupported));
            }
            SpringKind::FixedFixed(b) => return translational(beam(b, Beam::FixedFixed)),
            SpringKind::AxialRod(rod) => {
                return translational(rod_stiffness(rod.youngs_modulus, rod.area, rod.length));
            }
            SpringKind::Shaft(s) => {
                return Some(SpringRate {
                    k: shaft_stiffness(s.shear_modulus, s.diameter, s.length),
                    torsional: true,
                });
            }
            SpringKind::HelicalSpring(c) => {
                return translational(helical_spring_stiffness(
                    c.shear_modulus,
                    c.wire_diameter,
                    c.coil_diameter,
                    c.active_coils,
                ));
            }
            SpringKind::Pulley(p) => return translational(pulley_stiffness(p.k1, p.k2)),
        };
        rate.map_err(|(here, why)| r.error(here, why)).ok()
    }
}

/// A beam's own mass, of which a share moves with the load point (Rayleigh).
#[request]
#[derive(ToSchema)]
pub struct BeamMassInput {
    /// The beam's mass, kg.
    /// Example: `"5 kg"`.
    #[field(quantity = MASS, above = 0, required = "the beam's mass")]
    pub mass: f64,
    /// `cantilever` (33/140 of it), `simply_supported` (17/35) or `fixed_fixed` (13/35).
    #[schema(example = "cantilever", value_type = Support)]
    pub support: Beam,
}

/// A uniform disc on the shaft.
#[request]
#[derive(ToSchema)]
pub struct DiscInput {
    /// The disc's mass, kg.
    /// Example: `"25 kg"`.
    #[field(quantity = MASS, above = 0, required = "the disc's mass")]
    pub mass: f64,
    /// Its diameter, m: J = m·d²/8.
    /// Example: `"400 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "its diameter")]
    pub diameter: f64,
}

/// What moves: the parts given are added up.
#[request(into = MassTotal)]
#[derive(ToSchema)]
pub struct MassInput {
    /// A point mass, kg.
    /// Example: `"10 kg"`.
    #[field(quantity = MASS, above = 0)]
    pub mass: Option<f64>,
    /// A spring's own mass m_s, kg: adds m_s/3 (Rayleigh).
    /// Example: `"0.3 kg"`.
    #[field(quantity = MASS, above = 0)]
    pub spring_mass: Option<f64>,
    /// A beam's own mass.
    pub beam_mass: Option<BeamMassInput>,
    /// A moment of inertia, kg·m² (torsional).
    /// Example: `"25 kg*m^2"`.
    #[field(quantity = INERTIA, above = 0)]
    pub moment_of_inertia: Option<f64>,
    /// A uniform disc (torsional).
    pub disc: Option<DiscInput>,
}

/// What moves, as the system takes it: the total m_eq (kg) or J_eq (kg·m²), and whether it
/// is torsional.
#[derive(Debug, Clone, Copy)]
pub struct MassTotal {
    m: f64,
    torsional: bool,
}

impl MassInput {
    /// Parts of one kind, added up.
    fn validate(self, r: &mut Reader, at: &str, _: &Ctx) -> Option<MassTotal> {
        let translational =
            self.mass.is_some() || self.spring_mass.is_some() || self.beam_mass.is_some();
        let torsional = self.moment_of_inertia.is_some() || self.disc.is_some();
        if !translational && !torsional {
            return r.refused(at, "give mass, spring_mass, beam_mass (translational) or moment_of_inertia, disc (torsional)");
        }
        if translational && torsional {
            return r.refused(at, "translational parts (mass, spring_mass, beam_mass) and torsional ones (moment_of_inertia, disc) cannot be added");
        }
        let total = self.mass.unwrap_or(0.0)
            + self.spring_mass.unwrap_or(0.0) / 3.0
            + self
                .beam_mass
                .as_ref()
                .map_or(0.0, |b| beam_mass_fraction(b.support) * b.mass)
            + self.moment_of_inertia.unwrap_or(0.0)
            + self
                .disc
                .as_ref()
                .map_or(0.0, |d| disc_inertia(d.mass, d.diameter));
        Some(MassTotal {
            m: total,
            torsional,
        })
    }
}

/// A simple pendulum.
#[request]
#[derive(ToSchema)]
pub struct PendulumInput {
    /// Length L from the pivot to the bob, m: ωn = √(g/L).
    /// Example: `"1 m"`.
    #[field(quantity = LENGTH, above = 0, required = "the length")]
    pub length: f64,
}

/// A rigid body swinging about a pivot.
#[request]
#[derive(ToSchema)]
pub struct CompoundPendulumInput {
    /// Its mass m, kg.
    /// Example: `"2 kg"`.
    #[field(quantity = MASS, above = 0, required = "the mass")]
    pub mass: f64,
    /// Distance d from the pivot to the centre of mass, m.
    /// Example: `"250 mm"`.
    #[field(quantity = LENGTH, above = 0, required = "the pivot distance")]
    pub pivot_distance: f64,
    /// Moment of inertia J₀ about the pivot, kg·m²: ωn = √(m·g·d/J₀).
    /// Example: `"0.1667 kg*m^2"`.
    #[field(quantity = INERTIA, above = 0, required = "J₀ about the pivot")]
    pub moment_of_inertia: f64,
}

/// Request of `POST /v1/equivalent-system`: a `spring` with a `mass`, or a `pendulum`, or a
/// `compound_pendulum`.
#[request(into = ValidEquivalent, one_of(system = Parts))]
#[derive(ToSchema)]
#[schema(example = json!({
    "spring": {"series": [{"stiffness": "2 kN/m"},
                          {"cantilever": {"youngs_modulus": "200 GPa", "second_moment": "8333 mm^4", "length": "1 m"}}]},
    "mass": {"mass": "10 kg", "spring_mass": "0.3 kg"}
}))]
pub struct EquivalentRequest {
    /// The spring.
    #[field(one_of = "system")]
    pub spring: Option<SpringRate>,
    /// What moves (with `spring`).
    #[field(required_with = spring, required = "what moves, e.g. {\"mass\": \"10 kg\"}")]
    pub mass: Option<MassTotal>,
    /// Or a simple pendulum.
    #[field(one_of = "system")]
    pub pendulum: Option<PendulumInput>,
    /// Or a compound pendulum.
    #[field(one_of = "system")]
    pub compound_pendulum: Option<CompoundPendulumInput>,
}

impl EquivalentRequest {
    /// A spring and a mass of one kind; the system they make.
    fn validate(self, r: &mut Reader, _: &str, _: &Ctx) -> Option<ValidEquivalent> {
        let (torsional, k, m, f_hz) = match &self.system {
            Parts::Spring(spring) => {
                let Some(mass) = self.mass else {
                    // `mass_with_spring` has said so.
                    return None;
                };
                if spring.torsional != mass.torsional {
                    let (spring_kind, mass_kind) = (
                        SystemKind::of(spring.torsional).name(),
                        SystemKind::of(mass.torsional).name(),
                    );
                    return r.refused(
                        path(&[Self::KEYS.mass]),
                        format!("the spring is {spring_kind} but the mass is {mass_kind}"),
                    );
                }
                (spring.torsional, Some(spring.k), Some(mass.m), None)
            }
            Parts::Pendulum(p) => (false, None, None, Some(pendulum_frequency(p.length) / TAU)),
            Parts::CompoundPendulum(p) => (
                true,
                Some(compound_pendulum_stiffness(p.mass, p.pivot_distance)),
                Some(p.moment_of_inertia),
                None,
            ),
        };
        let wn = match (k, m, f_hz) {
            (Some(k), Some(m), _) => (k / m).sqrt(),
            (_, _, Some(f)) => TAU * f,
            _ => return r.refused("", "give a spring with a mass, or a pendulum"),
        };
        Some(ValidEquivalent {
            torsional,
            k,
            m,
            f_hz,
            wn,
        })
    }
}

/// The equivalent system, ready to be sent as `system` to the other analyses.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct SystemOutput {
    /// m_eq, kg (translational).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 10.1)]
    #[unit("kg")]
    pub mass: Option<f64>,
    /// k_eq, N/m (translational).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = 1600.0)]
    #[unit("N/m")]
    pub stiffness: Option<f64>,
    /// J_eq, kg·m² (torsional).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    #[unit("kg*m^2")]
    pub moment_of_inertia: Option<f64>,
    /// kt_eq, N·m/rad (torsional).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    #[unit("N*m/rad")]
    pub torsional_stiffness: Option<f64>,
    /// fn, Hz (a simple pendulum, which has no mass in its frequency).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(example = json!(null))]
    #[unit("Hz")]
    pub natural_frequency: Option<f64>,
}

/// Response of `POST /v1/equivalent-system`.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct EquivalentResponse {
    /// `translational` or `torsional`.
    #[schema(example = "translational", value_type = SystemKind)]
    pub kind: &'static str,
    /// k_eq (N/m) or kt_eq (N·m/rad); `null` for a simple pendulum.
    #[schema(example = 1600.0)]
    #[unit("N/m", torsional = "N*m/rad")]
    pub stiffness: Option<f64>,
    /// m_eq (kg) or J_eq (kg·m²); `null` for a simple pendulum.
    #[schema(example = 10.1)]
    #[unit("kg", torsional = "kg*m^2")]
    pub mass: Option<f64>,
    /// kt_eq, N·m/rad, of a torsional system; `null` for a translational one. (`stiffness`
    /// holds kt_eq too, kept for the clients that read it there.)
    #[schema(example = json!(null))]
    #[unit("N*m/rad")]
    pub torsional_stiffness: Option<f64>,
    /// J_eq, kg·m², of a torsional system; `null` for a translational one. (`mass` holds J_eq
    /// too.)
    #[schema(example = json!(null))]
    #[unit("kg*m^2")]
    pub moment_of_inertia: Option<f64>,
    /// ωn = √(k_eq/m_eq), rad/s.
    #[schema(example = 12.59)]
    #[unit("rad/s")]
    pub natural_frequency_rad_s: f64,
    /// fn, Hz.
    #[schema(example = 2.003)]
    #[unit("Hz")]
    pub natural_frequency_hz: f64,
    /// Tn, s.
    #[schema(example = 0.499)]
    #[unit("s")]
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

    fn cost(_: &ValidEquivalent) -> u64 {
        1
    }

    type Answer = EquivalentResponse;

    fn solve(request: ValidEquivalent) -> Result<EquivalentResponse, ApiError> {
        let ValidEquivalent {
            torsional,
            k,
            m,
            f_hz,
            wn,
        } = request;
        Ok(EquivalentResponse {
            kind: SystemKind::of(torsional).name(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_beam_mass_names_its_support_as_the_spring_of_that_beam_is_named() {
        let springs = [
            SpringInput::KEYS.cantilever,
            SpringInput::KEYS.simply_supported,
            SpringInput::KEYS.fixed_fixed,
        ];
        assert_eq!(Beam::ALL.map(Beam::as_str), springs);
    }
}
