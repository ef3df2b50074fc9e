//! `POST /v1/random-synthesis`: a shaker's drive from a PSD, held to the target through the
//! socket (the CI script holds it to scipy's Welch and kurtosis besides).

use crate::helpers::{assert_each_refused, numbers, spawn_app};
use serde_json::{Value, json};

const PATH: &str = "/v1/random-synthesis";

/// NAVMAT P-9492's profile: 6.06 g rms from 20 Hz to 2 kHz.
fn navmat() -> Value {
    json!({"frequencies": [20, 80, 350, 2000],
           "values": ["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"]})
}

fn worst_band_db(body: &Value) -> f64 {
    numbers(&body["check"]["bands"]["error_db"])
        .into_iter()
        .fold(0.0, |m, e| m.max(e.abs()))
}

#[tokio::test]
async fn a_20_s_navmat_drive_meets_every_third_octave_and_its_rms() {
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"psd": navmat(), "duration": "20 s", "seed": 3}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["sample_rate_hz"], 5120.0);
    assert_eq!(b["points"], 102_400);
    let acceleration = numbers(&b["series"]["acceleration"]);
    assert_eq!(acceleration.len(), 102_400);
    // The rms of the series returned, computed here, against 6.06 g.
    let rms = (acceleration.iter().map(|v| v * v).sum::<f64>() / acceleration.len() as f64).sqrt();
    let target = 6.0614 * 9.80665;
    assert!((rms / target - 1.0).abs() < 0.01, "{rms} against {target}");
    assert!((b["check"]["rms"].as_f64().unwrap() - rms).abs() < 1e-9 * rms);
    // Every third octave from 25 Hz to 1.6 kHz, within ±1 dB.
    let centers = numbers(&b["check"]["bands"]["center_hz"]);
    assert!(centers.len() >= 18, "{centers:?}");
    assert!(worst_band_db(b) < 1.0, "{}", b["check"]["bands"]);
    let k = b["check"]["kurtosis"].as_f64().unwrap();
    assert!((k - 3.0).abs() < 0.3, "{k}");
    assert!(
        b["warnings"].as_array().unwrap().is_empty(),
        "{}",
        b["warnings"]
    );
}

#[tokio::test]
async fn the_same_seed_gives_the_same_bytes_and_another_seed_another_drive() {
    let app = spawn_app().await;
    let body = json!({"psd": navmat(), "duration": "1 s", "seed": 42, "kurtosis": 5});
    let (a, b) = (
        app.post(PATH, body.clone()).await,
        app.post(PATH, body.clone()).await,
    );
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.text, b.text);
    let mut other = body;
    other["seed"] = json!(43);
    let c = app.post(PATH, other).await;
    assert_ne!(
        a.body["series"]["acceleration"],
        c.body["series"]["acceleration"]
    );
}

#[tokio::test]
async fn a_kurtosis_of_6_is_met_with_the_psd_within_one_and_a_half_db() {
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"psd": navmat(), "duration": "20 s", "kurtosis": 6, "sample_rate": 12000}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let k = a.body["check"]["kurtosis"].as_f64().unwrap();
    assert!((k / 6.0 - 1.0).abs() < 0.1, "{k}");
    assert!(worst_band_db(&a.body) < 1.5, "{}", a.body["check"]["bands"]);
    // At the default rate the cubic's harmonics fold back: said.
    let folded = app
        .post(
            PATH,
            json!({"psd": navmat(), "duration": "1 s", "kurtosis": 6}),
        )
        .await;
    assert!(
        folded.body["warnings"][0]
            .as_str()
            .unwrap()
            .contains("folds back")
    );
}

#[tokio::test]
async fn a_sine_on_random_is_at_its_line_and_peak() {
    let app = spawn_app().await;
    let quiet = json!({"frequencies": [20, 2000], "values": ["1e-8 g^2/Hz", "1e-8 g^2/Hz"]});
    let a = app
        .post(
            PATH,
            json!({"psd": quiet, "duration": "2 s",
                   "sines": [{"frequency": 120.2, "amplitude": "2 g"}]}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["sine_frequencies_hz"], json!([120.0]));
    let peak = numbers(&a.body["series"]["acceleration"])
        .into_iter()
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    assert!((peak / (2.0 * 9.80665) - 1.0).abs() < 0.02, "{peak}");
    // Velocity of a sine a·sin(ωt): its peak a/ω, no drift.
    let v = numbers(&a.body["series"]["velocity"]);
    let vpeak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let want = 2.0 * 9.80665 / (std::f64::consts::TAU * 120.0);
    assert!((vpeak / want - 1.0).abs() < 0.02, "{vpeak} {want}");
}

#[tokio::test]
async fn what_cannot_be_a_drive_is_refused_at_its_field() {
    let app = spawn_app().await;
    assert_each_refused(
        &app,
        PATH,
        vec![
            (
                json!({"psd": navmat(), "duration": "1 s", "sample_rate": 3000}),
                "/sample_rate",
                "above twice",
            ),
            (
                json!({"psd": navmat(), "duration": "1 h"}),
                "/duration",
                "more than",
            ),
            (
                json!({"psd": navmat(), "duration": "1 ms"}),
                "/duration",
                "at least 16",
            ),
            (
                json!({"psd": navmat(), "duration": 1, "kurtosis": 25}),
                "/kurtosis",
                "at most 20",
            ),
            (
                json!({"psd": navmat(), "duration": 1,
                       "sines": [{"frequency": 3000, "amplitude": 1}]}),
                "/sines/0/frequency",
                "below half the sample rate",
            ),
            (json!({"psd": navmat()}), "/duration", "required"),
        ],
    )
    .await;
}

#[tokio::test]
async fn the_series_comes_as_csv_and_the_levels_as_a_plot() {
    let app = spawn_app().await;
    let csv = app
        .get("/v1/random-synthesis?psd.frequencies=[20,2000]&psd.values=[1,1]&duration=0.1&format=csv")
        .await;
    assert_eq!(csv.status, 200, "{}", csv.text);
    let mut lines = csv.text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time_s"), "{header}");
    assert_eq!(lines.count(), 512);
    let svg = app
        .get(
            "/v1/random-synthesis?psd.frequencies=[20,2000]&psd.values=[1,1]&duration=1&format=svg",
        )
        .await;
    assert_eq!(svg.status, 200);
    assert!(svg.text.contains("drive, third octaves"));
    assert!(svg.text.contains("target −3 dB") && svg.text.contains("target +3 dB"));
}
