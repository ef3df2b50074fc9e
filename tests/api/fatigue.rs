//! Fatigue damage, through the socket. The spectral methods against FLife and the rainflow
//! count against the `rainflow` package are `scripts/fatigue-check.py` (in CI); here: the
//! closed forms, the S–N conventions, the record's cycles and the refusals.

use crate::helpers::{assert_close, assert_each_refused, numbers, spawn_app};
use serde_json::json;

const PATH: &str = "/v1/fatigue-damage";

fn gamma_half_integer(k: f64) -> f64 {
    // Γ(1 + k/2) for k = 4: Γ(3) = 2.
    assert_eq!(k, 4.0);
    2.0
}

/// A flat stress PSD G on [f₁, f₂]: m₀ = G(f₂ − f₁), m₂ = G(f₂³ − f₁³)/3; the narrow band is
/// ν₀·T·(√(2m₀))^k·Γ(1 + k/2)/C, and an S–N curve given by ranges is the same curve.
#[tokio::test]
async fn a_flat_band_meets_the_narrow_band_closed_form() {
    let app = spawn_app().await;
    let (g, f1, f2, k, t): (f64, f64, f64, f64, f64) = (4e12, 50.0, 150.0, 4.0, 7200.0);
    let psd = json!({"frequencies": [f1, f2], "values": [g, "4 MPa^2/Hz"]});
    let a = app
        .post(
            PATH,
            json!({"sn_curve": {"exponent": k, "reference_stress": "100 MPa", "reference_cycles": 1e7},
                   "psd": psd, "duration": "2 h"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let m0 = g * (f2 - f1);
    let m2 = g * (f2.powi(3) - f1.powi(3)) / 3.0;
    assert_close(&a.body["moments"]["m0"], m0, 1e-14, "m0");
    assert_close(&a.body["moments"]["m2"], m2, 1e-14, "m2");
    let nu = (m2 / m0).sqrt();
    assert_close(&a.body["zero_crossing_rate_hz"], nu, 1e-14, "ν₀");
    let c = 1e7 * 1e8f64.powf(k);
    let want = nu * t * (2.0 * m0).sqrt().powf(k) * gamma_half_integer(k) / c;
    assert_close(
        &a.body["methods"]["narrowband"]["damage"],
        want,
        1e-12,
        "D_NB",
    );
    assert_close(
        &a.body["methods"]["narrowband"]["life_s"],
        t / want,
        1e-12,
        "life",
    );
    assert_eq!(a.body["damage_from"], "dirlik");
    assert_eq!(a.body["recommended"], "dirlik");
    assert_eq!(a.body["damage"], a.body["methods"]["dirlik"]["damage"]);
    assert_eq!(a.body["cycles"], serde_json::Value::Null);
    // Every method is below the narrow band here (a wide band's peaks are not all cycles).
    for m in [
        "wirsching_light",
        "tovo_benasciutti",
        "dirlik",
        "zhao_baker",
    ] {
        let d = a.body["methods"][m]["damage"].as_f64().unwrap();
        assert!(d > 0.0 && d < want, "{m}: {d} vs {want}");
    }
    // The same curve by ranges: 200 MPa of range is 100 MPa of amplitude.
    let b = app
        .post(
            PATH,
            json!({"sn_curve": {"exponent": k, "reference_stress": "200 MPa", "reference_cycles": 1e7,
                                "stress": "range"},
                   "psd": psd, "duration": 7200}),
        )
        .await;
    assert_eq!(b.body["methods"], a.body["methods"]);
    // The PSD answer has no table of cycles.
    let csv = app
        .get(&format!(
            "{PATH}?sn_curve.exponent=4&sn_curve.reference_stress=100%20MPa&sn_curve.reference_cycles=1e7\
             &psd.frequencies=50,150&psd.values=4e12,4e12&duration=7200&format=csv"
        ))
        .await;
    csv.assert_problem(406);
}

/// ASTM E1049-85's example history, in MPa: its cycles as the standard counts them, Miner's
/// sum by hand, the damage scaled to a duration.
#[tokio::test]
async fn a_record_is_rainflow_counted_as_the_standard_counts_it() {
    let app = spawn_app().await;
    // The standard's −2, 1, −3, 5, −1, 3, −4, 4, −2 (×10 MPa), padded to 16 samples with
    // small wiggles that close cycles of their own.
    let history = [
        -2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0, -1.0, -1.5, -1.2, -1.4, -1.3, -1.35,
        -1.32,
    ];
    let values: Vec<String> = history
        .iter()
        .map(|v| format!("{} MPa", v * 10.0))
        .collect();
    let a = app
        .post(
            PATH,
            json!({"sn_curve": {"exponent": 3, "reference_stress": "50 MPa", "reference_cycles": 2e6},
                   "record": {"sample_rate": "1 kHz", "values": values}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let range = numbers(&a.body["cycles"]["range"]);
    let count = numbers(&a.body["cycles"]["count"]);
    // The standard's seven (ranges 3, 4, 4, 8, 9, 8, 6 in its units) are there with their
    // counts, in MPa × 10.
    for (r, c) in [(30.0, 0.5), (40.0, 1.0), (90.0, 0.5), (60.0, 0.5)] {
        assert!(
            range
                .iter()
                .zip(&count)
                .any(|(x, n)| (x - r * 1e6).abs() < 1e-3 && *n == c),
            "{r} MPa × {c} not in {range:?} {count:?}"
        );
    }
    let damage: f64 = range
        .iter()
        .zip(&count)
        .map(|(r, n)| n * (r / 2.0 / 50e6).powi(3) / 2e6)
        .sum();
    assert_close(&a.body["damage"], damage, 1e-14, "Miner");
    assert_close(&a.body["record_duration_s"], 0.016, 1e-15, "n/fs");
    assert_eq!(a.body["damage_from"], "rainflow");
    // Scaled to an hour: 3600/0.016 times the record.
    let b = app
        .post(
            PATH,
            json!({"sn_curve": {"exponent": 3, "reference_stress": "50 MPa", "reference_cycles": 2e6},
                   "record": {"sample_rate": 1000, "values": values}, "duration": "1 h"}),
        )
        .await;
    assert_close(&b.body["damage"], damage * 3600.0 / 0.016, 1e-12, "scaled");
    // Its cycles as CSV.
    let csv = app
        .post_raw(
            &format!("{PATH}?format=csv"),
            Some("application/json"),
            serde_json::to_vec(
                &json!({"sn_curve": {"exponent": 3, "reference_stress": "50 MPa",
                                                     "reference_cycles": 2e6},
                                       "record": {"sample_rate": 1000, "values": values}}),
            )
            .unwrap(),
        )
        .await;
    assert_eq!(csv.status, 200, "{}", csv.text);
    assert!(
        csv.text.starts_with("range_pa,mean_pa,count\n"),
        "{}",
        csv.text
    );
    assert_eq!(csv.text.lines().count(), 1 + range.len());
}

#[tokio::test]
async fn bad_curves_and_inputs_are_refused_at_their_field() {
    let app = spawn_app().await;
    let sn = json!({"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6});
    let psd = json!({"frequencies": [10, 100], "values": ["1 MPa^2/Hz", "1 MPa^2/Hz"]});
    let record = json!({"sample_rate": 100, "values": vec![1e6; 16]});
    assert_each_refused(
        &app,
        PATH,
        vec![
            (json!({"sn_curve": sn}), "", "psd"),
            (
                json!({"sn_curve": sn, "psd": psd, "record": record, "duration": 1}),
                "/record",
                "only one",
            ),
            (json!({"sn_curve": sn, "psd": psd}), "/duration", "required"),
            (
                json!({"sn_curve": {"exponent": 0, "reference_stress": 1e8, "reference_cycles": 1e6},
                       "psd": psd, "duration": 1}),
                "/sn_curve/exponent",
                "greater than 0",
            ),
            (
                json!({"sn_curve": {"exponent": 5, "reference_stress": "200 m", "reference_cycles": 1e6},
                       "psd": psd, "duration": 1}),
                "/sn_curve/reference_stress",
                "modulus",
            ),
            (
                json!({"sn_curve": sn, "duration": 1,
                       "psd": {"frequencies": [10, 100], "values": ["1 MPa^2/Hz", "-1 MPa^2/Hz"]}}),
                "/psd/values/1",
                "negative",
            ),
            (
                json!({"sn_curve": sn, "duration": 1,
                       "psd": {"frequencies": [10, 100], "values": ["1 g^2/Hz", "1 g^2/Hz"]}}),
                "/psd/values/0",
                "stress spectral density",
            ),
            (
                json!({"sn_curve": sn, "duration": 1,
                       "psd": {"frequencies": [1e90, 1e99], "values": [1e10, 1e10]}}),
                "/psd/frequencies",
                "beyond the doubles",
            ),
            (
                json!({"sn_curve": sn, "duration": 1,
                       "psd": {"frequencies": [0, 1e-90], "values": [1e-90, 1e-90]}}),
                "/psd/frequencies",
                "has m2 = ∫f^2·G df of about 1e-360",
            ),
            (
                json!({"sn_curve": sn, "duration": 1,
                       "psd": {"frequencies": [10, 100], "values": [0, 0]}}),
                "/psd/values",
                "no power",
            ),
            (
                json!({"sn_curve": sn, "record": {"sample_rate": 100, "values": [1]}}),
                "/record/values",
                "at least 2",
            ),
            (
                json!({"sn_curve": {"exponent": 50, "reference_stress": "1 Pa", "reference_cycles": 1e6},
                       "psd": {"frequencies": [10, 100], "values": ["1e6 MPa^2/Hz", "1e6 MPa^2/Hz"]},
                       "duration": 1e9}),
                "/sn_curve/reference_stress",
                "beyond the doubles",
            ),
        ],
    )
    .await;
}

const DAMAGE: &str = "/v1/damage-spectrum";

/// A flat PSD: the equivalent test PSD of an exposure as long as the test is the environment
/// itself, within what Miles' σ_z and ν₀⁺ = fn leave out (a few %); a shorter test needs a
/// PSD (T/T_test)^(2/b) times stronger; the damage grows with the exposure.
#[tokio::test]
async fn an_equivalent_test_of_the_same_length_is_the_environment() {
    let app = spawn_app().await;
    let g = 0.04;
    let ask = |duration: f64, test: f64| {
        json!({"psd": {"frequencies": [10, 3000], "values": [format!("{g} g^2/Hz"), format!("{g} g^2/Hz")]},
               "duration": duration, "test_duration": test, "fatigue_exponent": 6,
               "natural_frequencies": {"from": 50, "to": 800, "points_per_octave": 1}})
    };
    let same = app.post(DAMAGE, ask(3600.0, 3600.0)).await;
    assert_eq!(same.status, 200, "{}", same.text);
    let eq = numbers(&same.body["equivalent_psd"]["acceleration_g2_hz"]);
    for (i, v) in eq.iter().enumerate() {
        assert!((v / g - 1.0).abs() < 0.05, "{i}: {v} g²/Hz for {g}");
    }
    // Ten years into an hour: (87,600)^(2/6) ≈ 44.4 times the level.
    let ten_years = 10.0 * 8760.0 * 3600.0;
    let long = app.post(DAMAGE, ask(ten_years, 3600.0)).await;
    let eq_long = numbers(&long.body["equivalent_psd"]["acceleration"]);
    let eq_same = numbers(&same.body["equivalent_psd"]["acceleration"]);
    let ratio = (ten_years / 3600.0f64).powf(2.0 / 6.0);
    for (a, b) in eq_long.iter().zip(&eq_same) {
        assert!((a / b / ratio - 1.0).abs() < 1e-12, "{a} / {b} vs {ratio}");
    }
    let d_long = numbers(&long.body["fds"]["damage"]);
    let d_same = numbers(&same.body["fds"]["damage"]);
    for (a, b) in d_long.iter().zip(&d_same) {
        assert!((a / b / (ten_years / 3600.0) - 1.0).abs() < 1e-12);
    }
    // The ERS grows with √(2 ln ν₀⁺T).
    let ers = numbers(&long.body["ers"]["relative_displacement"]);
    let ers_same = numbers(&same.body["ers"]["relative_displacement"]);
    assert!(ers.iter().zip(&ers_same).all(|(a, b)| a > b));
    // CSV with the three spectra, and the SVG.
    let csv = app
        .post_raw(
            &format!("{DAMAGE}?format=csv"),
            Some("application/json"),
            serde_json::to_vec(&ask(3600.0, 3600.0)).unwrap(),
        )
        .await;
    assert!(csv.text.starts_with("frequency_hz,damage,ers_relative_displacement_m,ers_pseudo_acceleration_m_s2,equivalent_psd_m2_s4_hz,equivalent_psd_g2_hz,log10_damage\n"), "{}", csv.text);
    let svg = app
        .post_raw(
            &format!("{DAMAGE}?format=svg"),
            Some("application/json"),
            serde_json::to_vec(&ask(3600.0, 3600.0)).unwrap(),
        )
        .await;
    assert_eq!(svg.status, 200);
    assert!(svg.text.contains("equivalent test PSD"));
}

/// A record: its own length is the exposure; a longer one scales the damage; the ERS is the
/// largest |z| over the record.
#[tokio::test]
async fn a_record_is_its_own_exposure_unless_scaled() {
    let app = spawn_app().await;
    let t: Vec<f64> = (0..400).map(|i| i as f64 * 1e-4).collect();
    let a: Vec<f64> = t
        .iter()
        .map(|t| 50.0 * (-60.0 * t).exp() * (std::f64::consts::TAU * 700.0 * t).sin())
        .collect();
    let ask = |extra: serde_json::Value| {
        let mut body = json!({"record": {"times": t, "accelerations": a}, "fatigue_exponent": 4,
                              "natural_frequencies": {"from": 200, "to": 3200, "points_per_octave": 1}});
        if let Some(d) = extra.get("duration") {
            body["duration"] = d.clone();
        }
        body
    };
    let own = app.post(DAMAGE, ask(json!({}))).await;
    assert_eq!(own.status, 200, "{}", own.text);
    assert_close(&own.body["duration_s"], 0.0399, 1e-12, "last − first");
    let scaled = app
        .post(DAMAGE, ask(json!({"duration": 0.0399 * 10.0})))
        .await;
    for (x, y) in numbers(&scaled.body["fds"]["damage"])
        .iter()
        .zip(numbers(&own.body["fds"]["damage"]))
    {
        assert!((x / y - 10.0).abs() < 1e-12);
    }
    // The oscillator at 800 Hz (near the tone) responds most (in pseudo acceleration).
    let z = numbers(&own.body["ers"]["pseudo_acceleration"]);
    let f = numbers(&own.body["ers"]["frequency_hz"]);
    let top = f[z
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0];
    assert_eq!(top, 800.0, "{f:?} {z:?}");
    assert_eq!(own.body["equivalent_psd"], serde_json::Value::Null);
}

#[tokio::test]
async fn bad_environments_are_refused_at_their_field() {
    let app = spawn_app().await;
    let psd = json!({"frequencies": [20, 2000], "values": ["0.01 g^2/Hz", "0.01 g^2/Hz"]});
    assert_each_refused(
        &app,
        DAMAGE,
        vec![
            (json!({"fatigue_exponent": 5}), "", "psd"),
            (json!({"psd": psd, "fatigue_exponent": 5}), "/duration", "required"),
            (json!({"psd": psd, "duration": 10}), "/fatigue_exponent", "required"),
            (json!({"psd": psd, "duration": 10, "fatigue_exponent": 0}), "/fatigue_exponent", "greater than 0"),
            (json!({"psd": psd, "duration": 10, "fatigue_exponent": 5, "q_factor": 0.4}), "/q_factor", "greater than 0.5"),
            (
                json!({"record": {"times": [0, 0.01], "accelerations": [0, 1]}, "fatigue_exponent": 5,
                       "natural_frequencies": {"from": 0.01, "to": 100}}),
                "/natural_frequencies/from",
                "0.001/T",
            ),
            (
                json!({"record": {"times": [0, 0.01, 0.005], "accelerations": [0, 1, 0]}, "fatigue_exponent": 5}),
                "/record/times/2",
                "must not decrease",
            ),
        ],
    )
    .await;
}

/// A constant-amplitude record: `cycles` full cycles between mean + amplitude and mean −
/// amplitude, MPa.
fn constant_amplitude(mean: f64, amplitude: f64, cycles: usize) -> Vec<String> {
    let mut v = Vec::with_capacity(2 * cycles + 1);
    for _ in 0..cycles {
        v.push(format!("{} MPa", mean + amplitude));
        v.push(format!("{} MPa", mean - amplitude));
    }
    v.push(format!("{} MPa", mean + amplitude));
    v
}

#[tokio::test]
async fn mean_stress_corrections_equal_their_closed_forms_on_a_constant_amplitude_record() {
    let app = spawn_app().await;
    let (sm, sa, n) = (150.0e6, 100.0e6, 50usize);
    let (k, s_ref, n_ref) = (5.0f64, 200.0e6, 1e6);
    let record = json!({"sample_rate": 100, "values": constant_amplitude(sm / 1e6, sa / 1e6, n)});
    let (su, sy, sf) = (600.0e6, 400.0e6, 900.0e6);
    let smax = sm + sa;
    for (correction, equivalent) in [
        (
            json!({"correction": "goodman", "ultimate_strength": "600 MPa"}),
            sa / (1.0 - sm / su),
        ),
        (
            json!({"correction": "gerber", "ultimate_strength": "600 MPa"}),
            sa / (1.0 - (sm / su).powi(2)),
        ),
        (
            json!({"correction": "soderberg", "yield_strength": "400 MPa"}),
            sa / (1.0 - sm / sy),
        ),
        (
            json!({"correction": "morrow", "fatigue_strength_coefficient": "900 MPa"}),
            sa / (1.0 - sm / sf),
        ),
        (json!({"correction": "swt"}), (smax * sa).sqrt()),
    ] {
        let a = app
            .post(
                "/v1/fatigue-damage",
                json!({"sn_curve": {"exponent": k, "reference_stress": "200 MPa", "reference_cycles": n_ref},
                       "record": record, "mean_stress": correction}),
            )
            .await;
        assert_eq!(a.status, 200, "{}", a.text);
        let b = &a.body;
        assert_eq!(b["mean_stress_correction"], correction["correction"]);
        // The rainflow count of this record: n cycles of range 2·Sa (in whole cycles and
        // half cycles of the residue), each counted at S_eq.
        let counts: f64 = numbers(&b["cycles"]["count"]).iter().sum();
        assert!((counts - n as f64).abs() < 1e-12, "{counts}");
        for e in numbers(&b["cycles"]["equivalent_amplitude"]) {
            assert!(
                (e / equivalent - 1.0).abs() < 1e-12,
                "{e} against {equivalent}"
            );
        }
        let want = n as f64 * (equivalent / s_ref).powf(k) / n_ref;
        assert_close(&b["damage"], want, 1e-9, &format!("{correction}"));
    }
    // Without a correction the same record counts its amplitude as it is.
    let plain = app
        .post(
            "/v1/fatigue-damage",
            json!({"sn_curve": {"exponent": k, "reference_stress": "200 MPa", "reference_cycles": n_ref},
                   "record": record}),
        )
        .await;
    assert_close(
        &plain.body["damage"],
        n as f64 * (sa / s_ref).powf(k) / n_ref,
        1e-9,
        "uncorrected",
    );
    assert!(plain.body["cycles"]["equivalent_amplitude"].is_null());
}

#[tokio::test]
async fn a_cycle_beyond_the_material_and_corrections_without_their_strength_are_refused() {
    let app = spawn_app().await;
    let sn = json!({"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6});
    let record = json!({"sample_rate": 100, "values": constant_amplitude(700.0, 100.0, 3)});
    let psd = json!({"frequencies": [10, 100], "values": ["1 MPa^2/Hz", "1 MPa^2/Hz"]});
    assert_each_refused(
        &app,
        "/v1/fatigue-damage",
        vec![
            (
                json!({"sn_curve": sn, "record": record,
                       "mean_stress": {"correction": "goodman", "ultimate_strength": "600 MPa"}}),
                "/mean_stress/ultimate_strength",
                "counted cycle 0 (mean 7e8 Pa, amplitude 1e8 Pa) has its mean at or beyond 6e8 Pa",
            ),
            (
                json!({"sn_curve": sn, "record": record, "mean_stress": {"correction": "goodman"}}),
                "/mean_stress/ultimate_strength",
                "required with goodman",
            ),
            (
                json!({"sn_curve": sn, "record": record,
                       "mean_stress": {"correction": "swt", "yield_strength": "400 MPa"}}),
                "/mean_stress/yield_strength",
                "swt does not take it",
            ),
            (
                json!({"sn_curve": sn, "psd": psd, "duration": "1 h",
                       "mean_stress": {"correction": "swt"}}),
                "/mean_stress",
                "give a stress record",
            ),
            (
                json!({"sn_curve": sn, "psd": psd, "duration": "1 h", "matrix": {}}),
                "/matrix",
                "give a stress record",
            ),
            (
                json!({"sn_curve": sn, "record": record, "matrix": {"range_bins": 0}}),
                "/matrix/range_bins",
                "must be from 1 to 1000, got 0",
            ),
        ],
    )
    .await;
}

#[tokio::test]
async fn the_rainflow_matrix_is_the_histogram_of_the_answers_own_cycles_over_its_edges() {
    let app = spawn_app().await;
    // A random-looking stress history: a sum of incommensurate sines.
    let values: Vec<f64> = (0..3000)
        .map(|i| {
            let t = i as f64 * 0.001;
            80e6 * (37.0 * t).sin()
                + 40e6 * (113.0 * t + 1.0).sin()
                + 25e6 * (311.0 * t).sin()
                + 20e6
        })
        .collect();
    let a = app
        .post(
            "/v1/fatigue-damage",
            json!({"sn_curve": {"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6},
                   "record": {"sample_rate": 1000, "values": values},
                   "matrix": {"range_bins": 7, "mean_bins": 5}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let b = &a.body;
    let m = &b["rainflow_matrix"];
    let (re, me) = (numbers(&m["range_edges"]), numbers(&m["mean_edges"]));
    assert_eq!((re.len(), me.len()), (8, 6));
    let (range, mean, count) = (
        numbers(&b["cycles"]["range"]),
        numbers(&b["cycles"]["mean"]),
        numbers(&b["cycles"]["count"]),
    );
    assert_eq!(re[0], 0.0);
    assert_eq!(re[7], range.iter().cloned().fold(0.0, f64::max));
    assert_eq!(me[0], mean.iter().cloned().fold(f64::INFINITY, f64::min));
    // The histogram, counted here by comparisons with the edges (numpy's rule).
    let bin = |edges: &[f64], v: f64| {
        let last = edges.len() - 2;
        (0..=last)
            .find(|&i| v >= edges[i] && (v < edges[i + 1] || i == last))
            .unwrap()
    };
    let mut want = vec![vec![0.0; 5]; 7];
    for i in 0..range.len() {
        want[bin(&re, range[i])][bin(&me, mean[i])] += count[i];
    }
    let got: Vec<Vec<f64>> = m["counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(got, want);
    let total: f64 = got.iter().flatten().sum();
    assert!((total - count.iter().sum::<f64>()).abs() < 1e-12);
}

/// H(r) = 1/√((1 − r²)² + (2ζr)²), written here from the textbook form.
fn transmissibility(r: f64, zeta: f64) -> f64 {
    1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
}

#[tokio::test]
async fn a_sine_environment_is_its_closed_form_and_a_sweep_its_integral() {
    let app = spawn_app().await;
    let g = 9.80665;
    let (zeta, b) = (0.05f64, 6.0f64);
    let band = json!({"from": 20, "to": 1000, "points": 9});
    // A 2 g sine at 80 Hz for 30 min.
    let a = app
        .post(
            "/v1/damage-spectrum",
            json!({"sine": {"frequency": 80, "amplitude": "2 g", "duration": "30 min"},
                   "natural_frequencies": band, "damping_ratio": zeta,
                   "fatigue_exponent": b}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    let fns = numbers(&a.body["fds"]["frequency_hz"]);
    assert_eq!(fns.len(), 9);
    assert_close(&a.body["duration_s"], 1800.0, 1e-15, "exposure");
    let damage = numbers(&a.body["fds"]["damage"]);
    let z = numbers(&a.body["ers"]["relative_displacement"]);
    for (i, fn_hz) in fns.iter().enumerate() {
        let wn = std::f64::consts::TAU * fn_hz;
        let want_z = 2.0 * g / (wn * wn) * transmissibility(80.0 / fn_hz, zeta);
        assert!(
            (z[i] / want_z - 1.0).abs() < 1e-12,
            "{fn_hz} Hz: z {}",
            z[i]
        );
        let want_d = 80.0 * 1800.0 * want_z.powf(b);
        assert!(
            (damage[i] / want_d - 1.0).abs() < 1e-12,
            "{fn_hz} Hz: D {}",
            damage[i]
        );
    }
    // A 1 g sweep from 5 Hz to 2 kHz at 1 octave a minute, twice: against Simpson's rule on
    // ∫ z(f)^b df with 2·10⁶ intervals over the band (and 2·10⁵ across each resonance).
    let s = app
        .post(
            "/v1/damage-spectrum",
            json!({"sine_sweep": {"from": 5, "to": 2000, "rate_octaves_per_min": 1,
                                  "amplitude": "1 g", "sweeps": 2},
                   "natural_frequencies": band, "damping_ratio": zeta,
                   "fatigue_exponent": b}),
        )
        .await;
    assert_eq!(s.status, 200, "{}", s.text);
    assert_eq!(numbers(&s.body["fds"]["frequency_hz"]), fns);
    let t = 2.0 * 60.0 * (2000.0f64 / 5.0).log2();
    assert_close(&s.body["duration_s"], t, 1e-12, "sweep exposure");
    let damage = numbers(&s.body["fds"]["damage"]);
    let zmax = numbers(&s.body["ers"]["relative_displacement"]);
    for (i, fn_hz) in fns.iter().enumerate() {
        let wn = std::f64::consts::TAU * fn_hz;
        let zf = |f: f64| g / (wn * wn) * transmissibility(f / fn_hz, zeta);
        let simpson = |a: f64, c: f64, n: usize| {
            let h = (c - a) / n as f64;
            let mut sum = zf(a).powf(b) + zf(c).powf(b);
            for k in 1..n {
                sum += zf(a + k as f64 * h).powf(b) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            sum * h / 3.0
        };
        let (lo, hi) = (fn_hz * 0.5, (fn_hz * 1.5).min(2000.0));
        let integral =
            simpson(5.0, lo, 200_000) + simpson(lo, hi, 200_000) + simpson(hi, 2000.0, 2_000_000);
        let want = 2.0 * 60.0 / (std::f64::consts::LN_2 * 1.0) * integral;
        assert!(
            (damage[i] / want - 1.0).abs() < 1e-9,
            "{fn_hz} Hz: {} against {want}",
            damage[i]
        );
        let rp = (1.0 - 2.0 * zeta * zeta).sqrt();
        let want_z = g / (wn * wn) * transmissibility(rp, zeta);
        assert!((zmax[i] / want_z - 1.0).abs() < 1e-12, "{fn_hz} Hz");
    }
    assert!(
        s.body["warnings"].as_array().unwrap().is_empty(),
        "{}",
        s.body["warnings"]
    );
}

#[tokio::test]
async fn a_sweep_too_fast_for_an_oscillator_says_so_and_sine_environments_refuse_what_they_do_not_take()
 {
    let app = spawn_app().await;
    // At 20 octaves a minute a 20 Hz oscillator, Q = 10, sees its half-power band for
    // 20·ln(1.05/0.95)·3/ln 2 ≈ 8.7 cycles.
    let fast = app
        .post(
            "/v1/damage-spectrum",
            json!({"sine_sweep": {"from": 5, "to": 500, "rate_octaves_per_min": 20, "amplitude": "1 g"},
                   "natural_frequencies": {"from": 20, "to": 200, "points": 2}, "fatigue_exponent": 6}),
        )
        .await;
    assert_eq!(fast.status, 200, "{}", fast.text);
    let w = fast.body["warnings"].to_string();
    assert!(
        w.contains("from 20 to 20 Hz") && w.contains("fewer than Q = 10"),
        "{w}"
    );
    assert_each_refused(
        &app,
        "/v1/damage-spectrum",
        vec![
            (
                json!({"sine_sweep": {"from": 500, "to": 50, "rate_octaves_per_min": 1, "amplitude": 1},
                       "fatigue_exponent": 6}),
                "/sine_sweep/to",
                "must be above from (500 Hz)",
            ),
            (
                json!({"sine": {"frequency": 50, "amplitude": 1, "duration": 10},
                       "duration": 100, "fatigue_exponent": 6}),
                "/duration",
                "leave duration out",
            ),
            (
                json!({"sine": {"frequency": 50, "amplitude": 1}, "fatigue_exponent": 6}),
                "/sine/duration",
                "required",
            ),
            (
                json!({"sine_sweep": {"from": 5, "to": 50, "amplitude": 1}, "fatigue_exponent": 6}),
                "/sine_sweep/rate_octaves_per_min",
                "required",
            ),
        ],
    )
    .await;
}
