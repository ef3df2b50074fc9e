//! Hostile and careless clients, through real sockets: each probe is bounded in time and
//! request count, and each would crash, hang or starve the server without its defence.

use crate::helpers::{Answer, TestApp, spawn_app, spawn_app_with};
use serde_json::{Value, json};
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use vibration_api::api::transport::serve::ConnLimits;
use vibration_api::api::{Config, Limits};

/// A raw connection to the app.
async fn connect(app: &TestApp) -> TcpStream {
    let addr = app.base.trim_start_matches("http://");
    TcpStream::connect(addr).await.expect("connect")
}

/// Reads what the server sends until it closes, or `within` passes; `None` if still open.
async fn read_until_closed(tcp: &mut TcpStream, within: Duration) -> Option<Vec<u8>> {
    let (got, closed) = read_for(tcp, within).await;
    closed.then_some(got)
}

/// What the server sends in `within` (or until it closes), and whether it closed.
async fn read_for(tcp: &mut TcpStream, within: Duration) -> (Vec<u8>, bool) {
    let mut got = Vec::new();
    let deadline = Instant::now() + within;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        match tokio::time::timeout(left, tcp.read(&mut buf)).await {
            Err(_) => return (got, false),
            Ok(Ok(0)) | Ok(Err(_)) => return (got, true),
            Ok(Ok(n)) => got.extend_from_slice(&buf[..n]),
        }
    }
}

/// Sends raw bytes and reads the whole answer (the request asks the server to close).
async fn raw(app: &TestApp, request: &[u8]) -> String {
    let mut tcp = connect(app).await;
    tcp.write_all(request).await.expect("write");
    let got = read_until_closed(&mut tcp, Duration::from_secs(10))
        .await
        .expect("the server answers and closes");
    String::from_utf8_lossy(&got).into_owned()
}

