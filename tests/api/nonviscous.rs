//! Dry friction, hysteretic damping, torsional and first-order systems through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::json;

const FREE: &str = "/v1/free-response";

#[tokio::test]
async fn rao_example_2_15_pulley_with_a_band_brake() {
    // Steel shaft G = 80 GPa, d = 50 mm, l = 1 m → kt = Gπd⁴/(32 l); J0 = 25 kg·m²;
    // friction torque 400 N·m; released from 6°.
    let kt = 80e9 * std::f64::consts::PI * 0.05f64.powi(4) / 32.0;
    let app = spawn_app().await;
    let a = app
        .post(FREE, json!({"system": {"moment_of_inertia": "25 kg*m^2", "torsional_stiffness": format!("{kt} N*m/rad")},
                           "initial": {"displacement": "6 deg"}, "friction": {"torque": "400 N*m"}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let f = &a.body["response"]["friction"];
    assert_eq!(f["half_cycles"], 6);
    assert_eq!(f["stops"], true);
    assert_close(&f["rest_position"], 0.006_935, 1e-4, "rest angle, rad");
    assert_close(
        &f["amplitude_loss_per_cycle"],
        4.0 * 400.0 / kt,
        1e-12,
        "4T/kt",
    );
    let wn = (kt / 25.0).sqrt();
    assert_close(
        &f["stop_time_s"],
        6.0 * std::f64::consts::PI / wn,
        1e-12,
        "six half periods",
    );
    assert_eq!(a.body["properties"]["kind"], "torsional");
    // The torsional names beside the translational ones kept for existing clients.
    let p = &a.body["properties"];
    assert_close(&p["moment_of_inertia"], 25.0, 0.0, "J");
    assert_close(&p["torsional_stiffness"], kt, 1e-9, "kt");
    assert_eq!(p["torsional_damping"], 0.0, "{}", a.text);
    assert_eq!(p["moment_of_inertia"], p["mass"]);
    assert_eq!(p["torsional_stiffness"], p["stiffness"]);
    assert_close(&f["torque"], 400.0, 0.0, "friction torque");
    assert_eq!(f["torque"], f["force"]);
    assert_close(
        &a.body["response"]["peak"]["displacement"],
        6f64.to_radians(),
        1e-15,
        "θ0",
    );
    let series = a.body["series"]["displacement"].as_array().expect("series");
    let last = series.last().and_then(|v| v.as_f64()).expect("last");
    assert_close(
        &json!(last),
        f["rest_position"].as_f64().unwrap(),
        1e-15,
        "at rest after the stop",
    );
}

#[tokio::test]
async fn friction_by_coefficient_and_normal_force() {
    let app = spawn_app().await;
    // μN = 0.1·98.0665 N; k = 1000 N/m: each half cycle loses 2μN/k. A translational system
    // has no torsional names.
    let a = app
        .post(
            FREE,
            json!({"system": {"mass": 10, "stiffness": "1 kN/m"},
                           "initial": {"displacement": "50 mm"},
                           "friction": {"coefficient": 0.1, "normal_force": "98.0665 N"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let f = &a.body["response"]["friction"];
    assert_eq!(f["torque"], serde_json::Value::Null);
    for name in [
        "moment_of_inertia",
        "torsional_stiffness",
        "torsional_damping",
    ] {
        assert_eq!(
            a.body["properties"][name],
            serde_json::Value::Null,
            "{name}"
        );
    }
    let drop = 2.0 * 9.806_65 / 1000.0;
    // 0.05 − n·drop ≤ F/k first at n = 3 (0.05 − 0.0588 < 0.0098).
    let n = f["half_cycles"].as_u64().unwrap();
    let rest = 0.05 - n as f64 * drop;
    assert!(
        rest.abs() <= 9.806_65 / 1000.0 && (rest + drop).abs() > 9.806_65 / 1000.0,
        "n = {n}"
    );
    assert_close(
        &f["rest_position"],
        rest * if n % 2 == 0 { 1.0 } else { -1.0 },
        1e-12,
        "rest",
    );
    let errors = app
        .post(
            FREE,
            json!({"system": {"natural_frequency": 1}, "friction": {"coefficient": 0.1}}),
        )
        .await;
    errors.assert_problem(422);
    let pointers: Vec<String> = errors.field_errors().into_iter().map(|(p, _)| p).collect();
    assert!(
        pointers.contains(&"/friction/normal_force".to_string())
            && pointers.contains(&"/system".to_string()),
        "{pointers:?}"
    );
}

#[tokio::test]
async fn rao_example_2_17_bridge_with_hysteretic_damping() {
    // m = 5e5 kg, k = 25e6 N/m, successive amplitudes in the ratio 1.04: πβ = ln 1.04.
    let app = spawn_app().await;
    let beta = 1.04f64.ln() / std::f64::consts::PI;
    let a = app
        .post(
            FREE,
            json!({"system": {"mass": "500 t", "stiffness": "25e6 N/m", "loss_factor": beta},
                           "initial": {"displacement": "10 mm"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let p = &a.body["properties"];
    assert_close(&json!(beta), 0.012_484, 1e-4, "β");
    assert_close(&p["damping"], 44_138.8, 1e-5, "c_eq = β√(km)");
    assert_close(&p["damping_ratio"], beta / 2.0, 1e-15, "ζ_eq = β/2");
    // The amplitude ratio over a cycle is e^δ ≈ 1.04.
    assert_close(
        &json!(p["log_decrement"].as_f64().unwrap().exp()),
        1.04,
        1e-5,
        "ratio per cycle",
    );
}

#[tokio::test]
async fn a_rotor_in_viscous_bearings_decays_with_time_constant_j_over_ct() {
    let app = spawn_app().await;
    let a = app
        .post(FREE, json!({"system": {"moment_of_inertia": "0.2 kg*m^2", "torsional_stiffness": 0, "torsional_damping": "0.05 N*m*s/rad"},
                           "initial": {"velocity": "3000 rpm"}, "samples": {"duration": "8 s", "points": 3}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let tau = 0.2 / 0.05;
    assert_close(
        &a.body["response"]["first_order_time_constant_s"],
        tau,
        1e-15,
        "J/ct",
    );
    let w0 = 3000.0 / 60.0 * std::f64::consts::TAU;
    let v = a.body["series"]["velocity"].as_array().unwrap();
    assert_close(&v[1], w0 * (-4.0f64 / tau).exp(), 1e-13, "ω(4 s)");
    assert_close(
        &a.body["series"]["displacement"][2],
        w0 * tau * (1.0 - (-8.0f64 / tau).exp()),
        1e-13,
        "θ(8 s)",
    );
    assert_eq!(a.body["properties"]["regime"], "non_oscillatory");
}

#[tokio::test]
async fn torsional_and_translational_fields_do_not_mix() {
    let app = spawn_app().await;
    let a = app
        .post(
            FREE,
            json!({"system": {"moment_of_inertia": 1, "stiffness": 100}}),
        )
        .await;
    a.assert_problem(422);
    assert!(
        a.field_errors()
            .iter()
            .any(|(p, d)| p == "/system/stiffness" && d.contains("torsional")),
        "{}",
        a.text
    );
    let base = app
        .post("/v1/base-excitation", json!({"system": {"moment_of_inertia": 1, "torsional_stiffness": 100}, "base": {"amplitude": 1, "frequency": 1}}))
        .await;
    base.assert_problem(422);
    assert_eq!(base.field_errors()[0].0, "/system/moment_of_inertia");
    let angle = app
        .post(FREE, json!({"system": {"moment_of_inertia": 1, "torsional_stiffness": 100}, "initial": {"displacement": "5 mm"}}))
        .await;
    angle.assert_problem(422);
    assert!(angle.text.contains("expected an angle"), "{}", angle.text);
}

#[tokio::test]
async fn torsional_systems_take_torques_and_answer_in_angles() {
    let app = spawn_app().await;
    let sys = json!({"moment_of_inertia": "2 kg*m^2", "torsional_stiffness": "800 N*m/rad", "damping_ratio": 0.05});
    // A suddenly applied torque of 40 N·m: static twist 0.05 rad, peak ≈ 2× less the damping.
    let step = app
        .post(
            "/v1/transient-response",
            json!({"system": sys, "excitation": {"type": "step", "force": "40 N*m"}}),
        )
        .await;
    assert_eq!(step.status, 200, "{}", step.text);
    assert_close(
        &step.body["response"]["static_deflection"],
        0.05,
        1e-15,
        "T0/kt, rad",
    );
    let zeta: f64 = 0.05;
    let overshoot = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert_close(
        &step.body["response"]["peak"]["displacement"],
        0.05 * (1.0 + overshoot),
        1e-12,
        "peak twist",
    );
    let forced = app
        .post("/v1/forced-response", json!({"system": sys, "force": {"amplitude": "40 N*m", "frequency": "20 rad/s"}, "limit": {"amplitude": "30 deg"}}))
        .await;
    assert_eq!(forced.status, 200, "{}", forced.text);
    assert_close(
        &forced.body["response"]["amplitude"],
        0.05 / (2.0 * zeta),
        1e-12,
        "X at r = 1, rad",
    );
    assert_close(
        &forced.body["limit"]["amplitude"],
        30f64.to_radians(),
        1e-15,
        "limit in rad",
    );
    let force_on_rotor = app
        .post(
            "/v1/transient-response",
            json!({"system": sys, "excitation": {"type": "step", "force": "40 N"}}),
        )
        .await;
    force_on_rotor.assert_problem(422);
    assert!(
        force_on_rotor.text.contains("expected a torque"),
        "{}",
        force_on_rotor.text
    );
}

/// Each analysis that takes only translational systems refuses a torsional one at
/// `/system/moment_of_inertia`, naming the analyses that take it; and each one it names does.
#[tokio::test]
async fn a_torsional_system_is_refused_naming_the_analyses_that_take_one() {
    let app = spawn_app().await;
    let sys = json!({"moment_of_inertia": "2 kg*m^2", "torsional_stiffness": "800 N*m/rad", "damping_ratio": 0.05});
    let mut named: Option<Vec<String>> = None;
    let undamped = json!({"moment_of_inertia": "2 kg*m^2", "torsional_stiffness": "800 N*m/rad"});
    for (analysis, body) in [
        (
            "damping-conversions",
            json!({"damping_ratio": 0.05, "system": undamped}),
        ),
        ("balancing-limit", json!({"system": sys})),
        ("base-excitation", json!({"system": sys})),
        (
            "random-vibration",
            json!({"system": sys, "psd": {"frequencies": [20, 2000], "values": [0.01, 0.01]}}),
        ),
        ("rotating-imbalance", json!({"system": sys})),
        ("impact", json!({"system": sys})),
        ("root-locus", json!({"system": sys})),
    ] {
        let a = app.post(&format!("/v1/{analysis}"), body).await;
        a.assert_problem(422);
        let errors = a.field_errors();
        let detail = errors
            .iter()
            .find(|(p, _)| p == "/system/moment_of_inertia")
            .map(|(_, d)| d.clone())
            .unwrap_or_else(|| panic!("{analysis}: {}", a.text));
        assert!(detail.starts_with(analysis), "{detail}");
        let list = detail
            .split_once("analysed by ")
            .map(|(_, l)| l)
            .unwrap_or_else(|| panic!("{detail}"));
        let names: Vec<String> = list
            .replace(" and ", ", ")
            .split(", ")
            .map(str::to_string)
            .collect();
        assert!(named.as_ref().is_none_or(|n| *n == names), "{detail}");
        named = Some(names);
    }
    let named = named.unwrap_or_default();
    let body = |analysis: &str| match analysis {
        "free-response" => json!({"system": sys, "initial": {"displacement": "2 deg"}}),
        "transient-response" => {
            json!({"system": sys, "excitation": {"type": "step", "force": "40 N*m"}})
        }
        "forced-response" => {
            json!({"system": sys, "force": {"amplitude": "40 N*m", "frequency": "20 rad/s"}})
        }
        "stability" => json!({"system": sys}),
        other => panic!("the refusal names {other}, which this test has no request for"),
    };
    assert_eq!(named.len(), 4, "{named:?}");
    for analysis in &named {
        let a = app.post(&format!("/v1/{analysis}"), body(analysis)).await;
        assert_eq!(a.status, 200, "{analysis}: {}", a.text);
        assert_eq!(
            a.body["properties"]["moment_of_inertia"], 2.0,
            "{analysis}: {}",
            a.text
        );
    }
}
