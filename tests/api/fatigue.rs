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
                json!({"sn_curve": sn, "record": {"sample_rate": 100, "values": [1, 2, 3]}}),
                "/record/values",
                "at least 16",
            ),
            (
                json!({"sn_curve": sn, "record": {"sample_rate": 100, "values": vec![1e6; 16]}}),
                "/record",
                "is constant",
            ),
            (
                json!({"sn_curve": {"exponent": 50, "reference_stress": "1 Pa", "reference_cycles": 1e6},
                       "psd": {"frequencies": [10, 100], "values": ["1e6 MPa^2/Hz", "1e6 MPa^2/Hz"]},
                       "duration": 1e9}),
                "/sn_curve/reference_stress",
                "beyond doubles",
            ),
        ],
    )
    .await;
}
