//! `POST /v1/free-response` through the socket: every regime, units, peaks, limits.

use crate::helpers::{assert_close, numbers, spawn_app};
use serde_json::json;

const FREE: &str = "/v1/free-response";

#[tokio::test]
async fn every_regime_is_classified_with_its_roots_and_stability() {
    let app = spawn_app().await;
    let cases = [
        (
            json!({"mass": 1, "stiffness": 100}),
            "undamped",
            "marginally_stable",
        ),
        (
            json!({"mass": 1, "stiffness": 100, "damping": 2}),
            "underdamped",
            "asymptotically_stable",
        ),
        (
            json!({"mass": 1, "stiffness": 100, "damping": 20}),
            "critically_damped",
            "asymptotically_stable",
        ),
        (
            json!({"mass": 1, "stiffness": 100, "damping": 50}),
            "overdamped",
            "asymptotically_stable",
        ),
        (
            json!({"mass": 1, "stiffness": 100, "damping": -2}),
            "underdamped",
            "unstable",
        ),
        (
            json!({"mass": 1, "stiffness": -100, "damping": 2}),
            "non_oscillatory",
            "unstable",
        ),
        (
            json!({"mass": 1, "stiffness": 0, "damping": 2}),
            "non_oscillatory",
            "marginally_stable",
        ),
        (
            json!({"mass": 1, "stiffness": 0}),
            "non_oscillatory",
            "unstable",
        ),
    ];
    for (system, regime, stability) in cases {
        let answer = app
            .post(
                FREE,
                json!({"system": system, "initial": {"displacement": 0.01}}),
            )
            .await;
        assert_eq!(answer.status, 200, "{system}: {}", answer.text);
        let p = &answer.body["properties"];
        assert_eq!(p["regime"], regime, "{system}");
        assert_eq!(p["stability"], stability, "{system}");
        let roots = p["roots"].as_array().expect("roots");
        assert_eq!(roots.len(), 2);
        // Vieta: s1·s2 = k/m and s1 + s2 = −c/m, whatever the regime.
        let (k, c) = (
            system["stiffness"].as_f64().unwrap(),
            system["damping"].as_f64().unwrap_or(0.0),
        );
        let (a, b) = (&roots[0], &roots[1]);
        let (ar, ai, br, bi) = (
            a["re"].as_f64().unwrap(),
            a["im"].as_f64().unwrap(),
            b["re"].as_f64().unwrap(),
            b["im"].as_f64().unwrap(),
        );
        assert!(
            (ar * br - ai * bi - k).abs() < 1e-9 * k.abs().max(1.0),
            "{system}: product"
        );
        assert!(
            (ar + br + c).abs() < 1e-9 * c.abs().max(1.0),
            "{system}: sum"
        );
        assert!(
            !answer.text.contains("NaN") && !answer.text.contains("inf"),
            "{}",
            answer.text
        );
    }
}

#[tokio::test]
async fn quantities_that_do_not_exist_are_null() {
    let app = spawn_app().await;
    let over = app
        .post(FREE, json!({"system": {"natural_frequency": 2, "damping_ratio": 3}, "initial": {"velocity": 1}}))
        .await;
    let p = &over.body["properties"];
    for field in [
        "damped_natural_frequency_rad_s",
        "damped_natural_frequency_hz",
        "damped_period_s",
        "log_decrement",
        "mass",
        "stiffness",
        "damping",
        "critical_damping",
    ] {
        assert!(p[field].is_null(), "{field} should be null: {}", over.text);
    }
    assert!(over.body["response"]["amplitude"].is_null());
    assert!(over.body["response"]["phase_rad"].is_null());
    let undamped = app
        .post(FREE, json!({"system": {"natural_frequency": 2}}))
        .await;
    assert!(undamped.body["properties"]["q_factor"].is_null());
    assert!(
        !undamped.text.contains("-0.0"),
        "negative zero in {}",
        undamped.text
    );
    assert!(undamped.body["properties"]["time_constant_s"].is_null());
    assert_eq!(undamped.body["properties"]["log_decrement"], 0.0);
}

