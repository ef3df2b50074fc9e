//! Shock response spectra and random vibration, through the socket.

use crate::helpers::{Answer, assert_close, numbers, spawn_app};
use serde_json::{Value, json};
use std::f64::consts::{PI, TAU};

const G: f64 = 9.806_65;

fn spectrum(a: &Answer, key: &str) -> Vec<f64> {
    numbers(&a.body["spectrum"][key])
}

/// Undamped, a rectangular pulse A for T: primary A(1 − cos ωT) below ωT = π and 2A above,
/// residual 2A|sin(ωT/2)| of both signs; pseudo velocity ωn·max|z| = max(primary,
/// residual)/ωn.
#[tokio::test]
async fn an_undamped_rectangular_pulse_is_its_closed_form() {
    let app = spawn_app().await;
    let (peak, t) = (100.0, 0.01);
    let a = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "rectangular", "peak": peak, "duration": "10 ms"},
                   "damping_ratio": 0,
                   "frequencies": {"from": 1, "to": 1000, "points": 60}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["q_factor"], Value::Null);
    assert_close(&a.body["input"]["velocity_change"], peak * t, 1e-15, "Δv");
    let f = spectrum(&a, "frequency_hz");
    assert_eq!(f.len(), 60);
    assert_close(&json!(f[0]), 1.0, 0.0, "from");
    assert_close(&json!(f[59]), 1000.0, 0.0, "to");
    for (i, &hz) in f.iter().enumerate() {
        let wt = TAU * hz * t;
        let primary = if wt < PI {
            peak * (1.0 - wt.cos())
        } else {
            2.0 * peak
        };
        let residual = 2.0 * peak * (wt / 2.0).sin().abs();
        let what = format!("{hz} Hz");
        assert_close(
            &json!(spectrum(&a, "positive_primary")[i]),
            primary,
            1e-12,
            &what,
        );
        // ẍ = A(1 − cos ωt) ≥ 0: nothing negative but rounding.
        assert!(spectrum(&a, "negative_primary")[i] < 1e-12 * peak, "{what}");
        for key in ["positive_residual", "negative_residual"] {
            let got = spectrum(&a, key)[i];
            assert!((got - residual).abs() < 1e-11 * peak, "{what} {key}: {got}");
        }
        assert_close(
            &json!(spectrum(&a, "maximax")[i]),
            primary.max(residual),
            1e-12,
            &what,
        );
        assert_close(
            &json!(spectrum(&a, "pseudo_velocity")[i]),
            primary.max(residual) / (TAU * hz),
            1e-11,
            &what,
        );
    }
}

/// A trapezoidal pulse and the table that draws it, shifted in time, give one spectrum: the
/// table's pieces are solved as the pulse's are, and the start time does not matter.
#[tokio::test]
async fn a_named_pulse_is_its_table_wherever_it_starts() {
    let app = spawn_app().await;
    let frequencies = json!({"from": 5, "to": 5000, "points_per_octave": 6});
    let pulse = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "trapezoidal", "peak": "-30 g", "duration": "8 ms",
                                  "rise_time": "2 ms"},
                   "q_factor": 25, "frequencies": frequencies}),
        )
        .await;
    assert_eq!(pulse.status, 200, "{}", pulse.text);
    let table = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "table", "times": ["1 s", 1.002, 1.006, "1008 ms"],
                                  "accelerations": [0, "-30 g", "-30 g", 0]},
                   "damping_ratio": 0.02, "frequencies": frequencies}),
        )
        .await;
    assert_eq!(table.status, 200, "{}", table.text);
    assert_eq!(pulse.body["damping_ratio"], 0.02);
    assert_close(
        &pulse.body["input"]["peak_acceleration"],
        30.0 * G,
        1e-15,
        "peak",
    );
    assert_close(&table.body["input"]["duration_s"], 0.008, 1e-12, "duration");
    assert_close(
        &pulse.body["input"]["velocity_change"],
        -30.0 * G * 0.006,
        1e-14,
        "Δv",
    );
    let n = spectrum(&pulse, "frequency_hz").len();
    // 5·2^(k/6) up to 5 kHz: k = 0 … 59 (2^(60/6) = 1024 > 1000).
    assert_eq!(n, 60, "5 Hz to 5 kHz at 6 to the octave");
    for key in [
        "maximax",
        "positive_primary",
        "negative_primary",
        "positive_residual",
        "negative_residual",
        "pseudo_velocity",
        "max_relative_displacement",
    ] {
        let (p, q) = (spectrum(&pulse, key), spectrum(&table, key));
        let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            // The table's times are 1.002 s and so on: their rounding moves the corners by 1e-16 s.
            assert!(
                (p[i] - q[i]).abs() <= 1e-9 * scale,
                "{key}[{i}]: {} against {}",
                p[i],
                q[i]
            );
        }
    }
    // A negative pulse: the mass is thrown the other way.
    let i = n / 2;
    assert!(spectrum(&pulse, "negative_primary")[i] > spectrum(&pulse, "positive_primary")[i]);
}

