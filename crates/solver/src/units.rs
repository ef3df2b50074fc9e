//! Quantities with units: `10`, `"100 lbf/in"`, `"3600 rpm"`, `"0.25 g"`.
//!
//! Every dimensional input of the API is either a JSON number in SI coherent units (a bare
//! number for a **frequency is in Hz**) or a string `"<number> <unit>"`. The unit is read
//! against the [`Dimension`] the field expects, so `"0.25 g"` is standard gravity in an
//! acceleration field and grams in a mass field.
//!
//! # Unit expressions
//!
//! A unit is a product of symbols, each with an optional integer power: `N*s/m`, `N·s/m`,
//! `lbf*s^2/in`, `m/s²`, `g*mm`. A `/` divides by the one symbol that follows it
//! (`m/s/s` is m·s⁻²). Every symbol carries an exact factor to SI and a dimension, so any
//! combination of the unit symbols (`SYMBOLS`) works, not only a fixed list of compound units.
//!
//! # Why a hand-made table and not `uom`
//!
//! `uom` types quantities at compile time; here the dimension is only known at run time (it
//! depends on which JSON field a string sits in) and the unit arrives as text, which `uom`
//! does not parse. It also costs a large amount of compile time for a few dozen factors. The
//! factors below are the exact definitions (NIST SP 811): lb = 0.45359237 kg,
//! in = 0.0254 m, lbf = 4.4482216152605 N, standard gravity = 9.80665 m/s².
//!
//! # Angles and frequencies
//!
//! Plane angle is its own base dimension so that `Hz` (cycles per second) and `rad/s` are
//! told apart, and a torsional stiffness (N·m/rad) is not a torque. The factor of each unit is
//! kept as `value · (2π)^p` with `p` counted separately, so that `"3600 rpm"` is exactly 60 Hz
//! and `"62.8 rad/s"` is exactly 62.8 rad/s: no conversion goes through a rounded 2π twice.

use std::f64::consts::TAU;
use std::fmt;

/// Exponents of mass, length, time and plane angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    mass: i8,
    length: i8,
    time: i8,
    angle: i8,
}

impl Dimension {
    const fn new(mass: i8, length: i8, time: i8, angle: i8) -> Self {
        Dimension {
            mass,
            length,
            time,
            angle,
        }
    }