#[tokio::test]
async fn undamped_series_is_the_exact_harmonic_motion() {
    let app = spawn_app().await;
    let (wn, x0, v0): (f64, f64, f64) = (2.0 * std::f64::consts::PI * 3.0, 0.002, -0.05);
    let answer = app
        .post(
            FREE,
            json!({"system": {"natural_frequency": 3}, "initial": {"displacement": x0, "velocity": v0},
                   "samples": {"duration": 2, "points": 2001}}),
        )
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    let s = &answer.body["series"];
    let (t, x, v) = (
        numbers(&s["time_s"]),
        numbers(&s["displacement"]),
        numbers(&s["velocity"]),
    );
    assert_eq!(t.len(), 2001);
    assert_eq!((t[0], t[2000]), (0.0, 2.0));
    let scale = x0.hypot(v0 / wn);
    for i in 0..t.len() {
        let want = x0 * (wn * t[i]).cos() + v0 / wn * (wn * t[i]).sin();
        assert!(
            (x[i] - want).abs() < 1e-12 * scale,
            "t = {}: {} vs {want}",
            t[i],
            x[i]
        );
        let want_v = -x0 * wn * (wn * t[i]).sin() + v0 * (wn * t[i]).cos();
        assert!(
            (v[i] - want_v).abs() < 1e-12 * scale * wn,
            "velocity at t = {}",
            t[i]
        );
    }
    assert_close(
        &answer.body["response"]["amplitude"],
        scale,
        1e-14,
        "amplitude",
    );
}

#[tokio::test]
async fn response_is_continuous_across_critical_damping_through_the_api() {
    let app = spawn_app().await;
    let mut finals = Vec::new();
    for zeta in [1.0 - 1e-12, 1.0, 1.0 + 1e-12] {
        let answer = app
            .post(
                FREE,
                json!({"system": {"natural_frequency": 5, "damping_ratio": zeta},
                       "initial": {"displacement": 0.01, "velocity": 0.3}, "samples": {"duration": 1, "points": 11}}),
            )
            .await;
        assert_eq!(answer.status, 200, "{}", answer.text);
        finals.push(numbers(&answer.body["series"]["displacement"]));
    }
    let wn = 10.0 * std::f64::consts::PI;
    for i in 0..11 {
        let t = i as f64 / 10.0;
        let exact = (0.01 + (0.3 + wn * 0.01) * t) * (-wn * t).exp();
        for series in &finals {
            assert!(
                (series[i] - exact).abs() <= 1e-12 * 0.02,
                "t = {t}: {} vs {exact}",
                series[i]
            );
        }
    }
}

#[tokio::test]
async fn rao_example_2_14_gives_the_250_mm_peak_in_us_and_si_units() {
    let app = spawn_app().await;
    // m = 200 kg, c = 554.518 N·s/m, k = 2358.283 N/m; x0 = 0, v0 = 1.429263 m/s.
    let si = app
        .post(
            FREE,
            json!({"system": {"mass": "200 kg", "stiffness": "2358.283 N/m", "damping": "554.518 N*s/m"},
                   "initial": {"velocity": "1.429263 m/s"}, "samples": {"duration": "2 s"}}),
        )
        .await;
    assert_eq!(si.status, 200, "{}", si.text);
    assert_close(
        &si.body["response"]["peak"]["displacement"],
        0.25,
        1e-5,
        "peak",
    );
    assert_close(
        &si.body["response"]["peak"]["time_s"],
        0.367_720,
        1e-5,
        "peak time",
    );
    assert_close(
        &si.body["properties"]["damping_ratio"],
        0.403_713,
        1e-5,
        "ζ",
    );
    assert_close(&si.body["properties"]["damped_period_s"], 2.0, 1e-5, "Td");
    // The same system in US customary units: 200 kg = 13.704 slug, k in lbf/in, c in lbf*s/in.
    let us = app
        .post(
            FREE,
            json!({"system": {"mass": format!("{} slug", 200.0 / 14.593_902_937_206_364),
                              "stiffness": format!("{} lbf/in", 2358.283 / 175.126_835_246_476_4),
                              "damping": format!("{} lbf*s/in", 554.518 / 175.126_835_246_476_4)},
                   "initial": {"velocity": format!("{} in/s", 1.429_263 / 0.0254)}, "samples": {"duration": "2000 ms"}}),
        )
        .await;
    assert_eq!(us.status, 200, "{}", us.text);
    for (path, want) in [
        (
            "peak displacement",
            &si.body["response"]["peak"]["displacement"],
        ),
        ("peak time", &si.body["response"]["peak"]["time_s"]),
    ] {
        let got = if path == "peak time" {
            &us.body["response"]["peak"]["time_s"]
        } else {
            &us.body["response"]["peak"]["displacement"]
        };
        assert_close(got, want.as_f64().unwrap(), 1e-12, path);
    }
}

