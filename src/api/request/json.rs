//! JSON bodies parsed into a `Value` with every key given once (serde_json keeps the last of
//! a key given twice; a request that did so would be read as half of what it says).

use crate::api::request::pointer::{index, pointer};
use crate::api::response::error::ApiError;
use serde_json::{Map, Value};

/// Parses a body as JSON; a syntax error is a 400 with its line and column.
pub fn parse_json(bytes: &[u8]) -> Result<Value, ApiError> {
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(ApiError::bad_request(
            "the request body is empty; expected a JSON object",
        ));
    }
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let parsed = serde::de::DeserializeSeed::deserialize(Unique { at: At::Root }, &mut de)
        .and_then(|v| de.end().map(|()| v));
    parsed.map_err(|e| {
        let message = e.to_string();
        if let Some(rest) = message.strip_prefix(DUPLICATE) {
            let (key, at) = rest.split_once(DUPLICATE_AT).unwrap_or((rest, ""));
            let at = at.rsplit_once(" at line ").map_or(at, |(a, _)| a);
            return ApiError::field(
                pointer(at, key),
                format!("\"{key}\" is given twice in the same object; give it once"),
            );
        }
        // serde_json appends " at line L column C"; the fields carry it already.
        let what = message
            .rsplit_once(" at line ")
            .map_or(message.as_str(), |(w, _)| w);
        ApiError::malformed_json(
            format!(
                "the body is not valid JSON: {what} (line {}, column {})",
                e.line(),
                e.column()
            ),
            e.line(),
            e.column(),
        )
    })
}

const DUPLICATE: &str = "duplicate key ";
const DUPLICATE_AT: &str = " in the object at ";

/// Builds a `Value` like serde_json does, but refuses an object with a key given twice (which
/// serde_json would resolve silently, keeping the last). The error names the object's pointer.
struct Unique<'a> {
    at: At<'a>,
}

/// Where a value is in the document: a chain of keys and indices on the stack, written out as
/// a JSON Pointer only for an error (a million-sample array costs no string per sample).
#[derive(Clone, Copy)]
enum At<'a> {
    Root,
    Key(&'a At<'a>, &'a str),
    Index(&'a At<'a>, usize),
}

impl At<'_> {
    fn pointer(&self) -> String {
        match self {
            At::Root => String::new(),
            At::Key(parent, key) => pointer(&parent.pointer(), key).into(),
            At::Index(parent, i) => index(&parent.pointer(), *i).into(),
        }
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for Unique<'_> {
    type Value = Value;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Unique<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let at = self.at;
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        while let Some(v) = seq.next_element_seed(Unique {
            at: At::Index(&at, out.len()),
        })? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let at = self.at;
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format!(
                    "{DUPLICATE}{key}{DUPLICATE_AT}{}",
                    at.pointer()
                )));
            }
            let value = map.next_value_seed(Unique {
                at: At::Key(&at, &key),
            })?;
            out.insert(key, value);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_duplicate_key_is_named_by_its_pointer() {
        let e = parse_json(br#"{"a": [1, {"b": 2, "b": 3}]}"#).err();
        let text = format!("{e:?}");
        assert!(text.contains("/a/1/b"), "{text}");
    }
}
