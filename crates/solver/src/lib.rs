//! # vibration-solver
//!
//! Single-degree-of-freedom vibration, exactly: the model behind the `vibration-api` service, as
//! a library of plain, synchronous Rust (no HTTP, no serialization, no runtime).
//!
//! ```text
//! m·ẍ + c·ẋ + k·x = f(t)
//!
//! ωn² = k/m        (signed: k < 0 gives ωn² < 0)
//! a   = c/(2m) = ζ·ωn      the decay rate of the envelope (signed)
//! Δ   = ωn² − a² = ωn²·(1 − ζ²)
//! roots s = −a ± √(−Δ)
//! ```
//!
//! The dynamics depend on (ωn², a) only, which is why the modal form (natural frequency and
//! damping ratio, no mass) is a complete description of the free response. Mass, stiffness and
//! damping coefficient are kept when known, for the outputs that need them (forces, c_c).
//!
//! Conventions: SI units throughout, angular frequencies in rad/s; a phase is a lag.
//! Sources: S. S. Rao, *Mechanical Vibrations*, ch. 2; D. Childs, lecture notes on dynamics,
//! ch. 3 (see `shared/seeds`), and each module's own.
//!
//! | module | what it computes |
//! | --- | --- |
//! | [`Sdof`] and its [`Spring`], [`Damper`] | the system: roots, regime, properties |
//! | [`free`], [`harmonic`], [`transient`], [`coulomb`], [`impact`] | responses in closed form |
//! | [`stability`], [`damping`], [`equivalent`], [`balancing`], [`severity`] | the system's measures |
//! | [`shock`], [`random`], [`fatigue`], [`spectral`], [`identify`] | spectra, damage, records |
//! | [`units`] | quantities with units: `"100 lbf/in"` read against a dimension, exactly |
//! | [`cancel`] | a computation's budget and stop: every loop whose length an input sets draws from it |
//!
//! ```
//! use vibration_solver::{Damper, Sdof, Spring};
//! use vibration_solver::units::{Dimension, Quantity};
//!
//! // Rao's motorcycle shock absorber (Example 2.11): 200 kg, damped period 2 s, x₁.₅ = x₁/4.
//! let m = Quantity::parse("200 kg", Dimension::MASS).unwrap().si();
//! let k = Quantity::parse("2358.283 N/m", Dimension::STIFFNESS).unwrap().si();
//! let c = Quantity::parse("554.518 N*s/m", Dimension::DAMPING).unwrap().si();
//! let shock = Sdof::new(Some(m), Spring::Stiffness(k), Damper::Coefficient(c)).unwrap();
//! let zeta = shock.damping_ratio().unwrap();
//! assert!((zeta - 0.403713).abs() < 1e-6);
//! let period = std::f64::consts::TAU / shock.damped_natural_frequency().unwrap();
//! assert!((period - 2.0).abs() < 1e-5);
//! ```

pub mod balancing;
pub mod cancel;
pub mod coulomb;
pub mod cycles;
pub mod damping;
pub mod divided;
pub mod equivalent;
pub mod fatigue;
pub mod free;
pub mod frf;
pub mod grid;
pub mod harmonic;
pub mod identify;
pub mod impact;
pub mod numeric;
pub mod precision;
pub mod random;
pub mod severity;
pub mod shock;
pub mod sine;
pub mod spectral;
pub mod stability;
pub mod synthesis;
pub mod transient;
pub mod units;
pub mod wavelets;

#[cfg(test)]
pub(crate) mod reference;

#[cfg(test)]
pub(crate) mod precise;

use crate::units::num;
use std::f64::consts::TAU;
use std::fmt;

