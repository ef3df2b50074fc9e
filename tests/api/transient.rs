//! `POST /v1/transient-response` through the socket.

use crate::helpers::{assert_close, numbers, spawn_app};
use serde_json::json;
use std::f64::consts::PI;

const PATH: &str = "/v1/transient-response";

#[tokio::test]
async fn a_suddenly_applied_weight_doubles_the_static_deflection() {
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"system": {"mass": "10 kg", "stiffness": "40 kN/m"},
                           "excitation": {"type": "step", "force": "98.0665 N"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let r = &a.body["response"];
    let x_st = 98.0665 / 40_000.0;
    assert_close(&r["static_deflection"], x_st, 1e-15, "mg/k");
    assert_close(&r["peak"]["displacement"], 2.0 * x_st, 1e-13, "2mg/k");
    assert_close(
        &r["peak"]["time_s"],
        PI / (4000f64).sqrt(),
        1e-12,
        "half a period",
    );
    assert_close(&r["dynamic_load_factor"], 2.0, 1e-13, "DLF");
    assert_close(&r["max_spring_force"]["force"], 2.0 * 98.0665, 1e-13, "2mg");
    assert_eq!(a.body["coordinate"], "absolute");
}

#[tokio::test]
async fn a_rectangular_pulse_leaves_the_textbook_residual_vibration() {
    let app = spawn_app().await;
    let (k, m, f0, td): (f64, f64, f64, f64) = (1e4, 1.0, 50.0, 0.02);
    let a = app
        .post(PATH, json!({"system": {"mass": m, "stiffness": k},
                           "excitation": {"type": "rectangular_pulse", "force": f0, "duration": td}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let wn = (k / m).sqrt();
    assert_close(
        &a.body["response"]["residual_amplitude"],
        2.0 * f0 / k * (wn * td / 2.0).sin().abs(),
        1e-12,
        "2(F0/k)|sin(ωn·td/2)|",
    );
    assert_close(
        &a.body["response"]["pulse_end"]["time_s"],
        td,
        0.0,
        "pulse end",
    );
    let x_end = f0 / k * (1.0 - (wn * td).cos());
    assert_close(
        &a.body["response"]["pulse_end"]["displacement"],
        x_end,
        1e-12,
        "x(td)",
    );
}

#[tokio::test]
async fn a_half_sine_pulse_series_matches_its_closed_form() {
    let app = spawn_app().await;
    // Undamped, ωn = 100 rad/s, Ω = π/td = 50 rad/s: during the pulse
    // x = (F0/k)/(1 − r²)·(sin Ωt − r·sin ωn t), r = Ω/ωn.
    let (k, f0, td) = (1e4, 10.0, PI / 50.0);
    let a = app
        .post(
            PATH,
            json!({"system": {"mass": 1, "stiffness": k},
                           "excitation": {"type": "half_sine_pulse", "force": f0, "duration": td},
                           "samples": {"duration": td, "points": 101}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let (t, x, f) = (
        numbers(&a.body["series"]["time_s"]),
        numbers(&a.body["series"]["displacement"]),
        numbers(&a.body["series"]["force"]),
    );
    let r: f64 = 0.5;
    for i in 0..t.len() {
        let want = f0 / k / (1.0 - r * r) * ((50.0 * t[i]).sin() - r * (100.0 * t[i]).sin());
        assert!(
            (x[i] - want).abs() < 1e-15,
            "t = {}: {} vs {want}",
            t[i],
            x[i]
        );
    }
    assert_eq!(f[0], 0.0, "the force starts at exactly 0");
}

#[tokio::test]
async fn a_ramp_then_hold_matches_the_superposition_of_two_ramps() {
    let app = spawn_app().await;
    let (k, f0, t1) = (400.0, 20.0, 0.3);
    let a = app
        .post(
            PATH,
            json!({"system": {"mass": 1, "stiffness": k},
                           "excitation": {"type": "ramp_hold", "force": f0, "rise_time": t1},
                           "samples": {"duration": 1, "points": 11}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let wn: f64 = 20.0;
    let ramp = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            f0 / (k * t1) * (t - (wn * t).sin() / wn)
        }
    };
    for (t, x) in numbers(&a.body["series"]["time_s"])
        .into_iter()
        .zip(numbers(&a.body["series"]["displacement"]))
    {
        let want = ramp(t) - ramp(t - t1);
        assert!((x - want).abs() < 1e-15, "t = {t}: {x} vs {want}");
    }
}

#[tokio::test]
async fn harmonic_forcing_at_undamped_resonance_grows_linearly_without_nan() {
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"system": {"mass": 1, "stiffness": 100},
                           "excitation": {"type": "harmonic", "force": 2, "frequency": "10 rad/s"},
                           "samples": {"duration": 5, "points": 6}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    for (t, x) in numbers(&a.body["series"]["time_s"])
        .into_iter()
        .zip(numbers(&a.body["series"]["displacement"]))
    {
        assert!(
            (x - 2.0 * t * (10.0 * t).sin() / 20.0).abs() < 1e-14,
            "t = {t}"
        );
    }
}

#[tokio::test]
async fn base_motion_is_reported_relative_to_the_base() {
    let app = spawn_app().await;
    // Constant base acceleration a0 from rest: z settles about −m·a0/k, peaking at −2m·a0/k.
    let a = app
        .post(
            PATH,
            json!({"system": {"mass": 2, "stiffness": 800},
                           "excitation": {"type": "base_acceleration", "acceleration": "1 g"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["coordinate"], "relative_to_base");
    assert_close(
        &a.body["response"]["peak"]["displacement"],
        -2.0 * 2.0 * 9.806_65 / 800.0,
        1e-13,
        "−2ma0/k",
    );
    // A tow line that snags at 2 m/s: z = −(v/ωn)·sin ωn t, the line stretches by v/ωn.
    let b = app
        .post(
            PATH,
            json!({"system": {"mass": 2, "stiffness": 800},
                           "excitation": {"type": "base_velocity", "velocity": "2 m/s"}}),
        )
        .await;
    assert_close(
        &b.body["response"]["peak"]["displacement"],
        -2.0 / 20.0,
        1e-13,
        "−v/ωn",
    );
    assert_close(
        &b.body["response"]["max_spring_force"]["force"],
        800.0 * 0.1,
        1e-13,
        "k·v/ωn",
    );
}

#[tokio::test]
async fn a_table_with_a_jump_is_the_same_as_a_rectangular_pulse() {
    let app = spawn_app().await;
    let sys = json!({"mass": 1, "stiffness": 1e4, "damping_ratio": 0.1});
    let samples = json!({"duration": 0.2, "points": 21});
    let table = app
        .post(PATH, json!({"system": sys, "samples": samples,
                           "excitation": {"type": "table", "times": [0, "20 ms", 0.02], "forces": [50, 50, 0]}}))
        .await;
    let pulse = app
        .post(PATH, json!({"system": sys, "samples": samples,
                           "excitation": {"type": "rectangular_pulse", "force": 50, "duration": 0.02}}))
        .await;
    assert_eq!(table.status, 200, "{}", table.text);
    let (a, b) = (
        numbers(&table.body["series"]["displacement"]),
        numbers(&pulse.body["series"]["displacement"]),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-15, "{x} vs {y}");
    }
}

#[tokio::test]
async fn bad_excitations_name_their_fields() {
    let app = spawn_app().await;
    let sys = json!({"mass": 1, "stiffness": 100});
    let cases = [
        (
            json!({"type": "rectangular_puls", "force": 1}),
            "/excitation/type",
            "did you mean \"rectangular_pulse\"",
        ),
        (
            json!({"type": "step", "force": 1, "duration": 2}),
            "/excitation/duration",
            "does not apply",
        ),
        (
            json!({"type": "ramp_hold", "force": 1}),
            "/excitation/rise_time",
            "required",
        ),
        (
            json!({"type": "half_sine_pulse", "force": 1, "duration": 0}),
            "/excitation/duration",
            "greater than 0",
        ),
        (
            json!({"type": "ramp", "rate": "5 N"}),
            "/excitation/rate",
            "expected a force rate",
        ),
        (
            json!({"type": "table", "times": [0, 1], "forces": [1]}),
            "/excitation/forces",
            "as many values",
        ),
        (
            json!({"type": "table", "times": [0.5, 1], "forces": [1, 2]}),
            "/excitation/times/0",
            "starts at t = 0",
        ),
        (
            json!({"type": "table", "times": [0, 2, 1], "forces": [1, 2, 3]}),
            "/excitation/times/2",
            "must not decrease",
        ),
        (
            json!({"type": "table", "times": [0, true], "forces": [1, 2]}),
            "/excitation/times/1",
            "expected",
        ),
    ];
    for (excitation, pointer, phrase) in cases {
        let a = app
            .post(PATH, json!({"system": sys, "excitation": excitation}))
            .await;
        a.assert_problem(422);
        let errors = a.field_errors();
        assert!(
            errors
                .iter()
                .any(|(p, d)| p == pointer && d.contains(phrase)),
            "{excitation}: {errors:?}"
        );
    }
    let modal = app
        .post(
            PATH,
            json!({"system": {"natural_frequency": 1}, "excitation": {"type": "step", "force": 1}}),
        )
        .await;
    modal.assert_problem(422);
    assert_eq!(modal.field_errors()[0].0, "/system/mass");
}

#[tokio::test]
async fn a_table_of_100000_pairs_is_accepted_and_one_more_is_not() {
    let app = spawn_app().await;
    let n = 100_000;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let forces: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 10.0 } else { 0.0 })
        .collect();
    let body = json!({"system": {"mass": 1, "stiffness": 1e4, "damping_ratio": 0.02},
                      "excitation": {"type": "table", "times": times, "forces": forces},
                      "samples": {"points": 11}});
    let a = app.post(PATH, body).await;
    assert_eq!(a.status, 200, "{}", &a.text[..a.text.len().min(500)]);
    let mut times: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-5).collect();
    times.truncate(n + 1);
    let forces = vec![1.0; n + 1];
    let too_many = app
        .post(PATH, json!({"system": {"mass": 1, "stiffness": 1e4}, "excitation": {"type": "table", "times": times, "forces": forces}}))
        .await;
    too_many.assert_problem(422);
    assert!(
        too_many.text.contains("1 to 100000 values"),
        "{}",
        too_many.text
    );
}
