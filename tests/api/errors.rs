//! Every error class, from every layer, is problem+json naming what was wrong.

use crate::helpers::{TestApp, spawn_app, spawn_app_with};
use serde_json::json;
use std::time::Duration;
use vibration_api::api::Config;

const FREE: &str = "/v1/free-response";

#[tokio::test]
async fn malformed_json_is_400_with_line_and_column() {
    let app = spawn_app().await;
    let answer = app
        .post_raw(
            FREE,
            Some("application/json"),
            b"{\n  \"system\": {\"mass\": 1,}\n}".to_vec(),
        )
        .await;
    answer.assert_problem(400);
    assert_eq!(answer.body["line"], 2);
    assert_eq!(answer.body["column"], 24);
    assert!(
        answer.body["detail"]
            .as_str()
            .unwrap_or("")
            .contains("line 2, column 24")
    );
}

#[tokio::test]
async fn an_empty_body_is_400_saying_so() {
    let app = spawn_app().await;
    let answer = app
        .post_raw(FREE, Some("application/json"), Vec::new())
        .await;
    answer.assert_problem(400);
    assert!(answer.text.contains("empty"), "{}", answer.text);
}

#[tokio::test]
async fn a_body_that_is_not_declared_json_is_415() {
    let app = spawn_app().await;
    for content_type in [
        Some("text/plain"),
        Some("application/x-www-form-urlencoded"),
        None,
    ] {
        let answer = app.post_raw(FREE, content_type, b"{}".to_vec()).await;
        answer.assert_problem(415);
        assert!(answer.text.contains("application/json"), "{}", answer.text);
    }
    // A charset parameter and a +json type are fine.
    let ok = app
        .post_raw(
            FREE,
            Some("application/json; charset=utf-8"),
            b"{}".to_vec(),
        )
        .await;
    assert_eq!(ok.status, 422, "{}", ok.text);
}

#[tokio::test]
async fn an_unknown_path_is_404_problem() {
    let app = spawn_app().await;
    let answer = app.get("/v1/free-responses").await;
    answer.assert_problem(404);
    assert!(
        answer.text.contains("/v1/free-responses"),
        "{}",
        answer.text
    );
}

#[tokio::test]
async fn a_wrong_method_is_405_problem_that_keeps_allow() {
    let app = spawn_app().await;
    // The batch route takes POST only.
    let answer = app.get("/v1/batch").await;
    answer.assert_problem(405);
    assert_eq!(answer.headers["allow"], "POST");
    assert!(answer.text.contains("allowed: POST"), "{}", answer.text);
    // An analysis answers GET (its query) as well.
    let response = app
        .client
        .delete(format!("{}{FREE}", app.base))
        .send()
        .await
        .expect("request sent");
    let answer = TestApp::read(response).await;
    answer.assert_problem(405);
    assert_eq!(answer.headers["allow"], "GET,HEAD,POST");
    assert!(
        answer.text.contains("allowed: GET,HEAD,POST"),
        "{}",
        answer.text
    );
}

#[tokio::test]
async fn a_body_over_the_limit_is_413_problem() {
    let app = spawn_app_with(Config {
        max_body_bytes: 1000,
        ..Config::default()
    })
    .await;
    let big = format!(
        "{{\"system\": {{\"mass\": 1}}, \"pad\": \"{}\"}}",
        "x".repeat(2000)
    );
    let answer = app
        .post_raw(FREE, Some("application/json"), big.into_bytes())
        .await;
    answer.assert_problem(413);
    assert!(answer.text.contains("1000 bytes"), "{}", answer.text);
}

#[tokio::test]
async fn a_request_over_the_time_limit_is_503_problem() {
    let app = spawn_app_with(Config {
        request_timeout: Duration::from_millis(1),
        ..Config::default()
    })
    .await;
    let answer = app
        .post(
            FREE,
            json!({"system": {"natural_frequency": 1}, "initial": {"displacement": 1},
                   "samples": {"points": 1_000_000}}),
        )
        .await;
    answer.assert_problem(503);
    assert_eq!(answer.body["type"], "/problems/timeout");
}

#[tokio::test]
async fn validation_reports_every_invalid_field_with_a_pointer() {
    let app = spawn_app().await;
    let answer = app
        .post(
            FREE,
            json!({
                "system": {"mass": -1, "stiffness": "100 lbf", "damping": true},
                "initial": {"displacement": "5 kg", "velocity": "fast"},
                "samples": {"duration": 0, "points": 1_000_001}
            }),
        )
        .await;
    answer.assert_problem(422);
    let errors = answer.field_errors();
    let pointers: Vec<&str> = errors.iter().map(|(p, _)| p.as_str()).collect();
    for expected in [
        "/system/mass",
        "/system/stiffness",
        "/system/damping",
        "/initial/displacement",
        "/initial/velocity",
        "/samples/duration",
        "/samples/points",
    ] {
        assert!(
            pointers.contains(&expected),
            "no error at {expected}: {errors:?}"
        );
    }
    let detail = |p: &str| {
        errors
            .iter()
            .find(|(q, _)| q == p)
            .map(|(_, d)| d.clone())
            .unwrap_or_default()
    };
    assert_eq!(detail("/system/mass"), "must be greater than 0, got -1");
    assert!(detail("/system/stiffness").contains("is a force, expected a stiffness"));
    assert!(detail("/system/damping").contains("got a boolean"));
    assert!(detail("/samples/points").contains("got 1000001"));
}