#[tokio::test]
async fn a_half_sine_spectrum_has_its_known_shape_as_json_csv_svg_and_get() {
    let app = spawn_app().await;
    let body = json!({"excitation": {"type": "half_sine", "peak": "50 g", "duration": "11 ms"},
                      "frequencies": {"from": 10, "to": 10000, "points_per_octave": 12}});
    let a = app.post("/v1/shock-response-spectrum", body).await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["q_factor"], 10.0);
    let peak = 50.0 * G;
    assert_close(
        &a.body["input"]["velocity_change"],
        2.0 * peak * 0.011 / PI,
        1e-14,
        "Δv",
    );
    let maximax = spectrum(&a, "maximax");
    assert_eq!(maximax.len(), 120);
    // The largest response is about 1.65 × the input near fn·T ≈ 1 (Q = 10), and the spectrum
    // tends to the pulse's peak far above it.
    let top = maximax.iter().fold(0.0f64, |m, v| m.max(*v));
    assert!((1.6..1.7).contains(&(top / peak)), "{}", top / peak);
    assert!(
        (maximax[119] / peak - 1.0).abs() < 2e-3,
        "{}",
        maximax[119] / peak
    );
    let get = "/v1/shock-response-spectrum?excitation.type=half_sine&excitation.peak=50%20g\
               &excitation.duration=11%20ms&frequencies.from=10&frequencies.to=10000\
               &frequencies.points_per_octave=12";
    let g = app.get(get).await;
    assert_eq!(g.status, 200, "{}", g.text);
    assert_eq!(g.body, a.body, "GET answers as POST");
    let csv = app.get(&format!("{get}&format=csv")).await;
    assert_eq!(csv.status, 200);
    assert!(
        csv.content_type().starts_with("text/csv"),
        "{}",
        csv.content_type()
    );
    let lines: Vec<&str> = csv.text.lines().collect();
    assert_eq!(
        lines[0],
        "frequency_hz,maximax_m_s2,positive_primary_m_s2,negative_primary_m_s2,\
         positive_residual_m_s2,negative_residual_m_s2,pseudo_velocity_m_s,\
         max_relative_displacement_m,pseudo_acceleration_m_s2"
    );
    assert_eq!(lines.len(), 121);
    let row: Vec<f64> = lines[120].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(row[1], maximax[119]);
    let svg = app.get(&format!("{get}&format=svg")).await;
    assert_eq!(svg.status, 200);
    assert_eq!(svg.content_type(), "image/svg+xml");
    for text in [
        "Shock response spectrum",
        "maximax",
        "pseudo velocity",
        "input peak",
    ] {
        assert!(svg.text.contains(text), "the plot has no {text}");
    }
    // As a batch item.
    let b = app
        .post(
            "/v1/batch",
            json!({"items": [{"analysis": "shock-response-spectrum", "input": {
                "excitation": {"type": "haversine", "peak": 100, "duration": 0.02}}}]}),
        )
        .await;
    assert_eq!(b.status, 200, "{}", b.text);
    let item = &b.body["results"][0];
    assert_eq!(item["status"], 200, "{item}");
    assert_close(
        &item["body"]["input"]["velocity_change"],
        1.0,
        1e-15,
        "haversine Δv = A·T/2",
    );
    assert_eq!(
        numbers(&item["body"]["spectrum"]["frequency_hz"]).len(),
        120,
        "default 10 Hz to 10 kHz at 1/12 octave"
    );
}

