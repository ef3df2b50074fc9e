//! Requests declared once: the runtime half of `#[request]` (the attribute is the workspace
//! crate `vibration-declare`).
//!
//! A request type says each fact about a field once, in its `#[field(...)]` declaration: its
//! dimension (and the unit a bare number means), bounds, default, "exactly one of" group,
//! list length. The attribute turns that into a [`Spec`] per field, reads each field through
//! its type's [`Field`] impl against that spec, and writes the same spec into the schema
//! ([`crate::api::request::schema::quantity_schema`], or utoipa's own bounds; a default in
//! the description). A rule across fields is declared where it can be (`required_with`,
//! `required_unless`, `one_of`, `at_most_one`), or named in `check(rule: fields)`; what is
//! left is the type's `validate`, which sees typed values, names fields by `Type::KEYS`, and
//! (with `into = T`) makes the domain type the answer is computed from.
//!
//! ```text
//! #[request] struct … { #[field(quantity = FORCE, above = 0)] amplitude: f64, … }
//!     ├─ Declared::read_fields: every field read, all errors recorded, groups, validate
//!     ├─ Field (so that it nests in another request)
//!     └─ #[schema(...)]: the bounds the reader enforces, in the spec (and its default, in
//!        the field's description)
//! ```

use crate::api::ctx::Ctx;
use crate::api::request::input::{Reader, kind, present, show};
use crate::api::request::pointer::pointer;
use crate::api::response::numbers::article;
use crate::units::{Dimension, Quantity, num};
use serde_json::{Map, Value};
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};

pub use vibration_declare::{Names, request};

/// A bound on a number.
#[derive(Debug, Clone, Copy)]
pub struct Bound {
    /// The bound, in the field's unit (SI; Hz for a frequency).
    pub value: f64,
    /// Whether the bound itself is allowed (`min`, `max`) or not (`above`, `below`).
    pub inclusive: bool,
}

/// What a field's declaration says, for its reader and its schema.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// A quantity's dimension (`None`: not a quantity).
    pub dimension: Option<Dimension>,
    /// Its dimension in a torsional system (a torque for a force).
    pub torsional: Option<Dimension>,
    /// A rate: rad/s as a bare number, any frequency unit as a string.
    pub angular_velocity: bool,
    /// A rate (as `angular_velocity`) when the system is torsional.
    pub torsional_angular_velocity: bool,
    /// The least value.
    pub lower: Option<Bound>,
    /// The greatest value.
    pub upper: Option<Bound>,
    /// Why the bounds are what they are, appended to their message.
    pub note: Option<&'static str>,
    /// The value when absent, as JSON (read as if given).
    pub default: Option<fn() -> Value>,
    /// What the "required" message names.
    pub required: Option<&'static str>,
    /// A list's least length.
    pub min_items: Option<usize>,
    /// A list's greatest length.
    pub max_items: Option<usize>,
    /// A count's greatest value: a limit of the service's (`MAX_SWEEP_POINTS`, say).
    pub limit: Option<fn(&crate::api::config::Limits) -> u64>,
    /// How deep a field may nest within itself (a spring of springs): the cap of the
    /// recursion its reading is.
    pub max_depth: Option<usize>,
    /// The spec's `x-dimension` of a quantity whose dimension is not one fixed [`Dimension`]
    /// (a measured amplitude of any quantity, a value of a varied parameter): see
    /// [`crate::api::request::schema::dimension_extensions`].
    pub x_dimension: Option<fn() -> Value>,
    /// The values of a measured record (`#[field(record)]`): a value far below the range is
    /// read as given (a subnormal as 0), the record's largest held to it
    /// ([`crate::units::sample`]).
    pub record: bool,
}

impl Spec {
    /// A spec that says nothing (a list's items, a nested object).
    pub const NONE: Spec = Spec {
        dimension: None,
        torsional: None,
        angular_velocity: false,
        torsional_angular_velocity: false,
        lower: None,
        upper: None,
        note: None,
        default: None,
        required: None,
        min_items: None,
        max_items: None,
        limit: None,
        max_depth: None,
        x_dimension: None,
        record: false,
    };

    /// Whether `x` is within the bounds; if not, the error is recorded at `here`.
    pub fn check(&self, r: &mut Reader, here: &str, x: f64) -> bool {
        let rule = match (self.lower, self.upper) {
            (Some(b), _) if !(x > b.value || (b.inclusive && x == b.value)) => {
                if b.inclusive && b.value == 0.0 {
                    "must not be negative".to_string()
                } else if b.inclusive {
                    format!("must be at least {}", num(b.value))
                } else {
                    format!("must be greater than {}", num(b.value))
                }
            }
            (_, Some(b)) if !(x < b.value || (b.inclusive && x == b.value)) => {
                if b.inclusive {
                    format!("must be at most {}", num(b.value))
                } else {
                    format!("must be less than {}", num(b.value))
                }
            }
            _ => return true,
        };
        let rule = match self.note {
            Some(note) => format!("{rule} ({note})"),
            None => rule,
        };
        r.error(here, format!("{rule}, got {}", num(x)));
        false
    }