/// The input a solver error is about, by what it is in the model: the caller (the service)
/// says which field of its own gave it (`Mass` → `/system/mass`, or `/system/moment_of_inertia`
/// for a torsional system), so that a renamed field never reaches the solver. Not
/// `non_exhaustive`: a caller maps every parameter, and a new one is a change it must place.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    /// The mass m (a torsional system's inertia J).
    Mass,
    /// The stiffness k (kt).
    Stiffness,
    /// The natural frequency ωn given instead of k.
    NaturalFrequency,
    /// The static deflection δst given instead of k.
    StaticDeflection,
    /// The damping coefficient c (ct).
    Damping,
    /// The damping ratio ζ.
    DampingRatio,
    /// The loss factor η (hysteretic damping).
    LossFactor,
    /// The characteristic polynomial's coefficient of s² (m).
    PolynomialMass,
    /// Its coefficient of s (c).
    PolynomialDamping,
    /// Its coefficient of s⁰ (k).
    PolynomialStiffness,
    /// The initial displacement x₀.
    InitialDisplacement,
    /// The initial velocity v₀.
    InitialVelocity,
    /// The length of a sampled window.
    Duration,
    /// The driving frequency of a steady state.
    DrivingFrequency,
    /// A damping measure: 100·ζ.
    PercentCritical,
    /// A damping measure: the logarithmic decrement δ.
    LogDecrement,
    /// A damping measure: the quality factor Q.
    QFactor,
    /// A damping measure: the specific damping capacity ψ.
    SpecificDampingCapacity,
    /// A damping measure: the half-power bandwidth.
    HalfPowerBandwidth,
    /// The first of two peak amplitudes.
    PeakFirst,
    /// The later of two peak amplitudes.
    PeakLater,
    /// How many cycles apart the two peaks are.
    PeakCycles,
    /// A dry friction force (or torque).
    Friction,
    /// An impact's arrival speed.
    Speed,
    /// A transient's excitation.
    Excitation,
    /// An S–N curve's exponent k.
    FatigueExponent,
    /// An S–N curve's reference stress.
    ReferenceStress,
    /// An S–N curve's reference cycles.
    ReferenceCycles,
}

impl Param {
    /// The parameter's name as messages give it (`mass`, `duration`).
    pub fn label(self) -> &'static str {
        match self {
            Param::Mass => "mass",
            Param::Stiffness => "stiffness",
            Param::NaturalFrequency => "natural_frequency",
            Param::StaticDeflection => "static_deflection",
            Param::Damping => "damping",
            Param::DampingRatio => "damping_ratio",
            Param::LossFactor => "loss_factor",
            Param::PolynomialMass => "m",
            Param::PolynomialDamping => "c",
            Param::PolynomialStiffness => "k",
            Param::InitialDisplacement => "displacement",
            Param::InitialVelocity => "velocity",
            Param::Duration => "duration",
            Param::DrivingFrequency => "frequency",
            Param::PercentCritical => "percent_critical",
            Param::LogDecrement => "log_decrement",
            Param::QFactor => "q_factor",
            Param::SpecificDampingCapacity => "specific_damping_capacity",
            Param::HalfPowerBandwidth => "half_power_bandwidth",
            Param::PeakFirst => "first",
            Param::PeakLater => "later",
            Param::PeakCycles => "cycles",
            Param::Friction => "friction",
            Param::Speed => "speed",
            Param::Excitation => "excitation",
            Param::FatigueExponent => "exponent",
            Param::ReferenceStress => "reference_stress",
            Param::ReferenceCycles => "reference_cycles",
        }
    }
}

