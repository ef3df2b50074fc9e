//! Requests declared once (`#[request]`): what the spec states of a field is what its reader
//! does. The bounds and defaults come from the served spec, so every declared field is held
//! without a line written here.

use crate::helpers::spawn_app;
use serde_json::{Value, json};

/// A schema with its `$ref`, `allOf` and non-null `oneOf` resolved.
fn resolve<'a>(spec: &'a Value, mut schema: &'a Value) -> &'a Value {
    for _ in 0..16 {
        if let Some(r) = schema["$ref"].as_str() {
            schema = &spec["components"]["schemas"][r.rsplit('/').next().unwrap_or("")];
        } else if let Some(first) = schema["allOf"].as_array().and_then(|a| a.first()) {
            schema = first;
        } else if let Some(alt) = schema["oneOf"]
            .as_array()
            .and_then(|a| a.iter().find(|s| s["type"] != "null"))
        {
            schema = alt;
        } else {
            break;
        }
    }
    schema
}

/// The numeric leaves of an example, each with its JSON Pointer and the schema of its
/// property (objects only: a list's items carry no bounds of their own).
fn leaves<'a>(
    spec: &'a Value,
    schema: &'a Value,
    value: &Value,
    at: &str,
    out: &mut Vec<(String, &'a Value)>,
) {
    let Value::Object(map) = value else { return };
    for (key, v) in map {
        let Some(property) = resolve(spec, schema)["properties"].get(key) else {
            continue;
        };
        let here = format!("{at}/{key}");
        match v {
            Value::Object(_) => leaves(spec, property, v, &here, out),
            Value::Number(_) | Value::String(_) => out.push((here, property)),
            _ => {}
        }
    }
}

/// A value just outside a property's declared bound (in the field's own unit, as a bare
/// number), when it declares one tighter than the range rule's ±1e100.
fn outside(property: &Value) -> Option<f64> {
    let bound = |key: &str| property[key].as_f64().filter(|b| b.abs() < 1e100);
    if let Some(b) = bound("exclusiveMinimum") {
        Some(b)
    } else if let Some(b) = bound("minimum") {
        Some(b - b.abs().max(1.0))
    } else if let Some(b) = bound("exclusiveMaximum") {
        Some(b)
    } else {
        bound("maximum").map(|b| b + b.abs().max(1.0))
    }
}

fn set(value: &mut Value, pointer: &str, to: Value) {
    if let Some(slot) = value.pointer_mut(pointer) {
        *slot = to;
    }
}

/// Every bound the spec declares on a field of an example is the reader's: a value just
/// outside it is refused, at that field.
#[tokio::test]
async fn every_declared_bound_in_the_spec_is_enforced_at_its_field() {
    let app = spawn_app().await;
    let spec = app.get("/openapi.json").await.body;
    let mut checked = 0;
    for name in vibration_api::api::ANALYSES {
        let post = &spec["paths"][format!("/v1/{name}")]["post"];
        let schema = &post["requestBody"]["content"]["application/json"]["schema"];
        let example = resolve(&spec, schema)["example"].clone();
        let mut found = Vec::new();
        leaves(&spec, schema, &example, "", &mut found);
        for (pointer, property) in found {
            let Some(x) = outside(property) else { continue };
            let mut body = example.clone();
            set(&mut body, &pointer, json!(x));
            let a = app.post(&format!("/v1/{name}"), body.clone()).await;
            a.assert_problem(422);
            assert!(
                a.field_errors().iter().any(|(p, _)| *p == pointer),
                "{name}: {pointer} = {x} (declared {property}) not refused there: {}",
                a.text
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 20,
        "only {checked} declared bounds in the examples"
    );
}

/// The default a field's description states ("Default: `peak`."), read back from the spec.
fn declared_default(property: &Value) -> Value {
    // utoipa puts the description of a `$ref` beside `null` inside the `oneOf`.
    let description = std::iter::once(property)
        .chain(property["oneOf"].as_array().into_iter().flatten())
        .chain(property["allOf"].as_array().into_iter().flatten())
        .find_map(|s| s["description"].as_str())
        .unwrap_or("");
    let text = description
        .split("Default: `")
        .nth(1)
        .and_then(|rest| rest.split('`').next())
        .unwrap_or_else(|| panic!("no default stated in {description:?}"));
    serde_json::from_str(text).unwrap_or_else(|_| Value::from(text))
}

/// A field left out means the default its description states, exactly as if it were given.
#[tokio::test]
async fn an_omitted_field_means_its_declared_default() {
    let app = spawn_app().await;
    let spec = app.get("/openapi.json").await.body;
    let schemas = &spec["components"]["schemas"];
    let measure = declared_default(&schemas["AmplitudeConversionRequest"]["properties"]["measure"]);
    assert_eq!(measure, "peak");
    let base = json!({"frequency": "50 Hz", "velocity": "4.5 mm/s"});
    let mut given = base.clone();
    given["measure"] = measure;
    let (a, b) = (
        app.post("/v1/amplitude-conversions", base).await,
        app.post("/v1/amplitude-conversions", given).await,
    );
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body, b.body);
    let points = declared_default(&schemas["SweepInput"]["properties"]["points"]);
    let swept = app
        .post(
            "/v1/forced-response",
            json!({"system": {"mass": 1, "stiffness": 100}, "force": {"amplitude": 1},
                   "sweep": {"from": 0, "to": 10}}),
        )
        .await;
    assert_eq!(swept.status, 200, "{}", swept.text);
    assert_eq!(
        swept.body["sweep"]["frequency_hz"]
            .as_array()
            .unwrap()
            .len() as u64,
        points.as_u64().unwrap()
    );
}

/// A name of a declared set that is a typo of one is answered with it.
#[tokio::test]
async fn a_mistyped_name_is_answered_with_the_closest_one() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/amplitude-conversions",
            json!({"frequency": 50, "velocity": 1, "measure": "rsm"}),
        )
        .await;
    a.assert_problem(422);
    let errors = a.field_errors();
    assert_eq!(errors[0].0, "/measure");
    assert!(
        errors[0].1.contains("did you mean \"rms\""),
        "{:?}",
        errors[0]
    );
}

