//! The last pass over the generated OpenAPI document: what utoipa's derives cannot say.
//!
//! - Answers: every field an answer always carries is `required` (nullable where it may be
//!   `null`), so that typed clients get `T | null`, not an optional `T | null | undefined`.
//!   utoipa marks an `Option` field optional, whatever serde does; our answers serialise every
//!   field (the few that are left out when empty are listed in [`SOMETIMES_ABSENT`]).
//! - The batch: an item is a `oneOf` over the analyses, `analysis` its discriminator, each with
//!   its own typed `input`; a result, each with its own typed `body` (the answer, or a problem).
//! - `x-scales`: the base units an analysis that reads an absolute standard still follows.
//! - Headers of the answers (`x-request-id`, `ETag`, `Cache-Control`, `Vary`, `Retry-After`,
//!   `Allow`) and the `format` parameter that every analysis's `POST` honours.

use crate::api::analyses::ANALYSES;
use crate::api::response::format::Format;
use serde_json::{Map, Value, json};

/// Answer schemas with fields that are left out, rather than `null`, when they do not apply:
/// a problem's optional members, and the equivalent system's `system`, which is sent on to the
/// other analyses as it is (so it has only the fields of its kind).
const SOMETIMES_ABSENT: [&str; 3] = ["Problem", "FieldError", "SystemOutput"];

/// Applies every step of this pass; `plots` are the analyses' plot defaults (for the
/// playground: `x-plot-defaults` on their operations), `summaries` their key answers
/// (`x-summary`), `variants` the fields each `type` takes (`x-variants`).
pub fn finish(
    doc: &mut Value,
    plots: &[(&str, &[crate::api::analysis::PlotDefault])],
    summaries: &[(&str, &[(&str, &str)])],
    variants: &[(&str, Value)],
    scales: &[(&str, crate::api::analysis::Scales)],
) {
    require_answer_fields(doc);
    document_scales(doc, scales);
    batch_union(doc);
    document_headers(doc);
    document_post_format(doc);
    document_plot_defaults(doc, plots);
    document_summaries(doc, summaries);
    document_system_form(doc);
    document_variants(doc, variants);
    document_arrow(doc);
    document_figure(doc);
}

/// `x-variants` on each object whose `type` picks the fields it takes (a transient's and a
/// shock's excitation, a record to identify): which fields each type takes, so that the
/// playground's form shows those of the chosen type only.
fn document_variants(doc: &mut Value, variants: &[(&str, Value)]) {
    for (name, fields) in variants {
        if let Some(schema) = doc.pointer_mut(&format!("/components/schemas/{name}")) {
            schema["x-variants"] = fields.clone();
        }
    }
}

/// The Arrow IPC stream beside every CSV answer ([`crate::api::response::arrow`]): the same table, binary.
fn document_arrow(doc: &mut Value) {
    document_beside(
        doc,
        "text/csv",
        crate::api::response::format::ARROW_STREAM,
        json!({"schema": {"type": "string", "format": "binary"}}),
        " With `Accept: application/vnd.apache.arrow.stream` (or `format=arrow`): the same table \
         as an Arrow IPC stream, each field's unit in its metadata, the answer's scalars in the \
         schema's.",
    );
}

/// The figure as data beside every SVG answer ([`crate::api::response::plot::FigureData`]).
fn document_figure(doc: &mut Value) {
    document_beside(
        doc,
        "image/svg+xml",
        crate::api::response::format::FIGURE_JSON,
        json!({"schema": {"$ref": "#/components/schemas/Figure"}}),
        " With `Accept: application/vnd.vibration.figure+json` (or `format=figure`): what the \
         SVG draws, as data — its panels, lines (each reduced to the extremes of at most 4,000 \
         buckets) and marks — for a page that draws it itself.",
    );
}

/// A representation `media` (its content `content`, its description `said`) beside every 200
/// answer that has the representation `beside`, on both operations of each path.
fn document_beside(doc: &mut Value, beside: &str, media: &str, content: Value, said: &str) {
    let Some(Value::Object(paths)) = doc.get_mut("paths") else {
        return;
    };
    let has = format!("/content/{}", beside.replace('/', "~1"));
    for item in paths.values_mut() {
        for method in ["get", "post"] {
            let Some(ok) = item.pointer_mut(&format!("/{method}/responses/200")) else {
                continue;
            };
            if ok.pointer(&has).is_none() {
                continue;
            }
            ok["content"][media] = content.clone();
            if let Some(Value::String(text)) = ok.get_mut("description") {
                text.push_str(said);
            }
        }
    }
}