#[tokio::test]
async fn bad_shocks_are_refused_field_by_field() {
    let app = spawn_app().await;
    let cases = [
        (
            json!({"excitation": {"type": "table", "times": [0, 0.002, 0.001], "accelerations": [0, 1, 0]}}),
            "/excitation/times/2",
            "must not decrease",
        ),
        (
            json!({"excitation": {"type": "table", "times": [0.1], "accelerations": [1]}}),
            "/excitation/times",
            "at least two",
        ),
        (
            json!({"excitation": {"type": "table", "times": [0, 1], "accelerations": [0, "NaN g"]}}),
            "/excitation/accelerations/1",
            "acceleration",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": "50 kg", "duration": "11 ms"}}),
            "/excitation/peak",
            "acceleration",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": "50 g", "duration": 0}}),
            "/excitation/duration",
            "greater than 0",
        ),
        (
            json!({"excitation": {"type": "trapezoidal", "peak": 1, "duration": 0.01, "rise_time": 0.006}}),
            "/excitation/rise_time",
            "duration/2",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01, "rise_time": 0.001}}),
            "/excitation/rise_time",
            "does not apply",
        ),
        (
            json!({"excitation": {"type": "halfsine", "peak": 1, "duration": 0.01}}),
            "/excitation/type",
            "did you mean \"half_sine\"",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "damping_ratio": 0.05, "q_factor": 10}),
            "/q_factor",
            "only one",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "damping_ratio": 2, "frequencies": {"from": 0.01, "to": 100}}),
            "/frequencies/from",
            "impulse",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "frequencies": {"from": 100, "to": 10}}),
            "/frequencies/to",
            "must not be below",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "frequencies": {"from": 10, "to": 100, "points": 1_000_000}}),
            "/frequencies/points",
            "2 to 100000",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "frequencies": {"from": 10, "to": 100, "spacing": "linear"}}),
            "/frequencies/spacing",
            "with points",
        ),
        (
            json!({"excitation": {"type": "half_sine", "peak": 1, "duration": 0.01},
                   "frequencies": {"from": 1, "to": 1e9, "points_per_octave": 96}}),
            "/frequencies",
            "evaluations",
        ),
    ];
    crate::helpers::assert_each_refused(&app, "/v1/shock-response-spectrum", cases.to_vec()).await;
}

/// A 100,000-point table at 1/24 octave up to 1 MHz: refused before any work, at once.
#[tokio::test]
async fn a_spectrum_too_costly_is_refused_before_it_starts() {
    let app = spawn_app().await;
    let n = 100_000;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let acc: Vec<f64> = (0..n).map(|i| ((i % 7) as f64) - 3.0).collect();
    let started = std::time::Instant::now();
    let a = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "table", "times": times, "accelerations": acc},
                   "frequencies": {"from": 1, "to": 1e6, "points_per_octave": 24}}),
        )
        .await;
    a.assert_problem(422);
    assert!(
        a.field_errors().iter().any(|(p, _)| p == "/frequencies"),
        "{}",
        a.text
    );
    // Reading and refusing, not computing (which would take minutes).
    assert!(started.elapsed().as_secs() < 20);
}

fn navmat(values: Value) -> Value {
    json!({"frequencies": [20, 80, 350, 2000], "values": values})
}

/// A flat PSD over fn·[1e-6, 1e6]: ∫|Tₐ|² df = fn·G·π(1 + 4ζ²)/(4ζ) and the relative
/// displacement's fn·G·π/(4ζ·ωn⁴) (less tails of relative size 1e-6, taken off), however
/// light the damping.
#[tokio::test]
async fn a_flat_psd_gives_the_closed_form_through_http() {
    let app = spawn_app().await;
    let (fn_hz, g) = (150.0, 2.0);
    for zeta in [1e-4, 0.01, 0.05, 0.4] {
        let a = app
            .post(
                "/v1/random-vibration",
                json!({"psd": {"frequencies": [fn_hz * 1e-6, fn_hz * 1e6], "values": [g, g]},
                       "system": {"natural_frequency": fn_hz, "damping_ratio": zeta}}),
            )
            .await;
        assert_eq!(a.status, 200, "{}", a.text);
        let z2 = 4.0 * zeta * zeta;
        let acc = fn_hz * g * (PI * (1.0 + z2) / (4.0 * zeta) - 1e-6 - z2 * 1e-6);
        let wn4 = (TAU * fn_hz).powi(4);
        let disp = fn_hz * g / wn4 * (PI / (4.0 * zeta) - 1e-6);
        let r = &a.body["response"];
        let what = format!("ζ {zeta}");
        assert_close(&r["rms_acceleration"], acc.sqrt(), 1e-10, &what);
        assert_close(&r["grms"], acc.sqrt() / G, 1e-10, &what);
        assert_close(&r["rms_relative_displacement"], disp.sqrt(), 1e-10, &what);
        assert_close(
            &r["three_sigma_acceleration"],
            3.0 * acc.sqrt(),
            1e-10,
            &what,
        );
        // Miles: √(π/2·fn·Q·G), below the exact value by √(1 + 4ζ²).
        let miles = (PI / 2.0 * fn_hz / (2.0 * zeta) * g).sqrt() / G;
        assert_close(&r["miles_grms"], miles, 1e-12, &what);
        assert_eq!(r["expected_peak_factor"], Value::Null);
        assert_eq!(a.body["vrs"], Value::Null);
    }
}