/// A recursion of declarations (a spring of springs) stops at its declared depth, with the
/// field that went too deep named.
#[tokio::test]
async fn a_spring_nested_past_its_declared_depth_is_refused_there() {
    let app = spawn_app().await;
    let nest = |depth: usize| {
        let mut spring = json!({"stiffness": "1 kN/m"});
        for _ in 0..depth {
            spring = json!({"series": [spring]});
        }
        spring
    };
    let ok = app
        .post(
            "/v1/equivalent-system",
            json!({"spring": nest(8), "mass": {"mass": 1}}),
        )
        .await;
    assert_eq!(ok.status, 200, "{}", ok.text);
    let deep = app
        .post(
            "/v1/equivalent-system",
            json!({"spring": nest(9), "mass": {"mass": 1}}),
        )
        .await;
    deep.assert_problem(422);
    let pointer = format!("/spring{}/series", "/series/0".repeat(8));
    assert!(
        deep.field_errors()
            .iter()
            .any(|(p, d)| *p == pointer && d.contains("nested at most 8 deep")),
        "{}",
        deep.text
    );
}

/// Schemathesis found it: a `null` item in a list (`"phases": [null]`) was refused without a
/// word, and the one path answered 500. Every item of every declared list is now read against
/// its field, and a `null` one is a 422 at its index, in every analysis that takes a list.
#[tokio::test]
async fn a_null_in_a_list_is_a_422_at_its_index() {
    let app = spawn_app().await;
    let frf = json!({"record": {"type": "frequency_response",
        "frequencies": [1, 2, 3, 4, 5, 6, 7, 8], "amplitudes": [1, 2, 3, 4, 3, 2, 1, 1],
        "phases": [null, 1, 2, 3, 4, 5, 6, 7]}});
    let cases = [
        ("/v1/identify", frf, "/record/phases/0"),
        (
            "/v1/transient-response",
            json!({"system": {"mass": 1, "stiffness": 100},
                   "excitation": {"type": "table", "times": [0, null], "forces": [1, 2]}}),
            "/excitation/times/1",
        ),
        (
            "/v1/field-balancing",
            json!({"planes": 2, "initial": [null, {"amplitude": 1, "phase": 0}],
                   "trials": [{"mass": 1, "angle": 0}, {"mass": 1, "angle": 90}],
                   "with_trial": [[{"amplitude": 1, "phase": 0}, {"amplitude": 1, "phase": 0}],
                                  [{"amplitude": 1, "phase": 0}, {"amplitude": 1, "phase": 0}]]}),
            "/initial/0",
        ),
        (
            "/v1/equivalent-system",
            json!({"spring": {"series": [null]}, "mass": {"mass": 1}}),
            "/spring/series/0",
        ),
    ];
    for (path, body, pointer) in cases {
        let a = app.post(path, body).await;
        a.assert_problem(422);
        assert!(
            a.field_errors().iter().any(|(p, _)| p == pointer),
            "{path}: {}",
            a.text
        );
    }
}