    /// A pure number (ratios, counts).
    pub const DIMENSIONLESS: Dimension = Dimension::new(0, 0, 0, 0);
    /// kg
    pub const MASS: Dimension = Dimension::new(1, 0, 0, 0);
    /// m
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0, 0);
    /// s
    pub const TIME: Dimension = Dimension::new(0, 0, 1, 0);
    /// rad/s (a bare number in a frequency field is in Hz)
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1, 1);
    /// m/s
    pub const VELOCITY: Dimension = Dimension::new(0, 1, -1, 0);
    /// m/s²
    pub const ACCELERATION: Dimension = Dimension::new(0, 1, -2, 0);
    /// N
    pub const FORCE: Dimension = Dimension::new(1, 1, -2, 0);
    /// N/m
    pub const STIFFNESS: Dimension = Dimension::new(1, 0, -2, 0);
    /// N·s/m
    pub const DAMPING: Dimension = Dimension::new(1, 0, -1, 0);
    /// kg·m
    pub const UNBALANCE: Dimension = Dimension::new(1, 1, 0, 0);
    /// rad
    pub const ANGLE: Dimension = Dimension::new(0, 0, 0, 1);
    /// N/s
    pub const FORCE_RATE: Dimension = Dimension::new(1, 1, -3, 0);
    /// kg·m²
    pub const INERTIA: Dimension = Dimension::new(1, 2, 0, 0);
    /// N·m (a torque)
    pub const TORQUE: Dimension = Dimension::new(1, 2, -2, 0);
    /// N·m/s
    pub const TORQUE_RATE: Dimension = Dimension::new(1, 2, -3, 0);
    /// N·m/rad
    pub const TORSIONAL_STIFFNESS: Dimension = Dimension::new(1, 2, -2, -1);
    /// N·m·s/rad
    pub const TORSIONAL_DAMPING: Dimension = Dimension::new(1, 2, -1, -1);
    /// Pa (a modulus of elasticity)
    pub const PRESSURE: Dimension = Dimension::new(1, -1, -2, 0);
    /// m²
    pub const AREA: Dimension = Dimension::new(0, 2, 0, 0);
    /// m⁴ (second moment of area)
    pub const SECOND_MOMENT: Dimension = Dimension::new(0, 4, 0, 0);
    /// (m/s²)²/Hz, an acceleration spectral density (a bare number is per Hz, as a frequency
    /// is in Hz; `g` in it is standard gravity: `"0.04 g^2/Hz"`).
    pub const ACCELERATION_PSD: Dimension = Dimension::new(0, 2, -3, -1);
    /// Pa²/Hz, a stress spectral density (a bare number is per Hz: `"100 MPa^2/Hz"`).
    pub const STRESS_PSD: Dimension = Dimension::new(2, -2, -3, -1);

    /// Whether it is a spectral density, stated per Hz (a bare number is per Hz, not per
    /// rad/s).
    pub fn is_density(self) -> bool {
        self == Dimension::ACCELERATION_PSD || self == Dimension::STRESS_PSD
    }

    /// self · other^power, or `None` when an exponent leaves the range of `i8` (a unit such
    /// as `kg^4*kg^4*…` sixty-four times: no real unit is near it).
    fn mul(self, other: Dimension, power: i8) -> Option<Dimension> {
        let add = |a: i8, b: i8| a.checked_add(b.checked_mul(power)?);
        Some(Dimension {
            mass: add(self.mass, other.mass)?,
            length: add(self.length, other.length)?,
            time: add(self.time, other.time)?,
            angle: add(self.angle, other.angle)?,
        })
    }

    /// The name used in messages (`"a stiffness"`) and examples of units for it.
    fn describe(self) -> (&'static str, &'static str) {
        match self {
            Dimension::DIMENSIONLESS => ("a pure number", "no unit"),
            Dimension::MASS => ("a mass", "kg, g, t, lb, slug"),
            Dimension::LENGTH => ("a length", "m, mm, um, in, ft"),
            Dimension::TIME => ("a time", "s, ms, min"),
            Dimension::FREQUENCY => ("a frequency", "Hz, kHz, rpm, cpm, rad/s"),
            Dimension::VELOCITY => ("a velocity", "m/s, mm/s, in/s, km/h, mph"),
            Dimension::ACCELERATION => ("an acceleration", "m/s^2, g, in/s^2, ft/s^2"),
            Dimension::FORCE => ("a force", "N, kN, lbf, kip"),
            Dimension::STIFFNESS => ("a stiffness", "N/m, N/mm, kN/m, lbf/in"),
            Dimension::DAMPING => ("a damping coefficient", "N*s/m, N*s/mm, lbf*s/in"),
            Dimension::UNBALANCE => ("an unbalance", "kg*m, g*mm, g*cm, oz*in"),
            Dimension::ANGLE => ("an angle", "rad, deg"),
            Dimension::FORCE_RATE => ("a force rate", "N/s, kN/s, lbf/s"),
            Dimension::INERTIA => ("a moment of inertia", "kg*m^2, g*cm^2, lb*in^2"),
            Dimension::TORQUE => ("a torque", "N*m, kN*m, lbf*ft, lbf*in"),
            Dimension::TORQUE_RATE => ("a torque rate", "N*m/s, lbf*ft/s"),
            Dimension::TORSIONAL_STIFFNESS => {
                ("a torsional stiffness", "N*m/rad, kN*m/rad, lbf*ft/rad")
            }
            Dimension::TORSIONAL_DAMPING => ("a torsional damping", "N*m*s/rad, lbf*ft*s/rad"),
            Dimension::PRESSURE => ("a modulus", "Pa, MPa, GPa, psi, ksi, N/mm^2"),
            Dimension::AREA => ("an area", "m^2, mm^2, in^2"),
            Dimension::SECOND_MOMENT => ("a second moment of area", "m^4, mm^4, cm^4, in^4"),
            Dimension::ACCELERATION_PSD => (
                "an acceleration spectral density",
                "g^2/Hz, m^2/s^4/Hz, in^2/s^4/Hz",
            ),
            Dimension::STRESS_PSD => ("a stress spectral density", "MPa^2/Hz, Pa^2/Hz, ksi^2/Hz"),
            _ => ("a compound quantity", "a product of SI units"),
        }
    }

    /// The exponents of mass, length, time and plane angle: kg·m·s⁻² is `[1, 1, -2, 0]`, a
    /// frequency (rad/s) `[0, 0, -1, 1]`. How a value of this dimension changes when the base
    /// units change: by M^a·L^b·T^c (the angle, a ratio of lengths, by nothing).
    ///
    /// ```
    /// use vibration_solver::units::Dimension;
    /// assert_eq!(Dimension::FORCE.exponents(), [1, 1, -2, 0]);
    /// assert_eq!(Dimension::ACCELERATION_PSD.exponents(), [0, 2, -3, -1]);
    /// ```
    pub fn exponents(self) -> [i8; 4] {
        [self.mass, self.length, self.time, self.angle]
    }

    /// Whether it holds a plane angle (a frequency, an angle, a rate in rad/s).
    pub fn has_angle(self) -> bool {
        self.angle != 0
    }

    /// The article-free name: `"stiffness"`.
    pub fn name(self) -> &'static str {
        let (name, _) = self.describe();
        name.split_once(' ').map_or(name, |(_, rest)| rest)
    }

    /// Examples of units of this dimension, for messages and docs.
    pub fn example_units(self) -> &'static str {
        self.describe().1
    }
}

/// One unit symbol: `value · (2π)^two_pi` SI units of `dimension`.
struct Symbol {
    name: &'static str,
    value: f64,
    two_pi: i8,
    dimension: Dimension,
}

const fn sym(name: &'static str, value: f64, two_pi: i8, dimension: Dimension) -> Symbol {
    Symbol {
        name,
        value,
        two_pi,
        dimension,
    }
}

/// Exact definitions (NIST SP 811, appendix B).
const LB: f64 = 0.453_592_37;
const INCH: f64 = 0.0254;
const FOOT: f64 = 0.3048;
const LBF: f64 = 4.448_221_615_260_5;
/// Standard acceleration of gravity, m/s² (CGPM 1901, exact).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

const M: Dimension = Dimension::MASS;
const L: Dimension = Dimension::LENGTH;
const T: Dimension = Dimension::TIME;
const A: Dimension = Dimension::ANGLE;
const F: Dimension = Dimension::FORCE;
const FREQ: Dimension = Dimension::FREQUENCY;
const VEL: Dimension = Dimension::VELOCITY;

