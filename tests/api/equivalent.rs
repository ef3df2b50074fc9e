//! `POST /v1/equivalent-system` through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

const PATH: &str = "/v1/equivalent-system";

#[tokio::test]
async fn springs_and_beams_combine_and_the_answer_is_a_usable_system() {
    let app = spawn_app().await;
    let a = app
        .post(PATH, json!({
            "spring": {"parallel": [
                {"series": [{"stiffness": "2 kN/m"}, {"stiffness": "2000 N/m"}]},
                {"simply_supported": {"youngs_modulus": "29e6 psi", "second_moment": "0.02 in^4", "length": "40 in"}}]},
            "mass": {"mass": "10 kg", "spring_mass": "0.6 kg",
                     "beam_mass": {"mass": "3.5 kg", "support": "simply_supported"}}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let psi = 4.448_221_615_260_5 / 0.0254f64.powi(2);
    let beam = 48.0 * 29e6 * psi * 0.02 * 0.0254f64.powi(4) / (40.0 * 0.0254f64).powi(3);
    let k = 1000.0 + beam;
    let m = 10.0 + 0.2 + 17.0 / 35.0 * 3.5;
    assert_close(&a.body["stiffness"], k, 1e-13, "k_eq");
    assert_close(&a.body["mass"], m, 1e-14, "m_eq");
    assert_close(
        &a.body["natural_frequency_rad_s"],
        (k / m).sqrt(),
        1e-14,
        "ωn",
    );
    // The system it returns goes straight into another analysis.
    let free = app
        .post(
            "/v1/free-response",
            json!({"system": a.body["system"], "initial": {"displacement": "1 mm"}}),
        )
        .await;
    assert_eq!(free.status, 200, "{}", free.text);
    assert_close(
        &free.body["properties"]["natural_frequency_rad_s"],
        (k / m).sqrt(),
        1e-14,
        "same ωn",
    );
}

#[tokio::test]
async fn rao_examples_shaft_pulley_and_pendulums() {
    let app = spawn_app().await;
    let shaft = app
        .post(PATH, json!({"spring": {"shaft": {"shear_modulus": "80 GPa", "diameter": "50 mm", "length": "1 m"}},
                           "mass": {"moment_of_inertia": "25 kg*m^2"}}))
        .await;
    assert_eq!(shaft.body["kind"], "torsional");
    assert_eq!(shaft.body["torsional_stiffness"], shaft.body["stiffness"]);
    assert_eq!(shaft.body["moment_of_inertia"], 25.0);
    assert_close(
        &shaft.body["system"]["torsional_stiffness"],
        49_087.385,
        1e-8,
        "Rao 2.15 kt",
    );
    let pulley = app
        .post(PATH, json!({"spring": {"pulley": {"k1": "1000 N/m", "k2": "1500 N/m"}}, "mass": {"mass": 5}}))
        .await;
    assert_close(
        &pulley.body["stiffness"],
        1000.0 * 1500.0 / (4.0 * 2500.0),
        1e-15,
        "Rao 2.5 k1k2/(4(k1+k2))",
    );
    let simple = app
        .post(PATH, json!({"pendulum": {"length": "9.80665 m"}}))
        .await;
    assert_close(
        &simple.body["natural_frequency_rad_s"],
        1.0,
        1e-15,
        "√(g/L)",
    );
    assert!(simple.body["system"]["mass"].is_null());
    // A uniform rod 0.5 m long swinging about one end: J0 = mL²/3, d = L/2.
    let rod = app
        .post(PATH, json!({"compound_pendulum": {"mass": 2, "pivot_distance": "250 mm", "moment_of_inertia": 2.0 * 0.25 / 3.0}}))
        .await;
    assert_close(
        &rod.body["natural_frequency_rad_s"],
        (1.5f64 * 9.806_65 / 0.5).sqrt(),
        1e-14,
        "√(mgd/J0)",
    );
    let disc = app
        .post(PATH, json!({"spring": {"torsional_stiffness": "100 N*m/rad"}, "mass": {"disc": {"mass": 8, "diameter": "0.5 m"}}}))
        .await;
    assert_close(&disc.body["mass"], 8.0 * 0.25 / 8.0, 1e-15, "m·d²/8");
    let coil = app
        .post(PATH, json!({"spring": {"helical_spring": {"shear_modulus": "79 GPa", "wire_diameter": "3 mm", "coil_diameter": "25 mm", "active_coils": 8}},
                           "mass": {"mass": 1}}))
        .await;
    assert_close(
        &coil.body["stiffness"],
        79e9 * 0.003f64.powi(4) / (8.0 * 0.025f64.powi(3) * 8.0),
        1e-13,
        "Gd⁴/(8D³n)",
    );
}

#[tokio::test]
async fn parts_that_do_not_fit_are_named() {
    let app = spawn_app().await;
    let cases = [
        (
            json!({"spring": {"stiffness": 1}, "mass": {"moment_of_inertia": 1}}),
            "/mass",
        ),
        (
            json!({"spring": {"stiffness": 1, "shaft": {}}, "mass": {"mass": 1}}),
            "/spring/stiffness",
        ),
        (
            json!({"spring": {"series": []}, "mass": {"mass": 1}}),
            "/spring/series",
        ),
        (
            json!({"spring": {"cantilever": {"youngs_modulus": "200 GPa", "second_moment": "1 mm^2", "length": 1}}, "mass": {"mass": 1}}),
            "/spring/cantilever/second_moment",
        ),
        (json!({"spring": {"stiffness": 1}}), "/mass"),
        (
            json!({"spring": {"stiffness": 1}, "mass": {"mass": 1, "disc": {"mass": 1, "diameter": 1}}}),
            "/mass",
        ),
        (
            json!({"pendulum": {"length": 1}, "spring": {"stiffness": 1}}),
            "/pendulum",
        ),
    ];
    for (body, pointer) in cases {
        let a = app.post(PATH, body.clone()).await;
        a.assert_problem(422);
        assert!(
            a.field_errors().iter().any(|(p, _)| p == pointer),
            "{body}: {}",
            a.text
        );
    }
}
