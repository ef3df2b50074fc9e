//! Hostile input: duplicate keys, extremes, and fuzzed bodies against every route.

use crate::helpers::spawn_app;
use proptest::prelude::*;
use serde_json::{Value, json};

/// Every analysis's route, and the batch's.
fn routes() -> Vec<String> {
    vibration_api::api::ANALYSES
        .iter()
        .chain(&["batch"])
        .map(|name| format!("/v1/{name}"))
        .collect()
}

#[tokio::test]
async fn a_key_given_twice_is_refused_not_silently_resolved() {
    let app = spawn_app().await;
    let a = app
        .post_raw(
            "/v1/free-response",
            Some("application/json"),
            br#"{"system": {"mass": 1, "stiffness": 100, "mass": 100}}"#.to_vec(),
        )
        .await;
    a.assert_problem(422);
    assert_eq!(a.field_errors()[0].0, "/system/mass");
    assert!(a.text.contains("given twice"), "{}", a.text);
}

#[tokio::test]
async fn extreme_numbers_are_answered_or_refused_never_a_5xx() {
    let app = spawn_app().await;
    for system in [
        json!({"mass": 1e308, "stiffness": 1e308}),
        json!({"mass": 1e-308, "stiffness": 1e308, "damping": 1e308}),
        json!({"mass": 1, "stiffness": 1e-308}),
        json!({"mass": -0.0, "stiffness": 1}),
        json!({"mass": 1, "stiffness": 1, "damping": -0.0}),
    ] {
        for route in ["/v1/free-response", "/v1/stability"] {
            let a = app
                .post(
                    route,
                    json!({"system": system, "initial": {"displacement": 1e308}}),
                )
                .await;
            assert!(a.status.as_u16() < 500, "{route} {system}: {}", a.text);
            assert!(
                !a.text.contains("NaN") && !a.text.contains("inf"),
                "{route} {system}: {}",
                &a.text[..a.text.len().min(300)]
            );
        }
    }
    let neg_zero = app
        .post(
            "/v1/free-response",
            json!({"system": {"mass": -0.0, "stiffness": 1}}),
        )
        .await;
    neg_zero.assert_problem(422);
    assert_eq!(neg_zero.field_errors()[0].0, "/system/mass");
}

/// JSON built from the names the routes know, with values of every type, nested.
fn json_like() -> impl Strategy<Value = Value> {
    let names = prop::sample::select(vec![
        "system",
        "mass",
        "stiffness",
        "damping",
        "damping_ratio",
        "natural_frequency",
        "initial",
        "displacement",
        "velocity",
        "samples",
        "duration",
        "points",
        "force",
        "amplitude",
        "frequency",
        "sweep",
        "from",
        "to",
        "spacing",
        "limit",
        "base",
        "acceleration",
        "road",
        "imbalance",
        "unbalance",
        "excitation",
        "type",
        "times",
        "forces",
        "polynomial",
        "m",
        "c",
        "k",
        "vary",
        "parameter",
        "spring",
        "series",
        "items",
        "analysis",
        "input",
        "friction",
        "torque",
        "speed",
        "rotor_mass",
        "balance_grade",
        "moment_of_inertia",
        "loss_factor",
    ]);
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<f64>()
            .prop_map(|f| serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number)),
        (-1e6f64..1e6).prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        prop::sample::select(vec![
            "10 kg",
            "3600 rpm",
            "0.25 g",
            "1 lbf*s^2/in",
            "x",
            "",
            "1e999 m",
            "linear",
            "log",
            "step",
            "table",
            "damping",
            "G6.3",
            "-5 N/m"
        ])
        .prop_map(Value::from),
    ];
    leaf.prop_recursive(4, 64, 8, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::btree_map(names.clone(), inner, 0..6).prop_map(|m| Value::Object(
                m.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
            )),
        ]
    })
}

fn check(
    runtime: &tokio::runtime::Runtime,
    app: &crate::helpers::TestApp,
    route: &str,
    body: Vec<u8>,
) -> Result<(), TestCaseError> {
    let a = runtime.block_on(app.post_raw(route, Some("application/json"), body));
    let status = a.status.as_u16();
    prop_assert!(
        status < 500,
        "{route}: {status} {}",
        &a.text[..a.text.len().min(400)]
    );
    if status >= 400 {
        prop_assert_eq!(a.content_type(), "application/problem+json");
    } else {
        prop_assert!(!a.text.contains("NaN"));
    }
    Ok(())
}

