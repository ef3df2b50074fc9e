//! `POST /v1/stability` and `POST /v1/root-locus` through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

#[tokio::test]
async fn rao_example_2_18_oscillation_drift_and_growth() {
    let app = spawn_app().await;
    let cases = [
        (
            json!({"m": 2, "c": 0, "k": 8}),
            "steady_oscillation",
            "marginally_stable",
        ),
        (json!({"m": 2, "c": 0, "k": 0}), "linear_drift", "unstable"),
        (
            json!({"m": 2, "c": 0, "k": -8}),
            "exponential_growth",
            "unstable",
        ),
        (
            json!({"m": 1, "c": 2, "k": 101}),
            "decaying_oscillation",
            "asymptotically_stable",
        ),
        (
            json!({"m": 1, "c": -2, "k": 101}),
            "growing_oscillation",
            "unstable",
        ),
        (
            json!({"m": 1, "c": 5, "k": 0}),
            "settles_to_offset",
            "marginally_stable",
        ),
        (
            json!({"m": 1, "c": 5, "k": 4}),
            "exponential_decay",
            "asymptotically_stable",
        ),
        (
            json!({"m": 0, "c": 5, "k": 10}),
            "exponential_decay",
            "asymptotically_stable",
        ),
    ];
    for (poly, motion, stability) in cases {
        let a = app.post("/v1/stability", json!({"polynomial": poly})).await;
        assert_eq!(a.status, 200, "{poly}: {}", a.text);
        assert_eq!(a.body["motion"], motion, "{poly}");
        assert_eq!(a.body["stability"], stability, "{poly}");
    }
    let grow = app
        .post(
            "/v1/stability",
            json!({"polynomial": {"m": 2, "c": 0, "k": -8}}),
        )
        .await;
    assert_close(&grow.body["growth_rate"], 2.0, 1e-15, "α");
    assert_close(
        &grow.body["doubling_time_s"],
        std::f64::consts::LN_2 / 2.0,
        1e-15,
        "doubling",
    );
}

#[tokio::test]
async fn stability_of_a_system_with_units_includes_its_properties() {
    let app = spawn_app().await;
    let a = app
        .post("/v1/stability", json!({"system": {"mass": "1 slug", "stiffness": "-10 lbf/ft", "damping": "1 lbf*s/ft"}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["motion"], "exponential_growth");
    assert_eq!(a.body["properties"]["regime"], "non_oscillatory");
    // s² + s − 10 = 0 (everything in slug and lbf/ft scales alike): s = (−1 + √41)/2.
    assert_close(
        &a.body["roots"][0]["re"],
        (-1.0 + 41f64.sqrt()) / 2.0,
        1e-12,
        "root",
    );
    let both = app
        .post(
            "/v1/stability",
            json!({"system": {"mass": 1, "stiffness": 1}, "polynomial": {"m": 1, "c": 0, "k": 1}}),
        )
        .await;
    both.assert_problem(422);
    assert_eq!(both.field_errors()[0].0, "/polynomial");
}

#[tokio::test]
async fn rao_example_2_13_root_locus_over_damping() {
    let app = spawn_app().await;
    let a = app
        .post("/v1/root-locus", json!({"polynomial": {"m": 3, "c": 0, "k": 27},
                                       "vary": {"parameter": "damping", "from": 0, "to": 36, "points": 3}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["critical"]["value"], 18.0);
    assert_eq!(a.body["critical"]["root"], -3.0);
    let roots = &a.body["roots"];
    assert_eq!(roots[0][0], json!({"re": 0.0, "im": 3.0}));
    // c = 18: −3 twice.
    assert_close(&roots[1][0]["re"], -3.0, 1e-7, "double root");
    assert_close(&roots[1][1]["re"], -3.0, 1e-7, "double root");
    // c = 36: (−36 ± √(1296 − 324))/6.
    assert_close(
        &roots[2][0]["re"],
        (-36.0 + 972f64.sqrt()) / 6.0,
        1e-12,
        "slow root",
    );
    assert_close(
        &roots[2][1]["re"],
        (-36.0 - 972f64.sqrt()) / 6.0,
        1e-12,
        "fast root",
    );
    assert_eq!(a.body["motion"][0], "steady_oscillation");
    assert_eq!(a.body["motion"][2], "exponential_decay");
}

#[tokio::test]
async fn root_locus_over_stiffness_and_mass_with_units() {
    let app = spawn_app().await;
    let k = app
        .post("/v1/root-locus", json!({"system": {"mass": "1 kg", "stiffness": 1, "damping": "16 N*s/m"},
                                       "vary": {"parameter": "stiffness", "from": "0 N/m", "to": "0.128 kN/m", "points": 3}}))
        .await;
    assert_eq!(k.status, 200, "{}", k.text);
    assert_eq!(k.body["values"], json!([0.0, 64.0, 128.0]));
    assert_eq!(k.body["critical"]["value"], 64.0); // Rao eq. 2.121: s² + 16s + k
    let m = app
        .post("/v1/root-locus", json!({"polynomial": {"m": 1, "c": 14, "k": 20},
                                       "vary": {"parameter": "mass", "from": 1, "to": 5, "points": 5}}))
        .await;
    assert_close(&m.body["critical"]["value"], 196.0 / 80.0, 1e-15, "m*"); // Rao eq. 2.123
    let bad = app
        .post(
            "/v1/root-locus",
            json!({"polynomial": {"m": 1, "c": 1, "k": 1},
                                       "vary": {"parameter": "dampin", "from": 2, "to": 1}}),
        )
        .await;
    bad.assert_problem(422);
    assert!(
        bad.text.contains("did you mean \\\"damping\\\""),
        "{}",
        bad.text
    );
}