fn status_of(answer: &str) -> u16 {
    answer
        .split(' ')
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

fn body_of(answer: &str) -> Value {
    let body = answer.split_once("\r\n\r\n").map_or("", |(_, b)| b);
    serde_json::from_str(body).unwrap_or(Value::Null)
}

async fn health_ok(app: &TestApp) {
    let a = app.get("/health").await;
    assert_eq!(a.status, 200, "{}", a.text);
}

fn quick(limits: ConnLimits) -> Config {
    Config {
        connections: limits,
        ..Config::default()
    }
}

#[tokio::test]
async fn a_query_key_thousands_of_levels_deep_is_a_422_not_a_crash() {
    let app = spawn_app().await;
    // ~3,600 parts, 7 KB: this overflowed the stack and aborted the process.
    let key = vec!["a"; 3600].join(".");
    let a = app
        .get(&format!(
            "/v1/free-response?{key}=1&system.natural_frequency=1"
        ))
        .await;
    a.assert_problem(422);
    let errors = a.field_errors();
    assert!(errors[0].1.contains("levels deep"), "{:?}", errors[0]);
    // The echo of the hostile key is cut.
    assert!(errors[0].0.chars().count() <= 241, "{}", errors[0].0.len());
    assert!(a.text.len() < 4000, "{} bytes echoed", a.text.len());
    health_ok(&app).await;
}

#[tokio::test]
async fn deeply_nested_json_and_giant_units_are_refused() {
    let app = spawn_app().await;
    let deep = format!("{}1{}", "[".repeat(5000), "]".repeat(5000));
    let a = app
        .post_raw(
            "/v1/free-response",
            Some("application/json"),
            format!("{{\"system\": {deep}}}").into_bytes(),
        )
        .await;
    a.assert_problem(400);
    // Exponents that wrapped an i8: 64 factors of kg^4 were read as 10 kg.
    let units = vec!["kg^4"; 64].join("*");
    let a = app
        .post(
            "/v1/free-response",
            json!({"system": {"mass": format!("10 {units}"), "stiffness": 1000}}),
        )
        .await;
    a.assert_problem(422);
    assert_eq!(a.field_errors()[0].0, "/system/mass");
    let hz = format!("1 Hz^4{}", "*Hz".repeat(64));
    let a = app
        .post(
            "/v1/free-response",
            json!({"system": {"natural_frequency": hz}}),
        )
        .await;
    a.assert_problem(422);
    // A megabyte-long unknown unit is refused without a suggestion search over it.
    let long = format!("1 {}", "x".repeat(500_000));
    let a = app
        .post(
            "/v1/free-response",
            json!({"system": {"mass": long, "stiffness": 1}}),
        )
        .await;
    a.assert_problem(422);
    assert!(a.text.len() < 4000, "{} bytes echoed", a.text.len());
    health_ok(&app).await;
}

#[tokio::test]
async fn a_tiny_request_whose_window_spans_astronomically_many_periods_is_refused_at_once() {
    let app = spawn_app().await;
    // 150 bytes that took 2–10 s of CPU, past the client and the time-out.
    let a = app
        .post(
            "/v1/transient-response",
            json!({"system": {"mass": 1e100, "stiffness": 1e-100},
                   "excitation": {"type": "harmonic", "force": 1, "frequency": 1000},
                   "samples": {"points": 5}}),
        )
        .await;
    a.assert_problem(422);
    assert_eq!(a.field_errors()[0].0, "/samples/duration");
    assert!(a.text.contains("periods"), "{}", a.text);
    // The same system over a window it can search is answered.
    let ok = app
        .post(
            "/v1/transient-response",
            json!({"system": {"mass": 1e100, "stiffness": 1e-100},
                   "excitation": {"type": "harmonic", "force": 1, "frequency": 1000},
                   "samples": {"points": 5, "duration": 1}}),
        )
        .await;
    assert_eq!(ok.status, 200, "{}", ok.text);
}

/// A transient that needs seconds of peak search (in a debug build): 60,000 forcing periods.
fn long_search() -> Value {
    json!({"system": {"mass": 1, "stiffness": 1000, "damping_ratio": 0.01},
           "excitation": {"type": "harmonic", "force": 1, "frequency": 1000},
           "samples": {"points": 100, "duration": 60}})
}

/// One heavy slot, and a low threshold, so that a test can fill it.
fn one_slot() -> Config {
    Config {
        limits: Limits {
            heavy_concurrency: 1,
            heavy_threshold: 1000,
            ..Limits::default()
        },
        ..Config::default()
    }
}

/// Takes the heavy slot with a long search (abort the handle to let it go), and returns once
/// a heavy probe is turned away, so that the slot is known to be taken.
async fn take_the_slot(
    app: &TestApp,
) -> tokio::task::JoinHandle<reqwest::Result<reqwest::Response>> {
    let spawn_hold = || {
        let (client, url) = (
            app.client.clone(),
            format!("{}/v1/transient-response", app.base),
        );
        tokio::spawn(async move { client.post(url).json(&long_search()).send().await })
    };
    let mut hold = spawn_hold();
    let probe = json!({"system": {"natural_frequency": 5}, "samples": {"points": 2000}});
    let started = Instant::now();
    loop {
        tokio::time::sleep(Duration::from_millis(100)).await;
        if hold.is_finished() {
            // Turned away by a probe that held the slot at that moment: again.
            hold = spawn_hold();
            continue;
        }
        if app.post("/v1/free-response", probe.clone()).await.status == 503 {
            return hold;
        }
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "the long search never took the slot"
        );
    }
}

