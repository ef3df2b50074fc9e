//! The dimension sweep: physics does not depend on the units it is written in. Change the base
//! units (mass × M, length × L, time × T) and every input changes by its dimension, every
//! output by its own: an oracle for every analysis at once, with no reference solution.
//!
//! Each analysis of `ANALYSES` is asked its spec example, then the same example in other unit
//! systems: every numeric input scaled by its `x-dimension` (the spec's exponents of kg, m and
//! s, or what the spec says decides them: the value's own unit, another field's unit, the
//! parameter varied). Every number of the answer must then be the example's answer times the
//! factor its `x-unit` predicts, to 1e-9 of the largest value of its kind (each array's
//! scale), strings of a closed set and booleans unchanged, `null` where `null` was. Where the
//! prediction leaves the range of doubles, the answer may be a 422 naming a field (or the
//! result that left the range), or `null` for that value; nowhere else.
//!
//! An analysis that reads an absolute standard (ISO zones in mm/s, IEC band centres in Hz, a
//! grade in mm/s) says which base units it follows (`x-scales` on its operation, with why),
//! and is held on those axes only.
//!
//! - `cargo test`: the factor-2 probes (which hold every `x-unit` to what the answer does at
//!   an ordinary scale) and four unit systems up to 10^±30, in-process.
//! - `DIMENSIONS=full`: fifteen unit systems up to 10^±45 per base unit (`.ci/run`, against
//!   the release server with `DIMENSIONS_BASE`).
//!
//! Unit systems whose scaled inputs leave the range every request is held to (1e±100 in SI)
//! are skipped for that analysis; the sweep says how many were run.

use crate::helpers::spawn_app;
use serde_json::{Map, Value};
use std::collections::HashMap;
use vibration_api::units::Quantity;

/// Exponents of mass, length and time.
type Dims = [f64; 3];

/// A unit system: the factors of kg, m and s (a value of dimension M^a·L^b·T^c is multiplied
/// by M^a·L^b·T^c).
type System = [f64; 3];

/// The probes: one base unit doubled at a time.
const PROBES: [System; 3] = [[2.0, 1.0, 1.0], [1.0, 2.0, 1.0], [1.0, 1.0, 2.0]];

/// What `cargo test` runs besides the probes.
const SUBSET: [System; 4] = [
    [1e30, 1.0, 1.0],
    [1.0, 1e-30, 1.0],
    [1.0, 1.0, 1e30],
    [1e-15, 1e20, 1e-25],
];

/// The full sweep: each base unit alone at 10^±15 and 10^±45, and three mixed systems.
const FULL: [System; 15] = [
    [1e15, 1.0, 1.0],
    [1e-15, 1.0, 1.0],
    [1.0, 1e15, 1.0],
    [1.0, 1e-15, 1.0],
    [1.0, 1.0, 1e15],
    [1.0, 1.0, 1e-15],
    [1e45, 1.0, 1.0],
    [1e-45, 1.0, 1.0],
    [1.0, 1e45, 1.0],
    [1.0, 1e-45, 1.0],
    [1.0, 1.0, 1e45],
    [1.0, 1.0, 1e-45],
    [1e30, 1e-30, 1e15],
    [1e-20, 1e40, 1e-10],
    [1e10, 1e-45, 1e30],
];

/// The relative agreement asked of every value (of its kind's scale).
const TOLERANCE: f64 = 1e-9;

/// Beyond these magnitudes a predicted value may be refused or `null` (the doubles' range,
/// less the room a computation needs around its result).
const REPRESENTABLE: (f64, f64) = (1e-300, 1e300);

/// The range every input is held to (`units::computable`, in SI), less a margin for the
/// factor of 2π between Hz and rad/s.
const INPUT_RANGE: (f64, f64) = (1e-95, 1e95);

fn factor(system: &System, d: &Dims) -> f64 {
    system[0].powf(d[0]) * system[1].powf(d[1]) * system[2].powf(d[2])
}

fn dims_of(value: &Value) -> Option<Dims> {
    let map = value.as_object()?;
    let get = |k: &str| map.get(k).and_then(Value::as_f64).unwrap_or(0.0);
    Some([get("M"), get("L"), get("T")])
}

/// The dimension of a unit as the service reads it (`"g"` alone is standard gravity).
fn unit_dims(unit: &str) -> Option<Dims> {
    let q = Quantity::parse_any(&format!("1 {unit}")).ok()?;
    let [m, l, t, _] = q.dimension().exponents();
    Some([f64::from(m), f64::from(l), f64::from(t)])
}