#[tokio::test]
async fn the_peak_is_exact_and_at_least_every_sample() {
    let app = spawn_app().await;
    let answer = app
        .post(
            FREE,
            json!({"system": {"mass": 1, "stiffness": 400, "damping": 4},
                   "initial": {"displacement": "1 mm", "velocity": "200 mm/s"}, "samples": {"points": 7}}),
        )
        .await;
    let peak = answer.body["response"]["peak"]["displacement"]
        .as_f64()
        .unwrap();
    let t_peak = answer.body["response"]["peak"]["time_s"].as_f64().unwrap();
    // Exact: the first zero of v(t) = e^(−2t)·(v0·cos ωd t − (2·v0 + 400·x0)/ωd·sin ωd t).
    let (a, wd, x0, v0): (f64, f64, f64, f64) = (2.0, 396f64.sqrt(), 1e-3, 0.2);
    let t_exact = (v0 * wd / (a * v0 + 400.0 * x0)).atan() / wd;
    assert!((t_peak - t_exact).abs() < 1e-12, "{t_peak} vs {t_exact}");
    let x_exact = (-a * t_exact).exp()
        * (x0 * (wd * t_exact).cos() + (v0 + a * x0) / wd * (wd * t_exact).sin());
    assert!((peak - x_exact).abs() < 1e-15, "{peak} vs {x_exact}");
    for x in numbers(&answer.body["series"]["displacement"]) {
        assert!(x.abs() <= peak.abs());
    }
}

#[tokio::test]
async fn defaults_show_a_few_periods_with_1001_points() {
    let app = spawn_app().await;
    let answer = app
        .post(FREE, json!({"system": {"natural_frequency": 2, "damping_ratio": 0.01}, "initial": {"displacement": 1}}))
        .await;
    let t = numbers(&answer.body["series"]["time_s"]);
    assert_eq!(t.len(), 1001);
    assert_close(
        &json!(t[1000]),
        2.5 / (1.0 - 1e-4f64).sqrt(),
        1e-12,
        "five damped periods",
    );
}

#[tokio::test]
async fn a_million_points_are_served_and_one_more_is_422() {
    let app = spawn_app().await;
    let body = |points: u64| {
        json!({"system": {"natural_frequency": 50, "damping_ratio": 0.02},
                                    "initial": {"displacement": 0.001}, "samples": {"duration": 1, "points": points}})
    };
    let ok = app.post(FREE, body(1_000_000)).await;
    assert_eq!(ok.status, 200);
    assert_eq!(
        ok.body["series"]["time_s"].as_array().map(Vec::len),
        Some(1_000_000)
    );
    assert_eq!(
        ok.body["series"]["acceleration"].as_array().map(Vec::len),
        Some(1_000_000)
    );
    let too_many = app.post(FREE, body(1_000_001)).await;
    too_many.assert_problem(422);
    assert_eq!(too_many.field_errors()[0].0, "/samples/points");
}

