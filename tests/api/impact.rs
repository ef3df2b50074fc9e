//! `POST /v1/impact` through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

#[tokio::test]
async fn an_undamped_buffer_gives_back_the_speed_after_half_a_period() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/impact",
            json!({"system": {"mass": "200 kg", "stiffness": "50 kN/m"}, "speed": "18 km/h"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let wn = (50_000.0f64 / 200.0).sqrt();
    assert_close(
        &a.body["contact_duration_s"],
        std::f64::consts::PI / wn,
        1e-14,
        "π/ωn",
    );
    assert_close(&a.body["max_compression"]["value"], 5.0 / wn, 1e-13, "v/ωn");
    assert_close(
        &a.body["max_compression"]["time_s"],
        std::f64::consts::PI / (2.0 * wn),
        1e-13,
        "quarter period",
    );
    assert_close(&a.body["coefficient_of_restitution"], 1.0, 1e-12, "e");
}

#[tokio::test]
async fn damping_shortens_contact_and_softens_the_rebound() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/impact",
            json!({"system": {"mass": 200, "stiffness": 50_000, "damping_ratio": 0.3}, "speed": 5,
                                   "damping_sweep": {"from": 0, "to": 2, "points": 5}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let s = &a.body["damping_sweep"];
    let e: Vec<f64> = s["coefficient_of_restitution"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let t: Vec<f64> = s["contact_duration_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        e.windows(2).all(|w| w[1] < w[0]),
        "restitution falls with ζ: {e:?}"
    );
    assert!(
        t.windows(2).all(|w| w[1] < w[0]),
        "contact shortens with ζ: {t:?}"
    );
    // Underdamped closed form: t_c = (π − atan2(c·ωd, k − c·a))/ωd.
    let (m, k, z): (f64, f64, f64) = (200.0, 50_000.0, 0.3);
    let wn = (k / m).sqrt();
    let (c, a0, wd) = (2.0 * z * m * wn, z * wn, wn * (1.0 - z * z).sqrt());
    assert_close(
        &a.body["contact_duration_s"],
        (std::f64::consts::PI - (c * wd).atan2(k - c * a0)) / wd,
        1e-14,
        "t_c",
    );
    let bad = app
        .post(
            "/v1/impact",
            json!({"system": {"natural_frequency": 2}, "speed": -1}),
        )
        .await;
    bad.assert_problem(422);
    let pointers: Vec<String> = bad.field_errors().into_iter().map(|(p, _)| p).collect();
    assert!(
        pointers.contains(&"/speed".to_string()) && pointers.contains(&"/system/mass".to_string()),
        "{pointers:?}"
    );
}