/// The unit part of `"<number> <unit>"`.
fn unit_of(text: &str) -> Option<&str> {
    let (n, unit) = text.trim().split_once(' ')?;
    n.parse::<f64>().ok()?;
    Some(unit.trim())
}

/// The spec, with its references resolved as a schema is walked.
struct Spec<'a>(&'a Value);

impl<'a> Spec<'a> {
    fn resolve(&self, mut node: &'a Value) -> &'a Value {
        for _ in 0..32 {
            match node.get("$ref").and_then(Value::as_str) {
                Some(r) => {
                    let name = r.rsplit('/').next().unwrap_or("");
                    node = &self.0["components"]["schemas"][name];
                }
                None => return node,
            }
        }
        node
    }

    /// A schema's alternatives (`oneOf`, `anyOf`, `allOf` flattened), each resolved.
    fn alternatives(&self, node: &'a Value) -> Vec<&'a Value> {
        let node = self.resolve(node);
        let mut out = vec![node];
        for key in ["oneOf", "anyOf", "allOf"] {
            for item in node
                .get(key)
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                out.extend(self.alternatives(item));
            }
        }
        out
    }

    fn property(&self, node: &'a Value, key: &str) -> Option<&'a Value> {
        self.alternatives(node)
            .into_iter()
            .find_map(|a| a.get("properties")?.get(key))
    }

    fn items(&self, node: &'a Value) -> Option<&'a Value> {
        self.alternatives(node)
            .into_iter()
            .find_map(|a| a.get("items"))
    }

    /// An extension of the node or of one of its alternatives.
    fn extension(&self, node: &'a Value, key: &str) -> Option<&'a Value> {
        node.get(key)
            .or_else(|| self.alternatives(node).into_iter().find_map(|a| a.get(key)))
    }

    /// Whether values of the node are names of a closed set.
    fn closed_set(&self, node: &'a Value) -> bool {
        self.alternatives(node)
            .iter()
            .any(|a| a.get("enum").is_some() || a.get("const").is_some())
    }
}

/// A request's quantities, each with how it scales: found by walking the example beside its
/// schema.
struct Input {
    path: Vec<Step>,
    dims: Dims,
}

#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn get_path<'v>(value: &'v Value, path: &[Step]) -> &'v Value {
    path.iter().fold(value, |v, s| match s {
        Step::Key(k) => &v[k.as_str()],
        Step::Index(i) => &v[*i],
    })
}

fn set_path(value: &mut Value, path: &[Step], to: Value) {
    let mut at = value;
    for s in path {
        at = match s {
            Step::Key(k) => &mut at[k.as_str()],
            Step::Index(i) => &mut at[*i],
        };
    }
    *at = to;
}

fn shown(path: &[Step]) -> String {
    path.iter()
        .map(|s| match s {
            Step::Key(k) => format!("/{k}"),
            Step::Index(i) => format!("/{i}"),
        })
        .collect()
}

/// Whether the request describes a torsional system.
fn torsional(request: &Value) -> bool {
    let s = &request["system"];
    [
        "moment_of_inertia",
        "torsional_stiffness",
        "torsional_damping",
    ]
    .iter()
    .any(|k| !s[*k].is_null())
}

/// The dimension an `x-dimension` gives the value `leaf` of `request`.
fn resolve_dimension(x: &Value, leaf: &Value, request: &Value) -> Result<Dims, String> {
    match x {
        Value::String(s) if s == "unit" => match leaf {
            Value::String(text) => match unit_of(text) {
                Some(unit) => unit_dims(unit).ok_or(format!("unit {unit:?} not read")),
                None => Ok([0.0; 3]),
            },
            _ => Ok([0.0; 3]),
        },
        Value::Object(map) if map.contains_key("unit_of") => {
            let at = map["unit_of"].as_str().unwrap_or("");
            let unit = request
                .pointer(at)
                .and_then(Value::as_str)
                .or_else(|| map.get("default").and_then(Value::as_str))
                .ok_or(format!("no unit at {at}"))?;
            unit_dims(unit).ok_or(format!("unit {unit:?} not read"))
        }
        Value::Object(map) if map.contains_key("by") => {
            let at = map["by"].as_str().unwrap_or("");
            let name = request
                .pointer(at)
                .and_then(Value::as_str)
                .ok_or(format!("no name at {at}"))?;
            dims_of(&map["values"][name]).ok_or(format!("no dimension for {name:?}"))
        }
        other => dims_of(other).ok_or(format!("an x-dimension not understood: {other}")),
    }
}

/// Every numeric leaf of `example` with its dimension (an error names a leaf whose schema
/// says none, or what it says that cannot be read).
fn inputs(
    spec: &Spec,
    schema: &Value,
    example: &Value,
    request: &Value,
    path: &mut Vec<Step>,
    out: &mut Vec<Input>,
    errors: &mut Vec<String>,
) {
    let torsional = torsional(request);
    let x = |node: &Value| -> Option<Value> {
        let key = if torsional && spec.extension(node, "x-dimension-torsional").is_some() {
            "x-dimension-torsional"
        } else {
            "x-dimension"
        };
        spec.extension(node, key).cloned()
    };
    match example {
        Value::Object(map) => {
            for (k, v) in map {
                path.push(Step::Key(k.clone()));
                match spec.property(schema, k) {
                    Some(p) => inputs(spec, p, v, request, path, out, errors),
                    None => errors.push(format!("{}: not in the schema", shown(path))),
                }
                path.pop();
            }
        }
        Value::Array(items) => {
            // A column's dimension is on the array; a list of objects', on its items.
            let own = x(schema);
            let item_schema = spec.items(schema);
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                match (&own, item_schema) {
                    (Some(d), _) if !v.is_object() && !v.is_array() => {
                        leaf(d, v, request, path, out, errors)
                    }
                    (_, Some(s)) => inputs(spec, s, v, request, path, out, errors),
                    (None, None) => {}
                    (Some(_), None) => {}
                }
                path.pop();
            }
        }
        Value::Number(_) | Value::String(_) => {
            let numeric =
                example.is_number() || example.as_str().is_some_and(|s| unit_of(s).is_some());
            if !numeric {
                return;
            }
            match x(schema) {
                Some(d) => leaf(&d, example, request, path, out, errors),
                // A count or a ratio: the spec gives it no dimension.
                None => out.push(Input {
                    path: path.clone(),
                    dims: [0.0; 3],
                }),
            }
        }
        _ => {}
    }
}

fn leaf(
    x: &Value,
    value: &Value,
    request: &Value,
    path: &[Step],
    out: &mut Vec<Input>,
    errors: &mut Vec<String>,
) {
    match resolve_dimension(x, value, request) {
        Ok(dims) => out.push(Input {
            path: path.to_vec(),
            dims,
        }),
        Err(why) => errors.push(format!("{}: {why}", shown(path))),
    }
}

/// The example in the unit system, or `None` when a scaled input leaves the range the service
/// holds inputs to.
fn scaled(example: &Value, inputs: &[Input], system: &System) -> Option<Value> {
    let mut out = example.clone();
    for input in inputs {
        let f = factor(system, &input.dims);
        if f == 1.0 {
            continue;
        }
        let (number, unit) = match get_path(example, &input.path) {
            Value::Number(n) => (n.as_f64()?, None),
            Value::String(s) => {
                let unit = unit_of(s)?;
                let n: f64 = s.trim().split_once(' ')?.0.parse().ok()?;
                (n, Some(unit.to_string()))
            }
            _ => continue,
        };
        let x = number * f;
        // The SI magnitude, for the range: a unit's factor to SI times the number.
        let si = match &unit {
            Some(u) => Quantity::parse_any(&format!("1 {u}")).ok()?.si().abs() * x.abs(),
            None => x.abs(),
        };
        if si != 0.0 && !(INPUT_RANGE.0..=INPUT_RANGE.1).contains(&si) {
            return None;
        }
        let written = match unit {
            Some(u) => Value::from(format!("{} {u}", Value::from(x))),
            None => Value::from(x),
        };
        set_path(&mut out, &input.path, written);
    }
    Some(out)
}

/// What a template of an `x-unit` is read against: the request (and its quantities with their
/// dimensions) and the answer.
#[derive(Clone, Copy)]
struct Context<'a> {
    request: &'a Value,
    answer: &'a Value,
    inputs: &'a [Input],
}

/// How an `x-unit` changes a value: multiplied by a factor of the base units (exponents), or,
/// for a level in dB, shifted by 20·log10 of the factor of its reference's unit.
#[derive(Debug, Clone, Copy)]
enum Scaling {
    Times(Dims),
    Decibels(Dims),
    /// log₁₀ of a quantity of these dimensions: shifted by log₁₀ of its factor.
    Log10(Dims),
}

/// Reads an `x-unit`: a product of symbols with integer (or templated) powers, `/` dividing
/// by the term after it, `1` a pure number, `{/pointer}` the SI unit of the quantity the
/// request gives there (a number there is itself, as a power), `{/pointer|given}` the unit as
/// given, `{name}` the unit the answer's own field names; `dB re <number> <unit>` a level.
fn read_unit(text: &str, cx: Context) -> Result<Scaling, String> {
    if let Some(rest) = text.strip_prefix("dB re ") {
        let unit = unit_of(rest).ok_or(format!("a level's reference {rest:?}"))?;
        return Ok(Scaling::Decibels(read_product(unit, cx)?));
    }
    if let Some(inner) = text
        .strip_prefix("log10(")
        .and_then(|t| t.strip_suffix(')'))
    {
        return Ok(Scaling::Log10(read_product(inner, cx)?));
    }
    Ok(Scaling::Times(read_product(text, cx)?))
}

/// The value of a template `{…}`: a dimension, or a number (a power).
enum Template {
    Dims(Dims),
    Number(f64),
}

/// A template's value: as a power, the number the request gives there; as a unit, the
/// dimension of the request's quantity there (its `x-dimension`; of the first one inside a
/// list or an object), or of the unit it names, or of the unit the answer's field names.
fn template(inner: &str, power: bool, cx: Context) -> Result<Template, String> {
    let at = inner.split('|').next().unwrap_or("");
    if !at.starts_with('/') {
        // The unit an answer's field names (`null`: bare numbers, a pure number).
        return match &cx.answer[at] {
            Value::Null => Ok(Template::Dims([0.0; 3])),
            Value::String(unit) => unit_dims(unit)
                .map(Template::Dims)
                .ok_or(format!("unit {unit:?}")),
            _ => Err(format!("no answer field {at}")),
        };
    }
    let value = cx
        .request
        .pointer(at)
        .ok_or(format!("no request field {at}"))?;
    if power {
        return value
            .as_f64()
            .map(Template::Number)
            .ok_or(format!("a power that is not a number at {at}"));
    }
    if let Some(input) = cx.inputs.iter().find(|i| shown(&i.path).starts_with(at)) {
        return Ok(Template::Dims(input.dims));
    }
    match value.as_str() {
        Some(unit) => unit_dims(unit)
            .map(Template::Dims)
            .ok_or(format!("unit {unit:?}")),
        None => Err(format!("no quantity at {at}")),
    }
}

fn read_product(text: &str, cx: Context) -> Result<Dims, String> {
    let mut total = [0.0; 3];
    let mut sign = 1.0;
    let mut rest = text.trim();
    while !rest.is_empty() {
        // A term: a symbol or a template, then an optional power.
        let (base, after) = if let Some(r) = rest.strip_prefix('{') {
            let end = r.find('}').ok_or(format!("an open template in {text:?}"))?;
            (&rest[..end + 2], &r[end + 1..])
        } else {
            let end = rest.find(['*', '/', '^']).unwrap_or(rest.len());
            (&rest[..end], &rest[end..])
        };
        let mut power = 1.0;
        let mut after = after;
        if let Some(p) = after.strip_prefix('^') {
            if let Some(r) = p.strip_prefix('{') {
                let end = r.find('}').ok_or(format!("an open template in {text:?}"))?;
                power = match template(&r[..end], true, cx)? {
                    Template::Number(n) => n,
                    Template::Dims(_) => return Err(format!("a power that is a unit: {text:?}")),
                };
                after = &r[end + 1..];
            } else {
                let end = p.find(['*', '/']).unwrap_or(p.len());
                power = p[..end]
                    .parse()
                    .map_err(|_| format!("a power in {text:?}"))?;
                after = &p[end..];
            }
        }
        let dims = if let Some(inner) = base.strip_prefix('{').and_then(|b| b.strip_suffix('}')) {
            match template(inner, false, cx)? {
                Template::Dims(d) => d,
                Template::Number(_) => return Err(format!("a number as a unit: {text:?}")),
            }
        } else if base == "1" {
            [0.0; 3]
        } else if base == "g" {
            // In a product, `g` is the gram (`g*mm`); standard gravity is `gn`.
            [1.0, 0.0, 0.0]
        } else {
            unit_dims(base).ok_or(format!("the symbol {base:?} of {text:?}"))?
        };
        for (t, d) in total.iter_mut().zip(dims) {
            *t += sign * power * d;
        }
        match after.chars().next() {
            Some('*') => sign = 1.0,
            Some('/') => sign = -1.0,
            None => {}
            Some(c) => return Err(format!("{c:?} in {text:?}")),
        }
        rest = after.get(1..).unwrap_or("").trim_start();
    }
    Ok(total)
}

/// One numeric value of an answer: its path, its value, how it scales.
struct Output {
    path: Vec<Step>,
    value: Option<f64>,
    scaling: Option<Scaling>,
}

/// Every leaf of an answer beside its schema: numbers with their `x-unit`, and the strings of
/// a closed set and booleans (which must not change).
fn outputs(
    spec: &Spec,
    schema: Option<&Value>,
    answer: &Value,
    context: Context,
    path: &mut Vec<Step>,
    numbers: &mut Vec<Output>,
    fixed: &mut Vec<(Vec<Step>, Value)>,
) {
    let unit = |node: Option<&Value>| -> Option<String> {
        let node = node?;
        let key =
            if torsional(context.request) && spec.extension(node, "x-unit-torsional").is_some() {
                "x-unit-torsional"
            } else {
                "x-unit"
            };
        spec.extension(node, key)?.as_str().map(str::to_string)
    };
    match answer {
        Value::Object(map) => {
            for (k, v) in map {
                path.push(Step::Key(k.clone()));
                let s = schema.and_then(|s| spec.property(s, k));
                outputs(spec, s, v, context, path, numbers, fixed);
                path.pop();
            }
        }
        Value::Array(items) => {
            let item = schema.and_then(|s| spec.items(s));
            fixed.push((path.clone(), Value::from(items.len())));
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                outputs(spec, item, v, context, path, numbers, fixed);
                path.pop();
            }
        }
        Value::Number(n) => numbers.push(Output {
            path: path.clone(),
            value: n.as_f64(),
            scaling: unit(schema).and_then(|u| read_unit(&u, context).ok()),
        }),
        Value::Null => {
            // A value that may be a number: null must stay null, but for a prediction that
            // leaves the doubles (checked with the number).
            if unit(schema).is_some() {
                numbers.push(Output {
                    path: path.clone(),
                    value: None,
                    scaling: unit(schema).and_then(|u| read_unit(&u, context).ok()),
                });
            } else {
                fixed.push((path.clone(), Value::Null));
            }
        }
        Value::Bool(_) => fixed.push((path.clone(), answer.clone())),
        Value::String(_) => {
            if schema.is_some_and(|s| spec.closed_set(s)) {
                fixed.push((path.clone(), answer.clone()));
            }
        }
    }
}

