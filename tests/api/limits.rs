//! Configured limits and backpressure on heavy work.

use crate::helpers::{TestApp, spawn_app_with};
use serde_json::json;
use vibration_api::api::{Config, Limits};

#[tokio::test]
async fn limits_are_configurable_and_named_in_the_error() {
    let app = spawn_app_with(Config {
        limits: Limits {
            max_series_points: 10,
            max_sweep_points: 5,
            ..Limits::default()
        },
        ..Config::default()
    })
    .await;
    let free = app
        .post(
            "/v1/free-response",
            json!({"system": {"natural_frequency": 1}, "samples": {"points": 11}}),
        )
        .await;
    free.assert_problem(422);
    assert!(free.text.contains("from 2 to 10"), "{}", free.text);
    let sweep = app
        .post(
            "/v1/forced-response",
            json!({"system": {"natural_frequency": 1}, "force": {"amplitude": 1},
                                             "sweep": {"from": 1, "to": 2, "points": 6}}),
        )
        .await;
    sweep.assert_problem(422);
    assert_eq!(sweep.field_errors()[0].0, "/sweep/points");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_burst_of_heavy_requests_beyond_capacity_gets_503_with_retry_after() {
    let app = spawn_app_with(Config {
        limits: Limits {
            heavy_concurrency: 1,
            heavy_threshold: 1000,
            ..Limits::default()
        },
        ..Config::default()
    })
    .await;
    let body = json!({"system": {"natural_frequency": 50, "damping_ratio": 0.01},
                      "initial": {"displacement": 1}, "samples": {"points": 1_000_000}});
    // Collected before awaiting: a lazy map would send them one after another.
    let requests: Vec<_> = (0..6)
        .map(|_| {
            let (client, url, body) = (
                app.client.clone(),
                format!("{}/v1/free-response", app.base),
                body.clone(),
            );
            tokio::spawn(async move {
                TestApp::read(client.post(url).json(&body).send().await.expect("sent")).await
            })
        })
        .collect();
    let mut ok = 0;
    let mut busy = 0;
    for r in requests {
        let a = r.await.expect("joined");
        match a.status.as_u16() {
            200 => ok += 1,
            503 => {
                a.assert_problem(503);
                assert_eq!(a.body["type"], "/problems/at-capacity");
                assert_eq!(a.headers["retry-after"], "1");
                busy += 1;
            }
            other => panic!("unexpected {other}: {}", &a.text[..a.text.len().min(300)]),
        }
    }
    assert!(ok >= 1 && busy >= 1, "ok {ok}, busy {busy}");
    // Light requests are never turned away.
    let light = app
        .post(
            "/v1/free-response",
            json!({"system": {"natural_frequency": 1}, "samples": {"points": 10}}),
        )
        .await;
    assert_eq!(light.status, 200);
}
