//! What a request's documented schema says of its fields: the known names of an object, and
//! the form of a quantity field (a number in SI units or a string with a unit) in the spec.
//!
//! The schemas a declared field's [`Spec`] makes (its bounds, length and dimension) are here
//! too: the declaration says what the reader does, this what the spec says of it.
//!
//! Kept beside the reader rather than in `api::spec`: the declarations of `request` use them,
//! and `spec` imports the analyses (the registry), so a helper there would close a cycle.

use crate::api::request::declare::{Bound, Spec};
use crate::units::Dimension;
use serde_json::{Map, Value};
use utoipa::openapi::schema::SchemaType;
use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};
use utoipa::openapi::{RefOr, schema};
use utoipa::{PartialSchema, ToSchema};

/// The property names of a documented object schema (the known fields of a request object),
/// made once per type and kept for the life of the process (a `LazyLock` holds them).
pub fn schema_fields<T: ToSchema>() -> Vec<&'static str> {
    match T::schema() {
        RefOr::T(Schema::Object(object)) => object
            .properties
            .keys()
            .map(|k| &*k.clone().leak())
            .collect(),
        _ => Vec::new(),
    }
}

/// The schema of a dimensional input: a number in SI units (Hz for a frequency) or a string
/// `"<number> <unit>"`. Used by every such field, whose own description gives its unit.
pub fn any_quantity_schema() -> RefOr<Schema> {
    ObjectBuilder::new()
        .schema_type(schema::SchemaType::from_iter([Type::Number, Type::String]))
        .description(Some(QUANTITY_DESCRIPTION))
        .into()
}

pub const QUANTITY_DESCRIPTION: &str = "A number in the SI unit named above, or a string \
\"<number> <unit>\" read against the field's dimension; 0 or of a magnitude from 1e-100 to \
1e100 in SI units (see the README's limits).";

