//! `GET /v1/<analysis>?<dotted query>`: the same answers as the POST, errors naming the
//! parameter, formats, and cache validators.

use crate::helpers::{Answer, TestApp, spawn_app};
use serde_json::json;

const FORCED: &str = "system.mass=10&system.stiffness=1000%20N/m&system.damping_ratio=0.05\
                      &force.amplitude=10&force.frequency=1.5\
                      &sweep.from=0.1&sweep.to=10&sweep.points=5&sweep.spacing=log";

async fn get_with(app: &TestApp, path: &str, headers: &[(&str, &str)]) -> Answer {
    let mut request = app.client.get(format!("{}{path}", app.base));
    for (k, v) in headers {
        request = request.header(*k, *v);
    }
    TestApp::read(request.send().await.expect("request sent")).await
}

#[tokio::test]
async fn a_get_answers_what_the_post_of_its_query_answers() {
    let app = spawn_app().await;
    let got = app.get(&format!("/v1/forced-response?{FORCED}")).await;
    assert_eq!(got.status, 200, "{}", got.text);
    assert_eq!(got.headers["content-type"], "application/json");
    let posted = app
        .post(
            "/v1/forced-response",
            json!({"system": {"mass": 10, "stiffness": "1000 N/m", "damping_ratio": 0.05},
                   "force": {"amplitude": 10, "frequency": 1.5},
                   "sweep": {"from": 0.1, "to": 10, "points": 5, "spacing": "log"}}),
        )
        .await;
    assert_eq!(got.body, posted.body);
    assert_eq!(
        got.body["sweep"]["frequency_hz"].as_array().unwrap().len(),
        5
    );
}

#[tokio::test]
async fn lists_and_arrays_of_objects_travel_in_the_query() {
    let app = spawn_app().await;
    // A tabulated force as comma-separated lists (units allowed in each item).
    let table = app
        .get(
            "/v1/transient-response?system.mass=1&system.stiffness=100&excitation.type=table\
              &excitation.times=0,20%20ms,0.02&excitation.forces=50,50,0&samples.points=11",
        )
        .await;
    let posted = app
        .post(
            "/v1/transient-response",
            json!({"system": {"mass": 1, "stiffness": 100},
                   "excitation": {"type": "table", "times": [0, "20 ms", 0.02], "forces": [50, 50, 0]},
                   "samples": {"points": 11}}),
        )
        .await;
    assert_eq!(table.status, 200, "{}", table.text);
    assert_eq!(table.body, posted.body);
    // Springs in series, as indexed parameters and as JSON: k/2 either way.
    let indexed = app
        .get("/v1/equivalent-system?spring.series.0.stiffness=1000&spring.series.1.stiffness=1000&mass.mass=1")
        .await;
    assert_eq!(indexed.status, 200, "{}", indexed.text);
    assert_eq!(indexed.body["stiffness"], 500.0);
    let as_json = app
        .get("/v1/equivalent-system?spring.series=%5B%7B%22stiffness%22:1000%7D,%7B%22stiffness%22:1000%7D%5D&mass.mass=1")
        .await;
    assert_eq!(as_json.body, indexed.body);
    // A text field keeps a number-like value as text.
    let grade = app
        .get(
            "/v1/balancing-limit?system.mass=181.92&system.natural_frequency=10.4%20Hz\
              &system.damping_ratio=0.01&frequency=500%20rpm&limit.acceleration=0.1%20g\
              &rotor_mass=114&balance_grade=6.3",
        )
        .await;
    assert_eq!(grade.status, 200, "{}", grade.text);
    assert_eq!(grade.body["grade_check"]["grade"], "G6.3");
}