/// Every unit symbol the parser knows. `g` is the gram here; in an acceleration field the
/// expression `g` alone is standard gravity (see [`Quantity::parse`]).
static SYMBOLS: &[Symbol] = &[
    // mass
    sym("kg", 1.0, 0, M),
    sym("g", 1e-3, 0, M),
    sym("mg", 1e-6, 0, M),
    sym("t", 1e3, 0, M),
    sym("lb", LB, 0, M),
    sym("lbm", LB, 0, M),
    sym("slug", LBF / FOOT, 0, M),
    sym("oz", LB / 16.0, 0, M),
    // length
    sym("m", 1.0, 0, L),
    sym("km", 1e3, 0, L),
    sym("cm", 1e-2, 0, L),
    sym("mm", 1e-3, 0, L),
    sym("um", 1e-6, 0, L),
    sym("µm", 1e-6, 0, L),
    sym("μm", 1e-6, 0, L),
    sym("nm", 1e-9, 0, L),
    sym("in", INCH, 0, L),
    sym("ft", FOOT, 0, L),
    sym("yd", 0.9144, 0, L),
    sym("mil", INCH / 1000.0, 0, L),
    sym("mi", 1609.344, 0, L),
    // time
    sym("s", 1.0, 0, T),
    sym("ms", 1e-3, 0, T),
    sym("us", 1e-6, 0, T),
    sym("µs", 1e-6, 0, T),
    sym("min", 60.0, 0, T),
    sym("h", 3600.0, 0, T),
    // angle and frequency (SI: rad, rad/s)
    sym("rad", 1.0, 0, A),
    sym("deg", 1.0 / 360.0, 1, A),
    sym("rev", 1.0, 1, A),
    sym("Hz", 1.0, 1, FREQ),
    sym("kHz", 1e3, 1, FREQ),
    sym("rpm", 1.0 / 60.0, 1, FREQ),
    sym("cpm", 1.0 / 60.0, 1, FREQ),
    sym("rps", 1.0, 1, FREQ),
    // velocity
    sym("mph", 0.447_04, 0, VEL),
    // acceleration
    sym("gn", STANDARD_GRAVITY, 0, Dimension::ACCELERATION),
    // force
    sym("N", 1.0, 0, F),
    sym("kN", 1e3, 0, F),
    sym("mN", 1e-3, 0, F),
    sym("MN", 1e6, 0, F),
    sym("lbf", LBF, 0, F),
    sym("kip", LBF * 1000.0, 0, F),
    sym("ozf", LBF / 16.0, 0, F),
    sym("kgf", STANDARD_GRAVITY, 0, F),
    // percent, for ratios ("50 %" as a damping ratio is 0.5)
    sym("%", 0.01, 0, Dimension::DIMENSIONLESS),
    // pressure (moduli)
    sym("Pa", 1.0, 0, Dimension::PRESSURE),
    sym("kPa", 1e3, 0, Dimension::PRESSURE),
    sym("MPa", 1e6, 0, Dimension::PRESSURE),
    sym("GPa", 1e9, 0, Dimension::PRESSURE),
    sym("psi", LBF / (INCH * INCH), 0, Dimension::PRESSURE),
    sym("ksi", 1e3 * LBF / (INCH * INCH), 0, Dimension::PRESSURE),
];

/// Spellings accepted for a symbol besides its own (case variants people type).
fn alias(name: &str) -> Option<&'static str> {
    Some(match name {
        "hz" | "HZ" => "Hz",
        "khz" | "KHz" | "KHZ" => "kHz",
        "RPM" => "rpm",
        "CPM" => "cpm",
        "kp" => "kgf",
        "sec" => "s",
        "lbs" => "lb",
        "kips" => "kip",
        "inch" | "\"" => "in",
        "°" | "degree" | "degrees" => "deg",
        _ => return None,
    })
}

/// The case rule: a symbol as written; failing that, the one symbol that matches it ignoring
/// case (`KG` is kg, `KN/m` kN/m); none when two do (`mn` could be mN or MN), which
/// [`case_variants`] then names.
fn lookup(name: &str) -> Option<&'static Symbol> {
    let name = alias(name).unwrap_or(name);
    if let Some(s) = SYMBOLS.iter().find(|s| s.name == name) {
        return Some(s);
    }
    let mut folded = SYMBOLS.iter().filter(|s| s.name.eq_ignore_ascii_case(name));
    match (folded.next(), folded.next()) {
        (Some(one), None) => Some(one),
        _ => None,
    }
}

/// The symbols that match `name` ignoring case, when more than one does.
fn case_variants(name: &str) -> Vec<&'static str> {
    let found: Vec<&'static str> = SYMBOLS
        .iter()
        .filter(|s| s.name.eq_ignore_ascii_case(name))
        .map(|s| s.name)
        .collect();
    if found.len() > 1 { found } else { Vec::new() }
}