/// Why the solver refused its input. Each variant says exactly what was rejected.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SolverError {
    /// A parameter was NaN or infinite.
    NotFinite {
        /// The parameter's name (as in the API).
        param: Param,
    },
    /// A parameter that must be greater than zero was zero or negative.
    NotPositive {
        /// The parameter's name.
        param: Param,
        /// The value received.
        value: f64,
    },
    /// A parameter that must not be negative was negative.
    Negative {
        /// The parameter's name.
        param: Param,
        /// The value received.
        value: f64,
    },
    /// A value is out of the range in which the quantity exists.
    OutOfRange {
        /// The parameter's name.
        param: Param,
        /// The value received.
        value: f64,
        /// The range, as text (`"0 ≤ ψ < 1"`).
        range: &'static str,
    },
    /// A parameter is required by the other inputs but missing.
    Missing {
        /// The missing parameter's name.
        param: Param,
        /// Why it is needed.
        reason: &'static str,
    },
    /// An undamped system driven exactly at its natural frequency: no steady state exists.
    NoSteadyState {
        /// The parameter that sets the driving frequency.
        param: Param,
    },
    /// The requested response does not fit in a double (grows past 1e308 in the window).
    Overflow {
        /// The parameter that sets the window, whose reduction would help.
        param: Param,
        /// What overflows and why.
        detail: String,
    },
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolverError::NotFinite { param } => {
                write!(f, "{} must be a finite number", param.label())
            }
            SolverError::NotPositive { param, value } => {
                write!(
                    f,
                    "{} must be greater than 0, got {}",
                    param.label(),
                    num(*value)
                )
            }
            SolverError::Negative { param, value } => {
                write!(
                    f,
                    "{} must not be negative, got {}",
                    param.label(),
                    num(*value)
                )
            }
            SolverError::OutOfRange {
                param,
                value,
                range,
            } => {
                write!(
                    f,
                    "{} must satisfy {range}, got {}",
                    param.label(),
                    num(*value)
                )
            }
            SolverError::Missing { param, reason } => {
                write!(f, "{} is required: {reason}", param.label())
            }
            SolverError::Overflow { detail, .. } => f.write_str(detail),
            SolverError::NoSteadyState { .. } => f.write_str(
                "an undamped system driven exactly at its natural frequency has no steady state \
                 (the amplitude grows linearly with time); add damping or move the frequency",
            ),
        }
    }
}

impl std::error::Error for SolverError {}

impl SolverError {
    /// The input the error is about.
    pub fn param(&self) -> Param {
        match self {
            SolverError::NotFinite { param }
            | SolverError::NotPositive { param, .. }
            | SolverError::Negative { param, .. }
            | SolverError::OutOfRange { param, .. }
            | SolverError::Missing { param, .. }
            | SolverError::Overflow { param, .. }
            | SolverError::NoSteadyState { param } => *param,
        }
    }
}

pub(crate) fn finite(param: Param, value: f64) -> Result<f64, SolverError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SolverError::NotFinite { param })
    }
}

pub(crate) fn positive(param: Param, value: f64) -> Result<f64, SolverError> {
    if finite(param, value)? > 0.0 {
        Ok(value)
    } else {
        Err(SolverError::NotPositive { param, value })
    }
}

pub(crate) fn non_negative(param: Param, value: f64) -> Result<f64, SolverError> {
    if finite(param, value)? >= 0.0 {
        Ok(value)
    } else {
        Err(SolverError::Negative { param, value })
    }
}

/// How the spring is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spring {
    /// Stiffness k, N/m (any sign; needs the mass).
    Stiffness(f64),
    /// Undamped natural frequency ωn, rad/s (> 0).
    NaturalFrequency(f64),
    /// Static deflection under the weight δst, m (> 0): ωn = √(g/δst), k = m·g/δst.
    StaticDeflection(f64),
}

/// How the damper is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damper {
    /// No damper.
    None,
    /// Viscous coefficient c, N·s/m (any sign; needs the mass).
    Coefficient(f64),
    /// Damping ratio ζ = c/c_c (any sign; needs k > 0).
    Ratio(f64),
    /// Hysteretic damping of loss factor β, modelled as the viscous ζ = β/2 that dissipates as
    /// much per cycle at resonance (Rao §2.10): exact for harmonic motion at r = 1 only.
    LossFactor(f64),
}

/// The damping regime, by ζ (or `NonOscillatory` when k ≤ 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// ζ = 0.
    Undamped,
    /// 0 < |ζ| < 1 (a negative ζ oscillates with a growing envelope).
    Underdamped,
    /// |ζ| = 1 (within [`precision::CRITICAL_ZETA`]).
    CriticallyDamped,
    /// |ζ| > 1.
    Overdamped,
    /// k ≤ 0: no restoring force, the motion never oscillates.
    NonOscillatory,
}

