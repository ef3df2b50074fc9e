//! `POST /v1/shock-synthesis`: a pulse whose SRS meets a specification, held through the
//! socket to its own components' formulas and to an independently stepped oscillator (the CI
//! script holds it to pyyeti's `srs` besides).

use crate::helpers::{assert_each_refused, numbers, spawn_app};
use serde_json::{Value, json};
use std::f64::consts::{PI, TAU};

const PATH: &str = "/v1/shock-synthesis";
const G: f64 = 9.80665;

/// 20 g at 100 Hz rising to 200 g at 1 kHz, flat to 5 kHz.
fn spec() -> Value {
    json!({"frequencies": [100, 1000, 5000], "values": ["20 g", "200 g", "200 g"]})
}

/// The maximax absolute acceleration of an oscillator (fn, ζ) on the base acceleration `y`
/// sampled at fs (linear between samples, 0 after), by RK4 at a tenth of the sample interval
/// on z'' + 2ζωz' + ω²z = −ÿ, through the pulse and two periods after it.
fn stepped_maximax(y: &[f64], fs: f64, fn_hz: f64, zeta: f64) -> f64 {
    let w = TAU * fn_hz;
    let base = |t: f64| {
        let x = t * fs;
        let i = x.floor() as usize;
        if i + 1 >= y.len() {
            return 0.0;
        }
        let r = x - i as f64;
        y[i] * (1.0 - r) + y[i + 1] * r
    };
    let f = |t: f64, z: f64, v: f64| (v, -base(t) - 2.0 * zeta * w * v - w * w * z);
    let dt = 0.1 / fs;
    let end = y.len() as f64 / fs + 2.0 / fn_hz;
    let (mut t, mut z, mut v, mut most) = (0.0, 0.0, 0.0, 0.0f64);
    while t < end {
        let (k1z, k1v) = f(t, z, v);
        let (k2z, k2v) = f(t + dt / 2.0, z + dt / 2.0 * k1z, v + dt / 2.0 * k1v);
        let (k3z, k3v) = f(t + dt / 2.0, z + dt / 2.0 * k2z, v + dt / 2.0 * k2v);
        let (k4z, k4v) = f(t + dt, z + dt * k3z, v + dt * k3v);
        z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t += dt;
        most = most.max((2.0 * zeta * w * v + w * w * z).abs());
    }
    most
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The acceleration of the answer's components and compensation at t, by the formulas its
/// documentation gives.
fn from_components(b: &Value, t: f64) -> f64 {
    let mut a = 0.0;
    for c in b["components"].as_array().unwrap() {
        let (f, amp, d) = (
            number(&c["frequency_hz"]),
            number(&c["amplitude"]),
            number(&c["delay_s"]),
        );
        let tau = t - d;
        if tau <= 0.0 {
            continue;
        }
        if let Some(n) = c["half_sines"].as_f64() {
            if tau < n / (2.0 * f) {
                a += amp * (TAU * f * tau / n).sin() * (TAU * f * tau).sin();
            }
        } else {
            let zeta = number(&c["damping_ratio"]);
            let end = number(&b["compensation"]["length_s"]);
            if t < end {
                a += amp * (-zeta * TAU * f * tau).exp() * (TAU * f * tau).sin();
            }
        }
    }
    let k = &b["compensation"];
    if !k.is_null() {
        let l = number(&k["length_s"]);
        if t > 0.0 && t < l {
            a += number(&k["half_sine"]) * (PI * t / l).sin()
                + number(&k["full_sine"]) * (TAU * t / l).sin();
        }
    }
    a
}

/// The answer's series against its components, its check against its own numbers and a
/// stepped oscillator, and the pulse at rest at its end.
fn holds_together(b: &Value) {
    let fs = number(&b["sample_rate_hz"]);
    let s = &b["series"];
    let (t, a) = (numbers(&s["time_s"]), numbers(&s["acceleration"]));
    let (v, d) = (numbers(&s["velocity"]), numbers(&s["displacement"]));
    let n = t.len();
    assert_eq!(n as u64, b["points"].as_u64().unwrap());
    let scale = peak(&a);
    for (i, (ti, ai)) in t.iter().zip(&a).enumerate().step_by(7) {
        assert_eq!(*ti, i as f64 / fs);
        let want = from_components(b, *ti);
        assert!(
            (ai - want).abs() < 1e-9 * scale,
            "{ti} s: {ai} against {want}"
        );
    }
    // Velocity and displacement as the trapezoid integrals of the samples, to the
    // discretisation's error, and back at rest.
    let (mut vi, mut di) = (0.0, 0.0);
    let (mut worst_v, mut worst_d) = (0.0f64, 0.0f64);
    for i in 1..n {
        vi += 0.5 * (a[i - 1] + a[i]) / fs;
        di += 0.5 * (v[i - 1] + v[i]) / fs;
        worst_v = worst_v.max((vi - v[i]).abs());
        worst_d = worst_d.max((di - d[i]).abs());
    }
    assert!(worst_v < 0.02 * peak(&v), "{worst_v} of {}", peak(&v));
    assert!(worst_d < 0.02 * peak(&d), "{worst_d} of {}", peak(&d));
    assert_eq!(number(&b["final_velocity"]), v[n - 1]);
    assert_eq!(number(&b["final_displacement"]), d[n - 1]);
    assert!(v[n - 1].abs() < 1e-9 * peak(&v) && d[n - 1].abs() < 1e-9 * peak(&d));
    assert_eq!(number(&b["peak_acceleration"]), scale);
    let c = &b["srs_check"];
    let (f, target) = (numbers(&c["frequency_hz"]), numbers(&c["target"]));
    let (achieved, error) = (numbers(&c["achieved"]), numbers(&c["error_db"]));
    let zeta = number(&b["damping_ratio"]);
    for i in 0..f.len() {
        assert!((error[i] - 20.0 * (achieved[i] / target[i]).log10()).abs() < 1e-12);
        if i % 8 == 0 {
            let want = stepped_maximax(&a, fs, f[i], zeta);
            assert!(
                (achieved[i] / want - 1.0).abs() < 1e-3,
                "{} Hz: {} against {want}",
                f[i],
                achieved[i]
            );
        }
    }
}

#[tokio::test]
async fn a_wavelet_pulse_meets_the_specification_at_every_third_octave_and_ends_at_rest() {
    let app = spawn_app().await;
    let a = app
        .post(PATH, json!({"srs": spec(), "duration": "50 ms"}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["method"], "wavelets");
    assert_eq!(b["within_tolerance"], true);
    assert_eq!(b["sample_rate_hz"], 50_000.0);
    assert!(b["compensation"].is_null());
    let f = numbers(&b["srs_check"]["frequency_hz"]);
    // The base-10 third-octave centres from 100 Hz to 5 kHz: 100, 125.9, … 3981.
    assert_eq!(f.len(), 17);
    assert!((f[0] - 100.0).abs() < 1e-9 && (f[16] - 3981.07).abs() < 0.01);
    for e in numbers(&b["srs_check"]["error_db"]) {
        assert!((-1.5..=3.0).contains(&e), "{e}");
    }
    let target = numbers(&b["srs_check"]["target"]);
    assert!((target[0] - 20.0 * G).abs() < 1e-9 && (target[16] - 200.0 * G).abs() < 1e-9);
    let components = b["components"].as_array().unwrap();
    assert_eq!(components.len(), 17);
    for c in components {
        let n = c["half_sines"].as_u64().unwrap();
        let (fm, d) = (number(&c["frequency_hz"]), number(&c["delay_s"]));
        assert!(n >= 3 && n % 2 == 1 && c["damping_ratio"].is_null());
        assert!(d >= 0.0 && d + n as f64 / (2.0 * fm) <= 0.05 + 1e-12, "{c}");
    }
    assert!(
        b["warnings"].as_array().unwrap().is_empty(),
        "{}",
        b["warnings"]
    );
    holds_together(b);
}

#[tokio::test]
async fn damped_sines_with_their_compensating_sines_meet_it_too_and_end_at_rest() {
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"srs": spec(), "duration": "50 ms", "method": "damped_sines", "q_factor": 10}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["method"], "damped_sines");
    assert_eq!(b["within_tolerance"], true);
    assert_eq!(number(&b["compensation"]["length_s"]), 0.05);
    for c in b["components"].as_array().unwrap() {
        let z = number(&c["damping_ratio"]);
        assert!(
            c["half_sines"].is_null() && (0.05..=0.5).contains(&z),
            "{c}"
        );
    }
    holds_together(b);
}