#[tokio::test]
async fn unknown_fields_are_rejected_with_a_suggestion() {
    let app = spawn_app().await;
    let answer = app
        .post(
            FREE,
            json!({"system": {"mass": 1, "stifness": 100}, "intial": {}, "samples": {"point": 3}}),
        )
        .await;
    answer.assert_problem(422);
    let errors = answer.field_errors();
    let find = |p: &str| errors.iter().find(|(q, _)| q == p).map(|(_, d)| d.clone());
    assert!(
        find("/system/stifness").is_some_and(|d| d.contains("did you mean \"stiffness\"?")),
        "{errors:?}"
    );
    assert!(
        find("/intial").is_some_and(|d| d.contains("did you mean \"initial\"?")),
        "{errors:?}"
    );
    assert!(
        find("/samples/point").is_some_and(|d| d.contains("did you mean \"points\"?")),
        "{errors:?}"
    );
}

#[tokio::test]
async fn bodies_that_are_not_objects_are_422_at_the_root() {
    let app = spawn_app().await;
    for body in [json!([1, 2]), json!(3), json!("system"), json!(null)] {
        let answer = app.post(FREE, body.clone()).await;
        answer.assert_problem(422);
        assert_eq!(answer.field_errors()[0].0, "", "{body}: {}", answer.text);
    }
}

#[tokio::test]
async fn ambiguous_or_incomplete_systems_say_what_is_missing() {
    let app = spawn_app().await;
    let cases = [
        (json!({}), "/system", "required"),
        (
            json!({"system": {"mass": 1}}),
            "/system",
            "give one of: stiffness",
        ),
        (
            json!({"system": {"stiffness": 100}}),
            "/system/mass",
            "needs the mass",
        ),
        (
            json!({"system": {"mass": 1, "stiffness": 1, "natural_frequency": 1}}),
            "/system/natural_frequency",
            "only one",
        ),
        (
            json!({"system": {"mass": 1, "stiffness": 1, "damping": 1, "damping_ratio": 0.1}}),
            "/system/damping_ratio",
            "only one",
        ),
        (
            json!({"system": {"natural_frequency": 1, "damping": 1}}),
            "/system/mass",
            "needs the mass",
        ),
        (
            json!({"system": {"mass": 1, "stiffness": -1, "damping_ratio": 0.1}}),
            "/system/damping_ratio",
            "positive stiffness",
        ),
        (
            json!({"system": {"natural_frequency": "-3 Hz"}}),
            "/system/natural_frequency",
            "greater than 0",
        ),
        (
            json!({"system": {"mass": "NaN kg", "stiffness": 1}}),
            "/system/mass",
            "expected a number",
        ),
        (
            json!({"system": {"mass": "1 parsec", "stiffness": 1}}),
            "/system/mass",
            "unknown unit",
        ),
    ];
    for (body, pointer, phrase) in cases {
        let answer = app.post(FREE, body.clone()).await;
        answer.assert_problem(422);
        let errors = answer.field_errors();
        assert!(
            errors
                .iter()
                .any(|(p, d)| p == pointer && d.contains(phrase)),
            "{body}: expected {pointer} ~ {phrase:?}, got {errors:?}"
        );
    }
}

#[tokio::test]
async fn deeply_nested_and_out_of_range_json_is_400_not_a_crash() {
    let app = spawn_app().await;
    let deep = format!("{}{}", "[".repeat(10_000), "]".repeat(10_000));
    app.post_raw(FREE, Some("application/json"), deep.into_bytes())
        .await
        .assert_problem(400);
    let huge = br#"{"system": {"mass": 1e999, "stiffness": 1}}"#.to_vec();
    app.post_raw(FREE, Some("application/json"), huge)
        .await
        .assert_problem(400);
    // The server is still there.
    assert_eq!(app.get("/health").await.status, 200);
}

/// Routes of a test's own behind exactly the service's edge and accept loop; their base URL.
async fn serve_routes(routes: axum::Router, config: Config, templates: &[&str]) -> String {
    let app = vibration_api::api::App::new(routes, &config, templates.iter().copied());
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let base = format!("http://{}", listener.local_addr().expect("addr"));
    tokio::spawn(vibration_api::api::transport::serve::serve(
        listener,
        app,
        config.connections.clone(),
        std::future::pending(),
    ));
    base
}

