//! No request hangs, none answers 200 with a wrong answer: each defect found by probing the
//! service as a reliability engineer would, through the socket (the class they shared is
//! swept in `extremes.rs`).

use crate::helpers::{TestApp, spawn_app};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// The server on a runtime of its own, in a thread never joined: were a request to hang its
/// workers, the test still ends (a runtime with a stuck worker never finishes shutting down,
/// so one shared with the test would hang it).
fn spawn_detached_app() -> String {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap();
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
            tx.send(listener.local_addr().unwrap().to_string()).unwrap();
            let config = vibration_api::api::Config::default();
            vibration_api::api::transport::serve::serve(
                listener,
                vibration_api::api::router(&config),
                config.connections.clone(),
                std::future::pending(),
            )
            .await
        })
    });
    rx.recv().unwrap()
}

/// A GET on a plain socket, with a 20 s read time-out: were the request to hang the server,
/// this still returns (and the test fails).
fn timed_get(addr: &str, path: &str) -> (crate::helpers::Answer, Duration) {
    use std::io::{Read, Write};
    let (addr, path) = (addr.to_string(), path.to_string());
    let started = Instant::now();
    let raw = std::thread::spawn(move || {
        let mut s = std::net::TcpStream::connect(&addr).expect("connect");
        s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
        write!(
            s,
            "GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"
        )
        .unwrap();
        let mut out = Vec::new();
        s.read_to_end(&mut out).map(|_| out)
    })
    .join()
    .unwrap()
    .unwrap_or_else(|e| panic!("no answer within 20 s: {e}"));
    let text = String::from_utf8_lossy(&raw).into_owned();
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let status: u16 = head
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let mut headers = reqwest::header::HeaderMap::new();
    for line in head.lines().skip(1) {
        if let Some((k, v)) = line.split_once(':')
            && let (Ok(k), Ok(v)) = (
                reqwest::header::HeaderName::from_bytes(k.trim().as_bytes()),
                reqwest::header::HeaderValue::from_str(v.trim()),
            )
        {
            headers.insert(k, v);
        }
    }
    let answer = crate::helpers::Answer {
        status: reqwest::StatusCode::from_u16(status).unwrap_or(reqwest::StatusCode::BAD_GATEWAY),
        headers,
        body: serde_json::from_str(body).unwrap_or(Value::Null),
        text: body.to_string(),
    };
    (answer, started.elapsed())
}

fn pointers(a: &crate::helpers::Answer) -> Vec<String> {
    a.field_errors().into_iter().map(|(p, _)| p).collect()
}

/// A 150-byte GET (an `<img>` tag could send it) once hung a worker for good: ωn² overflowed,
/// a sample count saturated and the cost estimate rated it cheap.
#[test]
fn the_shock_spectrum_that_hung_a_worker_is_refused_at_once() {
    let addr = spawn_detached_app();
    for pulse in ["half_sine", "haversine"] {
        let path = format!(
            "/v1/shock-response-spectrum?excitation.type={pulse}&excitation.peak=50\
             &excitation.duration=1e-160&frequencies.from=1e158&frequencies.to=1e159\
             &frequencies.points=2"
        );
        let (a, took) = timed_get(&addr, &path);
        a.assert_problem(422);
        let at = pointers(&a);
        assert!(at.contains(&"/excitation/duration".to_string()), "{at:?}");
        assert!(at.contains(&"/frequencies/from".to_string()), "{at:?}");
        assert!(a.text.contains("1e-160"), "{}", a.text);
        assert!(took < Duration::from_secs(2), "{took:?}");
    }
    let (health, _) = timed_get(&addr, "/health");
    assert_eq!(health.status, 200);
}