    /// The dimension of a quantity field in the request being read.
    fn dimension_in(&self, r: &Reader) -> Dimension {
        match self.torsional {
            Some(t) if r.torsional() => t,
            _ => self.dimension.unwrap_or(Dimension::DIMENSIONLESS),
        }
    }
}

/// A value a request field can hold, read from JSON against its field's [`Spec`].
pub trait Field: Sized {
    /// Reads a given (non-null) value at `here`; an invalid one is recorded and `None`.
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Self>;

    /// What the "required" message names when the declaration does not say.
    fn what(_spec: &Spec) -> String {
        "a value".to_string()
    }
}

/// A request type declared with `#[request]`.
pub trait Declared: Sized {
    /// Its field names (any other is an unknown field).
    const KNOWN: &'static [&'static str];

    /// What it is read as: itself, or the domain type its `validate` makes of it
    /// (`#[request(into = Type)]`), so that what the answer needs is in the type, never a
    /// placeholder filled in afterwards.
    type Valid;

    /// Reads its fields out of `map`, the object at `at`: every error recorded, `None` when
    /// there is one.
    fn read_fields(
        r: &mut Reader,
        map: &Map<String, Value>,
        at: &str,
        ctx: &Ctx,
    ) -> Option<Self::Valid>;
}

/// A field that must be there (or has a default): `None` with its error recorded.
pub fn required<T: Field>(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    key: &str,
    spec: &Spec,
    ctx: &Ctx,
) -> Option<T> {
    match map.get(key).filter(|v| !v.is_null()) {
        Some(value) => nested(r, &pointer(at, key), spec, |r, here| {
            read_at(r, value, here, spec, ctx)
        }),
        None => match spec.default {
            Some(default) => read_at(r, &default(), &pointer(at, key), spec, ctx),
            None => {
                let what = spec.required.map_or_else(|| T::what(spec), str::to_string);
                r.error(pointer(at, key), format!("required: {what}"));
                None
            }
        },
    }
}

/// A field that may be left out: `Some(None)` when it is (absent or `null`).
pub fn optional<T: Field>(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    key: &str,
    spec: &Spec,
    ctx: &Ctx,
) -> Option<Option<T>> {
    match map.get(key).filter(|v| !v.is_null()) {
        Some(value) => nested(r, &pointer(at, key), spec, |r, here| {
            read_at(r, value, here, spec, ctx)
        })
        .map(Some),
        None => Some(None),
    }
}

/// An optional field read (`read`) that is required when `other` is given (`given`: the
/// declaration's `required_with = other`) or when it is not (`required_unless = other`):
/// "required with spring: what moves" or "required: a frequency" at the field, `why` saying
/// what it is. Whether `other` is given is whether it is present, valid or not (an invalid one
/// has its own error; this one is not its echo).
pub fn required_when<T>(
    r: &mut Reader,
    map: &Map<String, Value>,
    at: &str,
    key: &str,
    (other, given): (&str, bool),
    why: &str,
    read: Option<Option<T>>,
) -> Option<Option<T>> {
    if matches!(read, Some(None)) && present(map, other) == given {
        let detail = if given {
            format!("required with {other}: {why}")
        } else {
            format!("required: {why}")
        };
        r.error(pointer(at, key), detail);
        return None;
    }
    read
}

/// `T::read`, held to its contract: a value it refuses has its error recorded (a reader that
/// forgot to say why is answered with what was expected, not with a 500).
fn read_at<T: Field>(
    r: &mut Reader,
    value: &Value,
    here: &str,
    spec: &Spec,
    ctx: &Ctx,
) -> Option<T> {
    let before = r.error_count();
    let read = T::read(r, value, here, spec, ctx);
    if read.is_none() && r.error_count() == before {
        r.error(
            here,
            format!("expected {}, got {}", T::what(spec), show(value)),
        );
    }
    read
}

/// Reads a field at `here` one level deeper, refused past its declared `max_depth`.
fn nested<T>(
    r: &mut Reader,
    here: &str,
    spec: &Spec,
    read: impl FnOnce(&mut Reader, &str) -> Option<T>,
) -> Option<T> {
    let Some(most) = spec.max_depth else {
        return read(r, here);
    };
    if r.depth() >= most {
        r.error(here, format!("must be nested at most {most} deep"));
        return None;
    }
    r.set_depth(r.depth() + 1);
    let value = read(r, here);
    r.set_depth(r.depth() - 1);
    value
}