/// `x-form` on the system object (the component, and the inline copy that adds `q_factor`):
/// how the playground's form offers it ([`crate::api::inputs::system::form_model`]).
fn document_system_form(doc: &mut Value) {
    let model = crate::api::inputs::system::form_model();
    let dimensions = crate::api::inputs::system::field_dimensions();
    // The system's quantities' dimensions (its reader is not declared: utoipa's `value_type`
    // keeps no extension).
    let dimension = |schema: &mut Value| {
        for (field, d) in &dimensions {
            if let Some(p) = schema.pointer_mut(&format!("/properties/{field}")) {
                p["x-dimension"] = crate::api::request::schema::dimension_json(*d);
            }
        }
    };
    if let Some(schema) = doc.pointer_mut("/components/schemas/SystemInput") {
        schema["x-form"] = model.clone();
        dimension(schema);
    }
    let Some(Value::Object(schemas)) = doc.pointer_mut("/components/schemas") else {
        return;
    };
    for schema in schemas.values_mut() {
        if let Some(system) = schema.pointer_mut("/properties/system")
            && system.get("$ref").is_none()
            && system.get("properties").is_some()
        {
            system["x-form"] = model.clone();
            dimension(system);
        }
    }
}

/// `x-scales` on both operations of each analysis that reads an absolute standard: the base
/// units its answer still follows (`axes`), the request fields that bring the standard in
/// (`fields`, as pointers; none: always), and why ([`crate::api::analysis::Analysis::SCALES`]).
fn document_scales(doc: &mut Value, scales: &[(&str, crate::api::analysis::Scales)]) {
    for (analysis, s) in scales {
        let fields: Vec<String> = s.fields.iter().map(|f| format!("/{f}")).collect();
        let value = json!({"axes": s.axes, "fields": fields, "why": s.why});
        for method in ["get", "post"] {
            if let Some(op) = doc.pointer_mut(&format!("/paths/~1v1~1{analysis}/{method}")) {
                op["x-scales"] = value.clone();
            }
        }
    }
}

/// `x-summary` on both operations of each analysis: the key answers (a JSON pointer into the
/// answer and a label with its unit), which the playground and the embeds show as results.
fn document_summaries(doc: &mut Value, summaries: &[(&str, &[(&str, &str)])]) {
    for (analysis, items) in summaries {
        let list: Vec<Value> = items
            .iter()
            .map(|(pointer, label)| serde_json::json!({"pointer": pointer, "label": label}))
            .collect();
        for method in ["get", "post"] {
            if let Some(op) = doc.pointer_mut(&format!("/paths/~1v1~1{analysis}/{method}")) {
                op["x-summary"] = Value::Array(list.clone());
            }
        }
    }
}

/// `x-plot-defaults` on both operations of each analysis that has them: the query parameters
/// that turn its example into a useful plot.
fn document_plot_defaults(doc: &mut Value, plots: &[(&str, &[crate::api::analysis::PlotDefault])]) {
    for (analysis, defaults) in plots.iter().filter(|(_, d)| !d.is_empty()) {
        let values: Map<String, Value> = defaults
            .iter()
            .map(|(path, v)| (path.join("."), Value::from(*v)))
            .collect();
        for method in ["get", "post"] {
            if let Some(op) = doc.pointer_mut(&format!("/paths/~1v1~1{analysis}/{method}")) {
                op["x-plot-defaults"] = Value::Object(values.clone());
            }
        }
    }
}

fn schema_name(reference: &str) -> Option<&str> {
    reference.strip_prefix("#/components/schemas/")
}

/// The names of the component schemas a value refers to, transitively.
fn referenced(doc: &Value, start: &Value, out: &mut Vec<String>) {
    match start {
        Value::Object(map) => {
            if let Some(name) = map
                .get("$ref")
                .and_then(Value::as_str)
                .and_then(schema_name)
                && !out.iter().any(|n| n == name)
            {
                out.push(name.to_string());
                if let Some(schema) = doc.pointer(&format!("/components/schemas/{name}")) {
                    referenced(doc, schema, out);
                }
            }
            map.values().for_each(|v| referenced(doc, v, out));
        }
        Value::Array(items) => items.iter().for_each(|v| referenced(doc, v, out)),
        _ => {}
    }
}

