//! From the lab bench: vibration severity and field balancing, through the socket.

use crate::helpers::{assert_close, spawn_app};
use serde_json::{Value, json};
use std::f64::consts::{SQRT_2, TAU};

#[tokio::test]
async fn a_reading_on_a_boundary_in_any_unit_belongs_to_the_higher_zone() {
    let app = spawn_app().await;
    let table = [
        (1, "rigid", [2.3, 4.5, 7.1]),
        (1, "flexible", [3.5, 7.1, 11.0]),
        (2, "rigid", [1.4, 2.8, 4.5]),
        (2, "flexible", [2.3, 4.5, 7.1]),
    ];
    for (group, foundation, bounds) in table {
        for (i, b) in bounds.iter().enumerate() {
            for reading in [
                json!(format!("{b} mm/s")),
                json!(b / 1000.0),
                json!(format!("{} m/s", b / 1000.0)),
            ] {
                let a = app
                    .post(
                        "/v1/vibration-severity",
                        json!({"velocity_rms": reading, "machine_group": group, "foundation": foundation}),
                    )
                    .await;
                assert_eq!(a.status, 200, "{}", a.text);
                let want = ["B", "C", "D"][i];
                assert_eq!(
                    a.body["zone"], want,
                    "{group} {foundation} {reading}: {}",
                    a.text
                );
                assert_eq!(a.body["boundaries_mm_s"]["a_b"], bounds[0]);
                assert_eq!(a.body["boundaries_mm_s"]["c_d"], bounds[2]);
                assert!(
                    a.body["standard"]
                        .as_str()
                        .unwrap()
                        .starts_with("ISO 10816-3:2009")
                );
                if want == "D" {
                    assert_eq!(a.body["margin_to_next_mm_s"], Value::Null);
                }
            }
            // Just below the boundary: the zone before it, and the margin to it.
            let a = app
                .post(
                    "/v1/vibration-severity",
                    json!({"velocity_rms": format!("{} mm/s", b - 0.01), "machine_group": group,
                           "foundation": foundation}),
                )
                .await;
            assert_eq!(a.body["zone"], ["A", "B", "C"][i], "{}", a.text);
            assert_close(&a.body["margin_to_next_mm_s"], 0.01, 1e-9, "margin");
        }
    }
}

#[tokio::test]
async fn peak_displacement_and_a_record_become_an_rms_velocity() {
    let app = spawn_app().await;
    let post = |body: Value| {
        let app = &app;
        async move { app.post("/v1/vibration-severity", body).await }
    };
    let a =
        post(json!({"velocity_peak": "4.5 mm/s", "machine_group": 2, "foundation": "rigid"})).await;
    assert_close(&a.body["velocity_rms_mm_s"], 4.5 / SQRT_2, 1e-15, "peak/√2");
    assert_eq!(a.body["zone"], "C");
    assert_eq!(a.body["reading"], "velocity_peak");
    // x_rms at 25 Hz whose velocity is 2.8 mm/s: on the B/C boundary of group 2, rigid.
    let x = 2.8e-3 / (TAU * 25.0);
    let a = post(
        json!({"displacement_rms": x, "frequency": "1500 rpm", "machine_group": 2,
                        "foundation": "rigid"}),
    )
    .await;
    assert_close(&a.body["velocity_rms_mm_s"], 2.8, 1e-12, "2πf·x");
    assert_eq!(a.body["zone"], "C", "{}", a.text);
    let a = post(
        json!({"displacement_peak_to_peak": "2 mil", "frequency": 60, "machine_group": 1,
                        "foundation": "flexible"}),
    )
    .await;
    let v = TAU * 60.0 * 2.0 * 25.4e-6 / (2.0 * SQRT_2) * 1000.0;
    assert_close(&a.body["velocity_rms_mm_s"], v, 1e-12, "pp");
    // A triangle wave of 6 mm/s peak on a 1 mm/s offset: rms 6/√3 (the offset removed).
    let a = post(json!({"record": {"times": [0, 0.005, 0.01, 0.015, 0.02],
                                   "velocities": ["1 mm/s", "7 mm/s", "1 mm/s", "-5 mm/s", "1 mm/s"]},
                        "machine_group": 2, "foundation": "flexible"}))
    .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(
        &a.body["velocity_rms_mm_s"],
        6.0 / 3f64.sqrt(),
        1e-12,
        "record",
    );
    assert_eq!(a.body["zone"], "B");
    assert!(a.body["meaning"].as_str().unwrap().contains("long-term"));
    // As a GET, and in a batch.
    let g = app
        .get("/v1/vibration-severity?velocity_rms=3.2%20mm%2Fs&machine_group=2&foundation=rigid")
        .await;
    assert_eq!(g.body["zone"], "C", "{}", g.text);
    let b = app
        .post(
            "/v1/batch",
            json!({"items": [{"analysis": "vibration-severity",
                              "input": {"velocity_rms": 0.012, "machine_group": 1, "foundation": "rigid"}}]}),
        )
        .await;
    assert_eq!(b.body["results"][0]["body"]["zone"], "D", "{}", b.text);
}