/// Retries a request until it is answered 200, for at most `within`.
async fn eventually_ok(app: &TestApp, path: &str, body: &Value, within: Duration) -> Answer {
    let started = Instant::now();
    loop {
        let a = app.post(path, body.clone()).await;
        if a.status == 200 || started.elapsed() > within {
            return a;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_computation_stops_when_its_client_leaves_and_frees_its_slot() {
    let app = spawn_app_with(one_slot()).await;
    let impatient = reqwest::Client::builder()
        .timeout(Duration::from_millis(300))
        .build()
        .expect("client");
    let gone = impatient
        .post(format!("{}/v1/transient-response", app.base))
        .json(&long_search())
        .send()
        .await;
    assert!(gone.is_err(), "the client gave up first");
    // The one heavy slot is free again once the abandoned search has stopped.
    let next = json!({"system": {"natural_frequency": 5}, "initial": {"displacement": 1},
                      "samples": {"points": 5000}});
    let a = eventually_ok(&app, "/v1/free-response", &next, Duration::from_secs(3)).await;
    assert_eq!(a.status, 200, "the slot stayed taken: {}", a.text);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_computation_stops_when_its_request_times_out() {
    let app = spawn_app_with(Config {
        request_timeout: Duration::from_millis(300),
        ..one_slot()
    })
    .await;
    let a = app.post("/v1/transient-response", long_search()).await;
    a.assert_problem(503);
    let next = json!({"system": {"natural_frequency": 5}, "initial": {"displacement": 1},
                      "samples": {"points": 5000}});
    let a = eventually_ok(&app, "/v1/free-response", &next, Duration::from_secs(3)).await;
    assert_eq!(a.status, 200, "the slot stayed taken: {}", a.text);
}

#[tokio::test]
async fn a_batch_has_one_budget_for_all_its_items() {
    let app = spawn_app().await;
    // 19.6 KB that asked for 19,000,000 points (1.6 GB of answer).
    let item = json!({"analysis": "free-response",
                      "input": {"system": {"natural_frequency": 1}, "samples": {"points": 190_000}}});
    let a = app
        .post("/v1/batch", json!({"items": vec![item; 100]}))
        .await;
    a.assert_problem(422);
    assert_eq!(a.field_errors()[0].0, "/items");
    assert!(
        a.text.contains("one batch may compute 1000000"),
        "{}",
        a.text
    );
    // An item large enough to be streamed alone is written in place, whole, in the batch.
    let large = json!({"analysis": "free-response",
                       "input": {"system": {"natural_frequency": 1}, "initial": {"displacement": 1},
                                 "samples": {"points": 30_000}}});
    let a = app.post("/v1/batch", json!({"items": [large]})).await;
    assert_eq!(a.status, 200, "{}", &a.text[..a.text.len().min(300)]);
    assert_eq!(
        a.body["results"][0]["body"]["series"]["time_s"]
            .as_array()
            .map(Vec::len),
        Some(30_000)
    );
    // Work no item declares is drawn from the budget as it runs: searches of 60,000 periods
    // each (about 2e7 evaluations) exhaust it at the first item.
    let hidden = json!({"analysis": "transient-response", "input": long_search()});
    let a = app
        .post("/v1/batch", json!({"items": [hidden.clone(), hidden]}))
        .await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["failed"], 2, "{}", a.text);
    assert_eq!(a.body["results"][0]["status"], 422);
    assert!(
        a.body["results"][0]["body"]["detail"]
            .as_str()
            .is_some_and(|d| d.contains("budget") || d.contains("points that one batch")),
        "{}",
        a.text
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_heavy_batch_takes_a_heavy_slot() {
    let app = spawn_app_with(one_slot()).await;
    // The slot is taken by a long search; a batch whose work is heavy is then refused 503 for
    // its items, as each would be alone.
    let hold = take_the_slot(&app).await;
    let item = json!({"analysis": "free-response",
                      "input": {"system": {"natural_frequency": 1}, "samples": {"points": 2000}}});
    let a = app.post("/v1/batch", json!({"items": [item]})).await;
    assert_eq!(a.status, 200, "{}", a.text);
    assert_eq!(a.body["results"][0]["status"], 503, "{}", a.text);
    hold.abort();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn clients_that_never_read_are_dropped_and_free_the_heavy_slots() {
    let app = spawn_app_with(Config {
        limits: Limits {
            heavy_concurrency: 2,
            ..Limits::default()
        },
        connections: ConnLimits {
            write_timeout: Duration::from_secs(1),
            ..ConnLimits::default()
        },
        ..Config::default()
    })
    .await;
    let body = json!({"system": {"natural_frequency": 50, "damping_ratio": 0.01},
                      "initial": {"displacement": 1}, "samples": {"points": 1_000_000}})
    .to_string();
    let request = format!(
        "POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
         Content-Length: {}\r\n\r\n{body}",
        body.len()
    );
    let mut stalled = Vec::new();
    for _ in 0..2 {
        let mut tcp = connect(&app).await;
        tcp.write_all(request.as_bytes()).await.expect("write");
        stalled.push(tcp); // never read
    }
    let small = json!({"system": {"natural_frequency": 5}, "samples": {"points": 30_000}});
    let a = eventually_ok(&app, "/v1/free-response", &small, Duration::from_secs(8)).await;
    assert_eq!(a.status, 200, "heavy work starved: {}", a.text);
    // Each stalled connection that was being answered was closed by the server mid-answer
    // (one may have been turned away with a 503 instead, under a loaded test machine, and the
    // large request above then answered before the other was dropped: reading it now would
    // unstall it, so first give it its write timeout).
    tokio::time::sleep(Duration::from_secs(3)).await;
    let mut dropped = 0;
    for mut tcp in stalled {
        let (got, closed) = read_for(&mut tcp, Duration::from_secs(10)).await;
        let text = String::from_utf8_lossy(&got[..got.len().min(200)]).into_owned();
        match status_of(&text) {
            200 => {
                assert!(closed, "a stalled answer was kept open");
                assert!(got.len() < 80_000_000, "the whole answer was sent");
                dropped += 1;
            }
            503 => {}
            other => panic!("{other}: {text}"),
        }
    }
    assert!(dropped >= 1, "no stalled answer was dropped");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn half_sent_requests_time_out_and_cannot_lock_out_health() {
    let app = spawn_app_with(quick(ConnLimits {
        header_read_timeout: Duration::from_secs(1),
        max_connections: 50,
        ..ConnLimits::default()
    }))
    .await;
    let mut held = Vec::new();
    for _ in 0..200 {
        let mut tcp = connect(&app).await;
        let _ = tcp
            .write_all(b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-")
            .await;
        held.push(tcp);
    }
    // At the cap the oldest half-sent connection makes room: /health is answered at once.
    let started = Instant::now();
    health_ok(&app).await;
    assert!(started.elapsed() < Duration::from_secs(1));
    // Each half-sent request is closed by the header timeout (or shed at the cap).
    for tcp in held.iter_mut().rev().take(5) {
        let got = read_until_closed(tcp, Duration::from_secs(5)).await;
        assert!(got.is_some(), "a half-sent request was kept open");
    }
    let metrics = app.get("/metrics").await;
    assert!(
        metrics.text.lines().any(|l| l
            .starts_with("http_connections_closed_total{reason=\"shed_at_capacity\"}")
            && !l.ends_with(" 0")),
        "{}",
        metrics.text
    );
}

#[tokio::test]
async fn idle_connections_close_after_the_keep_alive_timeout() {
    let app = spawn_app_with(quick(ConnLimits {
        keep_alive_timeout: Duration::from_millis(500),
        ..ConnLimits::default()
    }))
    .await;
    let mut tcp = connect(&app).await;
    tcp.write_all(b"GET /health HTTP/1.1\r\nHost: x\r\n\r\n")
        .await
        .expect("write");
    let started = Instant::now();
    let got = read_until_closed(&mut tcp, Duration::from_secs(5))
        .await
        .expect("closed after the keep-alive timeout");
    assert!(String::from_utf8_lossy(&got).starts_with("HTTP/1.1 200"));
    assert!(started.elapsed() >= Duration::from_millis(400));
}

#[tokio::test]
async fn invented_methods_share_one_metrics_label() {
    let app = spawn_app().await;
    for i in 0..50 {
        let answer = raw(
            &app,
            format!("M{i}X /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").as_bytes(),
        )
        .await;
        assert_eq!(status_of(&answer), 405, "{answer}");
    }
    let metrics = app.get("/metrics").await;
    assert!(!metrics.text.contains("method=\"M1X\""), "{}", metrics.text);
    assert!(
        metrics.text.contains("method=\"other\""),
        "{}",
        metrics.text
    );
}

/// The head of a raw answer, lower-cased, and its header named `name`.
fn header_of<'a>(answer: &'a str, name: &str) -> Option<&'a str> {
    let head = answer.split_once("\r\n\r\n").map_or(answer, |(h, _)| h);
    head.split("\r\n").skip(1).find_map(|line| {
        let (n, v) = line.split_once(':')?;
        n.eq_ignore_ascii_case(name).then(|| v.trim())
    })
}

/// hyper answers these itself, before the router sees them, with an empty body: each must
/// still be a problem naming what was wrong, and the connection closed after it.
#[tokio::test]
async fn requests_hyper_cannot_parse_get_problems_not_empty_answers() {
    let app = spawn_app().await;
    let long_target = format!(
        "GET /v1/free-response?{} HTTP/1.1\r\nHost: x\r\n\r\n",
        "a".repeat(70_000)
    );
    let many_headers = format!(
        "GET /health HTTP/1.1\r\nHost: x\r\n{}\r\n",
        (0..150)
            .map(|i| format!("X-{i}: 1\r\n"))
            .collect::<String>()
    );
    let big_header = format!(
        "GET /health HTTP/1.1\r\nHost: x\r\nX-Pad: {}\r\n\r\n",
        "b".repeat(100_000)
    );
    let cases: [(&[u8], u16, &str, &str); 5] = [
        (
            // RFC 9110 §15.5.15, as nginx answers it: the target is what is too long.
            long_target.as_bytes(),
            414,
            "/problems/uri-too-long",
            "POST",
        ),
        (
            big_header.as_bytes(),
            431,
            "/problems/headers-too-large",
            "32 KiB",
        ),
        (
            many_headers.as_bytes(),
            431,
            "/problems/headers-too-large",
            "100 header fields",
        ),
        (
            b"GE T /health HTTP/1.1\r\n\r\n",
            400,
            "/problems/malformed-request",
            "request line",
        ),
        (
            b"GET /health HTTP/1.1\r\nHost: x\r\nBad Header\r\n\r\n",
            400,
            "/problems/malformed-request",
            "header",
        ),
    ];
    for (request, status, kind, hint) in cases {
        let answer = raw(&app, request).await;
        assert_eq!(status_of(&answer), status, "{answer}");
        assert_eq!(
            header_of(&answer, "content-type"),
            Some("application/problem+json"),
            "{answer}"
        );
        let body = answer.split_once("\r\n\r\n").map_or("", |(_, b)| b);
        assert_eq!(
            header_of(&answer, "content-length").and_then(|n| n.parse().ok()),
            Some(body.len()),
            "{answer}"
        );
        let problem = body_of(&answer);
        assert_eq!(problem["type"], kind, "{answer}");
        assert_eq!(problem["status"], status, "{answer}");
        let detail = problem["detail"].as_str().unwrap_or("");
        assert!(detail.contains(hint), "{answer}");
    }
    // After a request answered in full on the same connection, too: the rewrite is keyed to
    // what hyper writes when no request is in flight, not to the connection's first bytes.
    let answer = raw(
        &app,
        b"GET /health HTTP/1.1\r\nHost: x\r\n\r\nGET /health HTTP/1.1\r\nBad Header\r\n\r\n",
    )
    .await;
    let (first, second) = answer
        .split_once("HTTP/1.1 400")
        .expect("a 400 after the 200");
    assert!(first.starts_with("HTTP/1.1 200"), "{answer}");
    assert!(second.contains("/problems/malformed-request"), "{answer}");
    // A query over the 16 KiB a GET reads, in a head the server reads whole: the route's 414.
    let long_query = format!(
        "GET /v1/free-response?{} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
        "a".repeat(20_000)
    );
    let answer = raw(&app, long_query.as_bytes()).await;
    assert_eq!(status_of(&answer), 414, "{answer}");
    assert_eq!(
        body_of(&answer)["instance"],
        "/v1/free-response",
        "{answer}"
    );
    // And the server is as it was.
    health_ok(&app).await;
}

#[tokio::test]
async fn a_declared_length_over_the_limit_is_413_at_once_without_100_continue() {
    let app = spawn_app().await;
    let mut tcp = connect(&app).await;
    tcp.write_all(
        b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
          Content-Length: 10000000000\r\nExpect: 100-continue\r\n\r\n",
    )
    .await
    .expect("write");
    let mut buf = vec![0u8; 4096];
    let n = tokio::time::timeout(Duration::from_secs(5), tcp.read(&mut buf))
        .await
        .expect("answered at once")
        .expect("read");
    let answer = String::from_utf8_lossy(&buf[..n]);
    assert!(answer.starts_with("HTTP/1.1 413"), "{answer}");
    assert!(!answer.contains("100 Continue"), "{answer}");
}

#[tokio::test]
async fn a_body_that_trickles_in_is_408() {
    let app = spawn_app_with(quick(ConnLimits {
        body_read_timeout: Duration::from_millis(500),
        ..ConnLimits::default()
    }))
    .await;
    let mut tcp = connect(&app).await;
    tcp.write_all(
        b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
          Content-Length: 100\r\n\r\n{\"sys",
    )
    .await
    .expect("write");
    let got = read_until_closed(&mut tcp, Duration::from_secs(5))
        .await
        .unwrap_or_default();
    let answer = String::from_utf8_lossy(&got);
    assert_eq!(status_of(&answer), 408, "{answer}");
    assert_eq!(body_of(&answer)["type"], "/problems/request-timeout");
}

#[tokio::test]
async fn host_headers_charsets_conditionals_and_security_headers() {
    let app = spawn_app().await;
    let no_host = raw(&app, b"GET /health HTTP/1.1\r\nConnection: close\r\n\r\n").await;
    assert_eq!(status_of(&no_host), 400, "{no_host}");
    assert!(no_host.contains("application/problem+json"), "{no_host}");
    let two = raw(
        &app,
        b"GET /health HTTP/1.1\r\nHost: a\r\nHost: b\r\nConnection: close\r\n\r\n",
    )
    .await;
    assert_eq!(status_of(&two), 400, "{two}");
    let old = raw(&app, b"GET /health HTTP/1.0\r\n\r\n").await;
    assert_eq!(status_of(&old), 200, "HTTP/1.0 needs no Host: {old}");

    let utf16 = app
        .post_raw(
            "/v1/damping-conversions",
            Some("application/json; charset=utf-16"),
            br#"{"q_factor": 20}"#.to_vec(),
        )
        .await;
    utf16.assert_problem(415);
    let utf8 = app
        .post_raw(
            "/v1/damping-conversions",
            Some("application/json; charset=UTF-8"),
            br#"{"q_factor": 20}"#.to_vec(),
        )
        .await;
    assert_eq!(utf8.status, 200, "{}", utf8.text);
    assert_eq!(utf8.headers["x-content-type-options"], "nosniff");

    let star = |query: &'static str| {
        let (client, url) = (app.client.clone(), format!("{}{query}", app.base));
        async move {
            TestApp::read(
                client
                    .get(url)
                    .header("if-none-match", "*")
                    .send()
                    .await
                    .expect("sent"),
            )
            .await
        }
    };
    let invalid = star("/v1/damping-conversions?q_factor=-3").await;
    invalid.assert_problem(422);
    let valid = star("/v1/damping-conversions?q_factor=20").await;
    assert_eq!(valid.status, 304);

    let page = app.get("/").await;
    let csp = page.headers["content-security-policy"]
        .to_str()
        .unwrap_or("");
    assert!(csp.contains("frame-ancestors 'self'"), "{csp}");
    let docs = app.get("/docs/").await;
    assert_eq!(docs.status, 200);
    assert!(
        docs.headers.contains_key("content-security-policy"),
        "{:?}",
        docs.headers
    );
}

#[tokio::test]
async fn concurrent_large_sweeps_go_through_the_gate() {
    let app = spawn_app_with(Config {
        limits: Limits {
            heavy_concurrency: 1,
            ..Limits::default()
        },
        ..Config::default()
    })
    .await;
    let sweeps = [
        (
            "/v1/forced-response",
            json!({"system": {"mass": 1, "stiffness": 100}, "force": {"amplitude": 1},
                                      "sweep": {"from": 0.1, "to": 10, "points": 100_000}}),
        ),
        (
            "/v1/base-excitation",
            json!({"system": {"mass": 1, "stiffness": 100, "damping_ratio": 0.1},
                                      "base": {"acceleration": "0.25 g", "frequency": 1}, "sweep": {"from": 0.1, "to": 10, "points": 100_000}}),
        ),
        (
            "/v1/rotating-imbalance",
            json!({"system": {"mass": 10, "stiffness": 1e5, "damping_ratio": 0.1},
                                         "imbalance": {"unbalance": "500 g*mm"},
                                         "sweep": {"from": 1, "to": 100, "points": 100_000}}),
        ),
        (
            "/v1/root-locus",
            json!({"system": {"mass": 1, "stiffness": 100},
                                 "vary": {"parameter": "damping", "from": 0, "to": 100, "points": 100_000}}),
        ),
    ];
    let mut busy = 0;
    for round in 0..3 {
        let requests: Vec<_> = sweeps
            .iter()
            .flat_map(|s| [s.clone(), s.clone()])
            .map(|(path, body)| {
                let (client, url) = (app.client.clone(), format!("{}{path}", app.base));
                tokio::spawn(async move {
                    TestApp::read(client.post(url).json(&body).send().await.expect("sent")).await
                })
            })
            .collect();
        for r in requests {
            let a = r.await.expect("joined");
            match a.status.as_u16() {
                200 => {}
                503 => busy += 1,
                other => panic!(
                    "round {round}: {other}: {}",
                    &a.text[..a.text.len().min(300)]
                ),
            }
        }
    }
    assert!(busy > 0, "no large sweep was ever turned away");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_large_body_is_parsed_only_in_a_heavy_slot() {
    let app = spawn_app_with(one_slot()).await;
    // A 100,000-pair force table: about 2 MB of JSON, whose parse tree is twenty times that.
    let n = 100_000;
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let forces: Vec<f64> = (0..n).map(|i| (i % 7) as f64).collect();
    let table = json!({"system": {"mass": 1, "stiffness": 1000, "damping_ratio": 0.05},
                       "excitation": {"type": "table", "times": times, "forces": forces},
                       "samples": {"points": 100}});
    let hold = take_the_slot(&app).await;
    let busy = app.post("/v1/transient-response", table.clone()).await;
    busy.assert_problem(503);
    assert_eq!(busy.body["type"], "/problems/at-capacity");
    hold.abort();
    let a = eventually_ok(
        &app,
        "/v1/transient-response",
        &table,
        Duration::from_secs(60),
    )
    .await;
    assert_eq!(a.status, 200, "{}", &a.text[..a.text.len().min(300)]);
}
