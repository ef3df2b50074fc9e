//! Reading requests: a field reader that collects every error (the body extractor is
//! [`crate::api::request::body`]).
//!
//! Requests are read from a `serde_json::Value` rather than deserialized straight into
//! structs, so that one request can report *all* its invalid fields (each with a JSON Pointer),
//! name unknown fields with a suggestion, and read every quantity against the dimension of its
//! field. The requests' types are declared once with `#[request]` (see
//! [`crate::api::request::declare`]), which reads their fields through this reader; the few
//! objects still read by hand (the system, a batch) take their known field names from their
//! documented structs ([`crate::api::request::schema::schema_fields`]), so the docs and the unknown-field check cannot drift.

use crate::api::request::pointer::pointer;
use crate::api::request::query::scalar_or_text;
use crate::api::response::error::{ApiError, FieldError};
use crate::api::response::numbers::article;
use crate::units::{Dimension, Quantity, closest, num};
use serde_json::{Map, Value};

/// Whether `key` is given: present and not `null` (a `null` field counts as left out).
pub fn present(map: &Map<String, Value>, key: &str) -> bool {
    map.get(key).is_some_and(|v| !v.is_null())
}

/// A given value as a quantity of `dimension` (a number in SI, or `"<number> <unit>"`), or why
/// not.
fn quantity_of(value: &Value, dimension: Dimension) -> Result<Quantity, String> {
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(x) => Quantity::from_number(x, dimension).map_err(|e| e.to_string()),
            None => Err(format!("must be a finite number, got {n}")),
        },
        Value::String(s) => Quantity::parse(s, dimension).map_err(|e| e.to_string()),
        other => Err(format!(
            "expected {} as a number or a string \"<number> <unit>\" ({}), got {}",
            dimension_phrase(dimension),
            dimension.example_units(),
            kind(other)
        )),
    }
}

/// The kind of a JSON value, for messages.
pub fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// An error that has been recorded in the [`Reader`] already.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Recorded;

/// Reads fields out of a request, collecting one error per invalid field.
#[derive(Debug, Default)]
pub struct Reader {
    errors: Vec<FieldError>,
    /// Reading a GET's query: each error names its query parameter too, and a list may be
    /// given comma-separated.
    query: bool,
    /// The request's system is torsional: declared fields of a load or a displacement take
    /// its torsional dimension (see [`crate::api::request::declare::Spec::torsional`]). Set
    /// when the reader is made, from the body ([`Reader::of_system`]).
    torsional: bool,
    /// How deep the field being read is nested within itself (see
    /// [`crate::api::request::declare::Spec::max_depth`]).
    depth: usize,
}

impl Reader {
    /// A reader with no errors yet.
    pub fn new() -> Self {
        Reader::default()
    }

    /// A reader of a request that came as a GET query (see [`crate::api::request::query`]).
    pub fn for_query() -> Self {
        Reader {
            query: true,
            ..Reader::default()
        }
    }