impl Regime {
    /// Every regime.
    pub const ALL: [Regime; 5] = [
        Regime::Undamped,
        Regime::Underdamped,
        Regime::CriticallyDamped,
        Regime::Overdamped,
        Regime::NonOscillatory,
    ];

    /// The API's name for the regime.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Undamped => "undamped",
            Regime::Underdamped => "underdamped",
            Regime::CriticallyDamped => "critically_damped",
            Regime::Overdamped => "overdamped",
            Regime::NonOscillatory => "non_oscillatory",
        }
    }

    /// The regime of a damping ratio ζ ≥ 0 (or of |ζ|).
    pub fn of_ratio(zeta: f64) -> Regime {
        let z = zeta.abs();
        if z == 0.0 {
            Regime::Undamped
        } else if (z - 1.0).abs() <= precision::CRITICAL_ZETA {
            Regime::CriticallyDamped
        } else if z < 1.0 {
            Regime::Underdamped
        } else {
            Regime::Overdamped
        }
    }
}

/// Lyapunov stability of the equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stability {
    /// Every root has a negative real part: any motion decays to rest.
    AsymptoticallyStable,
    /// Bounded but not decaying (undamped, or k = 0 with c > 0: a simple root at 0).
    MarginallyStable,
    /// Some motion grows without bound (a root with positive real part, or a double root at 0).
    Unstable,
}

impl Stability {
    /// Every kind of stability.
    pub const ALL: [Stability; 3] = [
        Stability::AsymptoticallyStable,
        Stability::MarginallyStable,
        Stability::Unstable,
    ];

    /// The API's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::AsymptoticallyStable => "asymptotically_stable",
            Stability::MarginallyStable => "marginally_stable",
            Stability::Unstable => "unstable",
        }
    }
}

/// A complex number `re + i·im`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    /// Real part, 1/s.
    pub re: f64,
    /// Imaginary part, rad/s.
    pub im: f64,
}

/// A single-degree-of-freedom mass–spring–damper, validated once.
#[derive(Debug, Clone, PartialEq)]
pub struct Sdof {
    mass: Option<f64>,
    stiffness: Option<f64>,
    damping: Option<f64>,
    /// ωn² = k/m, 1/s² (signed).
    wn2: f64,
    /// a = c/(2m) = ζ·ωn, 1/s (signed).
    a: f64,
    /// ζ when k > 0 (exactly as given when given).
    zeta: Option<f64>,
    /// A torsional system: the coordinate is an angle and m, k, c are J, kt, ct.
    torsional: bool,
    /// The loss factor β when the damping was given as one (ζ = β/2 then).
    loss_factor: Option<f64>,
}