/// A number of a dimension: SI, a frequency in Hz, a spectral density per Hz.
impl Field for f64 {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, _: &Ctx) -> Option<f64> {
        let x = if spec.angular_velocity || (spec.torsional_angular_velocity && r.torsional()) {
            r.angular_velocity_value(value, here)?
        } else {
            let dimension = spec.dimension_in(r);
            let q = r.quantity_value(value, here, dimension)?;
            value_of(&q, dimension)
        };
        spec.check(r, here, x).then_some(x)
    }

    fn what(spec: &Spec) -> String {
        match spec.dimension {
            Some(Dimension::FREQUENCY) => {
                "a frequency (a number is in Hz; or \"3600 rpm\")".to_string()
            }
            Some(d) => format!("{} {}", article(d.name()), d.name()),
            None => "a number".to_string(),
        }
    }
}

/// A quantity of any dimension (a measured amplitude: "18 mm", "0.5 g"; a number is
/// dimensionless), within the declared bounds in SI.
impl Field for Quantity {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, _: &Ctx) -> Option<Quantity> {
        let q = match value {
            Value::Number(n) => {
                Quantity::from_number(n.as_f64().unwrap_or(f64::NAN), Dimension::DIMENSIONLESS)
            }
            Value::String(s) => Quantity::parse_any(s),
            other => {
                r.error(
                    here,
                    format!(
                        "expected a number or a string \"<number> <unit>\", got {}",
                        show(other)
                    ),
                );
                return None;
            }
        };
        match q {
            Ok(q) => spec.check(r, here, q.si()).then_some(q),
            Err(e) => {
                r.error(here, e.to_string());
                None
            }
        }
    }

    fn what(_: &Spec) -> String {
        "a quantity".to_string()
    }
}

/// An angle in degrees: a number is in degrees (as analysers and drawings give them), a
/// string may carry a unit ("0.5 rad", "40 deg"); at most
/// [`crate::api::request::input::MAX_DEGREES`] in magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Degrees(pub f64);

impl Field for Degrees {
    fn read(r: &mut Reader, value: &Value, here: &str, _: &Spec, _: &Ctx) -> Option<Degrees> {
        let deg = match value {
            Value::Number(n) => n.as_f64(),
            Value::String(s) if s.trim().parse::<f64>().is_ok_and(f64::is_finite) => {
                s.trim().parse().ok()
            }
            _ => r
                .quantity_value(value, here, Dimension::ANGLE)
                .map(|q| q.si().to_degrees()),
        }?;
        r.degrees(here, deg).map(Degrees)
    }

    fn what(_: &Spec) -> String {
        "an angle in degrees (or \"1.2 rad\")".to_string()
    }
}

/// A quantity's value in its field's unit.
pub fn value_of(q: &Quantity, dimension: Dimension) -> f64 {
    if dimension == Dimension::FREQUENCY {
        q.hz()
    } else if dimension.is_density() {
        q.per_hz()
    } else {
        q.si()
    }
}

/// A whole number within the declared bounds (or up to the declared limit of the service).
impl Field for u64 {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<u64> {
        let bound = |b: Option<Bound>, up: bool| {
            b.map_or(if up { u64::MAX } else { 0 }, |b| {
                let v = b.value.max(0.0) as u64;
                match (b.inclusive, up) {
                    (true, _) => v,
                    (false, true) => v.saturating_sub(1),
                    (false, false) => v.saturating_add(1),
                }
            })
        };
        let most = match spec.limit {
            Some(limit) => limit(&ctx.limits),
            None => bound(spec.upper, true),
        };
        r.count_value(value, here, bound(spec.lower, false), most)
    }

    fn what(_: &Spec) -> String {
        "a whole number".to_string()
    }
}

/// `true` or `false` (in a query, also the words).
impl Field for bool {
    fn read(r: &mut Reader, value: &Value, here: &str, _: &Spec, _: &Ctx) -> Option<bool> {
        match value {
            Value::Bool(b) => Some(*b),
            Value::String(s) if s == "true" => Some(true),
            Value::String(s) if s == "false" => Some(false),
            other => {
                r.error(here, format!("expected true or false, got {}", show(other)));
                None
            }
        }
    }
}