#[tokio::test]
async fn a_seed_moves_the_components_the_same_way_every_time_and_lowers_the_peak() {
    let app = spawn_app().await;
    let body = json!({"srs": spec(), "duration": "50 ms", "seed": 3});
    let (a, again) = (
        app.post(PATH, body.clone()).await,
        app.post(PATH, body.clone()).await,
    );
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.text, again.text);
    assert_eq!(a.body["within_tolerance"], true);
    let mut other = body;
    other["seed"] = json!(4);
    let b = app.post(PATH, other).await;
    assert_ne!(a.body["components"], b.body["components"]);
    let centred = app
        .post(PATH, json!({"srs": spec(), "duration": "50 ms"}))
        .await;
    let peak_of = |x: &Value| number(&x["peak_acceleration"]);
    assert!(
        peak_of(&a.body) < peak_of(&centred.body),
        "{} {}",
        peak_of(&a.body),
        peak_of(&centred.body)
    );
    holds_together(&a.body);
}

#[tokio::test]
async fn a_duration_too_short_for_the_low_end_is_answered_as_a_miss_with_the_reason() {
    let app = spawn_app().await;
    let a = app
        .post(PATH, json!({"srs": spec(), "duration": "5 ms"}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["within_tolerance"], false);
    let warnings = b["warnings"].to_string();
    assert!(
        warnings.contains("holds no wavelet from 100 to 251.2 Hz"),
        "{warnings}"
    );
    assert!(warnings.contains("not within -1.5/+3 dB at"), "{warnings}");
    assert!(warnings.contains("100 Hz (-"), "{warnings}");
    // Fewer components than frequencies checked, each inside the 5 ms.
    assert_eq!(b["components"].as_array().unwrap().len(), 12);
    assert!(numbers(&b["srs_check"]["error_db"])[0] < -1.5);
    holds_together(b);
}

#[tokio::test]
async fn what_cannot_be_a_pulse_is_refused_at_its_field() {
    let app = spawn_app().await;
    assert_each_refused(
        &app,
        PATH,
        vec![
            (
                json!({"srs": spec(), "sample_rate": 9000}),
                "/sample_rate",
                "above twice",
            ),
            (
                json!({"srs": spec(), "duration": "0.2 ms"}),
                "/duration",
                "holds no wavelet",
            ),
            (
                json!({"srs": spec(), "duration": "1 min"}),
                "/duration",
                "more than the 1000000",
            ),
            (
                json!({"srs": {"frequencies": [1, 2000, 10000], "values": [10, 1000, 1000]}}),
                "/max_iterations",
                "evaluations",
            ),
            (
                json!({"srs": {"frequencies": [1e-4, 1e7], "values": [1, 1]}}),
                "/srs/frequencies",
                "ten decades",
            ),
            (
                json!({"srs": {"frequencies": [100, 50], "values": [1, 1]}}),
                "/srs/frequencies/1",
                "must not decrease",
            ),
            (
                json!({"srs": {"frequencies": [100, 500], "values": [1, 0]}}),
                "/srs/values/1",
                "greater than 0",
            ),
            (
                json!({"srs": spec(), "tolerance_db": {"lower": 1}}),
                "/tolerance_db/lower",
                "less than 0",
            ),
            (
                json!({"srs": spec(), "method": "wavelet"}),
                "/method",
                "damped_sines",
            ),
            (
                json!({"srs": spec(), "q_factor": 10, "damping_ratio": 0.05}),
                "/q_factor",
                "only one of damping_ratio, q_factor",
            ),
            (json!({"duration": 1}), "/srs", "required"),
        ],
    )
    .await;
}

#[tokio::test]
async fn the_series_comes_as_csv_and_the_srs_over_its_tolerance_as_a_plot() {
    let app = spawn_app().await;
    let query = "srs.frequencies=[100,1000,5000]&srs.values=[196,1961,1961]&duration=0.05";
    let csv = app.get(&format!("{PATH}?{query}&format=csv")).await;
    assert_eq!(csv.status, 200, "{}", csv.text);
    let mut lines = csv.text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time_s"), "{header}");
    let json = app.get(&format!("{PATH}?{query}")).await;
    assert_eq!(lines.count() as u64, json.body["points"].as_u64().unwrap());
    let svg = app.get(&format!("{PATH}?{query}&format=svg")).await;
    assert_eq!(svg.status, 200, "{}", svg.text);
    for name in [
        "specification",
        "lower tolerance",
        "upper tolerance",
        "pulse&apos;s SRS",
    ] {
        assert!(svg.text.contains(name), "{name}");
    }
}