/// All-zero spectra were presented as answers where ω² over- or underflowed.
#[tokio::test]
async fn a_spectrum_whose_squares_leave_doubles_is_refused_not_zero() {
    let app = spawn_app().await;
    for (excitation, frequencies, field) in [
        (
            json!({"type": "rectangular", "peak": 50, "duration": 1e-160}),
            json!({"from": 1e158, "to": 1e159, "points": 2}),
            "/excitation/duration",
        ),
        (
            json!({"type": "terminal_peak_sawtooth", "peak": 50, "duration": 1e-160}),
            json!({"from": 1e158, "to": 1e159, "points": 2}),
            "/excitation/duration",
        ),
        (
            json!({"type": "table", "times": [0, 1e-160, 2e-160], "accelerations": [0, 50, 0]}),
            json!({"from": 1e158, "to": 1e159, "points": 2}),
            "/excitation/times/1",
        ),
        (
            json!({"type": "half_sine", "peak": 50, "duration": 1e300}),
            json!({"from": 1e-297, "to": 1e-296, "points": 2}),
            "/excitation/duration",
        ),
    ] {
        let a = app
            .post(
                "/v1/shock-response-spectrum",
                json!({"excitation": excitation, "frequencies": frequencies}),
            )
            .await;
        a.assert_problem(422);
        assert!(pointers(&a).contains(&field.to_string()), "{}", a.text);
    }
    // Inside the range, however short the pulse, a smooth pulse's spectrum tends to its peak
    // far above 1/T, as the README says (fn·T from 100 to 1000 here).
    let a = app
        .post(
            "/v1/shock-response-spectrum",
            json!({"excitation": {"type": "half_sine", "peak": 50, "duration": 1e-50},
                   "frequencies": {"from": 1e52, "to": 1e53, "points": 2}}),
        )
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    for v in a.body["spectrum"]["maximax"].as_array().unwrap() {
        let v = v.as_f64().unwrap();
        assert!(
            (v - 50.0).abs() <= 50.0 * 0.02,
            "maximax {v}, the peak is 50"
        );
    }
}

/// A 250 kB CSV body whose header unit was 100,000 factors took 5.7 s and 850 MB (the unit was
/// copied into every cell): a unit is read once, and a long one refused before any row.
#[tokio::test]
async fn a_csv_unit_of_a_hundred_thousand_factors_is_refused_before_any_row() {
    let app = spawn_app().await;
    let unit = vec!["m"; 100_000].join("*");
    let mut body = format!("time [s],value [{unit}]\n");
    for i in 0..2000 {
        body.push_str(&format!("{},{}\n", i as f64 * 1e-3, (i as f64 * 0.1).sin()));
    }
    let started = Instant::now();
    let a = app
        .post_raw("/v1/identify", Some("text/csv"), body.into_bytes())
        .await;
    a.assert_problem(422);
    assert_eq!(pointers(&a), ["/record/values"], "{}", a.text);
    assert!(a.text.contains("at most 32"), "{}", a.text);
    assert!(
        a.text.len() < 2000,
        "the unit echoed: {} bytes",
        a.text.len()
    );
    assert!(started.elapsed() < Duration::from_secs(2));
    // A short unit of the wrong dimension for the times is named at its column.
    let wrong = app
        .post_raw(
            "/v1/identify",
            Some("text/csv"),
            b"time [kg],value [mm]\n0,1\n1,2\n".to_vec(),
        )
        .await;
    wrong.assert_problem(422);
    assert_eq!(pointers(&wrong), ["/record/times"], "{}", wrong.text);
}

/// JSON refused ζ = 1e300 while CSV answered `null` cells, Arrow NaN and SVG a drawing: a
/// request is refused, or answered, alike in every format.
#[tokio::test]
async fn every_format_refuses_what_json_refuses() {
    let app = spawn_app().await;
    let body = json!({"psd": {"frequencies": [20, 2000], "values": [0.04, 0.04]},
                      "system": {"natural_frequency": 100, "damping_ratio": 1e300}});
    let json = app.post("/v1/random-vibration", body.clone()).await;
    json.assert_problem(422);
    assert_eq!(pointers(&json), ["/system/damping_ratio"]);
    for format in ["csv", "arrow", "svg"] {
        let a = app
            .post(
                &format!("/v1/random-vibration?format={format}"),
                body.clone(),
            )
            .await;
        a.assert_problem(422);
        assert_eq!(a.body["errors"], json.body["errors"], "{format}");
    }
}