/// A list (in a query, also comma-separated), of the declared length; each item read with
/// the list's spec (its dimension and bounds), its errors at its index (the first 20).
impl<T: Field> Field for Vec<T> {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Vec<T>> {
        let Some(items) = items_of(r, value) else {
            r.error(here, format!("expected an array, got {}", kind(value)));
            return None;
        };
        let (least, most) = (
            spec.min_items.unwrap_or(0),
            spec.max_items.unwrap_or(usize::MAX),
        );
        if items.len() < least || items.len() > most {
            let range = match spec.max_items {
                Some(most) => format!("{least} to {most}"),
                None => format!("at least {least}"),
            };
            r.error(
                here,
                format!("must have {range} values, got {}", items.len()),
            );
            return None;
        }
        each(r, &items, here, |r, item, at| {
            T::read(r, item, at, spec, ctx)
        })
    }

    fn what(_: &Spec) -> String {
        "a list".to_string()
    }
}

/// A field that is one of a fixed set of names (an enum of the solver's), read by its names.
pub trait Named: Copy + 'static {
    /// Every value, in the order the messages list them.
    const ALL: &'static [Self];
    /// Its name in requests and answers.
    fn name(self) -> &'static str;
}

/// The fields each kind of `T` takes, as the spec's `x-variants` gives them to the playground's
/// form (`{"property": "type", "fields": {"step": ["force"], …}}`): the same lists the reader
/// checks a request against ([`takes_only`]).
pub fn variants<T: Named>(takes: fn(T) -> &'static [&'static str]) -> Value {
    let fields: serde_json::Map<String, Value> = T::ALL
        .iter()
        .map(|&kind| (kind.name().to_string(), Value::from(takes(kind).to_vec())))
        .collect();
    serde_json::json!({"property": "type", "fields": fields})
}

/// Reads one of the names of `T`; anything else is recorded, listing them.
pub fn read_named<T: Named>(r: &mut Reader, value: &Value, here: &str) -> Option<T> {
    if let Value::String(s) = value
        && let Some(v) = T::ALL.iter().find(|v| v.name() == s)
    {
        return Some(*v);
    }
    let names: Vec<String> = T::ALL.iter().map(|v| format!("\"{}\"", v.name())).collect();
    let list = match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    let hint = value
        .as_str()
        .and_then(|s| crate::units::closest(s, T::ALL.iter().map(|v| v.name())))
        .map(|s| format!(" (did you mean \"{s}\"?)"))
        .unwrap_or_default();
    r.error(here, format!("expected {list}, got {}{hint}", show(value)));
    None
}

/// What a [`Named`] field is, for messages: "one of linear, log".
pub fn named_what<T: Named>() -> String {
    let names: Vec<&str> = T::ALL.iter().map(|v| v.name()).collect();
    format!("one of {}", names.join(", "))
}

/// The spec's string enum of a set of names (the first as its example), with its description:
/// one named component, so that a generated client has one enum type for it.
pub fn names_schema<T: Named>(all: &[T], description: &str) -> RefOr<Schema> {
    ObjectBuilder::new()
        .schema_type(Type::String)
        .description(Some(description))
        .examples(all.first().map(|v| v.name()))
        .enum_values(Some(all.iter().map(|v| v.name())))
        .into()
}

/// A solver's enum read and documented by its names, which the solver says once (its `ALL`
/// and `as_str`): `impl Named`, `impl Field`, and `$schema`, the spec's string enum of them (a
/// type of the service's: the orphan rule keeps `ToSchema` off the solver's). The service's own
/// sets derive [`Names`] instead.
///
/// ```text
/// solver_names!(/// The windows. WindowName for Window, "scipy's periodic windows: …");
/// ```
#[macro_export]
macro_rules! solver_names {
    ($(#[$doc:meta])* $schema:ident for $t:ty, $description:literal) => {
        impl $crate::api::request::declare::Named for $t {
            const ALL: &'static [$t] = &<$t>::ALL;
            fn name(self) -> &'static str {
                self.as_str()
            }
        }
        $crate::named_field!($t);

        $(#[$doc])*
        pub struct $schema;

        impl utoipa::PartialSchema for $schema {
            fn schema() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
                $crate::api::request::declare::names_schema(
                    <$t as $crate::api::request::declare::Named>::ALL,
                    $description,
                )
            }
        }

        impl utoipa::ToSchema for $schema {
            fn name() -> std::borrow::Cow<'static, str> {
                std::borrow::Cow::Borrowed(stringify!($schema))
            }
        }
    };
}

pub use solver_names;

/// `impl Field` for a [`Named`] type of the solver's (see [`solver_names`]).
#[macro_export]
macro_rules! named_field {
    ($t:ty) => {
        impl $crate::api::request::declare::Field for $t {
            fn read(
                r: &mut $crate::api::request::input::Reader,
                value: &::serde_json::Value,
                here: &str,
                _: &$crate::api::request::declare::Spec,
                _: &$crate::api::ctx::Ctx,
            ) -> Option<Self> {
                $crate::api::request::declare::read_named(r, value, here)
            }

            fn what(_: &$crate::api::request::declare::Spec) -> String {
                $crate::api::request::declare::named_what::<$t>()
            }
        }
    };
}
pub use named_field;