#[tokio::test]
async fn a_navmat_profile_in_g_or_si_with_its_vrs_csv_svg_and_get() {
    let app = spawn_app().await;
    let g2 = G * G;
    let si = app
        .post(
            "/v1/random-vibration",
            json!({"psd": navmat(json!([0.01 * g2, 0.04 * g2, 0.04 * g2, 0.007 * g2])),
                   "system": {"mass": 2, "natural_frequency": "200 Hz", "damping_ratio": 0.05},
                   "duration": "1 h",
                   "natural_frequencies": {"from": 20, "to": 2000, "points_per_octave": 3}}),
        )
        .await;
    assert_eq!(si.status, 200, "{}", si.text);
    let g = app
        .post(
            "/v1/random-vibration",
            json!({"psd": navmat(json!(["0.01 g^2/Hz", "0.04 G²/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"])),
                   "system": {"natural_frequency": 200, "q_factor": 10}, "duration": "1 h",
                   "natural_frequencies": {"from": 20, "to": 2000, "points_per_octave": 3}}),
        )
        .await;
    assert_eq!(g.status, 200, "{}", g.text);
    for key in [
        "rms_acceleration",
        "rms_relative_displacement",
        "zero_crossing_rate_hz",
    ] {
        let (a, b) = (&si.body["response"][key], &g.body["response"][key]);
        assert_close(a, b.as_f64().unwrap(), 1e-13, key);
    }
    // NAVMAT P-9492: 6.06 grms.
    assert!((g.body["input"]["grms"].as_f64().unwrap() - 6.06).abs() < 0.005);
    let r = &g.body["response"];
    let nu = r["zero_crossing_rate_hz"].as_f64().unwrap();
    assert!((190.0..215.0).contains(&nu), "ν₀ {nu} near fn");
    let s = (2.0 * (nu * 3600.0).ln()).sqrt();
    assert_close(
        &r["expected_peak_factor"],
        s + 0.5772156649015329 / s,
        1e-12,
        "Davenport",
    );
    assert_close(
        &r["expected_peak_acceleration"],
        (s + 0.5772156649015329 / s) * r["rms_acceleration"].as_f64().unwrap(),
        1e-12,
        "peak",
    );
    // The VRS at 200 Hz is the system's own response.
    let vrs = &g.body["vrs"];
    let f = numbers(&vrs["frequency_hz"]);
    let i = f.iter().position(|x| (x - 160.0).abs() < 1e-9).unwrap();
    let at_160 = app
        .post(
            "/v1/random-vibration",
            json!({"psd": navmat(json!(["0.01 g^2/Hz", "0.04 g^2/Hz", "0.04 g^2/Hz", "0.007 g^2/Hz"])),
                   "system": {"natural_frequency": 160, "q_factor": 10}}),
        )
        .await;
    assert_close(
        &vrs["grms"][i],
        at_160.body["response"]["grms"].as_f64().unwrap(),
        1e-13,
        "VRS at 160 Hz",
    );
    assert_eq!(f.len(), 20, "20·2^(k/3) up to 2 kHz: k = 0 … 19");
    // GET, CSV, SVG.
    let get = "/v1/random-vibration?psd.frequencies=20,80,350,2000\
               &psd.values=0.01%20g%5E2%2FHz,0.04%20g%5E2%2FHz,0.04%20g%5E2%2FHz,0.007%20g%5E2%2FHz\
               &system.natural_frequency=200&system.q_factor=10&response_psd_points=5";
    let a = app.get(get).await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(
        &a.body["response"]["grms"],
        g.body["response"]["grms"].as_f64().unwrap(),
        1e-13,
        "GET",
    );
    assert_eq!(numbers(&a.body["response_psd"]["frequency_hz"]).len(), 5);
    let csv = app.get(&format!("{get}&format=csv")).await;
    assert_eq!(csv.status, 200);
    let lines: Vec<&str> = csv.text.lines().collect();
    assert_eq!(
        lines[0],
        "frequency_hz,input_psd_m2_s4_hz,response_psd_m2_s4_hz"
    );
    assert_eq!(lines.len(), 6);
    let first: Vec<f64> = lines[1].split(',').map(|c| c.parse().unwrap()).collect();
    assert_close(&json!(first[1]), 0.01 * g2, 1e-13, "PSD at 20 Hz");
    let svg = app.get(&format!("{get}&format=svg")).await;
    assert_eq!(svg.status, 200);
    for text in [
        "fn 200 Hz",
        "response (mass)",
        "breakpoint 80 Hz",
        "breakpoint 350 Hz",
    ] {
        assert!(svg.text.contains(text), "the plot has no {text}");
    }
}