#[tokio::test]
async fn bad_severity_requests_are_refused_field_by_field() {
    let app = spawn_app().await;
    let ok = json!({"machine_group": 2, "foundation": "rigid"});
    let with = |extra: Value| {
        let mut body = ok.clone();
        for (k, v) in extra.as_object().unwrap() {
            body[k] = v.clone();
        }
        body
    };
    let cases = [
        (ok.clone(), "", "give one of"),
        (
            with(json!({"velocity_rms": 1, "velocity_peak": 2})),
            "/velocity_peak",
            "only one",
        ),
        (
            with(json!({"velocity_rms": "-1 mm/s"})),
            "/velocity_rms",
            "negative",
        ),
        (
            with(json!({"velocity_rms": "1 mm"})),
            "/velocity_rms",
            "velocity",
        ),
        (
            with(json!({"displacement_rms": "10 um"})),
            "/frequency",
            "required",
        ),
        (
            with(json!({"velocity_rms": 0.001, "frequency": 25})),
            "/frequency",
            "applies with a displacement",
        ),
        (
            with(json!({"velocity_rms": 0.001, "machine_group": 3})),
            "/machine_group",
            "1 to 2",
        ),
        (
            with(json!({"velocity_rms": 0.001, "foundation": "stiff"})),
            "/foundation",
            "rigid",
        ),
        (
            json!({"velocity_rms": 0.001, "foundation": "rigid"}),
            "/machine_group",
            "required",
        ),
        (
            with(json!({"record": {"times": [0], "velocities": [1]}})),
            "/record/times",
            "at least two",
        ),
        (
            with(json!({"record": {"times": [0, 1, 0.5], "velocities": [1, 2, 3]}})),
            "/record/times/2",
            "must not decrease",
        ),
        (
            with(json!({"record": {"times": [0, 1], "velocities": [1, "NaN mm/s"]}})),
            "/record/velocities/1",
            "velocity",
        ),
    ];
    crate::helpers::assert_each_refused(&app, "/v1/vibration-severity", cases.to_vec()).await;
}

/// (amplitude, phase lag) of a reading phasor; a mass phasor from (kg, degrees with rotation).
fn lag(re: f64, im: f64) -> (f64, f64) {
    (re.hypot(im), (-im.atan2(re)).to_degrees().rem_euclid(360.0))
}
fn mul((a, b): (f64, f64), (c, d): (f64, f64)) -> (f64, f64) {
    (a * c - b * d, a * d + b * c)
}
fn at(m: f64, deg: f64) -> (f64, f64) {
    (m * deg.to_radians().cos(), m * deg.to_radians().sin())
}
fn add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 + b.0, a.1 + b.1)
}
fn reading(z: (f64, f64), unit_factor: f64, unit: &str) -> Value {
    let (amplitude, phase) = lag(z.0, z.1);
    json!({"amplitude": format!("{} {unit}", amplitude / unit_factor), "phase": phase})
}