/// The path with its indices left out: what values of one kind share (an array's scale).
fn kind(path: &[Step]) -> String {
    path.iter()
        .map(|s| match s {
            Step::Key(k) => format!("/{k}"),
            Step::Index(_) => "/*".to_string(),
        })
        .collect()
}

/// What one unit system did to one analysis.
enum Verdict {
    Held,
    Refused,
    Skipped,
}

struct Sweep {
    base: String,
    client: reqwest::Client,
    failures: Vec<String>,
}

impl Sweep {
    async fn post(&self, analysis: &str, body: &Value) -> (u16, Value) {
        let response = self
            .client
            .post(format!("{}/v1/{analysis}", self.base))
            .json(body)
            .send()
            .await
            .unwrap();
        let status = response.status().as_u16();
        let text = response.text().await.unwrap();
        (
            status,
            serde_json::from_str(&text).unwrap_or(Value::String(text)),
        )
    }

    /// The example's answer in `system`, against the prediction from `answer` at scale 1.
    #[allow(clippy::too_many_arguments)]
    async fn check(
        &mut self,
        spec: &Spec<'_>,
        analysis: &str,
        answer_schema: &Value,
        example: &Value,
        inputs: &[Input],
        base: &Value,
        system: &System,
    ) -> Verdict {
        let Some(request) = scaled(example, inputs, system) else {
            return Verdict::Skipped;
        };
        let what = format!(
            "/v1/{analysis} in kg × {:e}, m × {:e}, s × {:e}",
            system[0], system[1], system[2]
        );
        let (mut base_numbers, mut base_fixed) = (Vec::new(), Vec::new());
        outputs(
            spec,
            Some(answer_schema),
            base,
            Context {
                request: example,
                answer: base,
                inputs,
            },
            &mut Vec::new(),
            &mut base_numbers,
            &mut base_fixed,
        );
        // Each value's prediction, and whether it stays within the doubles.
        let predicted: Vec<(Vec<Step>, Option<f64>, bool)> = base_numbers
            .iter()
            .map(|o| {
                let p = match (o.value, o.scaling) {
                    (Some(v), Some(Scaling::Times(d))) => Some(v * factor(system, &d)),
                    (Some(v), Some(Scaling::Decibels(d))) => {
                        Some(v + 20.0 * factor(system, &d).log10())
                    }
                    (Some(v), Some(Scaling::Log10(d))) => Some(v + factor(system, &d).log10()),
                    (v, None) => v,
                    (None, _) => None,
                };
                // Beyond the doubles: outside their normal range, infinite, or a value that is
                // not 0 predicted as 0 (the prediction itself underflowed).
                let beyond = p.is_some_and(|p| {
                    p != 0.0 && !(REPRESENTABLE.0..=REPRESENTABLE.1).contains(&p.abs())
                }) || (o.value.is_some() && p.is_some_and(|p| !p.is_finite()))
                    || (o.value.is_some_and(|v| v != 0.0) && p == Some(0.0));
                (o.path.clone(), p, beyond)
            })
            .collect();
        let any_beyond = predicted.iter().any(|(_, _, b)| *b);
        let (status, answer) = self.post(analysis, &request).await;
        match status {
            200 => {}
            422 => {
                let errors = answer["errors"].as_array().cloned().unwrap_or_default();
                let named = !errors.is_empty()
                    && errors.iter().all(|e| {
                        !e["pointer"].as_str().unwrap_or("").is_empty()
                            || e["detail"]
                                .as_str()
                                .unwrap_or("")
                                .contains("exceeds the range of a double")
                    });
                if !named {
                    self.failures
                        .push(format!("{what}: a 422 that names no field: {answer}"));
                } else if !any_beyond {
                    let beyond_list: Vec<String> = errors
                        .iter()
                        .map(|e| {
                            format!(
                                "{}: {}",
                                e["pointer"].as_str().unwrap_or(""),
                                e["detail"].as_str().unwrap_or("")
                            )
                        })
                        .collect();
                    self.failures.push(format!(
                        "{what}: refused though every answer stays within the doubles: {}",
                        beyond_list.join("; ")
                    ));
                }
                return Verdict::Refused;
            }
            other => {
                self.failures
                    .push(format!("{what}: status {other}: {answer}"));
                return Verdict::Refused;
            }
        }
        let (mut numbers, mut fixed) = (Vec::new(), Vec::new());
        outputs(
            spec,
            Some(answer_schema),
            &answer,
            Context {
                request: &request,
                answer: &answer,
                inputs,
            },
            &mut Vec::new(),
            &mut numbers,
            &mut fixed,
        );
        if fixed != base_fixed {
            let differ: Vec<String> = fixed
                .iter()
                .zip(&base_fixed)
                .filter(|(a, b)| a != b)
                .take(4)
                .map(|((p, a), (_, b))| format!("{} is {a}, was {b}", shown(p)))
                .collect();
            self.failures.push(format!(
                "{what}: names, flags or lengths changed: {}",
                if differ.is_empty() {
                    format!("{} values against {}", fixed.len(), base_fixed.len())
                } else {
                    differ.join("; ")
                }
            ));
            return Verdict::Held;
        }
        if numbers.len() != predicted.len() {
            self.failures.push(format!(
                "{what}: {} numbers against {} at scale 1",
                numbers.len(),
                predicted.len()
            ));
            return Verdict::Held;
        }
        // Each kind's scale: the largest predicted magnitude among its values.
        let mut scale: HashMap<String, f64> = HashMap::new();
        for (path, p, _) in &predicted {
            let s = scale.entry(kind(path)).or_insert(0.0);
            *s = s.max(p.map_or(0.0, f64::abs));
        }
        let mut wrong = Vec::new();
        for (got, (path, want, beyond)) in numbers.iter().zip(&predicted) {
            if &got.path != path {
                wrong.push(format!("{} where {} was", shown(&got.path), shown(path)));
                continue;
            }
            let ok = match (got.value, want) {
                (None, None) => true,
                // Null for a value beyond the doubles (the answer says it cannot be had).
                (None, Some(_)) => *beyond,
                (Some(_), None) => false,
                (Some(g), Some(w)) => {
                    let decibels = matches!(
                        base_numbers_scaling(&base_numbers, path),
                        Some(Scaling::Decibels(_))
                    );
                    let tolerance = if decibels {
                        TOLERANCE * w.abs().max(1.0)
                    } else {
                        TOLERANCE * scale[&kind(path)]
                    };
                    (g - w).abs() <= tolerance || (*beyond && g.is_finite())
                }
            };
            if !ok {
                wrong.push(format!(
                    "{} is {} (expected {})",
                    shown(path),
                    got.value.map_or("null".into(), |v| format!("{v:e}")),
                    want.map_or("null".into(), |v| format!("{v:e}")),
                ));
            }
        }
        if !wrong.is_empty() {
            let n = wrong.len();
            wrong.truncate(6);
            self.failures
                .push(format!("{what}: {n} value(s) off: {}", wrong.join("; ")));
        }
        Verdict::Held
    }
}