/// Products written as one word, or with a point or hyphen (`Ns/m`, `N.s/m`, `N-s/m`,
/// `lbf-s/in`), and `r/min`, rewritten to the parser's form.
fn normalize(unit: &str) -> String {
    let chars: Vec<char> = unit.chars().collect();
    let mut out = String::with_capacity(unit.len());
    for (i, &c) in chars.iter().enumerate() {
        let between_letters = i > 0
            && chars[i - 1].is_alphabetic()
            && chars.get(i + 1).is_some_and(|n| n.is_alphabetic());
        if (c == '.' || c == '-') && between_letters {
            out.push('*');
        } else {
            out.push(c);
        }
    }
    let out = out.replace("r/min", "rpm").replace("r/s", "rps");
    out.split(' ')
        .map(|word| {
            word.split_inclusive(['*', '/', '·', '⋅'])
                .map(|term| {
                    let (name, op) = term
                        .strip_suffix(['*', '/', '·', '⋅'])
                        .map_or((term, ""), |n| (n, &term[n.len()..]));
                    let expanded = match name {
                        "Ns" => "N*s",
                        "kNs" => "kN*s",
                        "Nm" => "N*m",
                        "kNm" => "kN*m",
                        "Nms" => "N*m*s",
                        "lbfs" => "lbf*s",
                        other => other,
                    };
                    format!("{expanded}{op}")
                })
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A parsed quantity: `value · (2π)^two_pi` in SI coherent units of `dimension`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    value: f64,
    two_pi: i8,
    dimension: Dimension,
}

/// Why a quantity could not be read. The `Display` text is written for the API's `detail`.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitError {
    /// The text does not start with a number.
    NoNumber { text: String },
    /// The number is NaN or infinite (or overflows when converted).
    NotFinite { text: String },
    /// A unit symbol is not known.
    UnknownUnit {
        symbol: String,
        expected: Dimension,
        suggestion: Option<&'static str>,
    },
    /// The unit expression is malformed (`"N**m"`, `"m^x"`).
    Malformed { text: String, reason: &'static str },
    /// The unit is of another dimension than the field expects.
    WrongDimension {
        text: String,
        got: Dimension,
        expected: Dimension,
        /// A spelling of the right dimension, when a mass unit stands for its weight
        /// (`lb/in` for lbf/in, `kg` for kgf).
        suggestion: Option<String>,
    },
    /// The value (in SI units) is neither 0 nor of a magnitude the solvers can square and
    /// multiply: see [`computable`].
    OutOfRange { value: f64 },
}

/// The largest magnitude of a quantity a request may give, in SI units.
pub const LARGEST: f64 = 1e100;
/// The smallest magnitude, other than 0, of a quantity a request may give, in SI units.
pub const SMALLEST: f64 = 1e-100;

/// `value` when it is 0 or of a magnitude from [`SMALLEST`] to [`LARGEST`]; else
/// [`UnitError::OutOfRange`].
///
/// One rule for every number a request gives, read once where the request is read: the
/// solvers square their inputs and multiply them together (ω², m·k, c², ω·t, F/k·ωn²), and
/// products of up to three such values stay within doubles (1e±300) with room to spare, so no
/// intermediate overflows to infinity or underflows to zero unseen. Physical inputs lie far
/// inside it (a stiffness of 1e12 N/m, a time of 1e-12 s).
///
/// ```
/// use vibration_solver::units::computable;
/// assert_eq!(computable(2.5e-9), Ok(2.5e-9));
/// assert_eq!(computable(-0.0), Ok(-0.0));
/// assert!(computable(1e-160).is_err());
/// assert!(computable(5e-324).is_err());
/// assert!(computable(1e300).is_err());
/// ```
pub fn computable(value: f64) -> Result<f64, UnitError> {
    if value == 0.0 || (SMALLEST..=LARGEST).contains(&value.abs()) {
        Ok(value)
    } else {
        Err(UnitError::OutOfRange { value })
    }
}

/// A sample of a measured record, read as [`computable`] reads any number but for the small
/// ones: a value far below the range (a computed signal's tail, 1e-120 beside values of the
/// order of one) is harmless in a record — it perturbs every result by its own relative size —
/// so it is taken as given, a subnormal as 0 (what it is to every result); only what could
/// overflow, a magnitude above [`LARGEST`], is refused. The record's scale (its largest
/// magnitude) is held to the range by [`record_scale`].
///
/// ```
/// use vibration_solver::units::{computable, sample};
/// assert_eq!(sample(computable(1e-120)), Ok(1e-120));
/// assert_eq!(sample(computable(5e-324)), Ok(0.0));
/// assert!(sample(computable(1e101)).is_err());
/// ```
pub fn sample(read: Result<f64, UnitError>) -> Result<f64, UnitError> {
    match read {
        Err(UnitError::OutOfRange { value }) if value.abs() < SMALLEST => {
            Ok(if value.abs() < f64::MIN_POSITIVE {
                0.0
            } else {
                value
            })
        }
        other => other,
    }
}

/// A record's largest magnitude when it is 0 or within [`SMALLEST`]..[`LARGEST`]; else
/// [`UnitError::OutOfRange`] with it: a record whose every sample is below 1e-100 is out of
/// range as a whole (its squares and fourth powers leave the doubles), not sample by sample.
pub fn record_scale(values: &[f64]) -> Result<f64, UnitError> {
    computable(values.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
}

/// A number for a person: the shortest form that reads back as the same double, in
/// scientific notation outside 1e-4 ≤ |x| < 1e16 (Rust's `{}` would print 1e-300 with 300
/// zeros).
///
/// ```
/// use vibration_solver::units::num;
/// assert_eq!(num(0.25), "0.25");
/// assert_eq!(num(1e-300), "1e-300");
/// assert_eq!(num(-1.5e17), "-1.5e17");
/// assert_eq!(num(1e15), "1000000000000000");
/// assert_eq!(num(0.0), "0");
/// ```
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() || (1e-4..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnitError::NoNumber { text } => write!(
                f,
                "expected a number or a string \"<number> <unit>\", got \"{text}\""
            ),
            UnitError::NotFinite { text } => {
                write!(f, "must be a finite number, got {text}")
            }
            UnitError::UnknownUnit {
                symbol,
                expected,
                suggestion,
            } => {
                write!(f, "unknown unit \"{symbol}\"")?;
                if let Some(s) = suggestion {
                    write!(f, " (did you mean \"{s}\"?)")?;
                }
                let (what, examples) = expected.describe();
                write!(f, "; expected {what} such as {examples}")
            }
            UnitError::Malformed { text, reason } => {
                write!(f, "cannot read the unit \"{text}\": {reason}")
            }
            UnitError::WrongDimension {
                text,
                got,
                expected,
                suggestion,
            } => {
                let (got_name, _) = got.describe();
                let (want, examples) = expected.describe();
                write!(f, "\"{text}\" is {got_name}, expected {want}")?;
                match suggestion {
                    Some(s) => write!(f, ": did you mean \"{s}\"? (e.g. {examples})"),
                    None => write!(f, " (e.g. {examples})"),
                }
            }
            UnitError::OutOfRange { value } => write!(
                f,
                "must be 0 or of a magnitude from {} to {} in SI units, got {}: the solvers \
                 square and multiply their inputs, and beyond these bounds the results leave \
                 the range of doubles",
                num(SMALLEST),
                num(LARGEST),
                num(*value)
            ),
        }
    }
}

impl std::error::Error for UnitError {}

impl Quantity {
    /// A bare JSON number in a field of `dimension`: SI, except a frequency, which is in Hz.
    pub fn from_number(value: f64, dimension: Dimension) -> Result<Quantity, UnitError> {
        if !value.is_finite() {
            return Err(UnitError::NotFinite {
                text: value.to_string(),
            });
        }
        let two_pi = if dimension == Dimension::FREQUENCY {
            1
        } else if dimension.is_density() {
            -1
        } else {
            0
        };
        Ok(Quantity {
            value: computable(value)?,
            two_pi,
            dimension,
        })
    }

    /// Reads `"<number> <unit>"` against the dimension the field expects.
    ///
    /// A string with a number and no unit is read as a bare number. In an acceleration field
    /// the unit `g` alone is standard gravity (9.80665 m/s²); everywhere else `g` is the gram.
    ///
    /// ```
    /// use vibration_solver::units::{Dimension, Quantity};
    /// let k = Quantity::parse("100 lbf/in", Dimension::STIFFNESS).unwrap();
    /// assert!((k.si() - 17_512.683_524_647_64).abs() < 1e-9);
    /// let f = Quantity::parse("3600 rpm", Dimension::FREQUENCY).unwrap();
    /// assert_eq!(f.hz(), 60.0);
    /// let a = Quantity::parse("0.25 g", Dimension::ACCELERATION).unwrap();
    /// assert_eq!(a.si(), 0.25 * 9.80665);
    /// ```
    pub fn parse(text: &str, expected: Dimension) -> Result<Quantity, UnitError> {
        let trimmed = text.trim();
        let (number, unit) = split_number(trimmed).ok_or_else(|| UnitError::NoNumber {
            text: text.to_string(),
        })?;
        let value: f64 = number.parse().map_err(|_| UnitError::NoNumber {
            text: text.to_string(),
        })?;
        if !value.is_finite() {
            return Err(UnitError::NotFinite {
                text: text.to_string(),
            });
        }
        let unit = unit.trim();
        if unit.is_empty() {
            return Quantity::from_number(value, expected);
        }
        if unit.starts_with(',') && unit[1..].starts_with(|c: char| c.is_ascii_digit()) {
            return Err(UnitError::Malformed {
                text: trimmed.to_string(),
                reason: "a comma inside the number: write 1000 or 1.5 (no thousands \
                         separator, a point for decimals)",
            });
        }
        if expected == Dimension::ACCELERATION && (unit == "g" || unit == "G") {
            return Ok(Quantity {
                value: computable(value * STANDARD_GRAVITY)?,
                two_pi: 0,
                dimension: expected,
            });
        }
        // In a spectral density `g` is standard gravity (g^2/Hz), never the gram.
        let gravity;
        let unit = if expected == Dimension::ACCELERATION_PSD {
            gravity = gravity_for_gram(unit);
            gravity.as_str()
        } else {
            unit
        };
        let (factor, two_pi, dimension) = parse_unit(unit, expected)?;
        if dimension != expected {
            return Err(UnitError::WrongDimension {
                text: trimmed.to_string(),
                got: dimension,
                expected,
                suggestion: force_for_mass(unit, expected),
            });
        }
        let value = value * factor;
        if !value.is_finite() {
            return Err(UnitError::NotFinite {
                text: text.to_string(),
            });
        }
        Ok(Quantity {
            value: computable(value)?,
            two_pi,
            dimension,
        })
    }

    /// Reads `"<number> <unit>"` of whatever dimension its unit has (a bare number is a pure
    /// number; `g` alone is standard gravity). For ratios of two like quantities.
    pub fn parse_any(text: &str) -> Result<Quantity, UnitError> {
        let (_, unit) = split_number(text.trim()).ok_or_else(|| UnitError::NoNumber {
            text: text.to_string(),
        })?;
        let unit = unit.trim();
        let dimension = if unit.is_empty() {
            Dimension::DIMENSIONLESS
        } else if unit == "g" {
            Dimension::ACCELERATION
        } else {
            parse_unit(unit, Dimension::DIMENSIONLESS)?.2
        };
        Quantity::parse(text, dimension)
    }

    /// The value in SI coherent units (rad/s for a frequency, rad for an angle).
    pub fn si(&self) -> f64 {
        self.value * TAU.powi(i32::from(self.two_pi))
    }

    /// A frequency in Hz (cycles per second); for other dimensions, the SI value divided by 2π.
    pub fn hz(&self) -> f64 {
        self.value * TAU.powi(i32::from(self.two_pi) - 1)
    }

    /// A spectral density per Hz (per cycle per second, as it is always stated): the SI value
    /// times 2π, SI being per rad/s.
    pub fn per_hz(&self) -> f64 {
        self.value * TAU.powi(i32::from(self.two_pi) + 1)
    }

    /// `x` of this quantity's unit: what `"<x> <unit>"` reads as, bit for bit, when this is
    /// `"1 <unit>"` (a CSV column's unit, read once for all its cells).
    pub fn times(&self, x: f64) -> Result<Quantity, UnitError> {
        if !x.is_finite() {
            return Err(UnitError::NotFinite {
                text: x.to_string(),
            });
        }
        Ok(Quantity {
            value: computable(x * self.value)?,
            two_pi: self.two_pi,
            dimension: self.dimension,
        })
    }

    /// The dimension of the quantity.
    pub fn dimension(&self) -> Dimension {
        self.dimension
    }
}

/// Splits a leading decimal number (sign, digits, point, exponent) from the rest:
/// `"12.5e3 N/m"` is `("12.5e3", " N/m")`; `None` without a number.
///
/// ```
/// use vibration_solver::units::split_number;
/// assert_eq!(split_number("12.5e3 N/m"), Some(("12.5e3", " N/m")));
/// assert_eq!(split_number("kg"), None);
/// ```
pub fn split_number(text: &str) -> Option<(&str, &str)> {
    let bytes = text.as_bytes();
    let mut i = 0;
    if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - digits_start;
    if i < bytes.len() && bytes[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return None;
    }
    // An exponent only when digits follow: "2e-3 m" is a number, "2 ms" is not "2e…".
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        let exp_start = j;
        while j < bytes.len() && bytes[j].is_ascii_digit() {
            j += 1;
        }
        if j > exp_start {
            i = j;
        }
    }
    Some(text.split_at(i))
}