impl Sdof {
    /// Builds the system from its mass (optional in the modal form), spring and damper.
    ///
    /// Rules: m > 0 when given; a stiffness or a damping coefficient needs the mass;
    /// ωn > 0 and δst > 0; a damping ratio needs a positive stiffness. Stiffness and damping
    /// may have any sign (unstable systems are analysed, not refused, here).
    ///
    /// ```
    /// use vibration_solver::{Damper, Sdof, Spring};
    /// let s = Sdof::new(Some(200.0), Spring::Stiffness(2358.283), Damper::Coefficient(554.518)).unwrap();
    /// assert!((s.damping_ratio().unwrap() - 0.403713).abs() < 1e-6);
    /// ```
    pub fn new(mass: Option<f64>, spring: Spring, damper: Damper) -> Result<Sdof, SolverError> {
        let mass = mass.map(|m| positive(Param::Mass, m)).transpose()?;
        let need_mass = |reason| {
            mass.ok_or(SolverError::Missing {
                param: Param::Mass,
                reason,
            })
        };
        let (wn2, stiffness) = match spring {
            Spring::Stiffness(k) => {
                let k = finite(Param::Stiffness, k)?;
                let m = need_mass("a stiffness needs the mass to give a frequency")?;
                (k / m, Some(k))
            }
            Spring::NaturalFrequency(wn) => {
                let wn = positive(Param::NaturalFrequency, wn)?;
                (wn * wn, mass.map(|m| m * wn * wn))
            }
            Spring::StaticDeflection(d) => {
                let d = positive(Param::StaticDeflection, d)?;
                let g = crate::units::STANDARD_GRAVITY;
                (g / d, mass.map(|m| m * g / d))
            }
        };
        if !wn2.is_finite() {
            return Err(SolverError::OutOfRange {
                param: Param::Stiffness,
                value: stiffness.unwrap_or(wn2),
                range: "k/m within the range of a double",
            });
        }
        let loss_factor = match damper {
            Damper::LossFactor(b) => Some(finite(Param::LossFactor, b)?),
            _ => None,
        };
        let damper = match damper {
            Damper::LossFactor(b) => Damper::Ratio(0.5 * b),
            other => other,
        };
        let (a, damping, zeta) = match damper {
            Damper::None => (0.0, mass.map(|_| 0.0), (wn2 > 0.0).then_some(0.0)),
            Damper::Coefficient(c) => {
                let c = finite(Param::Damping, c)?;
                let m = need_mass("a damping coefficient needs the mass")?;
                let wn = (wn2 > 0.0).then(|| wn2.sqrt());
                (c / (2.0 * m), Some(c), wn.map(|wn| c / (2.0 * m * wn)))
            }
            Damper::Ratio(z) | Damper::LossFactor(z) => {
                let z = finite(Param::DampingRatio, z)?;
                if wn2 <= 0.0 {
                    return Err(SolverError::OutOfRange {
                        param: Param::DampingRatio,
                        value: z,
                        range: "a positive stiffness (ζ is undefined for k ≤ 0; give damping)",
                    });
                }
                let wn = wn2.sqrt();
                (z * wn, mass.map(|m| 2.0 * z * m * wn), Some(z))
            }
        };
        if !a.is_finite() {
            return Err(SolverError::OutOfRange {
                param: Param::Damping,
                value: damping.unwrap_or(a),
                range: "c/m within the range of a double",
            });
        }
        Ok(Sdof {
            mass,
            stiffness,
            damping,
            wn2,
            a,
            zeta,
            torsional: false,
            loss_factor,
        })
    }

    /// The same system read as torsional: the coordinate is an angle θ (rad) and m, k, c are the
    /// moment of inertia J (kg·m²), torsional stiffness kt (N·m/rad) and damping ct
    /// (N·m·s/rad). The equations are the same: J·θ̈ + ct·θ̇ + kt·θ = M(t).
    pub fn torsional(mut self) -> Sdof {
        self.torsional = true;
        self
    }

    /// Whether the system is torsional.
    pub fn is_torsional(&self) -> bool {
        self.torsional
    }

    /// Mass m, kg, when known.
    pub fn mass(&self) -> Option<f64> {
        self.mass
    }

    /// Stiffness k, N/m, when known.
    pub fn stiffness(&self) -> Option<f64> {
        self.stiffness
    }

    /// Viscous damping coefficient c, N·s/m, when known.
    pub fn damping(&self) -> Option<f64> {
        self.damping
    }

    /// ωn² = k/m, 1/s², signed.
    pub fn wn2(&self) -> f64 {
        self.wn2
    }

    /// Envelope decay rate a = c/(2m) = ζ·ωn, 1/s, signed.
    pub fn decay_rate(&self) -> f64 {
        self.a
    }

    /// Δ = ωn² − a²: positive when the free motion oscillates, at frequency √Δ.
    ///
    /// Computed as ωn²·(1−ζ)(1+ζ) when ζ is known, which keeps its relative accuracy as
    /// ζ → 1, and as ωn² − a² otherwise.
    pub fn discriminant(&self) -> f64 {
        match self.zeta {
            Some(z) => self.wn2 * ((1.0 - z) * (1.0 + z)),
            None => self.wn2 - self.a * self.a,
        }
    }