/// The schemas of the success answers of every route.
fn answer_schemas(doc: &Value) -> Vec<String> {
    let mut names = Vec::new();
    for item in doc["paths"]
        .as_object()
        .into_iter()
        .flatten()
        .map(|(_, v)| v)
    {
        for op in item.as_object().into_iter().flatten().map(|(_, v)| v) {
            for (status, response) in op["responses"].as_object().into_iter().flatten() {
                if status.starts_with('2') {
                    referenced(doc, &response["content"], &mut names);
                }
            }
        }
    }
    names.retain(|n| !SOMETIMES_ABSENT.contains(&n.as_str()));
    names
}

/// Marks every field of every answer schema required.
fn require_answer_fields(doc: &mut Value) {
    for name in answer_schemas(doc) {
        let Some(schema) = doc.pointer_mut(&format!("/components/schemas/{name}")) else {
            continue;
        };
        let Some(props) = schema.get("properties").and_then(Value::as_object) else {
            continue;
        };
        let all: Vec<Value> = props.keys().map(|k| Value::from(k.as_str())).collect();
        schema["required"] = Value::Array(all);
    }
}

/// The schema an analysis's `POST` takes, and the one it answers with.
fn analysis_schemas(doc: &Value, analysis: &str) -> Option<(Value, Value)> {
    let post = doc.pointer(&format!("/paths/~1v1~1{analysis}/post"))?;
    let request = post.pointer("/requestBody/content/application~1json/schema")?;
    let answer = post.pointer("/responses/200/content/application~1json/schema")?;
    Some((request.clone(), answer.clone()))
}