/// The spec's `x-variants` (which fields each `type` takes: the playground shows those of the
/// chosen type only) say what the service checks. For every type of each group that has them,
/// the analysis's example with that group replaced by the type and exactly its fields (each
/// field's own example) draws no error about which fields apply; one field more draws "does
/// not apply to type".
#[tokio::test]
async fn each_types_fields_in_the_spec_are_those_the_service_takes() {
    let app = spawn_app().await;
    let spec = app.get("/openapi.json").await.body;
    let schemas = &spec["components"]["schemas"];
    let example_of = |property: &Value| {
        let first = &property["examples"][0];
        if first.is_null() {
            property["example"].clone()
        } else {
            first.clone()
        }
    };
    for (route, group, schema) in [
        ("/v1/transient-response", "excitation", "ExcitationInput"),
        ("/v1/shock-response-spectrum", "excitation", "ShockInput"),
        ("/v1/identify", "record", "RecordInput"),
    ] {
        let variants = &schemas[schema]["x-variants"];
        assert_eq!(variants["property"], "type", "{schema}");
        let properties = schemas[schema]["properties"]
            .as_object()
            .expect("properties");
        let request = spec["paths"][route]["post"]["requestBody"]["content"]["application/json"]
            ["schema"]["$ref"]
            .as_str()
            .and_then(|r| r.rsplit('/').next())
            .expect("a request schema");
        let example = &schemas[request]["example"];
        let kinds = variants["fields"].as_object().expect("fields by type");
        let listed = schemas[schema]["properties"]["type"]["$ref"]
            .as_str()
            .and_then(|r| r.rsplit('/').next())
            .map(|t| schemas[t]["enum"].clone())
            .expect("the type's names");
        let mut names: Vec<&str> = listed
            .as_array()
            .expect("names")
            .iter()
            .filter_map(Value::as_str)
            .collect();
        names.sort_unstable();
        assert_eq!(
            kinds.keys().map(String::as_str).collect::<Vec<_>>(),
            names,
            "{schema}: every type"
        );
        for (kind, fields) in kinds {
            let fields: Vec<&str> = fields
                .as_array()
                .expect("names")
                .iter()
                .filter_map(Value::as_str)
                .collect();
            let mut given = json!({"type": kind});
            for f in &fields {
                given[*f] = example_of(&properties[*f]);
            }
            let mut body = example.clone();
            body[group] = given.clone();
            let answer = app.post(route, body.clone()).await;
            let about_fields: Vec<_> = answer
                .field_errors()
                .into_iter()
                .filter(|(at, detail)| {
                    at.starts_with(&format!("/{group}/"))
                        && (detail.contains("does not apply") || detail.starts_with("required"))
                })
                .collect();
            assert!(
                about_fields.is_empty(),
                "{route} {kind} with {fields:?}: {about_fields:?}"
            );
            if let Some(extra) = properties
                .keys()
                .find(|k| *k != "type" && !fields.contains(&k.as_str()))
            {
                body[group][extra] = example_of(&properties[extra]);
                let answer = app.post(route, body).await;
                assert!(
                    answer
                        .field_errors()
                        .iter()
                        .any(|(at, detail)| at == &format!("/{group}/{extra}")
                            && detail.contains("does not apply to type")),
                    "{route} {kind} with {extra} too: {}",
                    answer.text
                );
            }
        }
    }
}

/// `required_with` and `required_unless` as a user meets them: the field named, why it is
/// required, and nothing asked for when the condition does not hold.
#[tokio::test]
async fn a_field_required_with_or_unless_another_is_asked_for_only_then() {
    let app = spawn_app().await;
    let system = json!({"mass": "10 kg", "stiffness": "40 kN/m", "damping_ratio": 0.05});
    let imbalance = json!({"unbalance": "120 g*mm"});
    crate::helpers::assert_each_refused(
        &app,
        "/v1/rotating-imbalance",
        vec![(
            json!({"system": system, "imbalance": imbalance}),
            "/frequency",
            "required: a frequency",
        )],
    )
    .await;
    let swept = app
        .post(
            "/v1/rotating-imbalance",
            json!({"system": system, "imbalance": imbalance,
                   "sweep": {"from": 1, "to": 100, "points": 20}}),
        )
        .await;
    assert_eq!(swept.status, 200, "{}", swept.text);
    let spring = json!({"stiffness": "2 kN/m"});
    crate::helpers::assert_each_refused(
        &app,
        "/v1/equivalent-system",
        vec![
            (json!({"spring": spring}), "/mass", "required with spring"),
            // An invalid spring is still given: the mass is asked for beside its error.
            (
                json!({"spring": {"stiffness": -1}}),
                "/mass",
                "required with spring",
            ),
        ],
    )
    .await;
    let pendulum = app
        .post(
            "/v1/equivalent-system",
            json!({"pendulum": {"length": "1 m"}}),
        )
        .await;
    assert_eq!(pendulum.status, 200, "{}", pendulum.text);
}

/// A torsional system makes the loads torques wherever the system stands in the body (its
/// kind is read from the body before any field), and an error in it names its own field.
#[tokio::test]
async fn a_torsional_systems_kind_does_not_depend_on_the_order_of_the_fields() {
    let app = spawn_app().await;
    let system = json!({"moment_of_inertia": "0.5 kg*m^2", "torsional_stiffness": "2000 N*m/rad",
                        "damping_ratio": 0.05});
    let force = json!({"amplitude": "10 N*m", "frequency": 5});
    // serde_json keeps the keys sorted: "force" is read before "system" either way; the
    // answer must not depend on it.
    let a = app
        .post(
            "/v1/forced-response",
            json!({"force": force, "system": system}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    crate::helpers::assert_each_refused(
        &app,
        "/v1/forced-response",
        vec![(
            json!({"force": {"amplitude": "10 N", "frequency": 5}, "system": system}),
            "/force/amplitude",
            "expected a torque",
        )],
    )
    .await;
}