#[tokio::test]
async fn errors_name_the_query_parameter() {
    let app = spawn_app().await;
    let a = app
        .get("/v1/forced-response?system.mas=10&system.stiffness=-1&force.amplitude=10&force.frequency=1")
        .await;
    let fields = a.field_errors();
    assert_eq!(
        fields.iter().map(|(p, _)| p.as_str()).collect::<Vec<_>>(),
        ["/system/mas", "/system/stiffness"]
    );
    let params: Vec<&str> = a.body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["parameter"].as_str().unwrap())
        .collect();
    assert_eq!(params, ["system.mas", "system.stiffness"]);
    assert!(
        fields[0].1.contains("did you mean \"mass\""),
        "{}",
        fields[0].1
    );
    // Malformed queries: a repeated parameter, a path with an empty segment, a bad format.
    let b = app
        .get("/v1/forced-response?system.mass=1&system.mass=2&force..amplitude=1&format=png")
        .await;
    b.assert_problem(422);
    let params: Vec<&str> = b.body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["parameter"].as_str().unwrap())
        .collect();
    assert_eq!(params, ["system.mass", "force..amplitude", "format"]);
    assert!(b.text.contains("json, csv, svg"), "{}", b.text);
    // `null` is no number (a field is left out to be absent).
    let null = app
        .get("/v1/damping-conversions?q_factor=null&log_decrement=0.1")
        .await;
    null.assert_problem(422);
    assert_eq!(null.body["errors"][0]["parameter"], "q_factor");
    // Errors are not cached.
    assert!(b.headers.get("etag").is_none());
}

#[tokio::test]
async fn formats_come_from_the_query_or_accept_and_an_img_gets_svg() {
    let app = spawn_app().await;
    let csv = app
        .get(&format!("/v1/forced-response?{FORCED}&format=csv"))
        .await;
    assert_eq!(csv.status, 200);
    assert_eq!(csv.headers["content-type"], "text/csv; charset=utf-8");
    let rows: Vec<&str> = csv.text.lines().collect();
    assert_eq!(
        rows[0],
        "frequency_hz,frequency_ratio,amplification,amplitude_m,phase_lag_deg"
    );
    assert_eq!(rows.len(), 6);
    // What a browser sends for <img src>.
    let img = get_with(
        &app,
        &format!("/v1/forced-response?{FORCED}"),
        &[(
            "accept",
            "image/avif,image/webp,image/apng,image/svg+xml,image/*,*/*;q=0.8",
        )],
    )
    .await;
    assert_eq!(img.headers["content-type"], "image/svg+xml");
    roxmltree::Document::parse(&img.text).expect("well-formed SVG");
    // An analysis with nothing to plot refuses an explicit format rather than answer JSON.
    let none = app
        .get("/v1/damping-conversions?damping_ratio=0.05&format=svg")
        .await;
    none.assert_problem(406);
    let json = app.get("/v1/damping-conversions?damping_ratio=0.05").await;
    assert_eq!(json.status, 200);
    assert_eq!(json.body["q_factor"], 10.0);
}

#[tokio::test]
async fn answers_carry_validators_and_a_matching_if_none_match_is_304() {
    let app = spawn_app().await;
    let path = format!("/v1/forced-response?{FORCED}");
    let first = app.get(&path).await;
    let etag = first.headers["etag"].to_str().unwrap().to_string();
    assert!(etag.starts_with("W/\"") && etag.ends_with('"'), "{etag}");
    assert_eq!(first.headers["cache-control"], "public, max-age=86400");
    assert!(
        first
            .headers
            .get_all("vary")
            .iter()
            .any(|v| v.to_str().unwrap().contains("Accept"))
    );
    assert_eq!(app.get(&path).await.headers["etag"], etag.as_str());
    let again = get_with(&app, &path, &[("if-none-match", &etag)]).await;
    assert_eq!(again.status, 304);
    assert!(again.text.is_empty());
    assert_eq!(again.headers["etag"], etag.as_str());
    // Another query or another format is another answer.
    let other = app.get(&format!("{path}&format=csv")).await;
    assert_ne!(other.headers["etag"], etag.as_str());
    let stale = get_with(
        &app,
        &format!("{path}&format=csv"),
        &[("if-none-match", &etag)],
    )
    .await;
    assert_eq!(stale.status, 200);
}

#[tokio::test]
async fn head_a_long_query_and_post_only_routes() {
    let app = spawn_app().await;
    let head = app
        .client
        .head(format!("{}/v1/forced-response?{FORCED}", app.base))
        .send()
        .await
        .unwrap();
    assert_eq!(head.status(), 200);
    assert!(head.headers().get("etag").is_some());
    let long = format!(
        "/v1/forced-response?system.mass=1&pad={}",
        "x".repeat(20_000)
    );
    let a = app.get(&long).await;
    a.assert_problem(414);
    assert!(a.text.contains("POST"), "{}", a.text);
    app.get("/v1/batch?items=1").await.assert_problem(405);
}