/// The most symbols in one unit expression (`lbf*s^2/in` has three).
const MAX_UNIT_TERMS: usize = 16;

/// Longest word for which a spelling is suggested: the edit distance costs the product of
/// the lengths, and nothing that long is a typo of a unit.
const MAX_SUGGESTED_LEN: usize = 24;

/// Parses a unit expression into (factor, power of 2π, dimension).
fn parse_unit(unit: &str, expected: Dimension) -> Result<(f64, i8, Dimension), UnitError> {
    let normalized = normalize(unit);
    let unit = normalized.as_str();
    let mut factor = 1.0;
    let mut two_pi: i8 = 0;
    let mut dimension = Dimension::DIMENSIONLESS;
    let malformed = |reason| UnitError::Malformed {
        text: unit.to_string(),
        reason,
    };
    let mut sign: i8 = 1;
    let mut expect_term = true;
    let mut terms = 0;
    let mut rest = unit;
    while !rest.is_empty() {
        let c = rest.chars().next().unwrap_or(' ');
        if c == '*' || c == '·' || c == '⋅' || c == '/' || c == ' ' {
            if c == ' ' {
                rest = &rest[c.len_utf8()..];
                continue;
            }
            if expect_term {
                return Err(malformed("an operator must stand between two units"));
            }
            sign = if c == '/' { -1 } else { 1 };
            expect_term = true;
            rest = &rest[c.len_utf8()..];
            continue;
        }
        if !expect_term {
            // "N m": a space between two symbols multiplies them.
            sign = 1;
        }
        let end = rest
            .find(['*', '·', '⋅', '/', ' ', '^', '²', '³'])
            .unwrap_or(rest.len());
        let name = &rest[..end];
        rest = &rest[end..];
        let mut power: i8 = 1;
        if let Some(after) = rest.strip_prefix('^') {
            let digits_end = after
                .find(|ch: char| !(ch.is_ascii_digit() || ch == '-'))
                .unwrap_or(after.len());
            power = after[..digits_end]
                .parse()
                .ok()
                .filter(|p: &i8| (-4..=4).contains(p) && *p != 0)
                .ok_or_else(|| malformed("a power must be a whole number from -4 to 4"))?;
            rest = &after[digits_end..];
        } else if let Some(after) = rest.strip_prefix('²') {
            power = 2;
            rest = after;
        } else if let Some(after) = rest.strip_prefix('³') {
            power = 3;
            rest = after;
        }
        // `m/s2`: a power written without `^` after a known symbol.
        let (name, power) = match name.char_indices().last() {
            Some((i, d @ '2'..='4'))
                if power == 1
                    && i > 0
                    && lookup(name).is_none()
                    && lookup(&name[..i]).is_some() =>
            {
                (&name[..i], (d as u8 - b'0') as i8)
            }
            _ => (name, power),
        };
        let single = unit.trim() == name;
        let symbol = lookup(name).ok_or_else(|| UnitError::UnknownUnit {
            symbol: name.to_string(),
            expected,
            suggestion: suggest(name, single.then_some(expected)),
        })?;
        let p = sign * power;
        factor *= symbol.value.powi(i32::from(p));
        let too_large = || malformed("its powers add up beyond any real unit");
        two_pi = symbol
            .two_pi
            .checked_mul(p)
            .and_then(|t| two_pi.checked_add(t))
            .ok_or_else(too_large)?;
        dimension = dimension.mul(symbol.dimension, p).ok_or_else(too_large)?;
        terms += 1;
        if terms > MAX_UNIT_TERMS {
            return Err(malformed("it has more than 16 symbols; no real unit has"));
        }
        expect_term = false;
    }
    if expect_term {
        return Err(malformed("the unit ends with an operator"));
    }
    Ok((factor, two_pi, dimension))
}