/// A column of a table (times, forces, frequencies…): 1 to the declared limit of quantities
/// of the field's dimension, numbers or strings with a unit (a dimensionless column takes
/// any one unit: a measured record). Declared as `#[field(quantity = TIME, limit =
/// max_table_pairs)]`; [`check_pairs`] then holds two columns together.
///
/// The second member is the unit every item gave, when each is a string with the same unit
/// (`["0.01 g^2/Hz", "0.04 g^2/Hz"]`; identify's CSV route gives its record's cells so when
/// the header names a unit): plots show the values in it, as the request gave them. `None` for
/// numbers, or units that differ.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Column(pub Vec<f64>, pub Option<Unit>);

impl Column {
    /// The values in the unit they were given in (SI when none was), and its name: what a
    /// plot labels them with (`"g²/Hz"`), or `None` for SI.
    pub fn as_given(&self) -> (f64, Option<String>) {
        match &self.1 {
            Some(u) if u.si.is_finite() && u.si > 0.0 => (u.si, Some(pretty_unit(&u.text))),
            _ => (1.0, None),
        }
    }
}

/// A unit as a label prints it: `^2`, `^3` and `^4` as superscripts (`g^2/Hz` → `g²/Hz`).
pub fn pretty_unit(text: &str) -> String {
    text.replace("^2", "²")
        .replace("^3", "³")
        .replace("^4", "⁴")
}

/// The one unit every item of a column gave (each a string, the same unit after the number),
/// with its factor to the column's values (as [`value_of`] reads one of it).
fn common_unit(items: &[Value], dim: Dimension) -> Option<Unit> {
    fn unit_of(item: &Value) -> Option<&str> {
        item.as_str()
            .and_then(|s| crate::units::split_number(s.trim()))
            .map(|(_, unit)| unit.trim())
            .filter(|u| !u.is_empty())
    }
    let first = unit_of(items.first()?)?;
    if !items.iter().all(|item| unit_of(item) == Some(first)) {
        return None;
    }
    let one = format!("1 {first}");
    let q = if dim == Dimension::DIMENSIONLESS {
        Quantity::parse_any(&one)
    } else {
        Quantity::parse(&one, dim)
    }
    .ok()?;
    Some(Unit {
        text: first.to_string(),
        si: value_of(&q, dim),
        dimension: q.dimension(),
    })
}

impl Field for Column {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Column> {
        let most = match spec.limit {
            Some(l) => l(&ctx.limits) as usize,
            None => spec.max_items.unwrap_or(usize::MAX),
        };
        let dim = spec.dimension_in(r);
        let values = read_column(r, Some(value), here, dim, most, spec.record)?;
        if spec.record {
            record_in_range(r, here, &values)?;
        }
        let unit = items_of(r, value).and_then(|items| common_unit(&items, dim));
        Some(Column(values, unit))
    }

    fn what(_: &Spec) -> String {
        "an array of numbers (or strings with a unit)".to_string()
    }
}

/// A column's values at `here` (see [`Column`]): every bad item recorded (the first 20).
fn read_column(
    r: &mut Reader,
    value: Option<&Value>,
    here: &str,
    dim: Dimension,
    max_pairs: usize,
    record: bool,
) -> Option<Vec<f64>> {
    // A record's sample far below the range is read (see `units::sample`).
    let range = |read: Result<f64, crate::units::UnitError>| {
        if record {
            crate::units::sample(read)
        } else {
            read
        }
    };
    let Some(items) = value.and_then(|v| items_of(r, v)) else {
        r.error(
            here,
            "required for a table: an array of numbers (or strings with a unit)",
        );
        return None;
    };
    if items.is_empty() || items.len() > max_pairs {
        r.error(
            here,
            format!("must have 1 to {max_pairs} values, got {}", items.len()),
        );
        return None;
    }
    // The common case, a column of plain numbers, without a pointer made per item (a
    // million-sample record); anything else is read item by item, its errors at their index.
    let plain: Option<Vec<f64>> = items
        .iter()
        .map(|item| {
            let x = item.as_f64()?;
            range(Quantity::from_number(x, dim).map(|q| value_of(&q, dim))).ok()
        })
        .collect();
    if plain.is_some() {
        return plain;
    }
    each(r, &items, here, |r, item, at| {
        let q = match item {
            Value::Number(n) => n
                .as_f64()
                .ok_or(None)
                .and_then(|x| Quantity::from_number(x, dim).map_err(Some)),
            // A column of any one unit (a measured record): its SI value.
            Value::String(s) if dim == Dimension::DIMENSIONLESS => {
                Quantity::parse_any(s).map_err(Some)
            }
            Value::String(s) => Quantity::parse(s, dim).map_err(Some),
            _ => Err(None),
        }
        // A frequency column in Hz, like every frequency the service takes.
        .map(|q| value_of(&q, dim));
        let q = match q {
            Err(Some(e)) => range(Err(e)).map_err(Some),
            other => other,
        };
        match q.map_err(|e| e.map(|e| format!(": {e}"))) {
            Ok(x) => Some(x),
            Err(why) => {
                r.error(
                    at,
                    format!(
                        "expected {} as a number or \"<number> <unit>\", got {}{}",
                        dim.name(),
                        show(item),
                        why.unwrap_or_default()
                    ),
                );
                None
            }
        }
    })
}

