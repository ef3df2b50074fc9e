//! Near resonance, and answers that say what they mean (issue: "exact near resonance"),
//! through the socket.

use crate::helpers::{assert_close, numbers, spawn_app};
use serde_json::json;
use std::f64::consts::{PI, TAU};

const TRANSIENT: &str = "/v1/transient-response";
const FREE: &str = "/v1/free-response";

#[tokio::test]
async fn a_half_sine_of_half_the_natural_period_as_a_user_types_it_has_load_factor_pi_over_2() {
    let app = spawn_app().await;
    // 1/30 s is Tn/2 of a 15 Hz system, within an ulp: it answered 1.0 (36 % low) before.
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": 1, "natural_frequency": 15},
                   "excitation": {"type": "half_sine_pulse", "force": 100, "duration": 0.03333333333333333}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(
        &a.body["response"]["dynamic_load_factor"],
        PI / 2.0,
        1e-12,
        "DLF",
    );
}

#[tokio::test]
async fn harmonic_forcing_at_a_natural_frequency_computed_from_the_static_deflection_grows_linearly()
 {
    let app = spawn_app().await;
    let (m, delta, f0) = (2.0, 0.001, 10.0);
    let wn = (9.806_65f64 / delta).sqrt();
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "static_deflection": delta},
                   "excitation": {"type": "harmonic", "force": f0, "frequency": wn / TAU},
                   "samples": {"points": 201, "duration": 20.0 * TAU / wn}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    // From rest at resonance: x = F0·t·sin(ωn·t)/(2m·ωn) (Rao §3.3).
    let t = numbers(&a.body["series"]["time_s"]);
    let x = numbers(&a.body["series"]["displacement"]);
    let scale = f0 * t[200] / (2.0 * m * wn);
    for (ti, xi) in t.iter().zip(&x) {
        let want = f0 * ti * (wn * ti).sin() / (2.0 * m * wn);
        assert!(
            (xi - want).abs() <= 1e-12 * scale,
            "x({ti}) = {xi}, want {want}"
        );
    }
    // The exact peak lies on the envelope F0·t/(2m·ωn), in the last period of the window.
    let peak = a.body["response"]["peak"]["displacement"]
        .as_f64()
        .map_or(0.0, f64::abs);
    assert!(
        peak <= scale * (1.0 + 1e-12) && peak >= 0.95 * scale,
        "{peak} vs {scale}"
    );
}

#[tokio::test]
async fn an_undamped_system_has_no_time_for_its_zero_damper_force() {
    let app = spawn_app().await;
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": 1, "stiffness": 100},
                   "excitation": {"type": "step", "force": 1}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let damper = &a.body["response"]["max_damper_force"];
    assert_eq!(damper["force"], 0.0);
    assert!(damper["time_s"].is_null(), "{damper}");
    assert!(a.body["response"]["max_spring_force"]["time_s"].is_number());
}

#[tokio::test]
async fn a_ramp_hold_reports_the_vibration_left_about_its_final_deflection() {
    let app = spawn_app().await;
    let (m, k, f0, t1): (f64, f64, f64, f64) = (1.0, 400.0, 10.0, 0.1);
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "stiffness": k},
                   "excitation": {"type": "ramp_hold", "force": f0, "rise_time": t1}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    // Undamped: after the rise the residual amplitude about F0/k is
    // (F0/k)·|2 sin(ωn·t1/2)|/(ωn·t1) (Rao §4.7, Childs L10).
    let wn = (k / m).sqrt();
    let want = f0 / k * (2.0 * (wn * t1 / 2.0).sin()).abs() / (wn * t1);
    assert_close(
        &a.body["response"]["residual_amplitude"],
        want,
        1e-12,
        "residual",
    );
}

#[tokio::test]
async fn base_acceleration_has_a_static_deflection_and_a_load_factor() {
    let app = spawn_app().await;
    let (m, k, a0) = (2.0, 800.0, 9.806_65);
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "stiffness": k},
                   "excitation": {"type": "base_acceleration", "acceleration": "1 g"}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let r = &a.body["response"];
    assert_close(&r["static_deflection"], -m * a0 / k, 1e-15, "−m·a0/k");
    // A suddenly applied constant acceleration doubles the static deflection, undamped.
    assert_close(&r["dynamic_load_factor"], 2.0, 1e-12, "DLF");
}

#[tokio::test]
async fn a_snag_starts_from_the_state_before_the_base_moves() {
    let app = spawn_app().await;
    // The base jumps to 2 m/s; the mass moved at 0.5 m/s before: the relative velocity just
    // after is 0.5 − 2 (as the spec says).
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": 1, "stiffness": 100},
                   "initial": {"velocity": 0.5},
                   "excitation": {"type": "base_velocity", "velocity": 2},
                   "samples": {"points": 3}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(&a.body["series"]["velocity"][0], -1.5, 1e-15, "ż(0+)");
    let spec = app.get("/openapi.json").await;
    assert!(
        spec.text.contains("minus the base's"),
        "the spec documents what is computed"
    );
}

