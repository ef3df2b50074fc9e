//! `POST /v1/batch` through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

#[tokio::test]
async fn each_item_is_answered_or_failed_on_its_own() {
    let app = spawn_app().await;
    let a = app
        .post("/v1/batch", json!({"items": [
            {"analysis": "damping-conversions", "input": {"q_factor": 20}},
            {"analysis": "forced-response", "input": {"system": {"mass": 10, "stiffness": 1000, "damping_ratio": 0.05},
                                                      "force": {"amplitude": 10, "frequency": "10 rad/s"}}},
            {"analysis": "free-response", "input": {"system": {"mass": -1, "stifness": 3}}},
            {"analysis": "no-such-analysis", "input": {}}
        ]}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let results = a.body["results"].as_array().expect("results");
    assert_eq!(results.len(), 4);
    assert_eq!(results[0]["status"], 200);
    assert_close(
        &results[0]["body"]["damping_ratio"],
        0.025,
        1e-15,
        "ζ = 1/(2Q)",
    );
    assert_close(
        &results[1]["body"]["response"]["amplification"],
        10.0,
        1e-12,
        "H(1)",
    );
    assert_eq!(results[2]["status"], 422);
    let pointers: Vec<&str> = results[2]["body"]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect();
    assert!(
        pointers.contains(&"/system/stifness") && pointers.contains(&"/system/mass"),
        "{pointers:?}"
    );
    assert_eq!(results[3]["status"], 404);
    assert_eq!(results[3]["body"]["type"], "/problems/not-found");
    assert_eq!(
        (a.body["succeeded"].as_u64(), a.body["failed"].as_u64()),
        (Some(2), Some(2))
    );
}

#[tokio::test]
async fn a_bad_batch_is_rejected_whole_with_pointers() {
    let app = spawn_app().await;
    let too_many: Vec<_> = (0..101)
        .map(|_| json!({"analysis": "stability", "input": {}}))
        .collect();
    let big = app.post("/v1/batch", json!({"items": too_many})).await;
    big.assert_problem(422);
    assert!(big.text.contains("at most 100 items"), "{}", big.text);
    let nested = app
        .post("/v1/batch", json!({"items": [{"analysis": "batch", "input": {}}, {"analysis": 3}, {"analyis": "x"}, {"analysis": "impact"}]}))
        .await;
    nested.assert_problem(422);
    let pointers: Vec<String> = nested.field_errors().into_iter().map(|(p, _)| p).collect();
    for p in [
        "/items/0/analysis",
        "/items/1/analysis",
        "/items/2/analyis",
        "/items/3/input",
    ] {
        assert!(pointers.contains(&p.to_string()), "{p} in {pointers:?}");
    }
}
