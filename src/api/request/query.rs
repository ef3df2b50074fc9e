//! `GET /v1/<analysis>?<query>`: every analysis as a URL, for `<img src>`, links and caches.
//!
//! The query is the request's fields flattened with dots
//! (`?system.mass=10&system.stiffness=1000&force.amplitude=10&sweep.from=0.1`); a numeric
//! segment is an array index (`excitation.segments.0.type=step`), and a value that is a JSON
//! array (`excitation.times=[0,0.1,0.2]`) is taken as one. Values are read as JSON would
//! have them: numbers, `true`/`false`, otherwise strings (`system.mass=10 kg`); there is no
//! `null`: a field is left out to be absent. The
//! `format` parameter (`json`, `csv`, `svg`) overrides `Accept`.
//!
//! [`QueryRequest`] reads such a request into the JSON a `POST` would have sent, which the
//! analysis then reads as it reads a POST (see [`crate::api::analysis`]); its errors name the query
//! parameter (`parameter`) beside the pointer, recorded where each error is found.
//! A successful answer is a pure function of the URL (and of the version of the service): it
//! carries an `ETag` and `Cache-Control: public, max-age=86400`, and a matching
//! `If-None-Match` is answered 304 without computing anything.

use crate::api::request::json::parse_json;
use crate::api::response::error::{ApiError, FieldError, PROBLEM_JSON};
use crate::api::response::format::Format;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// The `key=value` pairs of a query string, percent- and `+`-decoded (invalid UTF-8 replaced).
pub fn form_urlencoded_pairs(query: &str) -> impl Iterator<Item = (String, String)> + '_ {
    query.split('&').filter(|p| !p.is_empty()).map(|pair| {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        (percent_decode(k), percent_decode(v))
    })
}