#[tokio::test]
async fn an_unstable_motion_that_would_overflow_is_422_on_the_duration() {
    let app = spawn_app().await;
    let answer = app
        .post(FREE, json!({"system": {"mass": 1, "stiffness": -100}, "initial": {"displacement": 1}, "samples": {"duration": "10 min"}}))
        .await;
    answer.assert_problem(422);
    let errors = answer.field_errors();
    assert_eq!(errors[0].0, "/samples/duration");
    assert!(
        errors[0].1.contains("choose a duration below"),
        "{errors:?}"
    );
}

#[tokio::test]
async fn modal_and_physical_forms_give_the_same_motion() {
    let app = spawn_app().await;
    let physical = app
        .post(FREE, json!({"system": {"mass": 4, "stiffness": 1600, "damping": 16}, "initial": {"displacement": 0.01}, "samples": {"duration": 1, "points": 50}}))
        .await;
    let modal = app
        .post(FREE, json!({"system": {"natural_frequency": "20 rad/s", "damping_ratio": 0.1}, "initial": {"displacement": "10 mm"}, "samples": {"duration": "1 s", "points": 50}}))
        .await;
    let (a, b) = (
        numbers(&physical.body["series"]["displacement"]),
        numbers(&modal.body["series"]["displacement"]),
    );
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-15, "{x} vs {y}");
    }
    assert!(modal.body["properties"]["mass"].is_null());
    assert_eq!(physical.body["properties"]["critical_damping"], 160.0);
}

#[tokio::test]
async fn static_deflection_gives_the_natural_frequency() {
    let app = spawn_app().await;
    let answer = app
        .post(
            FREE,
            json!({"system": {"mass": "1 t", "static_deflection": "2 mm"}}),
        )
        .await;
    assert_eq!(answer.status, 200, "{}", answer.text);
    assert_close(
        &answer.body["properties"]["natural_frequency_rad_s"],
        (9.80665f64 / 0.002).sqrt(),
        1e-15,
        "ωn",
    );
    assert_close(
        &answer.body["properties"]["stiffness"],
        1000.0 * 9.80665 / 0.002,
        1e-15,
        "k",
    );
}

/// Past the heavy threshold the series is streamed; past four blocks of 16,384 values a
/// column is formatted on two threads, alternate blocks each: every value arrives, in order,
/// on the closed form.
#[tokio::test]
async fn a_large_series_is_streamed_with_the_same_exact_values() {
    let app = spawn_app().await;
    let (wn, x0): (f64, f64) = (2.0 * std::f64::consts::PI * 3.0, 0.002);
    let n = 100_001;
    let answer = app
        .post(
            FREE,
            json!({"system": {"natural_frequency": 3}, "initial": {"displacement": x0},
                           "samples": {"duration": 2, "points": n}}),
        )
        .await;
    assert_eq!(answer.status, 200);
    assert!(
        answer.headers.get("content-length").is_none(),
        "expected a streamed (chunked) body"
    );
    let s = &answer.body["series"];
    let (t, x, v) = (
        numbers(&s["time_s"]),
        numbers(&s["displacement"]),
        numbers(&s["velocity"]),
    );
    assert_eq!(
        (t.len(), x.len(), v.len(), numbers(&s["acceleration"]).len()),
        (n, n, n, n)
    );
    for i in 0..n {
        assert!(
            (t[i] - 2.0 * i as f64 / (n - 1) as f64).abs() <= 4e-16,
            "t[{i}] = {}",
            t[i]
        );
        assert!(
            (x[i] - x0 * (wn * t[i]).cos()).abs() < 1e-15,
            "x at t = {}",
            t[i]
        );
        assert!(
            (v[i] + x0 * wn * (wn * t[i]).sin()).abs() < 1e-13,
            "v at t = {}",
            t[i]
        );
    }
    assert_eq!(answer.body["properties"]["regime"], "undamped");
    assert_close(
        &answer.body["response"]["amplitude"],
        x0,
        1e-15,
        "amplitude",
    );
}