#[tokio::test]
async fn a_breakaway_outside_the_swept_range_says_so() {
    let app = spawn_app().await;
    // c² = 4mk at c = 18: outside 0..10, inside 0..40.
    for (to, inside) in [(10.0, false), (40.0, true)] {
        let a = app
            .post(
                "/v1/root-locus",
                json!({"polynomial": {"m": 3, "c": 0, "k": 27},
                       "vary": {"parameter": "damping", "from": 0, "to": to, "points": 5}}),
            )
            .await;
        assert_eq!(a.status, 200, "{}", a.text);
        assert_close(&a.body["critical"]["value"], 18.0, 1e-12, "c at breakaway");
        assert_eq!(a.body["critical"]["in_range"], inside, "to {to}");
    }
}

#[tokio::test]
async fn a_growing_oscillation_has_a_doubling_time() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/stability",
            json!({"polynomial": {"m": 1, "c": -0.2, "k": 100}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["motion"], "growing_oscillation");
    assert_close(
        &a.body["doubling_time_s"],
        2f64.ln() / 0.1,
        1e-12,
        "ln 2/0.1",
    );
}

#[tokio::test]
async fn a_free_rotor_has_one_time_constant() {
    let app = spawn_app().await;
    let a = app
        .post(FREE, json!({"system": {"moment_of_inertia": 0.2, "torsional_stiffness": 0, "torsional_damping": 0.05},
                           "initial": {"velocity": 10}, "samples": {"points": 3}}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(
        &a.body["response"]["first_order_time_constant_s"],
        4.0,
        1e-15,
        "J/ct",
    );
    assert!(
        a.body["properties"]["time_constant_s"].is_null(),
        "no envelope to give a second, different time constant for: {}",
        a.body["properties"]
    );
}

#[tokio::test]
async fn zero_friction_is_refused_and_overdamped_friction_rests_at_its_edge() {
    let app = spawn_app().await;
    let zero = app
        .post(
            FREE,
            json!({"system": {"mass": 1, "stiffness": 100, "damping_ratio": 0.05},
                   "initial": {"displacement": 0.1}, "friction": {"force": 0}}),
        )
        .await;
    zero.assert_problem(422);
    assert_eq!(zero.field_errors()[0].0, "/friction/force");
    assert!(zero.text.contains("leave friction out"), "{}", zero.text);
    // ζ = 3 with friction 2 N on k = 100 N/m from 0.1 m: it creeps to F/k = 0.02 m.
    let creep = app
        .post(
            FREE,
            json!({"system": {"mass": 1, "stiffness": 100, "damping_ratio": 3},
                   "initial": {"displacement": 0.1}, "friction": {"force": 2}}),
        )
        .await;
    assert_eq!(creep.status, 200, "{}", creep.text);
    let f = &creep.body["response"]["friction"];
    assert_eq!(f["stops"], false, "{f}");
    assert!(f["stop_time_s"].is_null(), "{f}");
    assert_close(&f["rest_position"], 0.02, 1e-15, "F/k");
}

#[tokio::test]
async fn a_loss_factor_comes_with_a_note_of_what_it_approximates() {
    let app = spawn_app().await;
    let hysteretic = json!({"mass": 10, "stiffness": 1000, "loss_factor": 0.02});
    let viscous = json!({"mass": 10, "stiffness": 1000, "damping_ratio": 0.01});
    for (path, extra) in [
        (
            FREE,
            json!({"initial": {"displacement": 0.01}, "samples": {"points": 3}}),
        ),
        (
            TRANSIENT,
            json!({"excitation": {"type": "step", "force": 1}, "samples": {"points": 3}}),
        ),
        ("/v1/impact", json!({"speed": 1})),
        (
            "/v1/forced-response",
            json!({"force": {"amplitude": 1, "frequency": 1}}),
        ),
    ] {
        for (system, noted) in [(&hysteretic, true), (&viscous, false)] {
            let mut body = extra.clone();
            body["system"] = system.clone();
            let a = app.post(path, body).await;
            assert_eq!(a.status, 200, "{path}: {}", a.text);
            let notes = a.body["properties"]["notes"]
                .as_array()
                .cloned()
                .unwrap_or_else(|| panic!("{path}: no notes in {}", a.body["properties"]));
            assert_eq!(notes.len(), usize::from(noted), "{path}: {notes:?}");
            if noted {
                assert!(
                    notes[0].as_str().is_some_and(|n| n.contains("ζ = β/2")),
                    "{notes:?}"
                );
            }
        }
    }
}

#[tokio::test]
async fn the_impact_damping_sweep_gives_the_stopping_time() {
    let app = spawn_app().await;
    let (m, k) = (200.0f64, 5e4f64);
    let a = app
        .post(
            "/v1/impact",
            json!({"system": {"mass": m, "stiffness": k}, "speed": 5,
                   "damping_sweep": {"from": 0, "to": 1, "points": 3}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let times = numbers(&a.body["damping_sweep"]["max_compression_time_s"]);
    assert_eq!(times.len(), 3);
    // Undamped, the mass stops a quarter period after contact.
    let wn = (k / m).sqrt();
    assert!((times[0] - PI / (2.0 * wn)).abs() < 1e-15, "{}", times[0]);
    // The same as a single impact at ζ = 0.5.
    let single = app
        .post(
            "/v1/impact",
            json!({"system": {"mass": m, "stiffness": k, "damping_ratio": 0.5}, "speed": 5}),
        )
        .await;
    assert_close(
        &single.body["max_compression"]["time_s"],
        times[1],
        1e-15,
        "ζ = 0.5",
    );
    assert!(times[2] < times[1] && times[1] < times[0], "{times:?}");
}

#[tokio::test]
async fn base_motion_gives_the_absolute_motion_of_the_mass_beside_the_relative_one() {
    let app = spawn_app().await;
    let (m, k, a0) = (1.0f64, 100.0f64, 2.0f64);
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "stiffness": k},
                   "excitation": {"type": "base_acceleration", "acceleration": a0},
                   "samples": {"points": 11, "duration": 1}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let s = &a.body["series"];
    let (t, z) = (numbers(&s["time_s"]), numbers(&s["displacement"]));
    let (x, xa) = (
        numbers(&s["absolute_displacement"]),
        numbers(&s["absolute_acceleration"]),
    );
    let wn = (k / m).sqrt();
    for i in 0..t.len() {
        // Undamped from rest: z = −(a0/ωn²)(1 − cos ωn·t), y = a0·t²/2, and the mass's
        // acceleration is ẍ = a0·(1 − cos ωn·t).
        let zt = -(a0 / (wn * wn)) * (1.0 - (wn * t[i]).cos());
        assert!((z[i] - zt).abs() < 1e-15, "z({})", t[i]);
        assert!(
            (x[i] - (zt + 0.5 * a0 * t[i] * t[i])).abs() < 1e-14,
            "x({})",
            t[i]
        );
        assert!(
            (xa[i] - a0 * (1.0 - (wn * t[i]).cos())).abs() < 1e-12,
            "ẍ({})",
            t[i]
        );
    }
    // A force excitation has none; the CSV of base motion has the three columns.
    let force = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": 1, "stiffness": 100},
                   "excitation": {"type": "step", "force": 1}, "samples": {"points": 3}}),
        )
        .await;
    assert!(force.body["series"]["absolute_displacement"].is_null());
    let csv = app
        .client
        .post(format!("{}{TRANSIENT}", app.base))
        .header("accept", "text/csv")
        .json(&json!({"system": {"mass": 1, "stiffness": 100},
                      "excitation": {"type": "base_velocity", "velocity": 2},
                      "samples": {"points": 3}}))
        .send()
        .await
        .expect("sent")
        .text()
        .await
        .expect("body");
    let header = csv.lines().next().unwrap_or_default();
    assert!(
        header.ends_with("absolute_velocity_m_s,absolute_acceleration_m_s2"),
        "{header}"
    );
    // Just after the snag the mass is still at rest: absolute velocity 0.
    let first: Vec<&str> = csv.lines().nth(1).unwrap_or_default().split(',').collect();
    assert_eq!(
        first[first.len() - 2].parse::<f64>().ok(),
        Some(0.0),
        "{csv}"
    );
}

#[tokio::test]
async fn harmonic_base_motion_from_rest_is_the_textbook_transient() {
    let app = spawn_app().await;
    let (m, k, y, f) = (1.0f64, 400.0f64, 0.002f64, 2.0f64);
    let (wn, w) = ((k / m).sqrt(), TAU * f);
    let r = w / wn;
    let a = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "stiffness": k},
                   "excitation": {"type": "base_harmonic", "amplitude": "2 mm", "frequency": f},
                   "samples": {"points": 41, "duration": 2}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let s = &a.body["series"];
    let t = numbers(&s["time_s"]);
    let (z, x) = (
        numbers(&s["displacement"]),
        numbers(&s["absolute_displacement"]),
    );
    // Undamped from rest, y = Y·sin(Ωt): x = Y·(sin Ωt − r·sin ωn·t)/(1 − r²) (Rao §3.6 with
    // the free motion that starts the mass at rest); z = x − y.
    for i in 0..t.len() {
        let xt = y * ((w * t[i]).sin() - r * (wn * t[i]).sin()) / (1.0 - r * r);
        assert!((x[i] - xt).abs() < 1e-13, "x({}) = {} vs {xt}", t[i], x[i]);
        assert!(
            (z[i] - (xt - y * (w * t[i]).sin())).abs() < 1e-13,
            "z({})",
            t[i]
        );
    }
    assert_close(
        &s["absolute_velocity"][0],
        0.0,
        1e-15,
        "the mass starts at rest",
    );
    // By the base's acceleration amplitude instead: the same motion.
    let by_acc = app
        .post(
            TRANSIENT,
            json!({"system": {"mass": m, "stiffness": k},
                   "excitation": {"type": "base_harmonic", "acceleration": y * w * w, "frequency": f},
                   "samples": {"points": 41, "duration": 2}}),
        )
        .await;
    let x2 = numbers(&by_acc.body["series"]["absolute_displacement"]);
    for (p, q) in x.iter().zip(&x2) {
        assert!((p - q).abs() < 1e-15, "{p} vs {q}");
    }
}