#[tokio::test]
async fn bad_psds_and_systems_are_refused_field_by_field() {
    let app = spawn_app().await;
    let system = json!({"natural_frequency": 200, "damping_ratio": 0.05});
    let cases = [
        (
            json!({"psd": {"frequencies": [20], "values": [1]}, "system": system}),
            "/psd/frequencies",
            "at least two",
        ),
        (
            json!({"psd": {"frequencies": [20, 20, 30], "values": [1, 1, 1]}, "system": system}),
            "/psd/frequencies/1",
            "must increase",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, 0]}, "system": system}),
            "/psd/values/1",
            "greater than 0",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, "1 g/Hz"]}, "system": system}),
            "/psd/values/1",
            "spectral density",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, 1, 1]}, "system": system}),
            "/psd/values",
            "as many",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, 1]},
                   "system": {"natural_frequency": 200}}),
            "/system/damping_ratio",
            "infinite",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, 1]},
                   "system": {"natural_frequency": 200, "q_factor": 10, "damping_ratio": 0.1}}),
            "/system/q_factor",
            "only one",
        ),
        (
            json!({"psd": {"frequencies": [20, 30], "values": [1, 1]},
                   "system": {"natural_frequency": 200, "q_factor": -1}}),
            "/system/q_factor",
            "greater than 0",
        ),
        (
            json!({"psd": {"frequencies": [20, 2000], "values": [1, 1]}, "system": system,
                   "natural_frequencies": {"from": 10, "to": 1000}}),
            "/natural_frequencies",
            "within the PSD's band",
        ),
        (
            json!({"psd": {"frequencies": [20, 2000], "values": [1, 1]}, "system": system,
                   "natural_frequencies": {"from": 100, "to": 1000, "points_per_octave": 0}}),
            "/natural_frequencies/points_per_octave",
            "1 to 96",
        ),
        (
            json!({"psd": {"frequencies": [20, 2000], "values": [1, 1]}, "system": system,
                   "duration": "1 ms"}),
            "/duration",
            "too short",
        ),
        (
            json!({"psd": {"frequencies": [20, 2000], "values": [1, 1]},
                   "system": {"moment_of_inertia": 1, "torsional_stiffness": 100, "damping_ratio": 0.1}}),
            "/system/moment_of_inertia",
            "translational",
        ),
    ];
    crate::helpers::assert_each_refused(&app, "/v1/random-vibration", cases.to_vec()).await;
}

