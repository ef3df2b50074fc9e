//! The steady-state analyses through the socket: forced, base, imbalance, balancing.

use crate::helpers::{assert_close, spawn_app};
use serde_json::{Value, json};
use std::f64::consts::TAU;

fn h(r: f64, z: f64) -> f64 {
    1.0 / ((1.0 - r * r).powi(2) + (2.0 * z * r).powi(2)).sqrt()
}

fn f(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("expected a number, got {v}"))
}

#[tokio::test]
async fn forced_response_amplitude_phase_and_resonance() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/forced-response",
            json!({
            "system": {"mass": "10 kg", "stiffness": "1000 N/m", "damping_ratio": 0.05},
            "force": {"amplitude": "10 N", "frequency": "10 rad/s"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let resp = &a.body["response"];
    // At r = 1: H = 1/(2ζ) = 10, ψ = 90°.
    assert_close(&resp["frequency_ratio"], 1.0, 1e-15, "r");
    assert_close(&resp["amplification"], 10.0, 1e-12, "H(1)");
    assert_close(&resp["amplitude"], 0.1, 1e-12, "X");
    assert_close(&resp["phase_lag_deg"], 90.0, 1e-12, "ψ");
    assert_close(
        &resp["transmitted_force"],
        10.0 * 10.0 * (1.0f64 + 0.01).sqrt(),
        1e-12,
        "F_T",
    );
    assert_close(&a.body["static_deflection"], 0.01, 1e-15, "F0/k");
    let res = &a.body["resonance"];
    assert_close(
        &res["frequency_ratio"],
        (1.0f64 - 2.0 * 0.0025).sqrt(),
        1e-14,
        "r peak",
    );
    assert_close(
        &res["amplification"],
        1.0 / (2.0 * 0.05 * (1.0f64 - 0.0025).sqrt()),
        1e-13,
        "H peak",
    );
}

#[tokio::test]
async fn forced_limit_band_edges_and_least_damping_are_exact() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/forced-response",
            json!({
            "system": {"mass": 10, "stiffness": 1000, "damping_ratio": 0.05},
            "force": {"amplitude": 10, "frequency": 1.5}, "limit": {"amplitude": "50 mm"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let l = &a.body["limit"];
    assert_eq!(l["exceeded"], true);
    assert_eq!(l["achievable"], true);
    let wn = 10.0;
    for edge in ["from", "to"] {
        let r = TAU * f(&l["exceeded_band_hz"][edge]) / wn;
        assert_close(&json!(0.01 * h(r, 0.05)), 0.05, 1e-12, edge);
    }
    let z = f(&l["min_damping_ratio"]);
    assert_close(
        &json!(0.01 / (2.0 * z * (1.0 - z * z).sqrt())),
        0.05,
        1e-12,
        "peak at ζ_min",
    );
    assert_close(&l["min_damping"], z * 200.0, 1e-14, "c_min");
    // A limit below the static deflection: no damping helps, the band starts at 0 Hz.
    let low = app
        .post(
            "/v1/forced-response",
            json!({
            "system": {"mass": 10, "stiffness": 1000, "damping_ratio": 0.05},
            "force": {"amplitude": 10, "frequency": 1.5}, "limit": {"amplitude": "5 mm"}}),
        )
        .await;
    assert_eq!(low.body["limit"]["achievable"], false);
    assert!(low.body["limit"]["min_damping_ratio"].is_null());
    assert_eq!(low.body["limit"]["exceeded_band_hz"]["from"], 0.0);
}

#[tokio::test]
async fn undamped_forcing_at_resonance_is_422_and_null_in_a_sweep() {
    let app = spawn_app().await;
    let exact = app
        .post(
            "/v1/forced-response",
            json!({"system": {"mass": 1, "stiffness": 100},
                                             "force": {"amplitude": 1, "frequency": "10 rad/s"}}),
        )
        .await;
    exact.assert_problem(422);
    assert_eq!(exact.field_errors()[0].0, "/force/frequency");
    let sweep = app
        .post(
            "/v1/forced-response",
            json!({"system": {"natural_frequency": 2},
                                             "force": {"amplitude": 1},
                                             "sweep": {"from": 1, "to": 3, "points": 3}}),
        )
        .await;
    assert_eq!(sweep.status, 200, "{}", sweep.text);
    assert!(
        sweep.body["sweep"]["amplification"][1].is_null(),
        "{}",
        sweep.text
    );
    assert!(sweep.body["response"].is_null());
    assert!(sweep.body["resonance"]["amplification"].is_null());
    assert!(!sweep.text.contains("NaN") && !sweep.text.contains("inf"));
}

#[tokio::test]
async fn sweeps_are_linear_or_log_and_bounded() {
    let app = spawn_app().await;
    let body = |spacing: &str, points: u64| {
        json!({
        "system": {"natural_frequency": 2, "damping_ratio": 0.1}, "force": {"amplitude": 1},
        "sweep": {"from": 0.1, "to": "1000 Hz", "points": points, "spacing": spacing}})
    };
    let log = app.post("/v1/forced-response", body("log", 5)).await;
    let hz: Vec<f64> = log.body["sweep"]["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    assert_eq!(hz.len(), 5);
    assert!(
        (hz[2] - 10.0).abs() < 1e-12 && hz[0] == 0.1 && hz[4] == 1000.0,
        "{hz:?}"
    );
    let amp = &log.body["sweep"]["amplification"];
    assert_close(&amp[2], h(5.0, 0.1), 1e-12, "H at 10 Hz");
    assert!(
        log.body["sweep"]["amplitude"][0].is_null(),
        "no stiffness: amplitude is null"
    );
    let big = app.post("/v1/forced-response", body("log", 100_000)).await;
    assert_eq!(big.status, 200);
    let too_big = app.post("/v1/forced-response", body("log", 100_001)).await;
    too_big.assert_problem(422);
    assert_eq!(too_big.field_errors()[0].0, "/sweep/points");
    let bad = app.post("/v1/forced-response", body("cubic", 5)).await;
    bad.assert_problem(422);
    assert_eq!(bad.field_errors()[0].0, "/sweep/spacing");
}

#[tokio::test]
async fn childs_example_3_10_instrument_package_damping() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/base-excitation",
            json!({
            "system": {"mass": "0.5 kg", "stiffness": "1e5 N/m"},
            "base": {"acceleration": "0.25 g", "frequency": "3600 rpm"},
            "limit": {"acceleration": "0.5 g"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let l = &a.body["limit"];
    assert_eq!(l["achievable"], true);
    assert_eq!(l["met"], false);
    assert_close(&l["damping_ratio_min"], 0.279_26, 1e-4, "ζ_min");
    assert_close(&l["damping_min"], 124.9, 1e-3, "c_min");
    assert!(l["damping_ratio_max"].is_null());
    // With that damping the package sees exactly 0.5 g.
    let z = f(&l["damping_ratio_min"]);
    let check = app
        .post(
            "/v1/base-excitation",
            json!({
            "system": {"mass": "0.5 kg", "stiffness": "1e5 N/m", "damping_ratio": z},
            "base": {"acceleration": "0.25 g", "frequency": "3600 rpm"}}),
        )
        .await;
    assert_close(
        &check.body["response"]["absolute_acceleration"],
        0.5 * 9.806_65,
        1e-10,
        "0.5 g",
    );
    assert_close(
        &check.body["response"]["base_acceleration"],
        0.25 * 9.806_65,
        1e-14,
        "0.25 g",
    );
}

#[tokio::test]
async fn transmissibility_is_one_at_root_two_for_every_damping() {
    let app = spawn_app().await;
    for z in [0.0, 0.05, 0.5, 2.0] {
        let a = app
            .post("/v1/base-excitation", json!({
                "system": {"natural_frequency": "10 rad/s", "damping_ratio": z},
                "base": {"amplitude": "1 mm", "frequency": format!("{} rad/s", 10.0 * 2f64.sqrt())}}))
            .await;
        assert_eq!(a.status, 200, "{}", a.text);
        assert_close(
            &a.body["response"]["transmissibility"],
            1.0,
            1e-12,
            &format!("T(√2) at ζ={z}"),
        );
        assert_close(
            &a.body["isolation_frequency_ratio"],
            2f64.sqrt(),
            1e-15,
            "√2",
        );
    }
}

#[tokio::test]
async fn a_road_profile_sets_the_frequency_from_speed_and_wavelength() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/base-excitation",
            json!({
            "system": {"mass": "1200 kg", "natural_frequency": "1.2 Hz", "damping_ratio": 0.3},
            "road": {"amplitude": "30 mm", "wavelength": "6 m", "speed": "72 km/h"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let resp = &a.body["response"];
    assert_close(&resp["frequency_hz"], 20.0 / 6.0, 1e-15, "f = v/λ");
    let r = (20.0 / 6.0) / 1.2;
    let t = h(r, 0.3) * (1.0 + (0.6 * r).powi(2)).sqrt();
    assert_close(&resp["transmissibility"], t, 1e-12, "T");
    assert_close(&resp["absolute_amplitude"], 0.03 * t, 1e-12, "X");
    assert_close(
        &resp["relative_amplitude"],
        0.03 * r * r * h(r, 0.3),
        1e-12,
        "Z",
    );
    let w = TAU * 20.0 / 6.0;
    assert_close(
        &resp["transmitted_force"],
        1200.0 * w * w * 0.03 * t,
        1e-12,
        "m·Ω²·X",
    );
}

#[tokio::test]
async fn above_root_two_the_limit_caps_the_damping() {
    let app = spawn_app().await;
    let a = app
        .post("/v1/base-excitation", json!({
            "system": {"mass": 1, "natural_frequency": "10 rad/s", "damping_ratio": 0.05},
            "base": {"amplitude": "1 mm", "frequency": "30 rad/s"}, "limit": {"displacement": "0.2 mm"}}))
        .await;
    let l = &a.body["limit"];
    assert_eq!(l["damping_ratio_min"], 0.0);
    let z = f(&l["damping_ratio_max"]);
    assert_close(
        &json!(h(3.0, z) * (1.0 + (6.0 * z).powi(2)).sqrt()),
        0.2,
        1e-12,
        "T at ζ_max",
    );
    assert_eq!(l["met"], true);
}

#[tokio::test]
async fn rotating_imbalance_amplitude_and_high_speed_limit() {
    let app = spawn_app().await;
    let body = |imb: Value| {
        json!({"system": {"mass": "50 kg", "stiffness": "2e6 N/m", "damping_ratio": 0.05},
                                   "imbalance": imb, "frequency": "3000 rpm"})
    };
    let a = app
        .post(
            "/v1/rotating-imbalance",
            body(json!({"unbalance": "500 g*mm"})),
        )
        .await;
    let b = app
        .post(
            "/v1/rotating-imbalance",
            body(json!({"mass": "100 g", "eccentricity": "5 mm"})),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let r = (3000.0 / 60.0 * TAU) / 200.0;
    let x = 5e-4 / 50.0 * r * r * h(r, 0.05);
    for ans in [&a, &b] {
        let resp = &ans.body["response"];
        assert_close(&resp["amplitude"], x, 1e-12, "X");
        assert_close(&resp["frequency_rpm"], 3000.0, 1e-15, "rpm");
        assert_close(
            &resp["centrifugal_force"],
            5e-4 * (100.0 * std::f64::consts::PI).powi(2),
            1e-12,
            "UΩ²",
        );
        assert_close(
            &resp["acceleration_amplitude"],
            x * (100.0 * std::f64::consts::PI).powi(2),
            1e-12,
            "Ω²X",
        );
    }
    assert_close(&a.body["high_speed_amplitude"], 1e-5, 1e-15, "U/M");
    assert_close(
        &a.body["resonance"]["frequency_ratio"],
        1.0 / (1.0f64 - 0.005).sqrt(),
        1e-14,
        "r peak",
    );
    let us = app
        .post(
            "/v1/rotating-imbalance",
            body(json!({"unbalance": "1 oz*in"})),
        )
        .await;
    assert_close(
        &us.body["unbalance"],
        0.028_349_523_125 * 0.0254,
        1e-14,
        "oz*in",
    );
    let bad = app.post("/v1/rotating-imbalance", json!({"system": {"natural_frequency": 10}, "imbalance": {"unbalance": 1, "mass": 1}, "frequency": 5})).await;
    bad.assert_problem(422);
    let pointers: Vec<String> = bad.field_errors().into_iter().map(|(p, _)| p).collect();
    assert!(
        pointers.contains(&"/system/mass".to_string())
            && pointers.contains(&"/imbalance/mass".to_string()),
        "{pointers:?}"
    );
}

#[tokio::test]
async fn balancing_limit_for_the_industrial_blower() {
    // Childs, Lecture 12: 500 rpm, fn = 10.4 Hz, rotor 114 kg, total weight 1784 N.
    let app = spawn_app().await;
    let total = 1784.0 / 9.806_65;
    let a = app
        .post("/v1/balancing-limit", json!({
            "system": {"mass": format!("{total} kg"), "natural_frequency": "10.4 Hz", "damping_ratio": 0.01},
            "frequency": "500 rpm", "limit": {"acceleration": "0.1 g"},
            "rotor_mass": "114 kg", "balance_grade": "G6.3"}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    let w = 500.0 / 60.0 * TAU;
    let r = w / (10.4 * TAU);
    let gain = r * r * h(r, 0.01);
    let x_allowed = 0.1 * 9.806_65 / (w * w);
    let u = x_allowed * total / gain;
    assert_close(&b["allowed_amplitude"], x_allowed, 1e-13, "X allowed");
    assert_close(&b["max_unbalance"], u, 1e-12, "U max");
    assert_close(&b["max_unbalance_g_mm"], u * 1e6, 1e-12, "U g·mm");
    assert_close(&b["max_eccentricity_um"], u / 114.0 * 1e6, 1e-12, "e µm");
    let quality = u / 114.0 * w * 1e3;
    assert_close(&b["balance_quality_mm_s"], quality, 1e-12, "e·Ω");
    assert_eq!(b["required_grade"], "G16", "quality {quality} mm/s");
    let g = &b["grade_check"];
    assert_close(
        &g["permissible_unbalance_g_mm"],
        1000.0 * 6.3 * 114.0 / w,
        1e-12,
        "U_per",
    );
    assert_eq!(g["meets_limit"], true);
    let api = &b["api_tolerance"];
    assert_close(
        &api["permissible_unbalance_g_mm"],
        6350.0 * 114.0 / 500.0,
        1e-12,
        "API",
    );
    // The unbalance that just meets the limit gives exactly the limit.
    assert_close(&json!(u / total * gain), x_allowed, 1e-13, "round trip");
}

#[tokio::test]
async fn balancing_limit_by_velocity_and_by_displacement_agree() {
    let app = spawn_app().await;
    let sys = json!({"mass": 100, "stiffness": "1e7 N/m", "damping_ratio": 0.05});
    let w = 1500.0 / 60.0 * TAU;
    let by_v = app
        .post(
            "/v1/balancing-limit",
            json!({"system": sys, "frequency": "1500 rpm", "limit": {"velocity": "2.8 mm/s"}}),
        )
        .await;
    let by_x = app.post("/v1/balancing-limit", json!({"system": sys, "frequency": "1500 rpm", "limit": {"displacement": format!("{} m", 2.8e-3 / w)}})).await;
    assert_close(
        &by_v.body["max_unbalance"],
        f(&by_x.body["max_unbalance"]),
        1e-12,
        "same U",
    );
    assert!(by_v.body["api_tolerance"].is_null() && by_v.body["required_grade"].is_null());
    let errors = app
        .post("/v1/balancing-limit", json!({"system": sys, "frequency": 25, "limit": {"velocity": 1, "acceleration": 1}, "balance_grade": "G6.3", "rotor_mass": "200 kg"}))
        .await;
    errors.assert_problem(422);
    let pointers: Vec<String> = errors.field_errors().into_iter().map(|(p, _)| p).collect();
    assert!(
        pointers.contains(&"/limit/acceleration".to_string()),
        "{pointers:?}"
    );
    assert!(
        pointers.contains(&"/rotor_mass".to_string()),
        "{pointers:?}"
    );
}

#[tokio::test]
async fn extreme_inputs_give_an_error_not_a_silent_null() {
    let app = spawn_app().await;
    // Ω² would overflow at 1e300 Hz: the frequency is refused at its field, by the one range
    // rule, before any work.
    let a = app
        .post(
            "/v1/base-excitation",
            json!({"system": {"mass": 1, "stiffness": 100},
                                             "base": {"amplitude": 1, "frequency": 1e300}}),
        )
        .await;
    a.assert_problem(422);
    assert_eq!(a.field_errors()[0].0, "/base/frequency");
    assert!(a.text.contains("1e300"), "{}", a.text);
    // Far above resonance H is tiny but not zero: (1 − r²)² would overflow (r = 6.3e50: r⁴
    // is 1.6e203, r⁸ past doubles), √ of it does not.
    let f = app
        .post(
            "/v1/forced-response",
            json!({"system": {"mass": 1e-100, "stiffness": 1},
                                             "force": {"amplitude": 1e100, "frequency": 1e100}}),
        )
        .await;
    assert_eq!(f.status, 200, "{}", f.text);
    let r = TAU * 1e100 / 1e50;
    assert_close(
        &f.body["response"]["amplification"],
        1.0 / ((r - 1.0) * (r + 1.0)),
        1e-12,
        "H far above",
    );
}

/// The force through spring and damper, F0·H·√(1 + (2ζr)²) = F0·T(r), stays finite where
/// (2ζr)² overflows: a damper so stiff that the mass barely moves passes the whole force on
/// (T → 1 as ζ → ∞), for a harmonic force and for an imbalance alike.
#[tokio::test]
async fn the_transmitted_force_does_not_overflow_under_enormous_damping() {
    let app = spawn_app().await;
    let forced = app
        .post(
            "/v1/forced-response",
            serde_json::json!({"system": {"mass": 1, "stiffness": 1, "damping_ratio": 1e100},
                               "force": {"amplitude": 10, "frequency": 0.2}}),
        )
        .await;
    assert_eq!(forced.status, 200, "{}", forced.text);
    assert_close(
        &forced.body["response"]["transmitted_force"],
        10.0,
        1e-12,
        "F_T → F0",
    );
    let imbalance = app
        .post(
            "/v1/rotating-imbalance",
            serde_json::json!({"system": {"mass": 1, "stiffness": 1, "damping_ratio": 1e100},
                               "imbalance": {"unbalance": 0.001}, "frequency": 0.2}),
        )
        .await;
    assert_eq!(imbalance.status, 200, "{}", imbalance.text);
    let w = std::f64::consts::TAU * 0.2;
    assert_close(
        &imbalance.body["response"]["transmitted_force"],
        0.001 * w * w,
        1e-12,
        "U·Ω²·T → U·Ω²",
    );
}

/// One amplitude of a sinusoid in every form: a 4.5 mm/s rms reading at 50 Hz (ISO 10816's
/// zone boundary for small machines) is 20.3 µm peak, 2.0 m/s² peak, 133.06 dB re 1 nm/s.
#[tokio::test]
async fn amplitude_conversions_of_a_velocity_reading() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/amplitude-conversions",
            json!({"frequency": "50 Hz", "velocity": "4.5 mm/s", "measure": "rms"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let w = TAU * 50.0;
    let v_peak = 0.0045 * 2f64.sqrt();
    assert_close(&a.body["velocity"]["rms"], 0.0045, 1e-15, "rms as given");
    assert_close(&a.body["velocity"]["peak"], v_peak, 1e-15, "peak = √2·rms");
    assert_close(
        &a.body["velocity"]["peak_to_peak"],
        2.0 * v_peak,
        1e-15,
        "pk-pk",
    );
    assert_close(
        &a.body["displacement"]["peak"],
        v_peak / w,
        1e-15,
        "X = V/Ω",
    );
    assert_close(
        &a.body["acceleration"]["peak"],
        v_peak * w,
        1e-15,
        "A = Ω·V",
    );
    assert_close(
        &a.body["acceleration_g"]["peak"],
        v_peak * w / 9.80665,
        1e-15,
        "in g",
    );
    assert_close(
        &a.body["velocity_db"],
        20.0 * (0.0045f64 / 1e-9).log10(),
        1e-14,
        "dB re 1 nm/s",
    );
    assert_close(
        &a.body["acceleration_db"],
        20.0 * (0.0045 * w / 1e-6).log10(),
        1e-14,
        "dB re 1 µm/s²",
    );
    // The same from the displacement, as a GET; 1 g peak is 1 g.
    let back = app
        .get(&format!(
            "/v1/amplitude-conversions?frequency=50&displacement={}&measure=peak",
            v_peak / w
        ))
        .await;
    assert_close(&back.body["velocity"]["rms"], 0.0045, 1e-14, "round trip");
    let g = app
        .post(
            "/v1/amplitude-conversions",
            json!({"frequency": 50, "acceleration": "1 g"}),
        )
        .await;
    assert_eq!(g.body["acceleration_g"]["peak"], 1.0, "{}", g.text);
    // A zero amplitude has no level.
    let zero = app
        .post(
            "/v1/amplitude-conversions",
            json!({"frequency": 50, "velocity": 0}),
        )
        .await;
    assert_eq!(zero.body["velocity_db"], Value::Null, "{}", zero.text);
}

/// Every field's error at once: a bad frequency, a measure that does not exist, two
/// amplitudes, and one of the wrong dimension.
#[tokio::test]
async fn amplitude_conversions_name_every_bad_field() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/amplitude-conversions",
            json!({"frequency": -1, "velocity": "4.5 mm", "displacement": 1, "measure": "average"}),
        )
        .await;
    a.assert_problem(422);
    let pointers: Vec<String> = a.field_errors().into_iter().map(|(p, _)| p).collect();
    for expected in ["/frequency", "/measure", "/velocity"] {
        assert!(
            pointers.iter().any(|p| p == expected),
            "{expected} in {pointers:?}"
        );
    }
    assert!(a.text.contains("expected a velocity"), "{}", a.text);
    let none = app
        .post("/v1/amplitude-conversions", json!({"frequency": 50}))
        .await;
    none.assert_problem(422);
    assert!(
        none.text
            .contains("give one of: displacement, velocity, acceleration"),
        "{}",
        none.text
    );
}