/// A record whose values were read one by one ([`crate::units::sample`]) has its scale within
/// the range; else the error is recorded at the record.
fn record_in_range(r: &mut Reader, here: &str, values: &[f64]) -> Option<()> {
    match crate::units::record_scale(values) {
        Ok(_) => Some(()),
        Err(e) => {
            r.error(
                here,
                format!("the record's largest magnitude {e} (every sample is out of range)"),
            );
            None
        }
    }
}

/// Samples of a record whose unit is given once beside them (`record.values` with `unit`):
/// 1 to the declared limit of plain numbers (JSON numbers; in a query, `1,2,3`), each read as a
/// record's sample ([`crate::units::sample`]: at most 1e100, a value far below the range read as
/// given). A string with a unit is refused: the unit is the record's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples(pub Vec<f64>);

impl Field for Samples {
    fn read(r: &mut Reader, value: &Value, here: &str, spec: &Spec, ctx: &Ctx) -> Option<Samples> {
        let most = match spec.limit {
            Some(l) => l(&ctx.limits) as usize,
            None => spec.max_items.unwrap_or(usize::MAX),
        };
        let Some(items) = items_of(r, value) else {
            r.error(
                here,
                format!("expected an array of numbers, got {}", kind(value)),
            );
            return None;
        };
        if items.is_empty() || items.len() > most {
            r.error(
                here,
                format!("must have 1 to {most} values, got {}", items.len()),
            );
            return None;
        }
        // A record's sample far below the range is read (see `units::sample`).
        let number = |item: &Value| {
            let x = item
                .as_f64()
                .or_else(|| item.as_str().and_then(|t| t.trim().parse().ok()))?;
            crate::units::sample(crate::units::computable(x)).ok()
        };
        let plain: Option<Vec<f64>> = items.iter().map(number).collect();
        if let Some(values) = plain {
            record_in_range(r, here, &values)?;
            return Some(Samples(values));
        }
        each(r, &items, here, |r, item, at| {
            let x = number(item);
            if x.is_none() {
                let why = match item.as_f64() {
                    Some(x) => format!(": {}", crate::units::computable(x).err()?),
                    None if item.is_string() => {
                        ": a sample is a plain number, in the record's unit (given once, \
                         beside the values)"
                            .to_string()
                    }
                    None => String::new(),
                };
                r.error(at, format!("expected a number, got {}{why}", show(item)));
            }
            x
        })
        .map(Samples)
    }

    fn what(_: &Spec) -> String {
        "an array of numbers".to_string()
    }
}

/// A unit alone, of any dimension (`"g"`, `"mm/s"`, `"MPa"`, `"N"`; `g` alone is standard
/// gravity): what the plain numbers beside it are in. Its factor to SI and its dimension are
/// read as the value of `"1 <unit>"` would be; at most 32 characters.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// As given (trimmed), for labels.
    pub text: String,
    /// One of it in SI coherent units.
    pub si: f64,
    /// Its dimension.
    pub dimension: Dimension,
}

impl Default for Unit {
    fn default() -> Unit {
        Unit {
            text: String::new(),
            si: 1.0,
            dimension: Dimension::DIMENSIONLESS,
        }
    }
}

impl Field for Unit {
    fn read(r: &mut Reader, value: &Value, here: &str, _: &Spec, _: &Ctx) -> Option<Unit> {
        const LONGEST: usize = 32;
        let Value::String(text) = value else {
            r.error(
                here,
                format!(
                    "expected a unit such as \"g\" or \"mm/s\", got {}",
                    show(value)
                ),
            );
            return None;
        };
        let text = text.trim();
        if text.is_empty() || text.chars().count() > LONGEST {
            r.error(
                here,
                format!(
                    "expected a unit of 1 to {LONGEST} characters, got {}",
                    show(value)
                ),
            );
            return None;
        }
        if text.starts_with(|c: char| c.is_ascii_digit() || c == '.' || c == '-' || c == '+') {
            r.error(
                here,
                format!("expected a unit alone (\"g\", \"mm/s\"), without a number, got {text:?}"),
            );
            return None;
        }
        match Quantity::parse_any(&format!("1 {text}")) {
            Ok(q) => Some(Unit {
                text: text.to_string(),
                si: q.si(),
                dimension: q.dimension(),
            }),
            Err(e) => {
                r.error(here, format!("expected a unit, got {text:?}: {e}"));
                None
            }
        }
    }