#[tokio::test]
async fn a_panic_in_a_handler_is_a_generic_500_and_the_server_keeps_serving() {
    use axum::Router;
    use axum::routing::get;
    async fn boom() -> &'static str {
        panic!("internal detail that must not leak")
    }
    // The log lines made on this thread (the test's runtime, where the server runs too).
    #[derive(Clone, Default)]
    struct Lines(std::sync::Arc<std::sync::Mutex<Vec<u8>>>);
    impl std::io::Write for Lines {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().expect("lines").extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let lines = Lines::default();
    let writer = lines.clone();
    let _logs = tracing::subscriber::set_default(
        tracing_subscriber::fmt()
            .with_ansi(false)
            .with_writer(move || writer.clone())
            .finish(),
    );
    let base = serve_routes(
        Router::new()
            .route("/boom", get(boom))
            .route("/ok", get(|| async { "ok" })),
        Config::default(),
        &["/boom", "/ok"],
    )
    .await;
    let client = reqwest::Client::new();
    let answer = crate::helpers::TestApp::read(
        client
            .get(format!("{base}/boom"))
            .header("x-request-id", "boom-7")
            .send()
            .await
            .expect("sent"),
    )
    .await;
    answer.assert_problem(500);
    // The error line names the request it was made for.
    let logged = String::from_utf8_lossy(&lines.0.lock().expect("lines")).to_string();
    let line = logged
        .lines()
        .find(|l| l.contains("a request handler panicked"))
        .unwrap_or_else(|| panic!("no panic line in {logged}"));
    assert!(line.contains("request_id=boom-7"), "{line}");
    assert!(!answer.text.contains("internal detail"), "{}", answer.text);
    // Caught by the edge, the 500 is an answer like any other: an id, CORS, its `instance`.
    assert!(answer.headers.get("x-request-id").is_some());
    assert_eq!(answer.headers["access-control-allow-origin"], "*");
    assert_eq!(answer.body["instance"], "/boom");
    let ok = client.get(format!("{base}/ok")).send().await.expect("sent");
    assert_eq!(ok.status(), 200);
}

/// A route that only waits (no computation, so no deadline of its own) is stopped by the
/// edge's time limit: its timer is set once the request first waits.
#[tokio::test]
async fn a_route_that_waits_past_the_time_limit_is_a_503_timeout_problem() {
    use axum::Router;
    use axum::routing::get;
    let config = Config {
        request_timeout: Duration::from_millis(200),
        ..Config::default()
    };
    let base = serve_routes(
        Router::new().route(
            "/slow",
            get(|| async {
                tokio::time::sleep(Duration::from_secs(30)).await;
                "late"
            }),
        ),
        config,
        &["/slow"],
    )
    .await;
    let started = std::time::Instant::now();
    let answer = crate::helpers::TestApp::read(
        reqwest::Client::new()
            .get(format!("{base}/slow"))
            .send()
            .await
            .expect("sent"),
    )
    .await;
    answer.assert_problem(503);
    assert_eq!(answer.body["type"], "/problems/timeout");
    assert_eq!(answer.body["instance"], "/slow");
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?}",
        started.elapsed()
    );
}

/// Every problem names its occurrence: `instance` is the request path, on a 400, 404, 405, 406,
/// 413, 414, 415 and 422 alike, by POST, GET and inside a batch.
#[tokio::test]
async fn every_problem_has_its_instance() {
    let app = spawn_app().await;
    let c = &app.client;
    let url = |path: &str| format!("{}{path}", app.base);
    let json = ("content-type", "application/json");
    let cases = [
        (
            c.post(url("/v1/free-response"))
                .header(json.0, json.1)
                .body("{\"system\":"),
            400,
            "/v1/free-response",
        ),
        (c.get(url("/v1/nothing-here")), 404, "/v1/nothing-here"),
        (c.delete(url("/v1/impact")), 405, "/v1/impact"),
        (
            c.post(url("/v1/damping-conversions?format=csv"))
                .header(json.0, json.1)
                .body("{\"q_factor\": 20}"),
            406,
            "/v1/damping-conversions",
        ),
        (
            c.post(url("/v1/impact"))
                .header(json.0, json.1)
                .body(vec![b' '; 2 << 20]),
            413,
            "/v1/impact",
        ),
        (
            c.get(url(&format!("/v1/impact?speed={}", "1".repeat(17 << 10)))),
            414,
            "/v1/impact",
        ),
        (c.post(url("/v1/impact")).body("{}"), 415, "/v1/impact"),
        (
            c.post(url("/v1/impact")).header(json.0, json.1).body("{}"),
            422,
            "/v1/impact",
        ),
        (c.get(url("/v1/impact?speed=-1")), 422, "/v1/impact"),
    ];
    for (request, status, instance) in cases {
        let answer = crate::helpers::TestApp::read(request.send().await.expect("sent")).await;
        answer.assert_problem(status);
        assert_eq!(answer.body["instance"], instance, "{}", answer.text);
    }
    let batch = app
        .post(
            "/v1/batch",
            json!({"items": [{"analysis": "impact", "input": {}}]}),
        )
        .await;
    assert_eq!(
        batch.body["results"][0]["body"]["instance"], "/v1/impact",
        "{}",
        batch.text
    );
}