/// Rewrites the quantity fields of a generated spec into their final form.
///
/// utoipa keeps an example only on primitive fields, so a quantity field carries its example
/// in the last line of its doc comment (``Example: `"10 kg"`.``). This turns every property
/// whose schema is [`Qty`] (alone, or `oneOf` with `null` when optional) into
/// `{"type": ["number", "string"], "description": …, "examples": [...]}`, the example moved
/// out of the description.
pub fn finish_quantity_fields(node: &mut Value) {
    match node {
        Value::Object(map) => {
            if let Some(Value::Object(props)) = map.get_mut("properties") {
                for prop in props.values_mut() {
                    rewrite_quantity_property(prop);
                    lift_example(prop);
                }
            }
            for child in map.values_mut() {
                finish_quantity_fields(child);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(finish_quantity_fields),
        _ => {}
    }
}

/// Any other property whose description ends with ``Example: `…`.``: the example moves into
/// `examples` (utoipa drops examples on object-valued fields too).
fn lift_example(prop: &mut Value) {
    let Some(Value::String(description)) = prop.get("description").cloned() else {
        return;
    };
    let Some((text, rest)) = description.rsplit_once("\nExample: `") else {
        return;
    };
    let Some(example) = rest
        .strip_suffix("`.")
        .and_then(|e| serde_json::from_str::<Value>(e).ok())
    else {
        return;
    };
    if let Value::Object(map) = prop {
        map.insert("description".into(), Value::from(text));
        map.insert("examples".into(), Value::Array(vec![example]));
    }
}

fn is_quantity(schema: &Value) -> bool {
    schema.get("description").and_then(Value::as_str) == Some(QUANTITY_DESCRIPTION)
}

fn rewrite_quantity_property(prop: &mut Value) {
    // Optional: {"oneOf": [Qty, null], "description"}; required: {"allOf": [Qty, {"description"}]}.
    let optional = if let Some(items) = prop.get("oneOf").and_then(Value::as_array) {
        if !items.iter().any(is_quantity) {
            return;
        }
        true
    } else if let Some(items) = prop.get("allOf").and_then(Value::as_array) {
        if !items.iter().any(is_quantity) {
            return;
        }
        false
    } else if is_quantity(prop) {
        false
    } else {
        return;
    };
    let own = |v: &Value| {
        v.get("description")
            .and_then(Value::as_str)
            .filter(|d| *d != QUANTITY_DESCRIPTION)
            .map(str::to_string)
    };
    let description = own(prop)
        .or_else(|| {
            prop.get("allOf")
                .and_then(Value::as_array)
                .and_then(|items| items.iter().find_map(own))
        })
        .unwrap_or_default();
    let (text, example) = match description.rsplit_once("\nExample: `") {
        Some((text, rest)) => (
            text.to_string(),
            rest.strip_suffix("`.")
                .and_then(|e| serde_json::from_str::<Value>(e).ok()),
        ),
        None => (description.clone(), None),
    };
    let mut types = vec![Value::from("number"), Value::from("string")];
    if optional {
        types.push(Value::from("null"));
    }
    let mut out = Map::new();
    out.insert("type".into(), Value::Array(types));
    // The range rule's outer bounds, for a number (JSON Schema's numeric keywords leave a
    // string alone); the inner one, |x| ≥ 1e-100 unless 0, is in the description.
    out.insert("minimum".into(), Value::from(-crate::units::LARGEST));
    out.insert("maximum".into(), Value::from(crate::units::LARGEST));
    out.insert(
        "description".into(),
        Value::from(format!("{text}\n\n{QUANTITY_DESCRIPTION}")),
    );
    if let Some(e) = example {
        out.insert("examples".into(), Value::Array(vec![e]));
    }
    // The extensions a field declares (`x-dimension`), wherever utoipa put them.
    let mut extensions = |node: &Value| {
        if let Some(map) = node.as_object() {
            for (k, v) in map.iter().filter(|(k, _)| k.starts_with("x-")) {
                out.insert(k.clone(), v.clone());
            }
        }
    };
    extensions(prop);
    for key in ["oneOf", "allOf"] {
        for item in prop
            .get(key)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            extensions(item);
        }
    }
    *prop = Value::Object(out);
}

/// A dimensional input in a documented request: a number (SI; a frequency in Hz) or
/// `"<number> <unit>"`. Documentation only; requests are read by
/// [`crate::api::request::input::Reader::quantity`].
pub struct Qty;

impl PartialSchema for Qty {
    fn schema() -> RefOr<Schema> {
        any_quantity_schema()
    }
}

impl ToSchema for Qty {}

/// The schema of a quantity field from its declaration: a number in the field's unit or a
/// string `"<number> <unit>"`, its description (the doc comment, the example lifted out of
/// its last line ``Example: `…`.``), and the declared bounds within the range rule's (the
/// default is in the description: see `crates/declare`, why not as `default`).
pub fn quantity_schema(doc: &str, optional: bool, spec: &Spec) -> RefOr<Schema> {
    let (text, example) = match doc.rsplit_once("\nExample: `") {
        Some((text, rest)) => (
            text,
            rest.strip_suffix("`.")
                .and_then(|e| serde_json::from_str::<Value>(e).ok()),
        ),
        None => (doc, None),
    };
    let mut types = vec![Type::Number, Type::String];
    if optional {
        types.push(Type::Null);
    }
    let largest = crate::units::LARGEST;
    let mut b = ObjectBuilder::new()
        .schema_type(SchemaType::from_iter(types))
        .description(Some(format!("{text}\n\n{}", QUANTITY_DESCRIPTION)));
    b = match spec.lower {
        Some(Bound {
            value,
            inclusive: false,
        }) => b.exclusive_minimum(Some(value)),
        Some(Bound { value, .. }) => b.minimum(Some(value.max(-largest))),
        None => b.minimum(Some(-largest)),
    };
    b = match spec.upper {
        Some(Bound {
            value,
            inclusive: false,
        }) => b.exclusive_maximum(Some(value)),
        Some(Bound { value, .. }) => b.maximum(Some(value.min(largest))),
        None => b.maximum(Some(largest)),
    };
    if let Some(e) = example {
        b = b.examples([e]);
    }
    b.extensions(Some(dimension_extensions(spec))).into()
}

/// The whole schema of a declared column of quantities (`#[field(quantity = TIME)]` on a
/// [`crate::api::request::declare::Column`]), or of plain numbers (`quantities` false: a record's samples in the request's
/// unit): an array (of `null` too when `optional`), its description, its example, its declared
/// length and its dimension.
pub fn column_schema(
    doc: &str,
    optional: bool,
    spec: &Spec,
    example: Option<Value>,
    quantities: bool,
) -> RefOr<Schema> {
    use utoipa::openapi::schema::ArrayBuilder;
    let types = if optional {
        SchemaType::from_iter([Type::Array, Type::Null])
    } else {
        SchemaType::Type(Type::Array)
    };
    let mut b = ArrayBuilder::new()
        .schema_type(types)
        .items(if quantities {
            any_quantity_schema()
        } else {
            ObjectBuilder::new()
                .schema_type(Type::Number)
                .format(Some(utoipa::openapi::SchemaFormat::KnownFormat(
                    utoipa::openapi::KnownFormat::Double,
                )))
                .into()
        })
        .description(Some(doc.to_string()))
        .min_items(spec.min_items)
        .max_items(spec.max_items)
        .extensions(Some(dimension_extensions(spec)));
    if let Some(e) = example {
        // `example`, as utoipa writes a field's own (the playground reads it there).
        #[allow(deprecated)]
        {
            b = b.example(Some(e));
        }
    }
    b.into()
}

/// How a quantity field's value changes with the base units, for the spec: `x-dimension`, the
/// exponents of kg, m and s (`{"M": 1, "L": 1, "T": -2}` for a force; `{"T": -1}` for a
/// frequency, Hz or rad/s alike: the plane angle, a ratio, scales with none; `{}` for a pure
/// number), and `x-dimension-torsional` where a torsional system reads it as another quantity
/// (a torque for a force).
pub fn dimension_extensions(spec: &Spec) -> utoipa::openapi::extensions::Extensions {
    let rate = Dimension::FREQUENCY;
    let dimension = if spec.angular_velocity {
        Some(rate)
    } else {
        spec.dimension
    };
    let torsional = if spec.torsional_angular_velocity {
        Some(rate)
    } else {
        spec.torsional
    };
    let mut out = utoipa::openapi::extensions::ExtensionsBuilder::new();
    if let Some(x) = spec.x_dimension {
        out = out.add("x-dimension", x());
    } else if let Some(d) = dimension {
        out = out.add("x-dimension", dimension_json(d));
    }
    if let Some(t) = torsional.filter(|t| Some(*t) != dimension) {
        out = out.add("x-dimension-torsional", dimension_json(t));
    }
    out.build()
}

/// A dimension as the spec's `x-dimension` states it: the non-zero exponents of mass (`M`),
/// length (`L`) and time (`T`).
///
/// ```
/// use vibration_api::api::request::schema::dimension_json;
/// use vibration_api::units::Dimension;
/// assert_eq!(dimension_json(Dimension::FORCE), serde_json::json!({"M": 1, "L": 1, "T": -2}));
/// assert_eq!(dimension_json(Dimension::FREQUENCY), serde_json::json!({"T": -1}));
/// assert_eq!(dimension_json(Dimension::ANGLE), serde_json::json!({}));
/// ```
pub fn dimension_json(d: Dimension) -> Value {
    let [m, l, t, _] = d.exponents();
    let mut out = Map::new();
    for (name, e) in [("M", m), ("L", l), ("T", t)] {
        if e != 0 {
            out.insert(name.into(), Value::from(e));
        }
    }
    Value::Object(out)
}