    fn what(_: &Spec) -> String {
        "a unit (\"g\", \"mm/s\", \"MPa\")".to_string()
    }
}

/// A list's items: a JSON array, or in a query also `1,2 ms,3`; `None` for anything else.
fn items_of<'v>(r: &Reader, value: &'v Value) -> Option<std::borrow::Cow<'v, [Value]>> {
    match value {
        Value::Array(items) => Some(std::borrow::Cow::Borrowed(items.as_slice())),
        Value::String(text) if r.is_query() => Some(std::borrow::Cow::Owned(
            text.split(',')
                .filter(|t| !t.trim().is_empty())
                .map(crate::api::request::query::scalar_or_text)
                .collect(),
        )),
        _ => None,
    }
}

/// Each item read at its index (`read` records why one is bad): all of them, or `None` once
/// any is bad — after the first 20 bad ones, enough to see the pattern (a 100,000-entry list
/// of errors helps nobody).
fn each<T>(
    r: &mut Reader,
    items: &[Value],
    here: &str,
    mut read: impl FnMut(&mut Reader, &Value, &str) -> Option<T>,
) -> Option<Vec<T>> {
    let mut out = Vec::with_capacity(items.len());
    let mut bad = 0;
    for (i, item) in items.iter().enumerate() {
        match read(r, item, &crate::api::request::pointer::index(here, i)) {
            Some(v) => out.push(v),
            None => {
                bad += 1;
                if bad == 20 {
                    break;
                }
            }
        }
    }
    (bad == 0).then_some(out)
}

/// Two columns of a table at `at` (`times` and `forces`, say) held together: as many values
/// in each, the first not decreasing (a repeated value is a jump). Recorded if not.
pub fn check_pairs(
    r: &mut Reader,
    at: &str,
    (x_name, xs): (&str, &[f64]),
    (name, values): (&str, &[f64]),
) -> bool {
    if xs.len() != values.len() {
        r.error(
            pointer(at, name),
            format!(
                "must have as many values as {x_name} ({}), got {}",
                xs.len(),
                values.len()
            ),
        );
        return false;
    }
    if let Some(i) = xs.windows(2).position(|w| w[1] < w[0]) {
        r.error(
            pointer(&pointer(at, x_name), &(i + 1).to_string()),
            format!(
                "{x_name} must not decrease: {} after {}",
                num(xs[i + 1]),
                num(xs[i])
            ),
        );
        return false;
    }
    true
}

/// Exactly one of `given` (each a key and whether it was given) at `at`: recorded as
/// [`Reader::one_of`] would (none: at `at`; each extra one at its own pointer), for a group
/// that depends on a value read (a torsional system's friction takes `torque`).
pub fn exactly_one(r: &mut Reader, at: &str, given: &[(&str, bool)]) -> bool {
    let keys: Vec<&str> = given.iter().map(|(k, _)| *k).collect();
    let present: Vec<&str> = given.iter().filter(|(_, g)| *g).map(|(k, _)| *k).collect();
    match present.as_slice() {
        [] => {
            r.error(at, format!("give one of: {}", keys.join(", ")));
            false
        }
        [_] => true,
        [first, rest @ ..] => {
            for extra in rest {
                r.error(
                    pointer(at, extra),
                    format!("give only one of {}; {first} is given too", keys.join(", ")),
                );
            }
            false
        }
    }
}

/// The fields of an object whose kind says which it takes (an excitation's `type`): each
/// given one that `kind` does not take is refused, and each it takes that is missing is
/// `missing(key)`; `given` is the object's optional fields (its `given()`), `optional` those
/// of `takes` that may be left out. Whether all was well.
pub fn takes_only(
    r: &mut Reader,
    at: &str,
    (kind, takes, optional): (&str, &[&str], &[&str]),
    given: &[(&str, bool)],
    missing: impl Fn(&str) -> String,
) -> bool {
    let before = r.error_count();
    for (key, given) in given {
        if *given && !takes.contains(key) {
            r.error(
                pointer(at, key),
                format!(
                    "does not apply to type {kind}, which takes: {}",
                    takes.join(", ")
                ),
            );
        } else if !given && takes.contains(key) && !optional.contains(key) {
            r.error(pointer(at, key), missing(key));
        }
    }
    r.error_count() == before
}

