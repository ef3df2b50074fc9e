//! `POST /v1/damping-conversions` through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

const CONV: &str = "/v1/damping-conversions";

#[tokio::test]
async fn childs_table_3_1_every_measure_of_ten_percent() {
    let app = spawn_app().await;
    for request in [
        json!({"damping_ratio": 0.1}),
        json!({"percent_critical": 10}),
        json!({"q_factor": 5}),
        json!({"loss_factor": 0.2}),
        json!({"log_decrement": 0.631_483_883_399_655_2}),
    ] {
        let answer = app.post(CONV, request.clone()).await;
        assert_eq!(answer.status, 200, "{request}: {}", answer.text);
        let b = &answer.body;
        assert_close(&b["damping_ratio"], 0.1, 1e-12, "ζ");
        assert_close(&b["percent_critical"], 10.0, 1e-12, "%");
        assert_close(&b["q_factor"], 5.0, 1e-12, "Q");
        assert_close(&b["log_decrement"], 0.631_484, 1e-6, "δ");
        assert_close(&b["loss_factor"], 0.2, 1e-12, "η");
        assert_close(
            &b["specific_damping_capacity"],
            1.0 - (-2.0f64 * 0.631_483_883_399_655_2).exp(),
            1e-12,
            "ψ",
        );
        assert_eq!(b["regime"], "underdamped");
        assert!(b["properties"].is_null() && b["damping"].is_null());
    }
}

#[tokio::test]
async fn childs_example_3_4_two_peaks_three_cycles_apart() {
    let app = spawn_app().await;
    let answer = app
        .post(
            CONV,
            json!({"peaks": {"first": "18 mm", "later": "3 mm", "cycles": 3}}),
        )
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    assert_close(&answer.body["log_decrement"], 6f64.ln() / 3.0, 1e-14, "δ");
    assert_close(&answer.body["damping_ratio"], 0.094_629, 1e-5, "ζ");
    let g = app
        .post(
            CONV,
            json!({"peaks": {"first": "0.9 g", "later": "0.15 g", "cycles": 3}}),
        )
        .await;
    assert_close(
        &g.body["damping_ratio"],
        0.094_629,
        1e-5,
        "ζ from accelerations",
    );
    let mixed = app
        .post(
            CONV,
            json!({"peaks": {"first": "18 mm", "later": "0.15 g", "cycles": 3}}),
        )
        .await;
    mixed.assert_problem(422);
    assert_eq!(mixed.field_errors()[0].0, "/peaks/later");
}

#[tokio::test]
async fn rao_example_2_11_log_decrement_with_a_system_gives_the_coefficient() {
    let app = spawn_app().await;
    let answer = app
        .post(
            CONV,
            json!({"log_decrement": 16f64.ln(), "system": {"mass": 200, "stiffness": "2358.283 N/m"}}),
        )
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    assert_close(&answer.body["damping_ratio"], 0.403_713, 1e-5, "ζ");
    assert_close(&answer.body["critical_damping"], 1373.545, 1e-5, "c_c");
    assert_close(&answer.body["damping"], 554.518, 1e-5, "c");
    assert_eq!(answer.body["properties"]["regime"], "underdamped");
}

#[tokio::test]
async fn a_coefficient_with_a_system_gives_the_ratio() {
    let app = spawn_app().await;
    let answer = app
        .post(CONV, json!({"damping": "1 lbf*s/in", "system": {"mass": "1 slug", "stiffness": "10 lbf/in"}}))
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    let c = 175.126_835_246_476_4;
    let want = c / (2.0 * (10.0 * c * 14.593_902_937_206_364f64).sqrt());
    assert_close(&answer.body["damping_ratio"], want, 1e-14, "ζ");
}

#[tokio::test]
async fn half_power_bandwidth_is_exact_not_two_zeta() {
    let app = spawn_app().await;
    let zeta: f64 = 0.2;
    let s = zeta * (1.0 - zeta * zeta).sqrt();
    let ratio =
        (1.0 - 2.0 * zeta * zeta + 2.0 * s).sqrt() - (1.0 - 2.0 * zeta * zeta - 2.0 * s).sqrt();
    let answer = app
        .post(CONV, json!({"half_power_bandwidth": format!("{} Hz", ratio * 50.0), "natural_frequency": "3000 rpm"}))
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    assert_close(&answer.body["damping_ratio"], zeta, 1e-12, "ζ");
    assert_close(
        &answer.body["half_power_bandwidth_hz"],
        ratio * 50.0,
        1e-12,
        "Δf",
    );
    let missing = app.post(CONV, json!({"half_power_bandwidth": 1})).await;
    missing.assert_problem(422);
    assert_eq!(missing.field_errors()[0].0, "/natural_frequency");
}

#[tokio::test]
async fn heavy_damping_has_no_log_decrement() {
    let app = spawn_app().await;
    let answer = app.post(CONV, json!({"damping_ratio": 1.5})).await;
    assert_eq!(answer.body["regime"], "overdamped");
    assert!(answer.body["log_decrement"].is_null());
    assert!(answer.body["specific_damping_capacity"].is_null());
    assert!(answer.body["half_power_bandwidth_ratio"].is_null());
    assert_close(&answer.body["q_factor"], 1.0 / 3.0, 1e-15, "Q");
}

#[tokio::test]
async fn exactly_one_measure_is_required() {
    let app = spawn_app().await;
    let none = app.post(CONV, json!({})).await;
    none.assert_problem(422);
    assert_eq!(none.field_errors()[0].0, "");
    let two = app
        .post(CONV, json!({"damping_ratio": 0.1, "q_factor": 5}))
        .await;
    two.assert_problem(422);
    assert_eq!(two.field_errors()[0].0, "/q_factor");
}

#[tokio::test]
async fn impossible_values_name_their_field() {
    let app = spawn_app().await;
    let cases = [
        (json!({"damping_ratio": -0.1}), "/damping_ratio"),
        (json!({"q_factor": 0}), "/q_factor"),
        (
            json!({"specific_damping_capacity": 1}),
            "/specific_damping_capacity",
        ),
        (
            json!({"peaks": {"first": 1, "later": 2, "cycles": 1}}),
            "/peaks/later",
        ),
        (
            json!({"peaks": {"first": 1, "later": 0.5}}),
            "/peaks/cycles",
        ),
        (
            json!({"half_power_bandwidth": 2, "natural_frequency": 1}),
            "/half_power_bandwidth",
        ),
        (json!({"damping": 10}), "/system"),
        (
            json!({"damping_ratio": 0.1, "system": {"mass": 1, "stiffness": 1, "damping": 3}}),
            "/system/damping",
        ),
        (json!({"log_decrement": "0.5 kg"}), "/log_decrement"),
        (json!({"damping_ration": 0.1}), "/damping_ration"),
    ];
    for (body, pointer) in cases {
        let answer = app.post(CONV, body.clone()).await;
        answer.assert_problem(422);
        let errors = answer.field_errors();
        assert!(
            errors.iter().any(|(p, _)| p == pointer),
            "{body}: expected {pointer}, got {errors:?}"
        );
    }
}