/// Values at the ends of the doubles: each answered or refused at once (a state beyond
/// doubles once sent the zero search and the quadrature round in circles), never a 5xx.
#[tokio::test]
async fn extreme_shocks_and_psds_are_answered_or_refused_at_once() {
    let app = spawn_app().await;
    let client = reqwest::Client::builder()
        .timeout(std::time::Duration::from_secs(20))
        .build()
        .unwrap();
    let cases = [
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "rectangular", "peak": 1e308, "duration": 1},
                                           "frequencies": {"from": 1, "to": 10, "points": 3}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "rectangular", "peak": -1.7e308, "duration": 1},
                                           "damping_ratio": 0, "frequencies": {"from": 1, "to": 10, "points": 3}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "half_sine", "peak": 1e308, "duration": 1},
                                           "damping_ratio": 100, "frequencies": {"from": 1, "to": 10, "points": 3}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "table", "times": [0, 1], "accelerations": [1e308, -1e308]},
                                           "damping_ratio": 1, "frequencies": {"from": 1, "to": 10, "points": 3}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "half_sine", "peak": 1e308, "duration": 1e-300}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "haversine", "peak": 5e-324, "duration": 1e300}}),
        ),
        (
            "shock-response-spectrum",
            json!({"excitation": {"type": "table", "times": [0, 5e-324], "accelerations": [1, 1]},
                                           "frequencies": {"from": 1e300, "to": 1.7e308, "points": 3}}),
        ),
        (
            "random-vibration",
            json!({"psd": {"frequencies": [1, 2], "values": [1e308, 1e308]},
                                    "system": {"natural_frequency": 1, "damping_ratio": 1e-300}}),
        ),
        (
            "random-vibration",
            json!({"psd": {"frequencies": [1e-300, 1e300], "values": [1e300, 1e-300]},
                                    "system": {"natural_frequency": "1e-300 Hz", "damping_ratio": 1e-300}}),
        ),
        (
            "random-vibration",
            json!({"psd": {"frequencies": [1, 1.0000000000000002], "values": [5e-324, 1e300]},
                                    "system": {"natural_frequency": 1, "damping_ratio": 0.1}, "duration": 1e300}),
        ),
        (
            "random-vibration",
            json!({"psd": {"frequencies": [1, 1e6], "values": [1, 1]},
                                    "system": {"natural_frequency": 1e3, "damping_ratio": 100},
                                    "natural_frequencies": {"from": 1, "to": 1e6, "points": 50}}),
        ),
    ];
    for (analysis, body) in cases {
        let response = client
            .post(format!("{}/v1/{analysis}", app.base))
            .json(&body)
            .send()
            .await
            .unwrap_or_else(|e| panic!("{analysis} {body}: {e}"));
        let status = response.status();
        let text = response.text().await.unwrap();
        assert!(status.as_u16() < 500, "{analysis} {body}: {status} {text}");
        assert!(
            !text.contains("NaN") && !text.contains("inf"),
            "{analysis} {body}: {}",
            &text[..text.len().min(300)]
        );
    }
}

/// A spectrum of seconds whose client leaves: its heavy slot is free again at once.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_spectrum_stops_when_its_client_leaves() {
    use vibration_api::api::{Config, Limits};
    let app = crate::helpers::spawn_app_with(Config {
        limits: Limits {
            heavy_concurrency: 1,
            heavy_threshold: 1000,
            ..Limits::default()
        },
        ..Config::default()
    })
    .await;
    let n = 50_000;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let acc: Vec<f64> = (0..n).map(|i| ((i * 37 % 101) as f64) - 50.0).collect();
    let long = json!({"excitation": {"type": "table", "times": times, "accelerations": acc},
                      "frequencies": {"from": 1, "to": 20000, "points_per_octave": 24}});
    let impatient = reqwest::Client::builder()
        .timeout(std::time::Duration::from_millis(1500))
        .build()
        .unwrap();
    let gone = impatient
        .post(format!("{}/v1/shock-response-spectrum", app.base))
        .json(&long)
        .send()
        .await;
    assert!(gone.is_err(), "the client gave up first");
    let next = json!({"psd": {"frequencies": [20, 2000], "values": [1, 1]},
                      "system": {"natural_frequency": 100, "damping_ratio": 0.05},
                      "natural_frequencies": {"from": 20, "to": 2000, "points": 2000}});
    let started = std::time::Instant::now();
    loop {
        let a = app.post("/v1/random-vibration", next.clone()).await;
        if a.status == 200 {
            break;
        }
        assert_eq!(a.status, 503, "{}", a.text);
        assert!(
            started.elapsed() < std::time::Duration::from_secs(3),
            "the abandoned spectrum kept its slot"
        );
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
}

/// The band-limited signal through `x` (one period of n samples at `fs`) at time `t`, by its
/// DFT written out (the Nyquist bin of an even n split between ±fs/2): the trigonometric
/// interpolant, independent of the service's FFT.
fn band_limited_at(spectrum: &[(f64, f64)], n: usize, fs: f64, t: f64) -> f64 {
    let mut sum = spectrum[0].0;
    for (k, &(re, im)) in spectrum.iter().enumerate().skip(1) {
        let weight = if 2 * k == n { 1.0 } else { 2.0 };
        let a = TAU * k as f64 * fs * t / n as f64;
        sum += weight * (re * a.cos() - im * a.sin());
    }
    sum / n as f64
}