fn noise(n: usize, seed: u64) -> Vec<f64> {
    // A fixed linear congruential generator through Box–Muller: Gaussian, reproducible.
    let mut state = seed;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (u, v) = (uniform(), uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        })
        .collect()
}

/// Fits that meant nothing were presented as results: noise is refused with its R², a
/// growing record is answered with what it is.
#[tokio::test]
async fn identify_refuses_noise_and_says_when_a_record_grows() {
    let app = spawn_app().await;
    let times: Vec<f64> = (0..400).map(|i| i as f64 * 1e-3).collect();
    let a = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "free_decay", "times": times, "values": noise(400, 7)}}),
        )
        .await;
    a.assert_problem(422);
    assert_eq!(pointers(&a), ["/record"], "{}", a.text);
    assert!(a.text.contains("R²"), "{}", a.text);
    // Noise as a frequency response: refused, or answered with what it lacks.
    let f: Vec<f64> = (1..=100).map(|i| i as f64).collect();
    let amplitudes: Vec<f64> = noise(100, 11).iter().map(|v| v.abs() + 0.01).collect();
    let frf = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "frequency_response", "frequencies": f, "amplitudes": amplitudes}}),
        )
        .await;
    match frf.status.as_u16() {
        422 => assert!(frf.text.contains("frequency response"), "{}", frf.text),
        200 => assert!(
            !frf.body["warnings"].as_array().unwrap().is_empty(),
            "{}",
            frf.text
        ),
        other => panic!("{other}: {}", frf.text),
    }
    // A growing oscillation: a finding, said in words, not a silent negative ζ.
    let t: Vec<f64> = (0..800).map(|i| i as f64 * 2.5e-3).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| (0.5 * t).exp() * (std::f64::consts::TAU * 5.0 * t).sin())
        .collect();
    let grows = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "free_decay", "times": t, "values": y}, "mass": 1}),
        )
        .await;
    assert_eq!(grows.status, 200, "{}", grows.text);
    assert!(grows.body["damping_ratio"].as_f64().unwrap() < 0.0);
    let warnings = grows.body["warnings"].to_string();
    assert!(warnings.contains("the record grows"), "{warnings}");
    // A clean decay has nothing to warn about.
    let y: Vec<f64> = t
        .iter()
        .map(|t| (-0.5 * t).exp() * (std::f64::consts::TAU * 5.0 * t).sin())
        .collect();
    let clean = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "free_decay", "times": t, "values": y}}),
        )
        .await;
    assert_eq!(clean.status, 200, "{}", clean.text);
    assert_eq!(clean.body["warnings"], json!([]));
    // FRF amplitudes are magnitudes: a negative one is named, not "every amplitude is 0".
    let negative = app
        .post(
            "/v1/identify",
            json!({"record": {"type": "frequency_response",
                              "frequencies": [1, 2, 3, 4, 5, 6, 7, 8], "amplitudes": [-1, -1, -1, -1, -1, -1, -1, -1]}}),
        )
        .await;
    negative.assert_problem(422);
    assert_eq!(pointers(&negative), ["/record/amplitudes/0"]);
}

/// From about 1e16 degrees one step between doubles is more than a degree: such phases and
/// angles are refused at their field.
#[tokio::test]
async fn field_balancing_refuses_phases_with_no_digits_left() {
    let app = spawn_app().await;
    let spec = app.get("/openapi.json").await.body;
    let example = spec["components"]["schemas"]["FieldBalancingRequest"]["example"].clone();
    let ok = app.post("/v1/field-balancing", example.clone()).await;
    assert_eq!(ok.status, 200, "{}", ok.text);
    for phase in [1e17, 1e300, -2e6] {
        let mut body = example.clone();
        body["initial"]["phase"] = json!(phase);
        let a = app.post("/v1/field-balancing", body).await;
        a.assert_problem(422);
        assert_eq!(pointers(&a), ["/initial/phase"], "{}", a.text);
        assert!(a.text.contains("360"), "{}", a.text);
    }
}