/// The closest known symbol to a misspelt one, if it is close enough to be a typo.
/// A spelling for an unknown symbol: the case variants when its case is ambiguous (`mn`: mN or
/// MN), else the closest symbol — of the field's dimension when the unit is that one symbol,
/// so that a force field never hears "did you mean kg".
fn suggest(name: &str, dimension: Option<Dimension>) -> Option<&'static str> {
    let variants = case_variants(name);
    if let Some(first) = variants.first() {
        return Some(first);
    }
    closest(
        name,
        SYMBOLS
            .iter()
            .filter(|s| dimension.is_none_or(|d| s.dimension == d))
            .map(|s| s.name),
    )
}

/// `unit` with each symbol `g` or `G` read as `gn`, standard gravity (`g^2/Hz` → `gn^2/Hz`).
fn gravity_for_gram(unit: &str) -> String {
    unit.split_inclusive(['*', '/', ' ', '·', '⋅', '^', '²'])
        .map(|term| {
            let name = term.trim_end_matches(['*', '/', ' ', '·', '⋅', '^', '²']);
            if name == "g" || name == "G" {
                format!("gn{}", &term[name.len()..])
            } else {
                term.to_string()
            }
        })
        .collect()
}

/// A unit of the expected dimension made by reading a mass as its weight: `lb` as lbf, `kg` as
/// kgf, `g` as gn (US shorthand `lb/in` for lbf/in).
fn force_for_mass(unit: &str, expected: Dimension) -> Option<String> {
    for (mass, force) in [("lb", "lbf"), ("lbs", "lbf"), ("kg", "kgf"), ("g", "gn")] {
        let replaced: Vec<String> = unit
            .split_inclusive(['*', '/', ' ', '·', '⋅', '^'])
            .map(|term| {
                let name = term.trim_end_matches(['*', '/', ' ', '·', '⋅', '^']);
                if name == mass {
                    format!("{force}{}", &term[name.len()..])
                } else {
                    term.to_string()
                }
            })
            .collect();
        let candidate = replaced.concat();
        if candidate != unit
            && parse_unit(&candidate, expected).is_ok_and(|(_, _, d)| d == expected)
        {
            return Some(candidate);
        }
    }
    None
}