/// A 20 kHz burst (tones at 0.5, 2.3 and 5.1 kHz under a Hann envelope, 20 ms), its SRS to
/// 8 kHz (2.5 samples per cycle at the top): read as band-limited data it equals the SRS of
/// the band-limited signal itself (sampled 100 times finer, by the DFT written out, then read
/// as straight lines) to 1e-3; read as straight lines it reads low near the top, and the
/// answer says so.
#[tokio::test]
async fn a_band_limited_burst_is_read_as_the_signal_through_its_samples() {
    let app = spawn_app().await;
    let (fs, n) = (20_000.0, 400);
    let x: Vec<f64> = (0..n)
        .map(|j| {
            let t = j as f64 / fs;
            let envelope = 0.5 - 0.5 * (TAU * j as f64 / n as f64).cos();
            envelope
                * (30.0 * (TAU * 500.0 * t).sin()
                    + 20.0 * (TAU * 2300.0 * t).sin()
                    + 15.0 * (TAU * 5100.0 * t + 0.4).sin())
        })
        .collect();
    let times: Vec<f64> = (0..n).map(|j| j as f64 / fs).collect();
    let spectrum: Vec<(f64, f64)> = (0..=n / 2)
        .map(|k| {
            x.iter().enumerate().fold((0.0, 0.0), |(re, im), (j, v)| {
                let a = TAU * ((j * k) % n) as f64 / n as f64;
                (re + v * a.cos(), im - v * a.sin())
            })
        })
        .collect();
    let fine = 100 * (n - 1) + 1;
    let fine_times: Vec<f64> = (0..fine).map(|i| i as f64 / (100.0 * fs)).collect();
    let fine_x: Vec<f64> = fine_times
        .iter()
        .map(|&t| band_limited_at(&spectrum, n, fs, t))
        .collect();
    let frequencies = json!({"from": 100, "to": 8000, "points_per_octave": 6});
    let ask = |times: &[f64], x: &[f64], reconstruction: &str| {
        json!({"excitation": {"type": "table", "times": times, "accelerations": x},
               "frequencies": frequencies, "q_factor": 10, "reconstruction": reconstruction})
    };
    let reference = app
        .post(
            "/v1/shock-response-spectrum",
            ask(&fine_times, &fine_x, "linear"),
        )
        .await;
    let band = app
        .post(
            "/v1/shock-response-spectrum",
            ask(&times, &x, "band_limited"),
        )
        .await;
    let linear = app
        .post("/v1/shock-response-spectrum", ask(&times, &x, "linear"))
        .await;
    for a in [&reference, &band, &linear] {
        assert_eq!(a.status, 200, "{}", a.text);
    }
    assert_eq!(band.body["reconstruction"], "band_limited");
    assert!(
        band.body["warnings"][0]
            .as_str()
            .unwrap()
            .contains("upsampled 23 times"),
        "{}",
        band.body["warnings"]
    );
    let (mut worst_linear, mut worst_band): (f64, f64) = (0.0, 0.0);
    for key in [
        "maximax",
        "positive_primary",
        "negative_residual",
        "pseudo_acceleration",
    ] {
        let (want, got, lin) = (
            spectrum_of(&reference, key),
            spectrum_of(&band, key),
            spectrum_of(&linear, key),
        );
        for i in 0..want.len() {
            let err = (got[i] - want[i]).abs() / want[i];
            assert!(
                err < 1e-3,
                "{key} at {} Hz: {} vs {} ({err:.2e})",
                spectrum_of(&band, "frequency_hz")[i],
                got[i],
                want[i]
            );
            worst_band = worst_band.max(err);
            worst_linear = worst_linear.max((lin[i] - want[i]).abs() / want[i]);
        }
    }
    eprintln!(
        "band-limited: {worst_band:.2e} off the reference at most; straight lines {worst_linear:.3}"
    );
    assert!(
        worst_linear > 0.03,
        "straight lines read {worst_linear:.3} off at most"
    );
    let warning = linear.body["warnings"][0].as_str().unwrap();
    assert!(warning.contains("2.784 samples per cycle"), "{warning}");
    assert!(warning.contains("band_limited"), "{warning}");
    // The pseudo acceleration is ωn²·max|z|.
    let f = spectrum_of(&band, "frequency_hz");
    let z = spectrum_of(&band, "max_relative_displacement");
    let pa = spectrum_of(&band, "pseudo_acceleration");
    for i in 0..f.len() {
        let w = TAU * f[i];
        assert!((pa[i] - w * w * z[i]).abs() <= 1e-15 * pa[i]);
    }
}

