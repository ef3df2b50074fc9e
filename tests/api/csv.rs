//! CSV answers (`Accept: text/csv`) through the socket.

use crate::helpers::{Answer, TestApp, spawn_app};
use serde_json::{Value, json};

async fn post_csv(app: &TestApp, path: &str, body: Value) -> Answer {
    let response = app
        .client
        .post(format!("{}{path}", app.base))
        .header("accept", "text/csv")
        .json(&body)
        .send()
        .await
        .expect("sent");
    TestApp::read(response).await
}

fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[tokio::test]
async fn a_free_response_series_comes_as_csv_with_units_in_the_header() {
    let app = spawn_app().await;
    for points in [11, 30_001] {
        let a = post_csv(&app, "/v1/free-response", json!({"system": {"natural_frequency": 3},
                          "initial": {"displacement": 0.002}, "samples": {"duration": 2, "points": points}})).await;
        assert_eq!(a.status, 200);
        assert_eq!(a.content_type(), "text/csv; charset=utf-8");
        let r = rows(&a.text);
        assert_eq!(
            r[0],
            [
                "time_s",
                "displacement_m",
                "velocity_m_s",
                "acceleration_m_s2"
            ]
        );
        assert_eq!(r.len(), points + 1, "a header and one row per sample");
        let (t, x): (f64, f64) = (r[points][0].parse().unwrap(), r[points][1].parse().unwrap());
        assert_eq!(t, 2.0);
        assert!((x - 0.002 * (6.0 * std::f64::consts::PI * 2.0).cos()).abs() < 1e-15);
    }
    // JSON stays the default, and wins when preferred.
    let json = app
        .post(
            "/v1/free-response",
            json!({"system": {"natural_frequency": 3}}),
        )
        .await;
    assert_eq!(json.content_type(), "application/json");
}

#[tokio::test]
async fn sweeps_and_root_loci_come_as_csv_with_empty_cells_for_null() {
    let app = spawn_app().await;
    let forced = post_csv(
        &app,
        "/v1/forced-response",
        json!({"system": {"natural_frequency": 2},
                          "force": {"amplitude": 1}, "sweep": {"from": 1, "to": 3, "points": 3}}),
    )
    .await;
    let r = rows(&forced.text);
    assert_eq!(
        r[0],
        [
            "frequency_hz",
            "frequency_ratio",
            "amplification",
            "amplitude_m",
            "phase_lag_deg"
        ]
    );
    assert_eq!(r.len(), 4);
    assert_eq!(
        r[2][2], "",
        "undamped at r = 1: no steady state, an empty cell"
    );
    assert_eq!(r[1][3], "", "no stiffness: no amplitude");
    let base = post_csv(&app, "/v1/base-excitation", json!({"system": {"natural_frequency": 2, "damping_ratio": 0.1},
                        "base": {"amplitude": "1 mm", "frequency": 1}, "sweep": {"from": 1, "to": 3, "points": 5}})).await;
    assert_eq!(rows(&base.text)[0][2], "transmissibility");
    let imbalance = post_csv(&app, "/v1/rotating-imbalance", json!({"system": {"mass": 50, "stiffness": "2e6 N/m", "damping_ratio": 0.05},
                             "imbalance": {"unbalance": "500 g*mm"}, "sweep": {"from": "600 rpm", "to": "6000 rpm", "points": 4}})).await;
    assert_eq!(rows(&imbalance.text)[1][1], "600.0");
    let locus = post_csv(
        &app,
        "/v1/root-locus",
        json!({"polynomial": {"m": 3, "c": 0, "k": 27},
                         "vary": {"parameter": "damping", "from": 0, "to": 36, "points": 3}}),
    )
    .await;
    let r = rows(&locus.text);
    assert_eq!(
        r[0],
        [
            "c",
            "root1_re_1_s",
            "root1_im_rad_s",
            "root2_re_1_s",
            "root2_im_rad_s",
            "stability",
            "motion"
        ]
    );
    assert_eq!(
        r[1],
        [
            "0.0",
            "0.0",
            "3.0",
            "0.0",
            "-3.0",
            "marginally_stable",
            "steady_oscillation"
        ]
    );
}

#[tokio::test]
async fn a_transient_comes_as_csv_with_its_force_column() {
    let app = spawn_app().await;
    let a = post_csv(&app, "/v1/transient-response", json!({"system": {"mass": 1, "stiffness": 100},
                     "excitation": {"type": "step", "force": 5}, "samples": {"duration": 1, "points": 5}})).await;
    let r = rows(&a.text);
    assert_eq!(r[0].last().map(String::as_str), Some("force_n"));
    assert_eq!(r.len(), 6);
    assert_eq!(r[1][4], "5.0");
}

#[tokio::test]
async fn csv_of_an_answer_without_a_table_is_406_problem() {
    let app = spawn_app().await;
    let a = post_csv(
        &app,
        "/v1/forced-response",
        json!({"system": {"natural_frequency": 2},
                     "force": {"amplitude": 1, "frequency": 1}}),
    )
    .await;
    a.assert_problem(406);
    assert!(a.text.contains("no sweep"), "{}", a.text);
}