fn percent_decode(text: &str) -> String {
    if !text.contains(['%', '+']) {
        return text.to_string();
    }
    let hex = |b: u8| (b as char).to_digit(16).map(|d| d as u8);
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => match (
                bytes.get(i + 1).and_then(|&b| hex(b)),
                bytes.get(i + 2).and_then(|&b| hex(b)),
            ) {
                (Some(h), Some(l)) => {
                    out.push(h * 16 + l);
                    i += 2;
                }
                _ => out.push(b'%'),
            },
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

pub use crate::api::config::MAX_QUERY_BYTES;

/// The most dot-separated segments in a parameter name: the deepest request field
/// (`spring.series.0.parallel.1.stiffness`, springs nested to their limit) is well within it,
/// and the tree built from a query, recursive, stays shallow.
pub const MAX_QUERY_DEPTH: usize = 32;

/// How long caches may keep a successful answer, seconds.
pub const MAX_AGE_S: u32 = 86_400;

/// The request a GET's query stands for, its format, and how to answer it from cache: the
/// extractor of every analysis's GET route.
pub struct QueryRequest {
    /// The request, as the JSON a POST would have sent.
    pub body: Value,
    /// The request's context, its format negotiated from `format=` and `Accept`.
    pub ctx: crate::api::ctx::Ctx,
    /// The answer's validator.
    pub etag: String,
    /// `If-None-Match` names this answer: 304 before computing anything.
    pub not_modified: bool,
    /// `If-None-Match: *`: 304 once the request is found valid and answered.
    pub any: bool,
}

impl<S: Send + Sync> axum::extract::FromRequestParts<S> for QueryRequest
where
    crate::api::ctx::Ctx: axum::extract::FromRef<S>,
{
    type Rejection = ApiError;

    async fn from_request_parts(
        parts: &mut axum::http::request::Parts,
        state: &S,
    ) -> Result<Self, Self::Rejection> {
        let mut ctx: crate::api::ctx::Ctx = axum::extract::FromRef::from_ref(state);
        let query = parts.uri.query().unwrap_or("");
        if query.len() > MAX_QUERY_BYTES {
            return Err(ApiError::uri_too_long(format!(
                "the query string is {} bytes, more than the {MAX_QUERY_BYTES} a GET reads; \
                 POST the request as JSON instead",
                query.len()
            )));
        }
        let (body, named) = parse_query(query).map_err(ApiError::validation)?;
        let accept = parts
            .headers
            .get(header::ACCEPT)
            .and_then(|v| v.to_str().ok());
        let (format, strict) = Format::negotiate(named, accept);
        ctx.format = format;
        ctx.strict = strict;
        ctx.query = true;
        let etag = etag(parts.uri.path(), query, format);
        let if_none_match = parts
            .headers
            .get(header::IF_NONE_MATCH)
            .and_then(|v| v.to_str().ok());
        Ok(QueryRequest {
            body,
            ctx,
            not_modified: if_none_match.is_some_and(|v| matches_etag(v, &etag)),
            any: if_none_match.is_some_and(is_any),
            etag,
        })
    }
}

impl QueryRequest {
    /// The answer to this GET, computed by `answer` unless the client's copy is current, with
    /// the cache headers of a successful one.
    pub async fn respond<F>(self, answer: impl FnOnce(Value, crate::api::ctx::Ctx) -> F) -> Response
    where
        F: Future<Output = Result<Response, ApiError>>,
    {
        if self.not_modified {
            let mut response = StatusCode::NOT_MODIFIED.into_response();
            cache_headers(&mut response, &self.etag);
            return response;
        }
        match answer(self.body, self.ctx).await {
            Ok(mut response) => {
                if self.any {
                    response = StatusCode::NOT_MODIFIED.into_response();
                }
                cache_headers(&mut response, &self.etag);
                response
            }
            Err(e) => e.into_response(),
        }
    }
}

fn cache_headers(response: &mut Response, etag: &str) {
    let headers = response.headers_mut();
    if let Ok(v) = HeaderValue::from_str(etag) {
        headers.insert(header::ETAG, v);
    }
    headers.insert(
        header::CACHE_CONTROL,
        HeaderValue::from_static(CACHE_CONTROL),
    );
    headers.insert(header::VARY, HeaderValue::from_static("Accept"));
}

const CACHE_CONTROL: &str = "public, max-age=86400";
const _: () = assert!(MAX_AGE_S == 86_400, "CACHE_CONTROL says max-age=86400");

/// Whether an `If-None-Match` value names this entity tag (weak comparison, RFC 9110 §13.1.2:
/// `W/` ignored), or is `*`.
fn matches_etag(header: &str, etag: &str) -> bool {
    let opaque = |t: &str| t.trim().trim_start_matches("W/").to_string();
    let ours = opaque(etag);
    header.split(',').any(|t| opaque(t) == ours)
}

/// Whether an `If-None-Match` value is `*`: true of any representation that exists, so it is
/// answered 304 only once the request has been found valid and answered.
fn is_any(header: &str) -> bool {
    header.trim() == "*"
}

/// A validator for the answer to this URL in this format from this version: FNV-1a over them
/// (the answer is a pure function of them). Weak, because the same answer goes out gzipped or
/// not (`Accept-Encoding`), which a strong tag would have to tell apart.
fn etag(path: &str, query: &str, format: Format) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let parts = [env!("CARGO_PKG_VERSION"), path, query, format.media_type()];
    for part in parts {
        for &b in part.as_bytes().iter().chain(&[0u8]) {
            hash ^= u64::from(b);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("W/\"{hash:016x}\"")
}

/// A query parameter's place in the tree being built.
enum Node {
    Leaf(String, Value),
    Branch(String, BTreeMap<String, Node>),
}

impl Node {
    /// The query parameter that made this node (the first one, for a branch).
    fn name(&self) -> &str {
        match self {
            Node::Leaf(n, _) | Node::Branch(n, _) => n,
        }
    }
}

/// The JSON request a query stands for, and the `format` it asks for; every bad parameter is
/// reported.
pub fn parse_query(query: &str) -> Result<(Value, Option<Format>), Vec<FieldError>> {
    let mut errors = Vec::new();
    let mut format = None;
    let mut root: BTreeMap<String, Node> = BTreeMap::new();
    let error = |name: &str, detail: String| FieldError {
        pointer: format!(
            "/{}",
            name.replace('~', "~0").replace('/', "~1").replace('.', "/")
        ),
        detail,
        parameter: Some(name.to_string()),
    };
    for (name, text) in form_urlencoded_pairs(query) {
        if name == "format" {
            match Format::from_name(&text) {
                Some(f) if format.is_none() => format = Some(f),
                Some(_) => errors.push(error(&name, "is given twice; give it once".into())),
                None => errors.push(error(
                    &name,
                    format!(
                        "expected one of {}, got \"{text}\"",
                        Format::NAMES.join(", ")
                    ),
                )),
            }
            continue;
        }
        let segments: Vec<&str> = name.split('.').collect();
        if segments.len() > MAX_QUERY_DEPTH {
            errors.push(error(
                &name,
                format!(
                    "is {} levels deep; no field of a request is deeper than {MAX_QUERY_DEPTH}",
                    segments.len()
                ),
            ));
            continue;
        }
        if segments.iter().any(|s| s.is_empty()) {
            errors.push(error(
                &name,
                "is not a field path: give names joined by dots, such as system.mass".into(),
            ));
            continue;
        }
        // Read as JSON would have it; a reader that wants a list takes `1,2,3` as one
        // ([`crate::api::request::input::Reader::list`]), one that wants text takes a number too.
        let value = scalar(&text);
        let value = match value {
            Ok(v) => v,
            Err(detail) => {
                errors.push(error(&name, detail));
                continue;
            }
        };
        if let Err(detail) = insert(&mut root, &segments, &name, value) {
            errors.push(error(&name, detail));
        }
    }
    let value = match to_value(root) {
        Ok(v) => v,
        Err((name, detail)) => {
            errors.push(error(&name, detail));
            Value::Null
        }
    };
    if errors.is_empty() {
        Ok((value, format))
    } else {
        Err(errors)
    }
}

fn insert(
    level: &mut BTreeMap<String, Node>,
    segments: &[&str],
    name: &str,
    value: Value,
) -> Result<(), String> {
    let (first, rest) = segments.split_first().ok_or("is empty")?;
    if rest.is_empty() {
        return match level.get(*first) {
            Some(Node::Leaf(..)) => Err("is given twice; give it once".into()),
            Some(Node::Branch(other, _)) => Err(format!(
                "is given both as a value and as an object (by {other}); give one"
            )),
            None => {
                level.insert(first.to_string(), Node::Leaf(name.to_string(), value));
                Ok(())
            }
        };
    }
    let child = level
        .entry(first.to_string())
        .or_insert_with(|| Node::Branch(name.to_string(), BTreeMap::new()));
    match child {
        Node::Branch(_, map) => insert(map, rest, name, value),
        Node::Leaf(..) => Err(format!(
            "cannot go inside {}, which is given a value of its own",
            segments_prefix(name, segments.len())
        )),
    }
}

/// The first segment of a dotted name, for messages.
fn segments_prefix(name: &str, remaining: usize) -> String {
    let all: Vec<&str> = name.split('.').collect();
    all[..all.len() + 1 - remaining].join(".")
}

/// The tree as JSON: a level whose keys are all numbers is an array, indexed from 0 without
/// gaps.
fn to_value(level: BTreeMap<String, Node>) -> Result<Value, (String, String)> {
    let numeric = !level.is_empty() && level.keys().all(|k| k.bytes().all(|b| b.is_ascii_digit()));
    let convert = |node: Node| match node {
        Node::Leaf(_, v) => Ok(v),
        Node::Branch(_, map) => to_value(map),
    };
    if numeric {
        let mut items: Vec<(usize, Node)> = Vec::with_capacity(level.len());
        for (k, node) in level {
            let index = k.parse::<usize>().ok().filter(|i| *i < MAX_QUERY_BYTES);
            let Some(index) = index else {
                return Err((
                    node.name().to_string(),
                    format!("index {k} is out of range"),
                ));
            };
            items.push((index, node));
        }
        items.sort_by_key(|(i, _)| *i);
        let mut out = Vec::with_capacity(items.len());
        for (expected, (index, node)) in items.into_iter().enumerate() {
            if index != expected {
                return Err((
                    node.name().to_string(),
                    format!(
                        "array indices must run 0, 1, 2, … without gaps; {expected} is missing"
                    ),
                ));
            }
            out.push(convert(node)?);
        }
        return Ok(Value::Array(out));
    }
    let mut map = Map::new();
    for (k, node) in level {
        map.insert(k, convert(node)?);
    }
    Ok(Value::Object(map))
}

/// Adds to a spec the `GET` form of every `POST /v1/…` analysis (batches excepted): its
/// request's fields as dotted query parameters (required where the field and all its parents
/// are), `format`, and the `POST`'s responses with 304 and 414.
pub fn document_get(spec: &mut Value) {
    let schemas = spec
        .pointer("/components/schemas")
        .cloned()
        .unwrap_or(Value::Null);
    let Some(paths) = spec.get_mut("paths").and_then(Value::as_object_mut) else {
        return;
    };
    for (path, ops) in paths.iter_mut() {
        if !path.starts_with("/v1/") || path == "/v1/batch" {
            continue;
        }
        let Some(post) = ops.get("post").cloned() else {
            continue;
        };
        let Some(body) = post.pointer("/requestBody/content/application~1json/schema") else {
            continue;
        };
        let mut parameters = Vec::new();
        flatten(&schemas, body, "", true, &mut parameters, 0);
        parameters.push(serde_json::json!({
            "name": "format",
            "in": "query",
            "required": false,
            "description": Format::PARAMETER_DOC,
            "schema": {"type": "string", "enum": Format::NAMES},
            "example": "svg",
        }));
        let mut responses = post["responses"].clone();
        if let Some(map) = responses.as_object_mut() {
            map.insert(
                "304".into(),
                serde_json::json!({"description": "Not modified: `If-None-Match` names the answer's `ETag`."}),
            );
            map.insert(
                "414".into(),
                serde_json::json!({
                    "description": format!("The query string is longer than {MAX_QUERY_BYTES} bytes; POST the request instead."),
                    "content": {PROBLEM_JSON: {"schema": {"$ref": "#/components/schemas/Problem"}}}
                }),
            );
        }
        let summary = post["summary"].as_str().unwrap_or("").to_string();
        let description = format!(
            "The analysis of `POST {path}` as a URL, for `<img src>`, links and caches: the \
             request's fields flattened with dots into query parameters \
             (`?system.mass=10&system.stiffness=1000`), a numeric segment being an array index; \
             lists as `1,2,3`. Same validation: a 422 names each bad `parameter` beside its \
             `pointer`. A successful answer carries an `ETag` and \
             `Cache-Control: public, max-age={MAX_AGE_S}`.\n\n{}",
            post["description"].as_str().unwrap_or("")
        );
        let get = serde_json::json!({
            "tags": post["tags"],
            "summary": format!("{summary} (GET)"),
            "description": description,
            "operationId": format!("{}_get", post["operationId"].as_str().unwrap_or("analysis")),
            "parameters": parameters,
            "responses": responses,
        });
        if let Some(ops) = ops.as_object_mut() {
            ops.insert("get".into(), get);
        }
    }
}

/// The query parameters of a request schema: one per leaf field, dotted.
fn flatten(
    schemas: &Value,
    schema: &Value,
    prefix: &str,
    required: bool,
    out: &mut Vec<Value>,
    depth: usize,
) {
    let description = schema.get("description").cloned();
    let schema = resolve(schemas, schema);
    // `Option<T>`: one alternative besides null.
    if let Some(alternatives) = schema.get("oneOf").and_then(Value::as_array) {
        let real: Vec<&Value> = alternatives
            .iter()
            .filter(|a| a.get("type") != Some(&Value::from("null")))
            .collect();
        if let [only] = real.as_slice() {
            let mut only = (*only).clone();
            if let (Some(d), Some(map)) = (description.clone(), only.as_object_mut()) {
                map.entry("description").or_insert(d);
            }
            return flatten(schemas, &only, prefix, false, out, depth);
        }
        // One object or a list of them (a field-balancing reading, or one per sensor): the
        // object's fields as parameters, none required; the list is given by index
        // (`initial.0.amplitude`), which the query reads as an array.
        if let Some(object) = real
            .iter()
            .map(|a| resolve(schemas, a))
            .find(|a| a.get("properties").is_some())
        {
            return flatten(schemas, object, prefix, false, out, depth);
        }
    }
    if let Some(props) = schema.get("properties").and_then(Value::as_object)
        && depth < 6
    {
        let needed: Vec<&str> = schema
            .get("required")
            .and_then(Value::as_array)
            .map(|r| r.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        for (name, prop) in props {
            let dotted = if prefix.is_empty() {
                name.clone()
            } else {
                format!("{prefix}.{name}")
            };
            let req = required && needed.contains(&name.as_str());
            flatten(schemas, prop, &dotted, req, out, depth + 1);
        }
        return;
    }
    let mut leaf = schema.clone();
    let description = leaf
        .get("description")
        .cloned()
        .or(description)
        .unwrap_or(Value::from(""));
    let example = leaf
        .get("example")
        .cloned()
        .or_else(|| leaf.pointer("/examples/0").cloned());
    if let Some(map) = leaf.as_object_mut() {
        for key in ["description", "example", "examples"] {
            map.remove(key);
        }
        // A query value is never null: leaving it out is how it is not given.
        if let Some(Value::Array(types)) = map.get_mut("type") {
            types.retain(|t| t != "null");
            if types.len() == 1 {
                let only = types[0].clone();
                map.insert("type".into(), only);
            }
        }
    }
    let list_of_objects = leaf["type"] == "array" && leaf["items"].get("$ref").is_some();
    let mut parameter = serde_json::json!({
        "name": prefix,
        "in": "query",
        "required": required,
        "description": description,
    });
    if list_of_objects {
        // Arrays of objects travel as JSON (or as indexed parameters: `name.0.field`); a
        // parameter with `content` has its example there (OpenAPI 3.1 allows none beside it).
        let mut media = serde_json::json!({"schema": leaf});
        if let Some(example) = example.clone() {
            media["example"] = example;
        }
        parameter["content"] = serde_json::json!({"application/json": media});
    } else {
        if leaf["type"] == "array" {
            parameter["style"] = Value::from("form");
            parameter["explode"] = Value::from(false);
        }
        parameter["schema"] = leaf;
    }
    if let Some(example) = example.filter(|_| !list_of_objects) {
        parameter["example"] = example;
    }
    out.push(parameter);
}

fn resolve<'a>(schemas: &'a Value, schema: &'a Value) -> &'a Value {
    match schema.get("$ref").and_then(Value::as_str) {
        Some(r) => r
            .strip_prefix("#/components/schemas/")
            .and_then(|name| schemas.get(name))
            .unwrap_or(schema),
        None => schema,
    }
}

/// One item of a comma-separated list, as JSON would have it (text when it is no JSON).
pub fn scalar_or_text(text: &str) -> Value {
    scalar(text).unwrap_or_else(|_| Value::String(text.to_string()))
}

/// A query value as JSON would have it.
pub(crate) fn scalar(text: &str) -> Result<Value, String> {
    let trimmed = text.trim();
    match trimmed {
        "true" => return Ok(Value::Bool(true)),
        "false" => return Ok(Value::Bool(false)),
        // No `null`: a parameter is left out to be absent, and `null` is no number.
        _ => {}
    }
    if trimmed.starts_with('[') || trimmed.starts_with('{') {
        return parse_json(trimmed.as_bytes())
            .map_err(|e| format!("is not valid JSON: {}", e.problem().detail));
    }
    // Only what JSON would read as a number (so `1e5` is, `0x10`, `.5` and `inf` are not).
    if is_json_number(trimmed)
        && let Ok(n @ Value::Number(_)) = serde_json::from_str::<Value>(trimmed)
    {
        return Ok(n);
    }
    Ok(Value::String(text.to_string()))
}

/// The JSON number grammar: `-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
pub(crate) fn is_json_number(text: &str) -> bool {
    let b = text.as_bytes();
    let mut i = usize::from(b.first() == Some(&b'-'));
    let digits = |i: &mut usize| {
        let start = *i;
        while b.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i > start
    };
    match b.get(i) {
        Some(b'0') => i += 1,
        Some(b'1'..=b'9') => {
            digits(&mut i);
        }
        _ => return false,
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        if !digits(&mut i) {
            return false;
        }
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if !digits(&mut i) {
            return false;
        }
    }
    i == b.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::response::error::parameter_of;
    use serde_json::json;

    #[test]
    fn a_query_is_the_request_it_flattens() {
        let (value, format) = parse_query(
            "grade=6.3&list=1,2.5,3%20s&system.mass=10&system.stiffness=1000%20N%2Fm&force.amplitude=10&sweep.spacing=log\
             &sweep.points=3&flag=true&format=svg&excitation.segments.1.type=step\
             &excitation.segments.0.type=ramp&excitation.times=[0,0.1]&name=a+b",
        )
        .unwrap();
        assert_eq!(format, Some(Format::Svg));
        assert_eq!(
            value,
            json!({
                "system": {"mass": 10, "stiffness": "1000 N/m"},
                "force": {"amplitude": 10},
                "sweep": {"spacing": "log", "points": 3},
                "flag": true,
                "excitation": {"segments": [{"type": "ramp"}, {"type": "step"}], "times": [0, 0.1]},
                "name": "a b",
                "grade": 6.3,
                "list": "1,2.5,3 s",
            })
        );
        assert_eq!(parse_query("").unwrap(), (json!({}), None));
        assert_eq!(scalar_or_text("3 s"), json!("3 s"));
        assert_eq!(scalar_or_text("2.5"), json!(2.5));
    }

    #[test]
    fn bad_parameters_are_each_named() {
        let errors = parse_query(
            "system.mass=1&system.mass=2&system=3&a..b=1&format=png&x.1=2&t=[1,&force.amplitude.x=1&force.amplitude=2",
        )
        .unwrap_err();
        let named: Vec<(&str, &str)> = errors
            .iter()
            .map(|e| (e.parameter.as_deref().unwrap(), e.pointer.as_str()))
            .collect();
        assert_eq!(
            named,
            vec![
                ("system.mass", "/system/mass"),
                ("system", "/system"),
                ("a..b", "/a//b"),
                ("format", "/format"),
                ("t", "/t"),
                ("force.amplitude", "/force/amplitude"),
                ("x.1", "/x/1"),
            ],
            "{errors:#?}"
        );
        assert!(errors[0].detail.contains("twice"));
        assert!(
            errors[6].detail.contains("0 is missing"),
            "{}",
            errors[6].detail
        );
    }

    #[test]
    fn numbers_are_what_json_reads_as_numbers() {
        for n in ["0", "-0", "10", "-2.5", "1e5", "1.5E-3", "2e+2"] {
            assert!(is_json_number(n), "{n}");
            assert!(scalar(n).unwrap().is_number(), "{n}");
        }
        for t in [
            "", "-", "01", ".5", "5.", "1e", "0x10", "inf", "NaN", "1 kg", "+1",
        ] {
            assert!(!is_json_number(t), "{t}");
            assert_eq!(scalar(t).unwrap(), Value::String(t.into()), "{t}");
        }
        assert_eq!(scalar("10").unwrap(), json!(10));
    }

    #[test]
    fn pointers_become_parameters() {
        assert_eq!(parameter_of("/system/mass"), "system.mass");
        assert_eq!(
            parameter_of("/excitation/segments/0/type"),
            "excitation.segments.0.type"
        );
        assert_eq!(parameter_of(""), "");
    }

    #[test]
    fn etags_differ_by_query_and_format() {
        let a = etag("/v1/x", "a=1", Format::Json);
        assert_eq!(a, etag("/v1/x", "a=1", Format::Json));
        assert_ne!(a, etag("/v1/x", "a=2", Format::Json));
        assert_ne!(a, etag("/v1/x", "a=1", Format::Svg));
        assert!(
            a.starts_with("W/\"") && a.ends_with('"') && a.len() == 20,
            "{a}"
        );
        assert!(matches_etag(&a, &a));
        assert!(
            matches_etag(&format!("\"x\", {}", &a[2..]), &a),
            "the strong form matches"
        );
        assert!(!matches_etag("*", &a), "`*` is answered after validation");
        assert!(is_any(" * "));
        assert!(!matches_etag("W/\"0000000000000000\"", &a));
    }
}