    /// Undamped natural frequency ωn = √(k/m), rad/s; `None` when k < 0.
    pub fn natural_frequency(&self) -> Option<f64> {
        (self.wn2 >= 0.0).then(|| self.wn2.sqrt())
    }

    /// Damping ratio ζ = c/(2√(km)); `None` when k ≤ 0.
    pub fn damping_ratio(&self) -> Option<f64> {
        self.zeta
    }

    /// Critical damping c_c = 2√(km) = 2mωn, N·s/m; needs the mass and k > 0.
    pub fn critical_damping(&self) -> Option<f64> {
        let m = self.mass?;
        (self.wn2 > 0.0).then(|| 2.0 * m * self.wn2.sqrt())
    }

    /// Damped natural frequency ωd = √Δ = ωn√(1−ζ²), rad/s, when the motion oscillates.
    pub fn damped_natural_frequency(&self) -> Option<f64> {
        let d = self.discriminant();
        (d > 0.0 && self.regime() != Regime::CriticallyDamped).then(|| d.sqrt())
    }

    /// Logarithmic decrement δ = ln(x_n/x_{n+1}) = 2πζ/√(1−ζ²) = 2π·a/ωd (negative for a
    /// growing oscillation); `None` when the motion does not oscillate.
    pub fn log_decrement(&self) -> Option<f64> {
        self.damped_natural_frequency().map(|wd| TAU * self.a / wd)
    }

    /// Quality factor Q = 1/(2ζ); `None` for ζ ≤ 0 or k ≤ 0.
    pub fn q_factor(&self) -> Option<f64> {
        self.zeta.filter(|z| *z > 0.0).map(|z| 0.5 / z)
    }

    /// The loss factor β, when the damping was given as hysteretic (see [`Damper::LossFactor`]).
    pub fn loss_factor(&self) -> Option<f64> {
        self.loss_factor
    }

    /// Time constant of the envelope e^(−ζωn·t) of the motion τ = 1/(ζωn) = 2m/c, s; `None`
    /// when c ≤ 0 (nothing decays) or k = 0 (no spring: the only decaying mode is the
    /// velocity's, e^(−t·c/m), whose time constant m/c is half of 2m/c and is reported on its
    /// own, as the free response's `first_order_time_constant_s`).
    pub fn time_constant(&self) -> Option<f64> {
        (self.a > 0.0 && self.wn2 != 0.0).then(|| 1.0 / self.a)
    }

    /// The damping regime.
    pub fn regime(&self) -> Regime {
        match self.zeta {
            Some(z) => Regime::of_ratio(z),
            None => Regime::NonOscillatory,
        }
    }

    /// The two characteristic roots of m·s² + c·s + k = 0, computed without cancellation.
    ///
    /// ```text
    /// Δ > 0:  s = −a ± i√Δ
    /// Δ ≤ 0:  β = √(−Δ);  the root with no cancellation is s₁ = −a − sign(a)·β,
    ///         the other s₂ = ωn²/s₁ (Vieta: s₁·s₂ = k/m)
    /// ```
    /// Ordered with the larger real part (or positive imaginary part) first.
    pub fn roots(&self) -> [Complex; 2] {
        if let Some(z) = self.zeta.map(f64::abs)
            && z > 1.0
            && self.wn2 > 0.0
        {
            // Overdamped: β = ωn·√(ζ−1)·√(ζ+1), without forming ζ² (Δ = ωn²·(1−ζ²) overflows
            // from |ζ| ≈ 1e154 on, while the roots, about −2ζωn and −ωn/(2ζ), do not).
            let beta = self.wn2.sqrt() * ((z - 1.0).sqrt() * (z + 1.0).sqrt());
            return ordered_real(real_roots_beta(self.a, beta, self.wn2));
        }
        roots_of(self.a, self.discriminant(), self.wn2)
    }