    /// The number of errors recorded so far.
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }

    /// Whether the request came as a GET query.
    pub fn is_query(&self) -> bool {
        self.query
    }

    /// Whether the request's system is torsional.
    pub fn torsional(&self) -> bool {
        self.torsional
    }

    /// How deep the field being read is nested within itself.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Sets how deep the field being read is nested.
    pub fn set_depth(&mut self, depth: usize) {
        self.depth = depth;
    }

    /// The reader of a request whose system is torsional or not, as the body says before any
    /// field is read (`inputs::system::is_torsional`): no field's reading depends on the
    /// order of the fields.
    pub fn of_system(self, torsional: bool) -> Self {
        Reader { torsional, ..self }
    }

    /// Records an error at `pointer` (and, for a query, the parameter that carried it).
    pub fn error(&mut self, pointer: impl Into<String>, detail: impl Into<String>) {
        let pointer = pointer.into();
        let parameter = Some(crate::api::response::error::parameter_of(&pointer))
            .filter(|p| self.query && !p.is_empty());
        self.errors.push(FieldError {
            pointer,
            detail: detail.into(),
            parameter,
        });
    }

    /// Records the error and gives `None`: `return r.refused(here, why)` in a request's
    /// `validate` that makes its domain type.
    pub fn refused<T>(
        &mut self,
        pointer: impl Into<String>,
        detail: impl Into<String>,
    ) -> Option<T> {
        self.error(pointer, detail);
        None
    }

    /// `map[key]` as a list: a JSON array, or in a query also `1,2 ms,3` (absent: `None`).
    pub fn list<'v>(
        &self,
        map: &'v Map<String, Value>,
        key: &str,
    ) -> Option<std::borrow::Cow<'v, [Value]>> {
        match map.get(key)? {
            Value::Array(items) => Some(std::borrow::Cow::Borrowed(items.as_slice())),
            Value::String(text) if self.query => Some(std::borrow::Cow::Owned(
                text.split(',')
                    .filter(|t| !t.trim().is_empty())
                    .map(scalar_or_text)
                    .collect(),
            )),
            _ => None,
        }
    }

    /// Records the field errors of a refusal found while reading (a solver's, say).
    pub fn refuse(&mut self, refusal: ApiError) {
        let problem = refusal.problem();
        match &problem.errors {
            Some(errors) => {
                for e in errors {
                    self.error(e.pointer.clone(), e.detail.clone());
                }
            }
            None => self.error("", problem.detail.clone()),
        }
    }

    /// Whether any error has been recorded.
    pub fn has_errors(&self) -> bool {
        !self.errors.is_empty()
    }

    /// `Ok` when every field was valid, else a 422 listing every invalid field.
    pub fn finish(self) -> Result<(), ApiError> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(ApiError::validation(self.errors))
        }
    }

    /// `value` as an object whose keys are all in `known`; unknown keys are errors, each with
    /// the closest known name as a suggestion.
    pub fn object<'v, K: AsRef<str>>(
        &mut self,
        value: &'v Value,
        at: &str,
        known: &[K],
    ) -> Option<&'v Map<String, Value>> {
        let Value::Object(map) = value else {
            self.error(at, format!("expected a JSON object, got {}", kind(value)));
            return None;
        };
        for key in map.keys() {
            if !known.iter().any(|k| k.as_ref() == key) {
                let mut detail = format!("unknown field \"{key}\"");
                if let Some(s) = closest(key, known.iter().map(AsRef::as_ref)) {
                    detail.push_str(&format!(" (did you mean \"{s}\"?)"));
                }
                let names: Vec<&str> = known.iter().map(AsRef::as_ref).collect();
                detail.push_str(&format!("; expected one of: {}", names.join(", ")));
                self.error(pointer(at, key), detail);
            }
        }
        Some(map)
    }

    /// An optional nested object (absent or `null` is `None`).
    pub fn child<'v>(
        &mut self,
        map: &'v Map<String, Value>,
        at: &str,
        key: &str,
        known: &[&str],
    ) -> Option<&'v Map<String, Value>> {
        match map.get(key) {
            None | Some(Value::Null) => None,
            Some(v) => self.object(v, &pointer(at, key), known),
        }
    }

    /// An optional quantity of `dimension`: a number (SI; Hz for a frequency) or
    /// `"<number> <unit>"`. Absent or `null` is `None`; an invalid one is recorded.
    pub fn quantity(
        &mut self,
        map: &Map<String, Value>,
        at: &str,
        key: &str,
        dimension: Dimension,
    ) -> Option<Quantity> {
        let value = map.get(key)?;
        if value.is_null() {
            return None;
        }
        // The pointer is built only for an error (nearly every field read is valid).
        quantity_of(value, dimension)
            .map_err(|e| self.error(pointer(at, key), e))
            .ok()
    }

    /// A given (non-null) value read as a quantity of `dimension` (see [`Reader::quantity`]).
    pub fn quantity_value(
        &mut self,
        value: &Value,
        here: &str,
        dimension: Dimension,
    ) -> Option<Quantity> {
        quantity_of(value, dimension)
            .map_err(|e| self.error(here, e))
            .ok()
    }

    /// An optional angular velocity, rad/s: a number is rad/s (not Hz, unlike a frequency
    /// field); a string takes any frequency unit ("3000 rpm", "2 rad/s", "10 deg/s").
    pub fn angular_velocity(
        &mut self,
        map: &Map<String, Value>,
        at: &str,
        key: &str,
    ) -> Option<f64> {
        match map.get(key) {
            None | Some(Value::Null) => None,
            Some(value) => self.angular_velocity_value(value, &pointer(at, key)),
        }
    }

    /// A given value read as an angular velocity (see [`Reader::angular_velocity`]).
    pub fn angular_velocity_value(&mut self, value: &Value, here: &str) -> Option<f64> {
        match value {
            Value::Number(n) => match n.as_f64() {
                Some(x) => self.computable(here, x),
                None => {
                    self.error(here, format!("must be a finite number, got {n}"));
                    None
                }
            },
            _ => self
                .quantity_value(value, here, Dimension::FREQUENCY)
                .map(|q| q.si()),
        }
    }

    /// An optional whole number in `[min, max]`.
    pub fn count(
        &mut self,
        map: &Map<String, Value>,
        at: &str,
        key: &str,
        min: u64,
        max: u64,
    ) -> Option<u64> {
        let value = map.get(key).filter(|v| !v.is_null())?;
        self.count_value(value, &pointer(at, key), min, max)
    }

    /// A given value read as a whole number in `[min, max]` (see [`Reader::count`]).
    pub fn count_value(&mut self, value: &Value, here: &str, min: u64, max: u64) -> Option<u64> {
        let n = match value {
            Value::Number(n) => n.as_u64().or_else(|| {
                n.as_f64()
                    .filter(|f| f.fract() == 0.0 && *f >= 0.0 && *f <= 9e15)
                    .map(|f| f as u64)
            }),
            Value::String(s) => s.trim().parse::<u64>().ok(),
            _ => None,
        };
        match n {
            Some(n) if (min..=max).contains(&n) => Some(n),
            Some(n) => {
                self.error(here, format!("must be from {min} to {max}, got {n}"));
                None
            }
            None => {
                self.error(
                    here,
                    format!(
                        "expected a whole number from {min} to {max}, got {}",
                        show(value)
                    ),
                );
                None
            }
        }
    }

    /// Exactly one of `keys` given in `map`: its name. None given is an error at `at`; each
    /// extra one is an error at its own pointer.
    pub fn one_of<'k>(
        &mut self,
        map: &Map<String, Value>,
        at: &str,
        keys: &[&'k str],
    ) -> Option<&'k str> {
        let mut given = keys.iter().copied().filter(|k| present(map, k)).peekable();
        let Some(first) = given.next() else {
            self.error(at, format!("give one of: {}", keys.join(", ")));
            return None;
        };
        if given.peek().is_none() {
            return Some(first);
        }
        for extra in given {
            self.error(
                pointer(at, extra),
                format!("give only one of {}; {first} is given too", keys.join(", ")),
            );
        }
        None
    }

    /// At most one of `keys` given: its name, `Ok(None)` for none; `Err` (recorded at each
    /// extra one's pointer) for more.
    pub fn at_most_one<'k>(
        &mut self,
        map: &Map<String, Value>,
        at: &str,
        keys: &[&'k str],
    ) -> Result<Option<&'k str>, Recorded> {
        if keys.iter().any(|k| present(map, k)) {
            self.one_of(map, at, keys).map(Some).ok_or(Recorded)
        } else {
            Ok(None)
        }
    }

    /// Checks a rule on an already-read value, recording `detail` (with the value) if broken.
    pub fn check(&mut self, at: &str, ok: bool, rule: &str, got: f64) -> bool {
        if !ok {
            self.error(at, format!("{rule}, got {}", num(got)));
        }
        ok
    }

    /// [`Reader::check`] of the field `key` of the object at `at`, its pointer built only for
    /// an error.
    pub fn check_field(&mut self, at: &str, key: &str, ok: bool, rule: &str, got: f64) -> bool {
        if !ok {
            self.error(pointer(at, key), format!("{rule}, got {}", num(got)));
        }
        ok
    }

    /// A bare number read at `at` outside [`Reader::quantity`]: kept when computable (see
    /// [`crate::units::computable`], the one rule for every number a request gives), else
    /// recorded.
    pub fn computable(&mut self, at: impl Into<String>, x: f64) -> Option<f64> {
        match crate::units::computable(x) {
            Ok(x) => Some(x),
            Err(e) => {
                self.error(at, e.to_string());
                None
            }
        }
    }

    /// An angle in degrees read at `at`: kept when within ±[`MAX_DEGREES`] (beyond, one step
    /// between doubles exceeds a degree long before 1e16), else recorded.
    pub fn degrees(&mut self, at: impl Into<String>, deg: f64) -> Option<f64> {
        if deg.abs() <= MAX_DEGREES {
            Some(deg)
        } else {
            self.error(
                at,
                format!(
                    "must be an angle of at most {} degrees in magnitude, got {} deg: reduce \
                     it modulo 360",
                    num(MAX_DEGREES),
                    num(deg)
                ),
            );
            None
        }
    }
}

/// The largest angle, in degrees, a request may give (phases, trial-mass angles).
pub const MAX_DEGREES: f64 = 1e6;

/// A JSON value shown in a message: strings quoted, others as JSON.
pub fn show(value: &Value) -> String {
    let text = value.to_string();
    if text.len() > 80 {
        format!("{}…", &text[..text.floor_char_boundary(80)])
    } else {
        text
    }
}

fn dimension_phrase(d: Dimension) -> String {
    format!("{} {}", article(d.name()), d.name())
}