/// The Arrow IPC answer of a series: read back with arrow-ipc, bit for bit the CSV's columns
/// (parsed by Rust's correctly rounded `f64::from_str`; serde_json's default parser may be one
/// ulp off, and `scripts/arrow-check.py` compares with the JSON through Python's), units in the
/// fields' metadata, the scalars in the schema's; negotiated by `Accept` as by `format`;
/// refused (406) for an analysis with no table. Both a small answer (written whole) and one
/// past the heavy threshold (streamed as it is encoded, in record batches, the columns' values
/// sent without a copy), in one batch and in several.
#[tokio::test]
async fn a_series_as_an_arrow_stream_is_its_json() {
    let app = crate::helpers::spawn_app().await;
    // 150,001 rows: three record batches, the last one short (its buffers padded).
    for points in [1001, 30_001, 150_001] {
        arrow_matches_csv(&app, points).await;
    }
    let none = app
        .get("/v1/damping-conversions?damping_ratio=0.05&format=arrow")
        .await;
    none.assert_problem(406);
}

/// A motion near the top of the range of a double (which the a-priori bound could not bound,
/// and which was sampled whole and checked) cannot be asked for any more: its initial
/// displacement is refused at the field, by the one range rule, in every format alike. The
/// largest motion that can be asked for is answered as it is sent, its Arrow answer its CSV's.
#[tokio::test]
async fn an_arrow_series_near_the_range_of_a_double_is_refused_at_the_field_alike() {
    use arrow_array::Float64Array;
    let app = crate::helpers::spawn_app().await;
    let query = |x0: &str| {
        format!(
            "/v1/free-response?system.natural_frequency=3&system.damping_ratio=0.02\
             &initial.displacement={x0}&samples.points=30001"
        )
    };
    // ẍ reaches about 3.6e102, far inside the range: bounded and sampled as it is sent.
    let near = query("1e100");
    let csv = app.get(&format!("{near}&format=csv")).await;
    assert_eq!(csv.status, 200, "{}", csv.text);
    let want: Vec<f64> = csv
        .text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    let arrow = app
        .client
        .get(format!("{}{near}&format=arrow", app.base))
        .send()
        .await
        .unwrap();
    assert_eq!(arrow.status(), 200);
    let bytes = arrow.bytes().await.unwrap();
    let reader =
        arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(bytes.to_vec()), None)
            .unwrap();
    let got: Vec<f64> = reader
        .flat_map(|b| {
            let b = b.unwrap();
            let c = b.column_by_name("acceleration_m_s2").unwrap().clone();
            c.as_any()
                .downcast_ref::<Float64Array>()
                .unwrap()
                .values()
                .to_vec()
        })
        .collect();
    assert_eq!(got, want);
    assert!(got.iter().any(|a| a.abs() > 1e102));
    // Past the range: refused at the field before any work, whatever the format.
    for x0 in ["1e300", "1e306"] {
        let over = query(x0);
        let json = app.get(&over).await;
        json.assert_problem(422);
        assert_eq!(json.field_errors()[0].0, "/initial/displacement");
        for format in ["arrow", "csv", "svg"] {
            let other = app.get(&format!("{over}&format={format}")).await;
            other.assert_problem(422);
            assert_eq!(other.body["errors"], json.body["errors"], "{format}");
        }
    }
}

async fn arrow_matches_csv(app: &crate::helpers::TestApp, points: usize) {
    use arrow_array::Float64Array;
    let query = format!(
        "/v1/free-response?system.natural_frequency=3&system.damping_ratio=0.02&initial.displacement=0.004&samples.points={points}"
    );
    let query = query.as_str();
    let json = app.get(query).await;
    let csv = app.get(&format!("{query}&format=csv")).await;
    let rows: Vec<Vec<f64>> = csv
        .text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    for response in [
        app.client
            .get(format!("{}{query}&format=arrow", app.base))
            .send()
            .await
            .unwrap(),
        app.client
            .get(format!("{}{query}", app.base))
            .header("accept", "application/vnd.apache.arrow.stream")
            .send()
            .await
            .unwrap(),
    ] {
        assert_eq!(response.status(), 200);
        assert_eq!(
            response.headers()["content-type"],
            "application/vnd.apache.arrow.stream"
        );
        let bytes = response.bytes().await.unwrap();
        let reader =
            arrow_ipc::reader::StreamReader::try_new(std::io::Cursor::new(bytes.to_vec()), None)
                .unwrap();
        let schema = reader.schema();
        let batches: Vec<_> = reader.map(|b| b.unwrap()).collect();
        // Streamed answers (from the heavy threshold, 20,000 rows) come in batches of 65,536.
        let expected_batches = if points < 20_000 {
            1
        } else {
            points.div_ceil(65_536)
        };
        assert_eq!(batches.len(), expected_batches);
        assert_eq!(batches.iter().map(|b| b.num_rows()).sum::<usize>(), points);
        for (j, (column, unit)) in [
            ("time_s", "s"),
            ("displacement_m", "m"),
            ("velocity_m_s", "m/s"),
            ("acceleration_m_s2", "m/s²"),
        ]
        .into_iter()
        .enumerate()
        {
            let values: Vec<f64> = batches
                .iter()
                .flat_map(|batch| {
                    let column = batch.column_by_name(column).unwrap();
                    let column = column.as_any().downcast_ref::<Float64Array>().unwrap();
                    column.values().to_vec()
                })
                .collect();
            let want: Vec<f64> = rows.iter().map(|r| r[j]).collect();
            assert_eq!(values, want, "{column}");
            assert_eq!(
                schema.field_with_name(column).unwrap().metadata()["unit"],
                unit
            );
        }
        let fn_text = &schema.metadata()["properties.natural_frequency_hz"];
        assert_eq!(
            fn_text.parse::<f64>().unwrap(),
            json.body["properties"]["natural_frequency_hz"]
                .as_f64()
                .unwrap()
        );
        assert_eq!(schema.metadata()["properties.regime"], "\"underdamped\"");
    }
}