fn spectrum_of(a: &Answer, key: &str) -> Vec<f64> {
    numbers(&a.body["spectrum"][key])
}

#[tokio::test]
async fn band_limited_needs_an_evenly_sampled_table() {
    let app = spawn_app().await;
    let path = "/v1/shock-response-spectrum";
    crate::helpers::assert_each_refused(
        &app,
        path,
        vec![
            (
                json!({"excitation": {"type": "half_sine", "peak": 100, "duration": 0.01},
                       "reconstruction": "band_limited"}),
                "/reconstruction",
                "a half_sine pulse is solved exactly",
            ),
            (
                json!({"excitation": {"type": "table", "times": [0, 0.001, 0.0025, 0.003],
                                      "accelerations": [0, 10, 5, 0]},
                       "reconstruction": "band_limited"}),
                "/excitation/times/2",
                "evenly sampled",
            ),
            (
                json!({"excitation": {"type": "table", "times": [0, 0.001, 0.002],
                                      "accelerations": [0, 10, 0]},
                       "reconstruction": "smooth"}),
                "/reconstruction",
                "band_limited",
            ),
        ],
    )
    .await;
    // Linear, given or not, is the table as it always was, to the bit.
    let table = json!({"type": "table", "times": [0, 0.001, 0.002], "accelerations": [0, 10, 0]});
    let a = app.post(path, json!({"excitation": table})).await;
    let b = app
        .post(
            path,
            json!({"excitation": table, "reconstruction": "linear"}),
        )
        .await;
    assert_eq!(a.body["spectrum"], b.body["spectrum"]);
    assert_eq!(a.body["reconstruction"], "linear");
}

/// Far below 1/T the shock is an impulse: answered (not refused), the maximax ωn·|Δv| to
/// first order in ωn·T, the pseudo velocity |Δv|; continuous with the closed form at 0.001/T.
#[tokio::test]
async fn far_below_one_over_the_duration_the_shock_is_answered_as_an_impulse() {
    let app = spawn_app().await;
    let a = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "half_sine", "peak": "50 g", "duration": "11 ms"},
                   "q_factor": 10,
                   "frequencies": {"from": 1e-5, "to": 1, "points_per_octave": 3}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let dv = a.body["input"]["velocity_change"].as_f64().unwrap();
    let f = spectrum(&a, "frequency_hz");
    let maximax = spectrum(&a, "maximax");
    let pv = spectrum(&a, "pseudo_velocity");
    for i in 0..f.len() {
        let w = TAU * f[i];
        let wt = w * 0.011;
        // With ζ = 0.05 the residual's first peak is e^(−ζ·atan(√(1−ζ²)/ζ)/√(1−ζ²))·ωn·|Δv|
        // for z and about ωn·|Δv| for the acceleration (within 2ζ).
        assert!(
            (maximax[i] - w * dv).abs() <= (0.11 + 2.0 * wt) * w * dv,
            "{} Hz: {}",
            f[i],
            maximax[i]
        );
        assert!(
            pv[i] <= dv * (1.0 + 2.0 * wt) && pv[i] >= 0.9 * dv,
            "{} Hz: {}",
            f[i],
            pv[i]
        );
    }
    // On both sides of 0.001/T = 0.0909 Hz the two methods join without a step.
    let b = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "half_sine", "peak": "50 g", "duration": "11 ms"},
                   "q_factor": 10,
                   "frequencies": {"from": 0.0909, "to": 0.091, "points": 2, "spacing": "linear"}}),
        )
        .await;
    assert_eq!(b.status, 200, "{}", b.text);
    let m = spectrum(&b, "maximax");
    let rel = (m[1] / m[0]) / (0.091 / 0.0909);
    assert!((rel - 1.0).abs() < 1e-6, "{m:?}");
}