#[tokio::test]
async fn a_tabulated_base_acceleration_is_integrated_exactly() {
    let app = spawn_app().await;
    let system = json!({"mass": 2, "stiffness": 800, "damping_ratio": 0.05});
    let samples = json!({"points": 21, "duration": 1.5});
    // A constant table is base_acceleration.
    let table = app
        .post(
            TRANSIENT,
            json!({"system": system, "samples": samples,
                   "excitation": {"type": "base_table", "times": [0, 1], "accelerations": ["3 m/s^2", "3 m/s^2"]}}),
        )
        .await;
    let constant = app
        .post(
            TRANSIENT,
            json!({"system": system, "samples": samples,
                   "excitation": {"type": "base_acceleration", "acceleration": 3}}),
        )
        .await;
    assert_eq!(table.status, 200, "{}", table.text);
    for key in [
        "displacement",
        "absolute_displacement",
        "absolute_acceleration",
    ] {
        let (p, q) = (
            numbers(&table.body["series"][key]),
            numbers(&constant.body["series"][key]),
        );
        for (a, b) in p.iter().zip(&q) {
            assert!(
                (a - b).abs() <= 1e-14 * b.abs().max(1e-3),
                "{key}: {a} vs {b}"
            );
        }
    }
    // A ramp then a drop to zero: the base's own motion, y = s·t³/6 up to 0.5 s, then the
    // velocity it reached.
    let ramp = app
        .post(
            TRANSIENT,
            json!({"system": system, "samples": samples,
                   "excitation": {"type": "base_table", "times": [0, 0.5, 0.5], "accelerations": [0, 10, 0]}}),
        )
        .await;
    assert_eq!(ramp.status, 200, "{}", ramp.text);
    let s = &ramp.body["series"];
    let (t, z, x) = (
        numbers(&s["time_s"]),
        numbers(&s["displacement"]),
        numbers(&s["absolute_displacement"]),
    );
    for i in 0..t.len() {
        let ti = t[i];
        let y = if ti <= 0.5 {
            20.0 * ti.powi(3) / 6.0
        } else {
            20.0 * 0.125 / 6.0 + 2.5 * (ti - 0.5)
        };
        assert!((x[i] - z[i] - y).abs() < 1e-14, "y({ti})");
    }
    let bad = app
        .post(
            TRANSIENT,
            json!({"system": system,
                   "excitation": {"type": "base_table", "times": [0, 1], "accelerations": [0]}}),
        )
        .await;
    bad.assert_problem(422);
    assert_eq!(bad.field_errors()[0].0, "/excitation/accelerations");
}

#[tokio::test]
async fn units_as_lab_engineers_type_them() {
    let app = spawn_app().await;
    let a = app
        .post(
            FREE,
            json!({"system": {"mass": "10 KG", "stiffness": "2.5 KN/m", "damping_ratio": "5 %"},
                   "initial": {"displacement": 0.01}, "samples": {"points": 2}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(&a.body["properties"]["damping_ratio"], 0.05, 1e-15, "5 %");
    assert_close(&a.body["properties"]["stiffness"], 2500.0, 1e-15, "KN/m");
    let c = app
        .post(
            FREE,
            json!({"system": {"mass": 10, "stiffness": 1000, "damping": "200 N-s/m"}}),
        )
        .await;
    assert_close(&c.body["properties"]["damping"], 200.0, 1e-15, "N-s/m");
    let wrong = app
        .post(
            FREE,
            json!({"system": {"mass": 10, "stiffness": "10 lb/in"}}),
        )
        .await;
    wrong.assert_problem(422);
    assert_eq!(wrong.field_errors()[0].0, "/system/stiffness");
    assert!(wrong.text.contains("lbf/in"), "{}", wrong.text);
}