/// The JSON Pointer of a field by its keys from the request's top (`Type::KEYS.name`s):
/// `path(&[Request::KEYS.force, Force::KEYS.frequency])` is `/force/frequency`.
pub fn path(keys: &[&str]) -> String {
    keys.iter()
        .fold(String::new(), |at, key| pointer(&at, key).into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn errors(r: Reader) -> Vec<(String, String)> {
        match r.finish() {
            Ok(()) => Vec::new(),
            Err(e) => e
                .problem()
                .errors
                .clone()
                .unwrap_or_default()
                .into_iter()
                .map(|e| (e.pointer, e.detail))
                .collect(),
        }
    }

    const fn bounded(lower: Option<Bound>, upper: Option<Bound>) -> Spec {
        Spec {
            lower,
            upper,
            ..Spec::NONE
        }
    }

    #[test]
    fn a_bound_says_what_it_is_and_what_came() {
        let (open, closed) = (
            |value| Bound {
                value,
                inclusive: false,
            },
            |value| Bound {
                value,
                inclusive: true,
            },
        );
        let cases = [
            (
                bounded(Some(open(0.0)), None),
                0.0,
                "must be greater than 0, got 0",
            ),
            (
                bounded(Some(closed(0.0)), None),
                -1.0,
                "must not be negative, got -1",
            ),
            (
                bounded(Some(closed(0.005)), None),
                0.001,
                "must be at least 0.005, got 0.001",
            ),
            (
                bounded(None, Some(closed(100.0))),
                101.0,
                "must be at most 100, got 101",
            ),
            (
                bounded(None, Some(open(1.0))),
                1.0,
                "must be less than 1, got 1",
            ),
        ];
        for (spec, x, message) in cases {
            let mut r = Reader::new();
            assert!(!spec.check(&mut r, "/x", x));
            assert_eq!(errors(r), [("/x".to_string(), message.to_string())]);
        }
        let mut r = Reader::new();
        let inside = bounded(Some(closed(0.0)), Some(open(1.0)));
        assert!(inside.check(&mut r, "/x", 0.0) && inside.check(&mut r, "/x", 0.5));
        assert!(errors(r).is_empty());
        let noted = Spec {
            note: Some("why"),
            ..bounded(Some(open(0.0)), None)
        };
        let mut r = Reader::new();
        noted.check(&mut r, "/x", -2.0);
        assert_eq!(errors(r)[0].1, "must be greater than 0 (why), got -2");
    }

    #[test]
    fn exactly_one_names_none_or_each_extra() {
        let mut r = Reader::new();
        assert!(exactly_one(&mut r, "/f", &[("a", false), ("b", true)]));
        assert!(!exactly_one(&mut r, "/f", &[("a", false), ("b", false)]));
        assert!(!exactly_one(
            &mut r,
            "/f",
            &[("a", true), ("b", true), ("c", true)]
        ));
        let pointers: Vec<String> = errors(r).into_iter().map(|(p, _)| p).collect();
        assert_eq!(pointers, ["/f", "/f/b", "/f/c"]);
    }

    #[test]
    fn a_path_is_a_json_pointer_with_its_keys_escaped() {
        assert_eq!(path(&["force", "frequency"]), "/force/frequency");
        assert_eq!(path(&["a/b", "c~d"]), "/a~1b/c~0d");
        assert_eq!(path(&[]), "");
    }

    #[test]
    fn a_list_is_held_to_its_length_and_each_item_to_its_spec() {
        let ctx = Ctx::new(
            &crate::api::config::Limits::default(),
            std::time::Duration::from_secs(1),
            std::time::Duration::from_secs(1),
        );
        let spec = Spec {
            min_items: Some(1),
            max_items: Some(2),
            ..bounded(
                Some(Bound {
                    value: 0.0,
                    inclusive: true,
                }),
                None,
            )
        };
        let mut r = Reader::new();
        let ok: Option<Vec<f64>> =
            Field::read(&mut r, &serde_json::json!([1, 2]), "/l", &spec, &ctx);
        assert_eq!(ok, Some(vec![1.0, 2.0]));
        let long: Option<Vec<f64>> =
            Field::read(&mut r, &serde_json::json!([1, 2, 3]), "/l", &spec, &ctx);
        let negative: Option<Vec<f64>> =
            Field::read(&mut r, &serde_json::json!([1, -1]), "/l", &spec, &ctx);
        assert!(long.is_none() && negative.is_none());
        assert_eq!(
            errors(r),
            [
                (
                    "/l".to_string(),
                    "must have 1 to 2 values, got 3".to_string()
                ),
                (
                    "/l/1".to_string(),
                    "must not be negative, got -1".to_string()
                ),
            ]
        );
    }
}