fn base_numbers_scaling(numbers: &[Output], path: &[Step]) -> Option<Scaling> {
    numbers
        .iter()
        .find(|o| o.path == path)
        .and_then(|o| o.scaling)
}

/// The axes an analysis follows (`x-scales` on its operation; all three when it says none).
fn axes(op: &Value) -> [bool; 3] {
    match op["x-scales"]["axes"].as_array() {
        Some(list) => {
            let has = |a: &str| list.iter().any(|v| v.as_str() == Some(a));
            [has("M"), has("L"), has("T")]
        }
        None => [true; 3],
    }
}

#[tokio::test]
async fn every_analysis_scales_with_the_base_units_or_refuses_at_a_field() {
    let full = std::env::var("DIMENSIONS").is_ok_and(|v| v == "full");
    let base = match std::env::var("DIMENSIONS_BASE") {
        Ok(base) => base,
        Err(_) => spawn_app().await.base,
    };
    let client = reqwest::Client::new();
    let spec_doc: Value = crate::helpers::served_spec(&client, &base).await;
    let spec = Spec(&spec_doc);
    let systems: Vec<System> = if full { FULL.to_vec() } else { SUBSET.to_vec() };
    let mut sweep = Sweep {
        base,
        client,
        failures: Vec::new(),
    };
    let mut report = Vec::new();
    let op_of = |analysis: &str| &spec_doc["paths"][format!("/v1/{analysis}")]["post"];
    let examples: Vec<(&str, Value)> = vibration_api::api::ANALYSES
        .iter()
        .map(|analysis| {
            let schema = &op_of(analysis)["requestBody"]["content"]["application/json"]["schema"];
            (*analysis, spec.resolve(schema)["example"].clone())
        })
        .chain(crate::helpers::further_examples())
        .collect();
    for (analysis, example) in examples {
        let op = op_of(analysis);
        let request_schema = &op["requestBody"]["content"]["application/json"]["schema"];
        let answer_schema = op["responses"]["200"]["content"]["application/json"]["schema"].clone();
        // The example on the axes it follows; and, where an absolute standard comes in with
        // some fields, the example without them on every axis.
        let follows = axes(op);
        let mut runs = vec![(example.clone(), follows)];
        let fields: Vec<&str> = op["x-scales"]["fields"]
            .as_array()
            .map(|f| f.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        if !fields.is_empty() && follows != [true; 3] {
            let mut without = example.clone();
            for f in &fields {
                if let Some(map) = without.as_object_mut() {
                    map.remove(f.trim_start_matches('/'));
                }
            }
            runs.push((without, [true; 3]));
        }
        for (example, follows) in runs {
            let (mut found, mut errors) = (Vec::new(), Vec::new());
            inputs(
                &spec,
                request_schema,
                &example,
                &example,
                &mut Vec::new(),
                &mut found,
                &mut errors,
            );
            for e in errors {
                sweep.failures.push(format!("/v1/{analysis} example: {e}"));
            }
            let (status, answer) = sweep.post(analysis, &example).await;
            assert_eq!(
                status, 200,
                "/v1/{analysis}: its example is refused: {answer}"
            );
            // Every number of the answer says how it scales.
            let (mut numbers, mut fixed) = (Vec::new(), Vec::new());
            outputs(
                &spec,
                Some(&answer_schema),
                &answer,
                Context {
                    request: &example,
                    answer: &answer,
                    inputs: &found,
                },
                &mut Vec::new(),
                &mut numbers,
                &mut fixed,
            );
            for o in numbers.iter().filter(|o| o.scaling.is_none()) {
                sweep.failures.push(format!(
                    "/v1/{analysis}: {} has no x-unit the sweep can read",
                    shown(&o.path)
                ));
            }
            let on_axes = |s: &System| -> System {
                let mut out = *s;
                for (f, keep) in out.iter_mut().zip(follows) {
                    if !keep {
                        *f = 1.0;
                    }
                }
                out
            };
            let mut tried: Vec<System> = Vec::new();
            let (mut held, mut refused, mut skipped) = (0, 0, 0);
            for system in PROBES.iter().chain(&systems).map(on_axes) {
                if system == [1.0; 3] || tried.contains(&system) {
                    continue;
                }
                tried.push(system);
                match sweep
                    .check(
                        &spec,
                        analysis,
                        &answer_schema,
                        &example,
                        &found,
                        &answer,
                        &system,
                    )
                    .await
                {
                    Verdict::Held => held += 1,
                    Verdict::Refused => refused += 1,
                    Verdict::Skipped => skipped += 1,
                }
            }
            report.push(format!(
                "{analysis}: {held} held, {refused} refused, {skipped} out of the inputs' range{}",
                if follows == [true; 3] {
                    String::new()
                } else {
                    let names: Vec<&str> = ["M", "L", "T"]
                        .iter()
                        .zip(follows)
                        .filter(|(_, f)| *f)
                        .map(|(n, _)| *n)
                        .collect();
                    format!(" (on {} only: an absolute standard)", names.join(", "))
                }
            ));
        }
    }
    println!(
        "dimension sweep ({}):\n  {}",
        if full { "full" } else { "subset" },
        report.join("\n  ")
    );
    assert!(
        sweep.failures.is_empty(),
        "{} failure(s) of the dimension sweep:\n{}",
        sweep.failures.len(),
        sweep.failures.join("\n")
    );
}

/// The sweep's reading of units, on its own.
#[test]
fn the_sweeps_unit_reader_reads_products_powers_templates_and_levels() {
    let request = serde_json::json!({"unit": "g", "b": 8, "x": "3 mm/s"});
    let answer = serde_json::json!({"u": "m/s"});
    let inputs = [Input {
        path: vec![Step::Key("x".into())],
        dims: [0.0, 1.0, -1.0],
    }];
    let cx = Context {
        request: &request,
        answer: &answer,
        inputs: &inputs,
    };
    let dims = |text: &str| match read_unit(text, cx) {
        Ok(Scaling::Times(d)) => d,
        other => panic!("{text}: {other:?}"),
    };
    assert_eq!(dims("N*s/m"), [1.0, 0.0, -1.0]);
    assert_eq!(dims("m^2/s^4/Hz"), [0.0, 2.0, -3.0]);
    assert_eq!(dims("1"), [0.0; 3]);
    assert_eq!(dims("1/s"), [0.0, 0.0, -1.0]);
    assert_eq!(dims("{/unit}^2/Hz"), [0.0, 2.0, -3.0]);
    assert_eq!(dims("m^{/b}"), [0.0, 8.0, 0.0]);
    assert_eq!(dims("{/x}/kg"), [-1.0, 1.0, -1.0]);
    assert_eq!(dims("{u}/kg"), [-1.0, 1.0, -1.0]);
    assert_eq!(dims("Hz^4*Pa^2"), [2.0, -2.0, -8.0]);
    assert_eq!(dims("g*mm"), [1.0, 1.0, 0.0]);
    assert_eq!(dims("gn^2/Hz"), [0.0, 2.0, -3.0]);
    assert_eq!(dims("N*m*s/rad"), [1.0, 2.0, -1.0]);
    assert!(matches!(
        read_unit("dB re 1e-9 m/s", cx),
        Ok(Scaling::Decibels([0.0, 1.0, -1.0]))
    ));
    assert!(matches!(
        read_unit("log10(m^{/b})", cx),
        Ok(Scaling::Log10([0.0, 8.0, 0.0]))
    ));
    let mut map = Map::new();
    map.insert("unit_of".into(), Value::from("/unit"));
    assert_eq!(
        resolve_dimension(&Value::Object(map), &Value::from(1.0), &request),
        Ok([0.0, 1.0, -2.0])
    );
}
