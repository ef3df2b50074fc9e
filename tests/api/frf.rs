//! `POST /v1/frf`: FRFs from measured input and output, through the socket (the CI script
//! holds them to scipy and sdypy-FRF besides).

use crate::helpers::{assert_each_refused, numbers, spawn_app};
use serde_json::{Value, json};
use std::f64::consts::TAU;

const PATH: &str = "/v1/frf";

/// A reproducible white noise in [−1, 1) (xorshift64*).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let r = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

/// The displacement of m·x'' + c·x' + k·x = f(t), f linear between the samples at fs, from
/// rest, by RK4 at a tenth of the sample interval: sampled at fs.
fn displacement(force: &[f64], fs: f64, (m, c, k): (f64, f64, f64)) -> Vec<f64> {
    let sub = 10;
    let dt = 1.0 / (fs * sub as f64);
    let at = |i: usize, r: f64| {
        let a = force[i];
        let b = force.get(i + 1).copied().unwrap_or(a);
        a + (b - a) * r
    };
    let accel = |x: f64, v: f64, f: f64| (f - c * v - k * x) / m;
    let (mut x, mut v) = (0.0, 0.0);
    let mut out = Vec::with_capacity(force.len());
    for i in 0..force.len() {
        out.push(x);
        for j in 0..sub {
            let r0 = j as f64 / sub as f64;
            let (f0, fh, f1) = (
                at(i, r0),
                at(i, r0 + 0.5 / sub as f64),
                at(i, r0 + 1.0 / sub as f64),
            );
            let (k1x, k1v) = (v, accel(x, v, f0));
            let (k2x, k2v) = (
                v + dt / 2.0 * k1v,
                accel(x + dt / 2.0 * k1x, v + dt / 2.0 * k1v, fh),
            );
            let (k3x, k3v) = (
                v + dt / 2.0 * k2v,
                accel(x + dt / 2.0 * k2x, v + dt / 2.0 * k2v, fh),
            );
            let (k4x, k4v) = (v + dt * k3v, accel(x + dt * k3x, v + dt * k3v, f1));
            x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
    }
    out
}

#[tokio::test]
async fn record_to_frf_to_identify_recovers_the_natural_frequency_and_damping() {
    // m = 1 kg, fn = 50 Hz, ζ = 0.02; a white-noise force at 1 kHz for 60 s; the
    // displacement with 0.1 % noise on it.
    let (m, fn_hz, zeta): (f64, f64, f64) = (1.0, 50.0, 0.02);
    let wn = TAU * fn_hz;
    let (k, c) = (m * wn * wn, 2.0 * zeta * m * wn);
    let fs = 1000.0;
    let force: Vec<f64> = noise(60_000, 1).iter().map(|v| 10.0 * v).collect();
    let mut x = displacement(&force, fs, (m, c, k));
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    for (xi, e) in x.iter_mut().zip(noise(60_000, 2)) {
        *xi += 1e-3 * rms * e * 3f64.sqrt();
    }
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"input": {"values": force, "unit": "N"},
                   "output": {"values": x, "unit": "m"},
                   "sample_rate": fs, "segment_points": 4096}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    assert_eq!(b["estimator"], "h1");
    assert!(b["segments"].as_u64().unwrap() > 20);
    let f = numbers(&b["frf"]["frequency_hz"]);
    let receptance: Vec<Option<f64>> = b["receptance"]
        .as_array()
        .unwrap()
        .iter()
        .map(Value::as_f64)
        .collect();
    // Below resonance the receptance is 1/k; the coherence near 1 where the force excites.
    let low = f.iter().position(|v| *v >= 5.0).unwrap();
    let r = receptance[low].unwrap();
    let want = 1.0 / (k * (1.0 - (5.0f64 / fn_hz).powi(2)).hypot(2.0 * zeta * 5.0 / fn_hz));
    assert!((r / want - 1.0).abs() < 0.02, "{r} against {want}");
    let coherence = &b["coherence"];
    assert!(
        coherence[low].as_f64().unwrap() > 0.99,
        "{}",
        coherence[low]
    );
    // The band around the resonance, to identify.
    let band: Vec<usize> = (0..f.len())
        .filter(|&i| f[i] >= 30.0 && f[i] <= 70.0)
        .collect();
    let freqs: Vec<f64> = band.iter().map(|&i| f[i]).collect();
    let amps: Vec<f64> = band.iter().map(|&i| receptance[i].unwrap()).collect();
    let id = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "frequency_response", "frequencies": freqs, "amplitudes": amps}}),
        )
        .await;
    assert_eq!(id.status, 200, "{}", id.text);
    let got_fn = id.body["natural_frequency_hz"].as_f64().unwrap();
    let got_zeta = id.body["damping_ratio"].as_f64().unwrap();
    assert!((got_fn / fn_hz - 1.0).abs() < 0.01, "fn {got_fn}");
    assert!((got_zeta / zeta - 1.0).abs() < 0.10, "ζ {got_zeta}");
    // The phase of a receptance lags: −90° at resonance.
    let at_fn = f.iter().position(|v| *v >= fn_hz).unwrap();
    let phase = b["frf"]["phase_deg"][at_fn].as_f64().unwrap();
    assert!((phase + 90.0).abs() < 10.0, "{phase}");
}