/// The candidate closest to `word` by edit distance, if within a typo's reach (≤ 2 edits,
/// and fewer than the word's length). Case differences count as half an edit.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    // The edit distance costs the product of the lengths: a long word (a hostile key of a
    // megabyte) is no typo of anything and is not compared.
    if word.len() > MAX_SUGGESTED_LEN {
        return None;
    }
    let limit = 2.min(word.chars().count().saturating_sub(1)).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit * 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Levenshtein distance ×2, a case-only difference costing 1 instead of 2.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).map(|j| 2 * j).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![2 * (i + 1); b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = if ca == cb {
                0
            } else if ca.eq_ignore_ascii_case(cb) {
                1
            } else {
                2
            };
            cur[j + 1] = (prev[j] + sub).min(prev[j + 1] + 2).min(cur[j] + 2);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &str, dim: Dimension) -> f64 {
        match Quantity::parse(text, dim) {
            Ok(q) => q.si(),
            Err(e) => panic!("{text}: {e}"),
        }
    }

    #[test]
    fn every_unit_of_the_contract_converts_exactly() {
        use Dimension as D;
        let cases: &[(&str, D, f64)] = &[
            ("1 kg", D::MASS, 1.0),
            ("1 g", D::MASS, 1e-3),
            ("1 t", D::MASS, 1000.0),
            ("1 lb", D::MASS, 0.453_592_37),
            ("1 slug", D::MASS, 14.593_902_937_206_364),
            ("1 lbf*s^2/in", D::MASS, 175.126_835_246_476_4),
            ("1 m", D::LENGTH, 1.0),
            ("1 cm", D::LENGTH, 0.01),
            ("1 mm", D::LENGTH, 1e-3),
            ("1 um", D::LENGTH, 1e-6),
            ("1 in", D::LENGTH, 0.0254),
            ("1 ft", D::LENGTH, 0.3048),
            ("1 s", D::TIME, 1.0),
            ("1 ms", D::TIME, 1e-3),
            ("1 min", D::TIME, 60.0),
            ("1 Hz", D::FREQUENCY, TAU),
            ("1 kHz", D::FREQUENCY, 1000.0 * TAU),
            ("60 rpm", D::FREQUENCY, TAU),
            ("60 cpm", D::FREQUENCY, TAU),
            ("62.8 rad/s", D::FREQUENCY, 62.8),
            ("1 m/s", D::VELOCITY, 1.0),
            ("1 mm/s", D::VELOCITY, 1e-3),
            ("1 in/s", D::VELOCITY, 0.0254),
            ("1 ft/s", D::VELOCITY, 0.3048),
            ("36 km/h", D::VELOCITY, 10.0),
            ("1 mph", D::VELOCITY, 0.447_04),
            ("1 m/s^2", D::ACCELERATION, 1.0),
            ("1 g", D::ACCELERATION, 9.806_65),
            ("1 in/s^2", D::ACCELERATION, 0.0254),
            ("1 ft/s^2", D::ACCELERATION, 0.3048),
            ("1 N", D::FORCE, 1.0),
            ("1 kN", D::FORCE, 1000.0),
            ("1 mN", D::FORCE, 1e-3),
            ("1 lbf", D::FORCE, 4.448_221_615_260_5),
            ("1 kip", D::FORCE, 4_448.221_615_260_5),
            ("1 N/m", D::STIFFNESS, 1.0),
            ("1 N/mm", D::STIFFNESS, 1000.0),
            ("1 kN/m", D::STIFFNESS, 1000.0),
            ("1 lbf/in", D::STIFFNESS, 175.126_835_246_476_4),
            ("1 lbf/ft", D::STIFFNESS, 14.593_902_937_206_364),
            ("1 N*s/m", D::DAMPING, 1.0),
            ("1 N*s/mm", D::DAMPING, 1000.0),
            ("1 lbf*s/in", D::DAMPING, 175.126_835_246_476_4),
            ("1 lbf*s/ft", D::DAMPING, 14.593_902_937_206_364),
            ("1 kg*m", D::UNBALANCE, 1.0),
            ("1 g*mm", D::UNBALANCE, 1e-6),
            ("1 g*cm", D::UNBALANCE, 1e-5),
            ("1 oz*in", D::UNBALANCE, 0.028_349_523_125 * 0.0254),
            ("1 lb*in", D::UNBALANCE, 0.453_592_37 * 0.0254),
        ];
        for (text, dim, want) in cases {
            let got = si(text, *dim);
            let err = ((got - want) / want).abs();
            assert!(err <= 4.0 * f64::EPSILON, "{text}: got {got}, want {want}");
        }
    }

    #[test]
    fn frequencies_in_cycles_are_exact_in_hz() {
        let q = Quantity::parse("3600 rpm", Dimension::FREQUENCY).unwrap();
        assert_eq!(q.hz(), 60.0);
        let q = Quantity::from_number(12.5, Dimension::FREQUENCY).unwrap();
        assert_eq!(q.hz(), 12.5);
        let q = Quantity::parse("62.8 rad/s", Dimension::FREQUENCY).unwrap();
        assert_eq!(q.si(), 62.8);
    }

    #[test]
    fn g_is_gravity_only_in_an_acceleration_field() {
        assert_eq!(si("2 g", Dimension::MASS), 2e-3);
        assert_eq!(si("2 g", Dimension::ACCELERATION), 2.0 * STANDARD_GRAVITY);
        let psd = |t: &str| {
            Quantity::parse(t, Dimension::ACCELERATION_PSD)
                .unwrap_or_else(|e| panic!("{t}: {e}"))
                .per_hz()
        };
        let g2 = STANDARD_GRAVITY * STANDARD_GRAVITY;
        assert!((psd("0.04 g^2/Hz") - 0.04 * g2).abs() < 1e-15 * g2);
        assert!((psd("0.04 G²/Hz") - 0.04 * g2).abs() < 1e-15 * g2);
        assert!((psd("2 m^2/s^4/Hz") - 2.0).abs() < 1e-15);
        assert!((psd("1 gn^2/kHz") - g2 / 1000.0).abs() < 1e-15 * g2);
        assert_eq!(psd("3"), 3.0);
        assert!(Quantity::parse("0.04 g/Hz", Dimension::ACCELERATION_PSD).is_err());
        assert_eq!(si("12 g*mm", Dimension::UNBALANCE), 12e-6);
    }

    #[test]
    fn unit_spellings_people_type_are_accepted() {
        assert_eq!(si("554 N·s/m", Dimension::DAMPING), 554.0);
        assert_eq!(si("554 N s/m", Dimension::DAMPING), 554.0);
        assert_eq!(si("3 m/s²", Dimension::ACCELERATION), 3.0);
        assert_eq!(si("1.5e-3 m", Dimension::LENGTH), 1.5e-3);
        assert_eq!(si("10kg", Dimension::MASS), 10.0);
        assert_eq!(si(" 10 ", Dimension::MASS), 10.0);
        assert_eq!(si("2 ms", Dimension::TIME), 2e-3);
        assert_eq!(si("-3 N/m", Dimension::STIFFNESS), -3.0);
        assert!((si("10 hz", Dimension::FREQUENCY) - 10.0 * TAU).abs() < 1e-12);
    }

    #[test]
    fn wrong_dimension_names_both_dimensions() {
        let err = Quantity::parse("100 lbf", Dimension::STIFFNESS).unwrap_err();
        assert_eq!(
            err.to_string(),
            "\"100 lbf\" is a force, expected a stiffness (e.g. N/m, N/mm, kN/m, lbf/in)"
        );
    }

    #[test]
    fn what_lab_engineers_type_is_read_or_refused_with_the_right_spelling() {
        let d = Dimension::DIMENSIONLESS;
        assert_eq!(si("50 %", d), 0.5);
        assert_eq!(si("2.5 %", d), 0.025);
        assert_eq!(si("10 kgf", Dimension::FORCE), 10.0 * STANDARD_GRAVITY);
        assert_eq!(si("10 kp", Dimension::FORCE), 10.0 * STANDARD_GRAVITY);
        for damping in [
            "200 Ns/m",
            "200 N.s/m",
            "200 N-s/m",
            "200 N*s/m",
            "200 N s/m",
        ] {
            assert_eq!(si(damping, Dimension::DAMPING), 200.0, "{damping}");
        }
        assert_eq!(si("2 kNs/m", Dimension::DAMPING), 2000.0);
        assert_eq!(
            si("1500 r/min", Dimension::FREQUENCY),
            si("1500 rpm", Dimension::FREQUENCY)
        );
        assert_eq!(si("9.81 m/s2", Dimension::ACCELERATION), 9.81);
        assert_eq!(
            si("3 lbf-s/in", Dimension::DAMPING),
            si("3 lbf*s/in", Dimension::DAMPING)
        );
        // Case: as written, else the one symbol it matches ignoring case.
        assert_eq!(si("10 KG", Dimension::MASS), 10.0);
        assert_eq!(si("2.5 KN/m", Dimension::STIFFNESS), 2500.0);
        assert_eq!(si("3 HZ", Dimension::FREQUENCY), 3.0 * TAU);
        assert_eq!(si("5 MN", Dimension::FORCE), 5e6);
        assert_eq!(si("5 mN", Dimension::FORCE), 5e-3);
        assert_eq!(si("2 G", Dimension::ACCELERATION), 2.0 * STANDARD_GRAVITY);
        let err = Quantity::parse("5 mn", Dimension::FORCE)
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean \"mN\""), "{err}");
        // A mass for its weight: say which force unit would do.
        let err = Quantity::parse("10 lb/in", Dimension::STIFFNESS)
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean \"lbf/in\""), "{err}");
        let err = Quantity::parse("10 kg", Dimension::FORCE)
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean \"kgf\""), "{err}");
        // Suggestions only of the field's dimension.
        let err = Quantity::parse("10 kpp", Dimension::FORCE)
            .unwrap_err()
            .to_string();
        assert!(!err.contains("\"kg\""), "{err}");
        let err = Quantity::parse("1,000 N/m", Dimension::STIFFNESS)
            .unwrap_err()
            .to_string();
        assert!(err.contains("no thousands separator"), "{err}");
    }

    #[test]
    fn unknown_unit_suggests_the_closest_symbol() {
        let err = Quantity::parse("10 kgg", Dimension::MASS).unwrap_err();
        assert!(err.to_string().contains("did you mean \"kg\""), "{err}");
        let err = Quantity::parse("10 furlong", Dimension::LENGTH).unwrap_err();
        assert!(!err.to_string().contains("did you mean"), "{err}");
    }

    #[test]
    fn malformed_text_is_an_error_not_a_number() {
        for text in [
            "", "kg", "abc", "1e999 kg", "NaN", "inf kg", "1 N**m", "1 m^x", "1 m/",
        ] {
            assert!(
                Quantity::parse(text, Dimension::MASS).is_err(),
                "{text:?} was accepted"
            );
        }
    }

    proptest::proptest! {
        #[test]
        fn any_text_is_read_or_refused_never_a_panic_or_a_non_finite(text in ".{0,40}") {
            for dim in [Dimension::MASS, Dimension::FREQUENCY, Dimension::ACCELERATION, Dimension::UNBALANCE, Dimension::TORSIONAL_STIFFNESS] {
                if let Ok(q) = Quantity::parse(&text, dim) {
                    proptest::prop_assert!(q.si().is_finite() && q.hz().is_finite(), "{text:?}");
                }
                let _ = Quantity::parse_any(&text);
            }
        }

        #[test]
        fn unit_like_text_is_read_or_refused(n in -1e6f64..1e6, unit in "[a-zA-Z*/^0-9 ·²]{0,12}") {
            let text = format!("{n} {unit}");
            if let Ok(q) = Quantity::parse(&text, Dimension::STIFFNESS) {
                proptest::prop_assert!(q.si().is_finite());
            }
        }
    }

    #[test]
    fn closest_finds_typos_only() {
        let fields = ["stiffness", "mass", "damping", "damping_ratio"];
        assert_eq!(closest("stifness", fields), Some("stiffness"));
        assert_eq!(closest("Mass", fields), Some("mass"));
        assert_eq!(closest("zzz", fields), None);
    }
}