/// Errors said "Malformed JSON" for what was not JSON, blamed the wrong field, or printed
/// numbers with hundreds of zeros.
#[tokio::test]
async fn errors_name_what_went_wrong() {
    let app = spawn_app().await;
    let latin1 = app
        .post_raw(
            "/v1/identify",
            Some("text/csv"),
            b"time [s],value\n0,1\n1,\xe9\n".to_vec(),
        )
        .await;
    latin1.assert_problem(400);
    assert_eq!(latin1.body["type"], "/problems/malformed-csv");
    // By POST the query parameter is the request's own; by GET it is named as a parameter.
    let bogus = app
        .post(
            "/v1/damping-conversions?format=bogus",
            json!({"q_factor": 10}),
        )
        .await;
    bogus.assert_problem(400);
    assert_eq!(bogus.body["type"], "/problems/invalid-parameter");
    assert!(bogus.text.contains("arrow"), "{}", bogus.text);
    let by_get = app
        .get("/v1/damping-conversions?q_factor=10&format=bogus")
        .await;
    by_get.assert_problem(422);
    assert_eq!(by_get.body["errors"][0]["parameter"], "format");
    assert!(by_get.text.contains("arrow"), "{}", by_get.text);
    // Out of range: the field itself, in scientific form.
    let tiny = app
        .post(
            "/v1/random-vibration",
            json!({"psd": {"frequencies": [20, 2000], "values": [0.04, 0.04]},
                   "system": {"natural_frequency": 1e-300, "damping_ratio": 0.05},
                   "duration": 1e-300}),
        )
        .await;
    tiny.assert_problem(422);
    let mut at = pointers(&tiny);
    at.sort();
    assert_eq!(
        at,
        ["/duration", "/system/natural_frequency"],
        "{}",
        tiny.text
    );
    assert!(tiny.text.contains("got 1e-300"), "{}", tiny.text);
    assert!(!tiny.text.contains("0.0000000"), "{}", tiny.text);
}

/// Negotiation and limits: a batch insisted on as CSV, SVG or Arrow is a 406 like every
/// JSON-only analysis; a body in another charset or a coded body is a 415; a header with an
/// unbalanced quote is malformed.
#[tokio::test]
async fn negotiation_and_media_types_are_refused_alike() {
    let app = spawn_app().await;
    let batch = json!({"items": [{"analysis": "damping-conversions", "input": {"q_factor": 20}}]});
    for format in ["arrow", "svg", "csv"] {
        let a = app
            .post(&format!("/v1/batch?format={format}"), batch.clone())
            .await;
        a.assert_problem(406);
    }
    let accept_csv = app
        .client
        .post(format!("{}/v1/batch", app.base))
        .header("accept", "text/csv")
        .json(&batch)
        .send()
        .await
        .unwrap();
    assert_eq!(accept_csv.status(), 406);
    let ok = app.post("/v1/batch", batch.clone()).await;
    assert_eq!(ok.status, 200, "{}", ok.text);
    let latin1 = app
        .post_raw(
            "/v1/identify",
            Some("text/csv; charset=latin1"),
            b"time,value\n0,1\n".to_vec(),
        )
        .await;
    latin1.assert_problem(415);
    let quote = app
        .post_raw(
            "/v1/identify",
            Some("text/csv"),
            b"\"time,value\n0,1\n1,2\n".to_vec(),
        )
        .await;
    quote.assert_problem(400);
    assert_eq!(quote.body["type"], "/problems/malformed-csv");
    let gzip = app
        .client
        .post(format!("{}/v1/damping-conversions", app.base))
        .header("content-type", "application/json")
        .header("content-encoding", "gzip")
        .body(vec![0x1f, 0x8b, 8, 0, 0, 0, 0, 0])
        .send()
        .await
        .unwrap();
    let gzip = TestApp::read(gzip).await;
    gzip.assert_problem(415);
    assert!(gzip.text.contains("Content-Encoding"), "{}", gzip.text);
    let _: Value = gzip.body;
}