#[tokio::test]
async fn an_acceleration_output_gives_all_three_and_g_is_applied() {
    let fs = 500.0;
    let force = noise(4096, 3);
    // y = 2·x (in g): an accelerance of 2 g/N = 19.6 (m/s²)/N at every frequency.
    let y: Vec<f64> = force.iter().map(|v| 2.0 * v).collect();
    let app = spawn_app().await;
    let a = app
        .post(
            PATH,
            json!({"input": {"values": force, "unit": "N"},
                   "output": {"values": y, "unit": "g"}, "sample_rate": fs}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    let f = numbers(&b["frf"]["frequency_hz"]);
    let g = 9.80665;
    for i in [3usize, 40, 100] {
        let w = TAU * f[i];
        let acc = b["accelerance"][i].as_f64().unwrap();
        assert!((acc / (2.0 * g) - 1.0).abs() < 1e-9, "{acc}");
        assert!((b["mobility"][i].as_f64().unwrap() * w / acc - 1.0).abs() < 1e-12);
        assert!((b["receptance"][i].as_f64().unwrap() * w * w / acc - 1.0).abs() < 1e-12);
        assert!((b["coherence"][i].as_f64().unwrap() - 1.0).abs() < 1e-9);
        assert!(b["frf"]["phase_deg"][i].as_f64().unwrap().abs() < 1e-9);
    }
    // At 0 Hz the receptance divides by ω: null.
    assert!(b["receptance"][0].is_null() && b["mobility"][0].is_null());
    let psd_out = numbers(&b["output_psd"]);
    let psd_in = numbers(&b["input_psd"]);
    assert!((psd_out[10] / psd_in[10] / (2.0 * g).powi(2) - 1.0).abs() < 1e-9);
}

#[tokio::test]
async fn warnings_name_one_segment_a_peak_without_coherence_and_units_without_receptance() {
    let app = spawn_app().await;
    let x = noise(256, 4);
    // One segment: coherence 1 by construction.
    let one = app
        .post(
            PATH,
            json!({"input": {"values": x}, "output": {"values": noise(256, 5)},
                   "sample_rate": 100, "segment_points": 256}),
        )
        .await;
    assert_eq!(one.status, 200, "{}", one.text);
    assert!(one.body["warnings"].to_string().contains("one segment"));
    // Unrelated records in many segments: the FRF's peaks have no coherence.
    let x = noise(8192, 6);
    let unrelated = app
        .post(
            PATH,
            json!({"input": {"values": x}, "output": {"values": noise(8192, 7)},
                   "sample_rate": 100, "segment_points": 256}),
        )
        .await;
    let w = unrelated.body["warnings"].to_string();
    assert!(w.contains("coherence below 0.8 at a peak"), "{w}");
    // An acceleration in and out: a transmissibility, no receptance.
    let t = app
        .post(
            PATH,
            json!({"input": {"values": noise(512, 8), "unit": "g"},
                   "output": {"values": noise(512, 9), "unit": "g"}, "sample_rate": 100}),
        )
        .await;
    assert_eq!(t.status, 200, "{}", t.text);
    assert!(t.body["receptance"].is_null() && t.body["accelerance"].is_null());
    assert!(t.body["warnings"].to_string().contains("no receptance"));
}

#[tokio::test]
async fn what_cannot_be_an_frf_is_refused_at_its_field() {
    let app = spawn_app().await;
    let x = noise(64, 10);
    assert_each_refused(
        &app,
        PATH,
        vec![
            (
                json!({"input": {"values": x}, "output": {"values": noise(63, 11)},
                       "sample_rate": 100}),
                "/output/values",
                "has 63 samples and the input 64",
            ),
            (
                json!({"input": {"values": noise(8, 1)}, "output": {"values": noise(8, 2)},
                       "sample_rate": 100}),
                "/input/values",
                "at least 16",
            ),
            (
                json!({"input": {"values": x, "unit": "rad"}, "output": {"values": x},
                       "sample_rate": 100}),
                "/input/unit",
                "measured signal",
            ),
            (
                json!({"input": {"values": x}, "output": {"values": x}, "sample_rate": 100,
                       "segment_points": 65}),
                "/segment_points",
                "at most the record's 64",
            ),
            (
                json!({"input": {"values": x}, "output": {"values": x}, "sample_rate": 100,
                       "estimator": "h3"}),
                "/estimator",
                "h2",
            ),
            (
                json!({"input": {"values": x}, "output": {"values": x}}),
                "",
                "sample_rate",
            ),
        ],
    )
    .await;
}

#[tokio::test]
async fn a_csv_body_is_the_json_request_and_the_answer_comes_as_csv_and_a_plot() {
    let app = spawn_app().await;
    let (x, y) = (noise(512, 12), noise(512, 13));
    let json = app
        .post(
            PATH,
            json!({"input": {"values": x, "unit": "N"}, "output": {"values": y, "unit": "g"},
                   "sample_rate": 200}),
        )
        .await;
    let rows: Vec<String> = x
        .iter()
        .zip(&y)
        .map(|(a, b)| format!("{a:?},{b:?}"))
        .collect();
    let body = format!("force [N],acceleration [g]\n{}\n", rows.join("\n"));
    let csv = app
        .post_raw(
            &format!("{PATH}?sample_rate=200"),
            Some("text/csv"),
            body.into_bytes(),
        )
        .await;
    assert_eq!(csv.status, 200, "{}", csv.text);
    assert_eq!(csv.body, json.body);
    let table = app
        .post(
            &format!("{PATH}?format=csv"),
            json!({"input": {"values": x}, "output": {"values": y}, "sample_rate": 200}),
        )
        .await;
    let header = table.text.lines().next().unwrap();
    assert!(
        header.starts_with("frequency_hz,real,imag,magnitude,phase_deg,coherence"),
        "{header}"
    );
    let svg = app
        .post(
            &format!("{PATH}?format=svg"),
            json!({"input": {"values": x}, "output": {"values": y}, "sample_rate": 200}),
        )
        .await;
    assert_eq!(svg.status, 200);
    for name in ["H1", "H2", "phase", "coherence"] {
        assert!(svg.text.contains(name), "{name}");
    }
}