    /// Stability of the equilibrium from the roots.
    pub fn stability(&self) -> Stability {
        let [r1, _] = self.roots();
        let largest = r1.re;
        if largest < 0.0 {
            Stability::AsymptoticallyStable
        } else if largest > 0.0 {
            Stability::Unstable
        } else if self.wn2 == 0.0 && self.a == 0.0 {
            // s = 0 twice: x = x0 + v0·t drifts.
            Stability::Unstable
        } else {
            Stability::MarginallyStable
        }
    }
}

/// The roots of s² + 2a·s + ωn² given Δ = ωn² − a²: −a ± i√Δ, or the real pair without
/// cancellation; the larger real part (or the positive imaginary part) first, and no −0.0.
pub(crate) fn roots_of(a: f64, delta: f64, wn2: f64) -> [Complex; 2] {
    if delta > 0.0 {
        let w = delta.sqrt();
        // + 0.0 turns −0.0 (undamped) into 0.0.
        let re = -a + 0.0;
        return [Complex { re, im: w }, Complex { re, im: -w }];
    }
    ordered_real(real_roots(a, -delta, wn2))
}

/// Two real roots as complex numbers, the larger first, and no −0.0.
fn ordered_real((s1, s2): (f64, f64)) -> [Complex; 2] {
    let (hi, lo) = if s1 >= s2 { (s1, s2) } else { (s2, s1) };
    [
        Complex {
            re: hi + 0.0,
            im: 0.0,
        },
        Complex {
            re: lo + 0.0,
            im: 0.0,
        },
    ]
}

/// The real roots −a ± β of s² + 2a·s + ωn² (β² = a² − ωn²), without cancellation.
pub(crate) fn real_roots(a: f64, beta2: f64, wn2: f64) -> (f64, f64) {
    real_roots_beta(a, beta2.sqrt(), wn2)
}

/// [`real_roots`] given β itself.
fn real_roots_beta(a: f64, beta: f64, wn2: f64) -> (f64, f64) {
    if a == 0.0 {
        return (beta, -beta);
    }
    let big = -a - a.signum() * beta;
    // big ≠ 0 since |big| ≥ |a| > 0.
    (big, wn2 / big)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The overdamped roots for any ζ a double holds: Vieta (s₁·s₂ = ωn², s₁ + s₂ = −2ζωn) to
    /// the last bits, where Δ = ωn²·(1 − ζ²) overflows; and the same roots as the Δ form
    /// where both work.
    #[test]
    fn overdamped_roots_do_not_overflow() {
        for zeta in [1.5, 1e3, 1e100, 1e160, 1e300] {
            let sys = Sdof::new(
                Some(2.0),
                Spring::NaturalFrequency(3.0),
                Damper::Ratio(zeta),
            )
            .expect("a valid system");
            let [s1, s2] = sys.roots();
            assert!(
                s1.re.is_finite() && s2.re.is_finite(),
                "ζ = {zeta}: {s1:?} {s2:?}"
            );
            assert_eq!((s1.im, s2.im), (0.0, 0.0));
            let product = s1.re * s2.re;
            assert!(
                (product - 9.0).abs() <= 1e-14 * 9.0,
                "ζ = {zeta}: s₁s₂ = {product}"
            );
            let sum = s1.re + s2.re;
            assert!(
                (sum + 6.0 * zeta).abs() <= 1e-15 * 6.0 * zeta,
                "ζ = {zeta}: s₁+s₂ = {sum}"
            );
        }
        let sys = Sdof::new(Some(2.0), Spring::NaturalFrequency(3.0), Damper::Ratio(1.5))
            .expect("a valid system");
        let [s1, s2] = roots_of(sys.decay_rate(), sys.discriminant(), 9.0);
        let [t1, t2] = sys.roots();
        assert!((s1.re - t1.re).abs() <= 1e-15 * s1.re.abs());
        assert!((s2.re - t2.re).abs() <= 1e-15 * s2.re.abs());
    }
}