#[test]
fn fuzzed_bodies_never_crash_any_route() {
    let runtime = tokio::runtime::Runtime::new().expect("runtime");
    let app = runtime.block_on(spawn_app());
    // A runner per run: one runner counts its cases across runs.
    let runner = || {
        proptest::test_runner::TestRunner::new(ProptestConfig {
            cases: 96,
            ..ProptestConfig::default()
        })
    };
    for route in routes() {
        let route = route.as_str();
        runner()
            .run(&prop::collection::vec(any::<u8>(), 0..200), |bytes| {
                check(&runtime, &app, route, bytes)
            })
            .unwrap_or_else(|e| panic!("{route} with bytes: {e}"));
        runner()
            .run(&json_like(), |value| {
                check(&runtime, &app, route, value.to_string().into_bytes())
            })
            .unwrap_or_else(|e| panic!("{route} with JSON: {e}"));
    }
    // The cases really went over the socket: the server counted them.
    let metrics = runtime.block_on(app.get("/metrics")).text;
    let posts: u64 = metrics
        .lines()
        .filter(|l| l.starts_with("http_requests_total{") && l.contains("method=\"POST\""))
        .filter_map(|l| l.rsplit_once(' ').and_then(|(_, n)| n.parse::<u64>().ok()))
        .sum();
    assert!(
        posts >= 12 * 2 * 96,
        "only {posts} requests reached the server"
    );
}

/// `null` is how JSON leaves a field out: each field of each analysis's example (and every
/// other documented field) set to `null` in turn is answered or refused, never a 5xx. (Found
/// by schemathesis: `"system": null` with `damping` was a 500, the check for a missing field
/// having looked for the key rather than a value.)
#[tokio::test]
async fn any_field_set_to_null_is_answered_or_refused_never_a_5xx() {
    let app = spawn_app().await;
    let spec = vibration_api::api::openapi();
    let mut tried = 0;
    for (path, ops) in spec["paths"].as_object().expect("paths") {
        let Some(get) = ops.get("get").filter(|_| path.starts_with("/v1/")) else {
            continue;
        };
        let schema = &ops["post"]["requestBody"]["content"]["application/json"]["schema"];
        let name = schema["$ref"].as_str().and_then(|r| r.rsplit('/').next());
        let example = name
            .map(|n| spec["components"]["schemas"][n]["example"].clone())
            .filter(Value::is_object)
            .expect("every request schema has an example");
        let fields = get["parameters"].as_array().expect("parameters");
        for field in fields.iter().filter_map(|p| p["name"].as_str()) {
            if field == "format" {
                continue;
            }
            // Each level of the dotted path in turn: `system`, then `system.mass`.
            let parts: Vec<&str> = field.split('.').collect();
            for depth in 1..=parts.len() {
                let mut body = example.clone();
                let mut node = &mut body;
                for part in &parts[..depth - 1] {
                    if !node[*part].is_object() {
                        node[*part] = json!({});
                    }
                    node = &mut node[*part];
                }
                node[parts[depth - 1]] = Value::Null;
                let answer = app.post(path, body.clone()).await;
                tried += 1;
                assert!(
                    answer.status.as_u16() < 500,
                    "{path} with {} = null: {}\n{body}",
                    parts[..depth].join("."),
                    answer.text
                );
            }
        }
    }
    assert!(tried > 300, "{tried} requests");
    // The cases that were 500s: a field that another one needs, given as null.
    for (path, body) in [
        (
            "/v1/damping-conversions",
            json!({"damping": 0.0, "system": null}),
        ),
        (
            "/v1/damping-conversions",
            json!({"half_power_bandwidth": 1, "natural_frequency": null}),
        ),
        (
            "/v1/balancing-limit",
            json!({"system": {"mass": 181.92, "natural_frequency": "10.4 Hz"},
            "frequency": "500 rpm", "limit": {"acceleration": "0.1 g"},
            "balance_grade": "G6.3", "rotor_mass": null}),
        ),
    ] {
        let answer = app.post(path, body.clone()).await;
        answer.assert_problem(422);
        assert!(!answer.field_errors().is_empty(), "{body}: {}", answer.text);
    }
}