/// A rotor with a known unbalance of 18 g at 212° (at 150 mm), an influence coefficient of
/// 0.22 (mm/s)/g lagging 75°: from the readings alone, the correction is 18 g at 32°.
#[tokio::test]
async fn one_plane_balancing_recovers_a_known_unbalance() {
    let app = spawn_app().await;
    let h = at(0.22e-3 / 1e-3, -75.0); // (m/s)/kg, lagging 75°
    let u0 = at(0.018, 212.0);
    let trial = at(0.025, 0.0);
    let r0 = mul(h, u0);
    let r1 = mul(h, add(u0, trial));
    let a = app
        .post(
            "/v1/field-balancing",
            json!({"initial": reading(r0, 1e-3, "mm/s"),
                   "trial": {"mass": "25 g", "angle": 0, "radius": "150 mm"},
                   "with_trial": reading(r1, 1e-3, "mm/s"),
                   "correction_radius": "100 mm", "positions": 12,
                   "rotor_mass": "300 kg", "frequency": "1480 rpm", "balance_grade": "G6.3"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["reading_unit"], "m/s");
    let h_out = &a.body["influence_coefficients"];
    assert_close(&h_out["amplitude_per_kg"], 0.22, 1e-9, "|H|");
    assert_close(&h_out["phase_deg"], 75.0, 1e-9, "H lag");
    let c = &a.body["corrections"][0];
    // 18 g at 150 mm is 27 g at 100 mm; opposite the unbalance.
    assert_close(&c["mass"], 0.027, 1e-9, "correction mass");
    assert_close(&c["angle_deg"], 32.0, 1e-9, "correction angle");
    assert_close(&c["unbalance"], 0.0027, 1e-9, "kg·m");
    // Split onto positions every 30°: 30° and 60°, adding up to the correction.
    let split = c["split"].as_array().unwrap();
    assert_eq!(
        (split[0]["position"].as_u64(), split[1]["position"].as_u64()),
        (Some(1), Some(2))
    );
    let sum = add(
        at(
            split[0]["mass"].as_f64().unwrap(),
            split[0]["angle_deg"].as_f64().unwrap(),
        ),
        at(
            split[1]["mass"].as_f64().unwrap(),
            split[1]["angle_deg"].as_f64().unwrap(),
        ),
    );
    let want = at(0.027, 32.0);
    assert!(
        (sum.0 - want.0).abs() < 1e-12 && (sum.1 - want.1).abs() < 1e-12,
        "{sum:?}"
    );
    let effect = (mul(h, trial).0.hypot(mul(h, trial).1)) / r0.0.hypot(r0.1);
    assert_close(&a.body["trial_effect_ratio"], effect, 1e-9, "effect");
    assert_eq!(a.body["condition_number"], Value::Null);
    // G6.3, 300 kg at 1480 rpm: U_per = 6.3e-3·300/Ω kg·m.
    let g = &a.body["grade_check"];
    let omega = 1480.0 / 60.0 * TAU;
    assert_close(
        &g["permissible_unbalance"],
        6.3e-3 * 300.0 / omega,
        1e-12,
        "U_per",
    );
    assert_close(&g["unbalance_found"], 0.0027, 1e-9, "U found");
    assert_close(
        &g["ratio"],
        0.0027 / (6.3e-3 * 300.0 / omega),
        1e-9,
        "ratio",
    );
    assert_eq!(g["within_grade"], true, "{g}");
}

#[tokio::test]
async fn two_plane_balancing_recovers_two_known_unbalances() {
    let app = spawn_app().await;
    // Influence coefficients in µm per kg (rows: sensors, columns: planes).
    let h = [
        [at(4000.0, -20.0), at(1500.0, -200.0)],
        [at(1200.0, -80.0), at(3500.0, -310.0)],
    ];
    let u = [at(0.02, 45.0), at(0.012, 250.0)];
    let apply = |u: [(f64, f64); 2]| {
        [
            add(mul(h[0][0], u[0]), mul(h[0][1], u[1])),
            add(mul(h[1][0], u[0]), mul(h[1][1], u[1])),
        ]
    };
    let trials = [at(0.01, 0.0), at(0.01, 90.0)];
    let r0 = apply(u);
    let r1 = apply([add(u[0], trials[0]), u[1]]);
    let r2 = apply([u[0], add(u[1], trials[1])]);
    let rd = |z| reading(z, 1.0, "um");
    let a = app
        .post(
            "/v1/field-balancing",
            json!({"planes": 2, "initial": [rd(r0[0]), rd(r0[1])],
                   "trials": [{"mass": "10 g", "angle": 0}, {"mass": "10 g", "angle": 90}],
                   "with_trial": [[rd(r1[0]), rd(r1[1])], [rd(r2[0]), rd(r2[1])]]}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["reading_unit"], "m");
    for (plane, (m, angle)) in [(0.02, 225.0), (0.012, 70.0)].into_iter().enumerate() {
        let c = &a.body["corrections"][plane];
        assert_eq!(c["plane"], plane as u64 + 1);
        assert_close(&c["mass"], m, 1e-9, "mass");
        assert_close(&c["angle_deg"], angle, 1e-9, "angle");
        assert_eq!(c["unbalance"], Value::Null, "no radius given");
    }
    let k = &a.body["influence_coefficients"];
    assert_close(
        &k[1][0]["amplitude_per_kg"],
        1200.0e-6,
        1e-9,
        "sensor 2 ← plane 1",
    );
    assert_close(&k[1][0]["phase_deg"], 80.0, 1e-9, "its lag");
    assert!(a.body["condition_number"].as_f64().unwrap() < 10.0);
}

#[tokio::test]
async fn bad_balancing_runs_are_refused_and_say_why() {
    let app = spawn_app().await;
    let one = |initial: Value, with_trial: Value| json!({"initial": initial, "trial": {"mass": "20 g", "angle": 0}, "with_trial": with_trial});
    let r = |a: f64, p: f64| json!({"amplitude": a, "phase": p});
    let same = [[r(5.0, 20.0), r(3.0, 50.0)], [r(5.0, 20.0), r(3.0, 50.0)]];
    let cases = [
        (
            one(r(0.0, 10.0), r(1.0, 20.0)),
            "/initial/amplitude",
            "greater than 0",
        ),
        (
            one(r(5.0, 40.0), r(5.01, 40.1)),
            "/with_trial",
            "heavier trial",
        ),
        (
            one(
                json!({"amplitude": "5 mm/s", "phase": 40}),
                json!({"amplitude": "3 um", "phase": 90}),
            ),
            "/with_trial/amplitude",
            "one quantity",
        ),
        (
            one(json!({"amplitude": "5 N", "phase": 40}), r(3.0, 90.0)),
            "/initial/amplitude",
            "displacement, velocity or acceleration",
        ),
        (
            json!({"planes": 2, "initial": r(5.0, 10.0), "trials": [], "with_trial": []}),
            "/initial",
            "array of 2",
        ),
        (
            json!({"planes": 2, "initial": [r(5.0, 10.0), r(4.0, 30.0)],
                "trials": [{"mass": 0.01, "angle": 0}, {"mass": 0.01, "angle": 0}],
                "with_trial": [[r(4.0, 40.0), r(3.5, 80.0)], [r(4.0, 40.0), r(3.5, 80.0)]]}),
            "/with_trial",
            "ill-conditioned",
        ),
        (
            json!({"planes": 2, "initial": [r(5.0, 10.0), r(4.0, 30.0)],
                "trials": [{"mass": 0.01, "angle": 0}, {"mass": 0.01, "angle": 90}],
                "with_trial": same}),
            "/with_trial",
            "ill-conditioned",
        ),
        (
            json!({"initial": r(5.0, 10.0), "trials": [], "trial": {"mass": 0.01, "angle": 0}, "with_trial": r(3.0, 1.0)}),
            "/trials",
            "planes: 2",
        ),
        (
            json!({"initial": r(5.0, 10.0), "trial": {"mass": 0.01, "angle": 0}, "with_trial": r(3.0, 1.0),
                "balance_grade": "G6.3", "rotor_mass": 100, "frequency": 25}),
            "/trial/radius",
            "required",
        ),
        (
            json!({"initial": r(5.0, 10.0), "trial": {"mass": 0.01, "angle": 0}, "with_trial": r(3.0, 1.0),
                "positions": 2}),
            "/positions",
            "3 to 3600",
        ),
    ];
    crate::helpers::assert_each_refused(&app, "/v1/field-balancing", cases.to_vec()).await;
}

/// A ring-down drawn by the service's own exact free response, sent back to be identified: as
/// JSON, and as the CSV a logger would export (in ms and mm); fn and ζ recovered to 1e-9.
#[tokio::test]
async fn identify_recovers_a_free_decay_the_service_drew_as_json_and_as_csv() {
    let app = spawn_app().await;
    let (fn_hz, zeta) = (7.0, 0.02);
    let drawn = app
        .post(
            "/v1/free-response",
            json!({"system": {"natural_frequency": fn_hz, "damping_ratio": zeta},
                   "initial": {"displacement": "2 mm", "velocity": "10 mm/s"},
                   "samples": {"points": 400, "duration": 1}}),
        )
        .await;
    assert_eq!(drawn.status, 200, "{}", drawn.text);
    let t = crate::helpers::numbers(&drawn.body["series"]["time_s"]);
    let x = crate::helpers::numbers(&drawn.body["series"]["velocity"]);
    let a = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "free_decay", "times": t, "values": x}, "mass": "3 kg"}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_close(&a.body["natural_frequency_hz"], fn_hz, 1e-9, "fn");
    assert_close(&a.body["damping_ratio"], zeta, 1e-9, "ζ");
    assert_eq!(a.body["method"], "free_decay_fit");
    let k = 3.0 * (TAU * fn_hz).powi(2);
    assert_close(&a.body["system"]["stiffness"], k, 1e-9, "k");
    assert_close(
        &a.body["system"]["damping"],
        2.0 * zeta * (k * 3.0).sqrt(),
        1e-9,
        "c",
    );
    assert!(a.body["fit"]["r_squared"].as_f64().unwrap() > 1.0 - 1e-15);
    // The same record as CSV, in ms and mm/s, the mass in the query.
    let mut csv = String::from("# exported by a logger\ntime [ms],velocity (mm/s)\n");
    for (ti, xi) in t.iter().zip(&x) {
        csv.push_str(&format!("{},{}\n", ti * 1e3, xi * 1e3));
    }
    let c = app
        .post_raw(
            "/v1/identify?mass=3%20kg",
            Some("text/csv"),
            csv.clone().into_bytes(),
        )
        .await;
    assert_eq!(c.status, 200, "{}", c.text);
    assert_close(&c.body["natural_frequency_hz"], fn_hz, 1e-9, "fn from CSV");
    assert_close(&c.body["damping_ratio"], zeta, 1e-9, "ζ from CSV");
    // Its fit as CSV and SVG.
    let svg = app
        .post_raw(
            "/v1/identify?format=svg",
            Some("text/csv"),
            csv.clone().into_bytes(),
        )
        .await;
    assert_eq!(svg.status, 200, "{}", svg.text);
    assert!(svg.text.contains("measured") && svg.text.contains("fitted"));
    // The measured points as markers (one per sample of the 400, and the legend's), the fit
    // as a line over them.
    let markers = svg.text.matches("<circle").count();
    assert!(
        (400..=402).contains(&markers),
        "{markers} markers for 400 samples"
    );
    let table = app
        .post_raw(
            "/v1/identify?format=csv",
            Some("text/csv"),
            csv.into_bytes(),
        )
        .await;
    assert_eq!(
        table.text.lines().next(),
        Some("time_s,measured,fitted,residual")
    );
    assert_eq!(table.text.lines().count(), 401);
}

/// A frequency response drawn by the service's forced-response sweep (amplitude and phase
/// lag): its fn and ζ, with and without the phases.
#[tokio::test]
async fn identify_recovers_a_frequency_response_the_service_drew() {
    let app = spawn_app().await;
    let (m, k, zeta): (f64, f64, f64) = (2.0, 5000.0, 0.03);
    let drawn = app
        .post(
            "/v1/forced-response",
            json!({"system": {"mass": m, "stiffness": k, "damping_ratio": zeta},
                   "force": {"amplitude": 10, "frequency": 5},
                   "sweep": {"from": 3, "to": 15, "points": 241}}),
        )
        .await;
    let f = &drawn.body["sweep"]["frequency_hz"];
    let amp = &drawn.body["sweep"]["amplitude"];
    let lag = &drawn.body["sweep"]["phase_lag_deg"];
    let fn_hz = (k / m).sqrt() / TAU;
    for (record, method) in [
        (
            json!({"type": "frequency_response", "frequencies": f, "amplitudes": amp, "phases": lag}),
            "complex",
        ),
        (
            json!({"type": "frequency_response", "frequencies": f, "amplitudes": amp}),
            "amplitudes",
        ),
    ] {
        let a = app.post("/v1/identify", json!({"record": record})).await;
        assert_eq!(a.status, 200, "{}", a.text);
        assert_eq!(a.body["method"], "frequency_response_fit");
        assert!(a.body["method_reason"].as_str().unwrap().contains(method));
        assert_close(&a.body["natural_frequency_hz"], fn_hz, 1e-9, "fn");
        assert_close(&a.body["damping_ratio"], zeta, 1e-9, "ζ");
        let half = &a.body["half_power"];
        assert!(
            (half["damping_ratio"].as_f64().unwrap() - zeta).abs() < 0.003,
            "{half}"
        );
    }
}

#[tokio::test]
async fn bad_records_are_refused_with_their_line_and_column() {
    let app = spawn_app().await;
    let times: Vec<f64> = (0..40).map(|i| i as f64 * 0.01).collect();
    let slow: Vec<f64> = times
        .iter()
        .map(|t| (-t).exp() * (TAU * 1.0 * t).cos())
        .collect();
    let cases = [
        (
            json!({"record": {"type": "free_decay", "times": times, "values": slow}}),
            "/record/times",
            "two cycles",
        ),
        (
            json!({"record": {"type": "free_decay", "times": [0, 1, 2, 3, 2.5, 5, 6, 7], "values": [1, 0, -1, 0, 1, 0, -1, 0]}}),
            "/record/times/4",
            "must not decrease",
        ),
        (
            json!({"record": {"type": "free_decay", "times": [0, 1, 2, 3, 3, 5, 6, 7], "values": [1, 0, -1, 0, 1, 0, -1, 0]}}),
            "/record/times/4",
            "must increase",
        ),
        (
            json!({"record": {"type": "free_decay", "times": [0, 1, 2], "values": [1, 0, -1]}}),
            "/record/times",
            "at least 8",
        ),
        (
            json!({"record": {"type": "ring_down", "times": [0], "values": [1]}}),
            "/record/type",
            "free_decay",
        ),
        (
            json!({"record": {"type": "free_decay", "times": [0, 1], "values": [1, 2], "phases": [1, 2]}}),
            "/record/phases",
            "does not apply",
        ),
        (
            json!({"record": {"type": "frequency_response", "frequencies": [1, 2, 3, 4, 5, 6, 7, 8], "amplitudes": [0, 0, 0, 0, 0, 0, 0, 0]}}),
            "/record",
            "no amplitude is greater than 0",
        ),
        (
            json!({"record": {"type": "free_decay", "times": [0, 1, 2, 3, 4, 5, 6, 7], "values": [1, 0, -1, 0, 1, 0, -1, 0]}, "mass": -1}),
            "/mass",
            "greater than 0",
        ),
    ];
    crate::helpers::assert_each_refused(&app, "/v1/identify", cases.to_vec()).await;
    let csv_cases = [
        ("time;x\n0;1\n", "", "semicolons"),
        ("0,1\n1,2\n", "", "header"),
        (
            "speed,x\n0,1\n",
            "/record",
            "time (a free decay) or frequency",
        ),
        (
            "time,x\n0,1\n0.1,NaN\n",
            "/record/values/1",
            "line 3, column 2",
        ),
        ("time,x\n0,1\n0.1,2,3\n", "", "line 3: 3 cells"),
        ("time,x,y\n0,1,2\n", "/record", "2 columns"),
        ("", "", "empty"),
    ];
    for (body, pointer, words) in csv_cases {
        let a = app
            .post_raw(
                "/v1/identify",
                Some("text/csv; charset=utf-8"),
                body.as_bytes().to_vec(),
            )
            .await;
        a.assert_problem(422);
        let errors = a.field_errors();
        assert!(
            errors
                .iter()
                .any(|(p, d)| p == pointer && d.contains(words)),
            "{body:?}: want {pointer} ({words}), got {errors:?}"
        );
    }
    // CSV where the analysis takes JSON only; and the media types the identify route names.
    let a = app
        .post_raw(
            "/v1/free-response",
            Some("text/csv"),
            b"time,x\n0,1\n".to_vec(),
        )
        .await;
    a.assert_problem(415);
    let a = app
        .post_raw(
            "/v1/identify",
            Some("text/plain"),
            b"time,x\n0,1\n".to_vec(),
        )
        .await;
    a.assert_problem(415);
    assert!(
        a.body["detail"].as_str().unwrap().contains("text/csv"),
        "{}",
        a.text
    );
}

/// At the ends of the doubles and with shapes that fit nothing: answered or refused at once,
/// never a number that is not one (a record of ±1e308 once came back as zone A, its square
/// overflowing to NaN and clamped to 0).
#[tokio::test]
async fn extreme_records_and_readings_are_answered_or_refused_never_wrong() {
    let app = spawn_app().await;
    let flat = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "frequency_response", "frequencies": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10],
                              "amplitudes": [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]}}),
        )
        .await;
    flat.assert_problem(422);
    assert!(flat.text.contains("resonance"), "{}", flat.text);
    let huge = app
        .post(
            "/v1/vibration-severity",
            json!({"record": {"times": [0, 5e-324], "velocities": [1e308, -1e308]},
                   "machine_group": 1, "foundation": "rigid"}),
        )
        .await;
    huge.assert_problem(422);
    let alternating: Vec<f64> = (0..20)
        .map(|i| if i % 2 == 0 { 1e308 } else { -1e308 })
        .collect();
    let cases = [
        (
            "identify",
            json!({"record": {"type": "free_decay", "times": (0..20).collect::<Vec<_>>(), "values": alternating}}),
        ),
        (
            "identify",
            json!({"record": {"type": "free_decay", "times": (0..20).map(|i| i as f64 * 1e-300).collect::<Vec<_>>(),
                                       "values": (0..20).map(|i| (i as f64).cos()).collect::<Vec<_>>()}}),
        ),
        (
            "identify",
            json!({"record": {"type": "frequency_response", "frequencies": (1..=10).map(|i| i as f64 * 1e300).collect::<Vec<_>>(),
                                       "amplitudes": [1, 2, 1e308, 2, 1, 1, 1, 1, 1, 1], "phases": vec![1e300; 10]}}),
        ),
        (
            "field-balancing",
            json!({"initial": {"amplitude": 1e308, "phase": 1e308}, "trial": {"mass": 1e-300, "angle": 0},
                                   "with_trial": {"amplitude": 5e-324, "phase": -1e308}}),
        ),
        (
            "vibration-severity",
            json!({"displacement_rms": 1e308, "frequency": 1e300, "machine_group": 1, "foundation": "rigid"}),
        ),
    ];
    for (analysis, body) in cases {
        let a = app.post(&format!("/v1/{analysis}"), body.clone()).await;
        assert!(a.status.as_u16() < 500, "{analysis} {body}: {}", a.text);
        // Valid JSON (no NaN or infinity can be in it), and no zone of a number that was not one.
        assert!(a.body.is_object(), "{analysis}: {}", a.text);
    }
}

/// A record that crosses its mean at every sample (30,000 times): the start of the fit looks at
/// each sample once, not once per crossing (which was 9e8 steps, minutes in a debug build).
#[tokio::test]
async fn a_record_of_many_crossings_is_fitted_at_once() {
    let app = spawn_app().await;
    let n = 30_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-4).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 } * (1.0 + 1e-3 * (i as f64).sin()))
        .collect();
    let started = std::time::Instant::now();
    let a = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "free_decay", "times": t, "values": y}}),
        )
        .await;
    assert!(a.status.as_u16() < 500, "{}", a.text);
    assert!(started.elapsed().as_secs() < 20, "{:?}", started.elapsed());
}