/// Component names for an analysis: `free-response` → `FreeResponse`.
fn camel(analysis: &str) -> String {
    analysis
        .split('-')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

/// The batch item and result as discriminated unions over the analyses.
fn batch_union(doc: &mut Value) {
    let mut items = Vec::new();
    let mut results = Vec::new();
    let mut item_mapping = Map::new();
    let mut result_mapping = Map::new();
    let mut new_schemas = Map::new();
    for analysis in ANALYSES {
        let Some((request, answer)) = analysis_schemas(doc, analysis) else {
            continue;
        };
        let name = camel(analysis);
        let literal = json!({"type": "string", "enum": [analysis], "example": analysis,
                             "description": "The analysis: its route is `/v1/<analysis>`."});
        let described = |schema: &Value, text: &str| {
            let mut schema = schema.clone();
            if let Some(map) = schema.as_object_mut() {
                map.insert("description".into(), Value::from(text));
            }
            schema
        };
        let request = described(&request, "Its request body, exactly as its route takes it.");
        new_schemas.insert(
            format!("{name}Item"),
            json!({
                "type": "object",
                "description": format!("A `{analysis}` item: its `input` is the request of `POST /v1/{analysis}`."),
                "required": ["analysis", "input"],
                "properties": {"analysis": literal, "input": request},
            }),
        );
        new_schemas.insert(
            format!("{name}Result"),
            json!({
                "type": "object",
                "description": format!("The answer to a `{analysis}` item: the route's answer, or a problem."),
                "required": ["analysis", "status", "body"],
                "properties": {
                    "analysis": literal,
                    "status": {"type": "integer", "description": "The HTTP status its route gives (200, or the problem's status).", "example": 200},
                    "body": {"oneOf": [answer, {"$ref": "#/components/schemas/Problem"}],
                             "description": "The route's JSON answer (status 200), or a problem (RFC 9457, pointers into this item's `input`)."},
                },
            }),
        );
        let item_ref = format!("#/components/schemas/{name}Item");
        let result_ref = format!("#/components/schemas/{name}Result");
        items.push(json!({"$ref": item_ref}));
        results.push(json!({"$ref": result_ref}));
        item_mapping.insert(analysis.to_string(), Value::from(item_ref));
        result_mapping.insert(analysis.to_string(), Value::from(result_ref));
    }
    let Some(schemas) = doc
        .pointer_mut("/components/schemas")
        .and_then(Value::as_object_mut)
    else {
        return;
    };
    for (key, mapping, alternatives) in [
        ("BatchItem", item_mapping, items),
        ("BatchResult", result_mapping, results),
    ] {
        let description = schemas
            .get(key)
            .and_then(|s| s.get("description"))
            .cloned()
            .unwrap_or(Value::from("One analysis of the batch."));
        schemas.insert(
            key.to_string(),
            json!({
                "description": description,
                "oneOf": alternatives,
                "discriminator": {"propertyName": "analysis", "mapping": mapping},
            }),
        );
    }
    schemas.extend(new_schemas);
}

fn header(description: &str, example: &str) -> Value {
    json!({"description": description, "schema": {"type": "string"}, "example": example})
}

/// The headers of the answers, on every response of every operation that has them.
fn document_headers(doc: &mut Value) {
    let Some(paths) = doc.get_mut("paths").and_then(Value::as_object_mut) else {
        return;
    };
    for (path, item) in paths.iter_mut() {
        let analysis = path.starts_with("/v1/") && path != "/v1/batch";
        for (method, op) in item.as_object_mut().into_iter().flatten() {
            let Some(responses) = op.get_mut("responses").and_then(Value::as_object_mut) else {
                continue;
            };
            for (status, response) in responses.iter_mut() {
                if response.get("$ref").is_some() {
                    continue;
                }
                let mut headers = Map::new();
                headers.insert(
                    "x-request-id".into(),
                    header(
                        "The request's id: the client's `x-request-id` if it sent one, else generated; in the logs too.",
                        "0f8c2b1e-5d4a-4c3b-9a7e-2d1f0b9c8a76",
                    ),
                );
                if method == "get" && analysis && (status == "200" || status == "304") {
                    headers.insert("ETag".into(), header("A weak validator of the answer: the service's version, the URL and the format. Send it back in `If-None-Match` for a 304.", "W/\"1f3a9c0d2b4e5f60\""));
                    headers.insert(
                        "Cache-Control".into(),
                        header(
                            "How long caches may keep the answer: a pure function of its URL.",
                            "public, max-age=86400",
                        ),
                    );
                    headers.insert(
                        "Vary".into(),
                        header("The answer depends on `Accept` too.", "Accept"),
                    );
                }
                if status == "503" {
                    headers.insert(
                        "Retry-After".into(),
                        header(
                            "Seconds to wait before trying again (when every heavy slot is busy).",
                            "1",
                        ),
                    );
                }
                if status == "405" {
                    headers.insert(
                        "Allow".into(),
                        header("The methods the route allows.", "GET, POST"),
                    );
                }
                if let Some(map) = response.as_object_mut() {
                    map.insert("headers".into(), Value::Object(headers));
                }
            }
        }
    }
}

/// The `format` query parameter, which every analysis's `POST` honours as its `GET` does.
fn document_post_format(doc: &mut Value) {
    for analysis in ANALYSES {
        let Some(post) = doc.pointer_mut(&format!("/paths/~1v1~1{analysis}/post")) else {
            continue;
        };
        post["parameters"] = json!([{
            "name": "format",
            "in": "query",
            "required": false,
            "description": Format::PARAMETER_DOC,
            "schema": {"type": "string", "enum": Format::NAMES},
            "example": "csv",
        }]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_analyses_become_component_names() {
        assert_eq!(camel("free-response"), "FreeResponse");
        assert_eq!(camel("stability"), "Stability");
    }

    #[test]
    fn every_answer_field_is_required_and_the_batch_is_a_union() {
        let doc = crate::api::router::openapi();
        let props = &doc["components"]["schemas"]["Properties"];
        let required = props["required"].as_array().expect("required").len();
        assert_eq!(
            required,
            props["properties"].as_object().expect("properties").len()
        );
        let item = &doc["components"]["schemas"]["BatchItem"];
        assert_eq!(item["oneOf"].as_array().map(Vec::len), Some(ANALYSES.len()));
        assert_eq!(
            doc["components"]["schemas"]["FreeResponseItem"]["properties"]["input"]["$ref"],
            "#/components/schemas/FreeResponseRequest"
        );
        // Problems keep their optional members.
        assert!(
            doc["components"]["schemas"]["Problem"]["required"]
                .as_array()
                .is_some_and(|r| !r.iter().any(|n| n == "instance"))
        );
    }
}
