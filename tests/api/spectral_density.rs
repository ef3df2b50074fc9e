//! The spectral density of a measured record (Welch), through the socket. Its agreement with
//! scipy for every window, detrend and overlap is `scripts/welch-check.py` (in CI); here: the
//! physics a user checks by hand, the units, the inputs and their refusals.

use crate::helpers::{assert_close, assert_each_refused, numbers, spawn_app, spawn_app_with};
use serde_json::{Value, json};
use std::f64::consts::TAU;
use vibration_api::api::config::{Config, Limits};

const G: f64 = 9.806_65;
const PATH: &str = "/v1/spectral-density";

/// A sine of amplitude `a` at `f` Hz, `n` samples at `fs`.
fn sine(a: f64, f: f64, fs: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| a * (TAU * f * j as f64 / fs).sin())
        .collect()
}

/// A tone on a bin holds its mean square A²/2 in that bin (rectangular window, one segment),
/// in g²/Hz as given and in (m/s²)²/Hz; the rms of the record and of the PSD are A/√2.
#[tokio::test]
async fn a_tone_on_a_bin_holds_its_mean_square_in_that_bin() {
    let app = spawn_app().await;
    let (fs, n, f, amplitude) = (1024.0, 1024, 100.0, 0.5);
    let a = app
        .post(
            PATH,
            json!({"record": {"sample_rate": fs, "values": sine(amplitude, f, fs, n)},
                   "unit": "g", "segment_points": n, "window": "rectangular"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["segments"], 1);
    assert_eq!(b["degrees_of_freedom"], 2);
    assert_eq!(b["samples_unused"], 0);
    assert_close(&b["resolution_hz"], 1.0, 0.0, "Δf");
    let freq = numbers(&b["psd"]["frequency_hz"]);
    let in_g = numbers(&b["psd"]["density_in_unit"]);
    let si = numbers(&b["psd"]["density"]);
    assert_eq!(freq.len(), n / 2 + 1);
    assert_eq!(freq[100], 100.0);
    let mean_square = amplitude * amplitude / 2.0;
    assert_close(
        &json!(in_g[100]),
        mean_square,
        1e-12,
        "the tone's bin, g²/Hz",
    );
    assert_close(&json!(si[100]), mean_square * G * G, 1e-12, "(m/s²)²/Hz");
    assert!(in_g[99] < 1e-20 && in_g[101] < 1e-20, "leakage off the bin");
    let rms = amplitude / 2f64.sqrt();
    assert_close(&b["rms_in_unit"], rms, 1e-12, "rms, g");
    assert_close(&b["rms"], rms * G, 1e-12, "rms, m/s²");
    assert_close(&b["rms_from_psd_in_unit"], rms, 1e-12, "Parseval");
    assert_eq!(b["unit"], "g");
}

/// White noise of variance σ² has a flat density σ²/(fs/2); averaged over many segments the
/// estimate is within its own 90 % confidence interval at most frequencies, and the band
/// levels add up to the rms.
#[tokio::test]
async fn white_noise_is_flat_within_its_confidence_and_its_bands_add_up() {
    let app = spawn_app().await;
    let (fs, n) = (2000.0, 65536);
    // A linear congruential generator's uniform noise: variance 1/12.
    let mut state = 7u64;
    let x: Vec<f64> = (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let a = app
        .post(
            PATH,
            json!({"record": {"sample_rate": fs, "values": x}, "segment_points": 256,
                   "bands": "third_octave"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    let level = (1.0 / 12.0) / (fs / 2.0);
    let (lower, upper) = (
        b["confidence_90"]["lower"].as_f64().unwrap(),
        b["confidence_90"]["upper"].as_f64().unwrap(),
    );
    assert!(lower < 1.0 && upper > 1.0);
    let g = numbers(&b["psd"]["density"]);
    let inside = g[1..g.len() - 1]
        .iter()
        .filter(|v| **v * upper >= level && **v * lower <= level)
        .count();
    assert!(
        inside as f64 >= 0.8 * (g.len() - 2) as f64,
        "{inside} of {} bins cover the true level",
        g.len() - 2
    );
    let rms = b["rms"].as_f64().unwrap();
    assert!((rms - (1.0f64 / 12.0).sqrt()).abs() < 0.01, "{rms}");
    // The third octaves from 5 Hz (its lower edge 4.47 Hz above Δf/2 = 3.9 Hz) up to 800 Hz,
    // the last wholly below fs/2 = 1000 Hz.
    let centres = numbers(&b["bands"]["center_hz"]);
    assert!((centres[0] - 10f64.powf(0.7)).abs() < 1e-9, "{centres:?}");
    assert!(
        (centres.last().unwrap() - 794.328_234_724_281_4).abs() < 1e-9,
        "{centres:?}"
    );
    let upper_edges = numbers(&b["bands"]["upper_hz"]);
    assert!(*upper_edges.last().unwrap() <= 1000.0);
    // Their mean squares add up to the PSD's over the span they cover.
    let band_ms: f64 = numbers(&b["bands"]["rms"]).iter().map(|r| r * r).sum();
    let (lo, hi) = (
        numbers(&b["bands"]["lower_hz"])[0],
        *upper_edges.last().unwrap(),
    );
    let df = b["resolution_hz"].as_f64().unwrap();
    let covered: f64 = g
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let f = k as f64 * df;
            v * ((f + df / 2.0).min(hi) - (f - df / 2.0).max(lo)).max(0.0)
        })
        .sum();
    assert!(
        (band_ms - covered).abs() <= 1e-12 * covered,
        "{band_ms} vs {covered}"
    );
}

/// Times, a CSV body (time in ms, velocity in mm/s) and a CSV column of values with the
/// sample rate in the query: the same answer as the JSON with a sample rate.
#[tokio::test]
async fn times_and_csv_bodies_give_the_same_answer() {
    let app = spawn_app().await;
    let (fs, n) = (500.0, 400);
    let x = sine(2.0, 60.0, fs, n);
    let t: Vec<f64> = (0..n).map(|j| j as f64 / fs).collect();
    let by_rate = app
        .post(
            PATH,
            json!({"record": {"sample_rate": fs, "values": x}, "unit": "mm/s"}),
        )
        .await;
    assert_eq!(by_rate.status, 200, "{}", by_rate.text);
    let want = numbers(&by_rate.body["psd"]["density"]);
    let by_times = app
        .post(
            PATH,
            json!({"record": {"times": t, "values": x}, "unit": "mm/s"}),
        )
        .await;
    let rows: Vec<String> = (0..n)
        .map(|j| format!("{},{}", j as f64 * 2.0, x[j]))
        .collect();
    let csv = format!("time [ms],velocity [mm/s]\n{}\n", rows.join("\n"));
    let by_csv = app.post_raw(PATH, Some("text/csv"), csv.into_bytes()).await;
    let one_column = format!(
        "velocity (mm/s)\n{}\n",
        x.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
    let by_column = app
        .post_raw(
            &format!("{PATH}?record.sample_rate=500&segment_points=64"),
            Some("text/csv"),
            one_column.into_bytes(),
        )
        .await;
    for (name, a) in [("times", &by_times), ("csv", &by_csv)] {
        assert_eq!(a.status, 200, "{name}: {}", a.text);
        assert_eq!(a.body["unit"], "mm/s", "{name}");
        let got = numbers(&a.body["psd"]["density"]);
        let top = want.iter().cloned().fold(0.0, f64::max);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= 1e-12 * top, "{name}: {g} vs {w}");
        }
        assert_close(&a.body["sample_rate_hz"], fs, 1e-12, name);
    }
    assert_eq!(by_column.status, 200, "{}", by_column.text);
    assert_eq!(by_column.body["segment_points"], 64);
    // mm/s: the SI density is 1e-6 times the one in the unit.
    let si = numbers(&by_column.body["psd"]["density"]);
    let unit = numbers(&by_column.body["psd"]["density_in_unit"]);
    assert!((si[10] - 1e-6 * unit[10]).abs() <= 1e-18 * unit[10].abs().max(1.0));
}

#[tokio::test]
async fn bad_records_and_options_are_refused_at_their_field() {
    let app = spawn_app().await;
    let x = sine(1.0, 10.0, 100.0, 64);
    let mut uneven: Vec<f64> = (0..64).map(|j| j as f64 * 0.01).collect();
    uneven[17] += 1e-5;
    let mut quoted: Vec<Value> = x.iter().map(|v| json!(v)).collect();
    quoted[3] = json!("0.3 g");
    let rec = |extra: Value| {
        let mut body = json!({"record": {"sample_rate": 100, "values": x}});
        for (k, v) in extra.as_object().unwrap() {
            body[k] = v.clone();
        }
        body
    };
    assert_each_refused(
        &app,
        PATH,
        vec![
            (
                json!({"record": {"times": uneven, "values": x}}),
                "/record/times/17",
                "evenly spaced",
            ),
            (
                json!({"record": {"sample_rate": 100, "values": quoted}}),
                "/record/values/3",
                "in the record's unit",
            ),
            (
                json!({"record": {"sample_rate": 100, "values": [1, 2, 3]}}),
                "/record/values",
                "at least 16",
            ),
            (json!({"record": {"values": x}}), "/record", "sample_rate"),
            (
                json!({"record": {"sample_rate": 100, "times": [0, 1], "values": x}}),
                "/record/times",
                "only one",
            ),
            (
                rec(json!({"segment_points": 65})),
                "/segment_points",
                "at most",
            ),
            (rec(json!({"segment_points": 2})), "/segment_points", "4"),
            (rec(json!({"overlap": 1})), "/overlap", "less than 1"),
            (rec(json!({"window": "hanning"})), "/window", "hann"),
            (rec(json!({"detrend": "mean"})), "/detrend", "constant"),
            (rec(json!({"bands": "1/3"})), "/bands", "third_octave"),
            (rec(json!({"unit": "Hz"})), "/unit", "measured signal"),
            (rec(json!({"unit": "furlong"})), "/unit", "unit"),
            (rec(json!({"unit": "3 g"})), "/unit", "without a number"),
        ],
    )
    .await;
}

/// Work past the limit (segments × N over 16 times the longest record) is refused at the
/// overlap before any is done.
#[tokio::test]
async fn an_overlap_that_would_repeat_the_work_too_often_is_refused() {
    let limits = Limits {
        max_series_points: 2000,
        ..Limits::default()
    };
    let app = spawn_app_with(Config {
        limits,
        ..Config::default()
    })
    .await;
    let x = sine(1.0, 10.0, 100.0, 2000);
    let a = app
        .post(
            PATH,
            json!({"record": {"sample_rate": 100, "values": x}, "segment_points": 1000,
                   "overlap": 0.99}),
        )
        .await;
    a.assert_problem(422);
    let errors = a.field_errors();
    assert_eq!(errors[0].0, "/overlap", "{errors:?}");
    assert!(errors[0].1.contains("smaller overlap"), "{errors:?}");
    let long = sine(1.0, 10.0, 100.0, 2001);
    let b = app
        .post(
            PATH,
            json!({"record": {"sample_rate": 100, "values": long}}),
        )
        .await;
    b.assert_problem(422);
    assert_eq!(b.field_errors()[0].0, "/record/values");
}

/// A million samples (the default limit) are answered, in a heavy slot.
#[tokio::test]
async fn a_million_sample_record_is_answered() {
    let app = spawn_app().await;
    let x = sine(1.0, 1234.5, 20_000.0, 1_000_000);
    let a = app
        .post(
            PATH,
            json!({"record": {"sample_rate": "20 kHz", "values": x}, "unit": "g"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", &a.text[..a.text.len().min(500)]);
    assert_eq!(a.body["segment_points"], 131_072);
    assert_eq!(a.body["segments"], 14);
    let f = numbers(&a.body["psd"]["frequency_hz"]);
    let g = numbers(&a.body["psd"]["density_in_unit"]);
    let peak = g
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| f[k])
        .unwrap();
    assert!((peak - 1234.5).abs() < 0.2, "{peak}");
    // The record's mean square is the PSD's, up to the Hann window's edges.
    assert_close(&a.body["rms_from_psd_in_unit"], 0.5f64.sqrt(), 1e-3, "rms");
}

/// GET, CSV and SVG, like every analysis.
#[tokio::test]
async fn get_csv_and_svg_answer_like_the_post() {
    let app = spawn_app().await;
    let x = sine(1.0, 10.0, 100.0, 32);
    let values: Vec<String> = x.iter().map(|v| format!("{v}")).collect();
    let query = format!(
        "{PATH}?record.sample_rate=100&record.values={}&unit=g",
        values.join(",")
    );
    let get = app.get(&query).await;
    assert_eq!(get.status, 200, "{}", get.text);
    let post = app
        .post(
            PATH,
            json!({"record": {"sample_rate": 100, "values": x}, "unit": "g"}),
        )
        .await;
    assert_eq!(get.body["psd"], post.body["psd"]);
    let csv = app.get(&format!("{query}&format=csv")).await;
    assert_eq!(csv.status, 200);
    assert!(
        csv.text
            .starts_with("frequency_hz,density,density_in_unit\n"),
        "{}",
        csv.text
    );
    assert_eq!(csv.text.lines().count(), 1 + 16 / 2 + 1);
    let svg = app.get(&format!("{query}&format=svg")).await;
    assert_eq!(svg.status, 200);
    assert!(
        svg.text.contains("PSD [g²/Hz]"),
        "the axis in the request's unit"
    );
}
