//! The real binary drains in-flight requests on SIGTERM.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_lets_an_in_flight_request_finish_then_exits() {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .args(["--port", &port.to_string()])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let base = format!("http://127.0.0.1:{port}");
    let client = reqwest::Client::new();
    let started = Instant::now();
    while client.get(format!("{base}/health")).send().await.is_err() {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "the server did not come up"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // A slow request: a million points (seconds in a debug build).
    let slow = tokio::spawn({
        let (client, base) = (client.clone(), base.clone());
        async move {
            let body = serde_json::json!({"system": {"natural_frequency": 50, "damping_ratio": 0.01},
                                          "initial": {"displacement": 1}, "samples": {"points": 1_000_000}});
            let response = client
                .post(format!("{base}/v1/free-response"))
                .json(&body)
                .send()
                .await
                .expect("the in-flight request is answered");
            (
                response.status(),
                response.bytes().await.map(|b| b.len()).unwrap_or(0),
            )
        }
    });
    tokio::time::sleep(Duration::from_millis(300)).await;
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let (status, bytes) = slow.await.expect("joined");
    assert_eq!(status, 200);
    assert!(bytes > 50_000_000, "the whole body arrived: {bytes} bytes");
    let deadline = Instant::now() + Duration::from_secs(20);
    let exit = loop {
        if let Some(code) = child.try_wait().expect("wait") {
            break code;
        }
        assert!(
            Instant::now() < deadline,
            "the server did not exit after SIGTERM"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(exit.success(), "exit status {exit}");
    assert!(
        client.get(format!("{base}/health")).send().await.is_err(),
        "still accepting after shutdown"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_exits_at_the_drain_deadline_with_a_slow_request_still_in_flight() {
    use tokio::io::AsyncWriteExt;
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .args([
            "--port",
            &port.to_string(),
            "--drain-timeout-secs",
            "1",
            "--body-read-timeout-secs",
            "600",
        ])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let addr = format!("127.0.0.1:{port}");
    let started = Instant::now();
    let mut slow = loop {
        if let Ok(s) = tokio::net::TcpStream::connect(&addr).await {
            break s;
        }
        assert!(started.elapsed() < Duration::from_secs(20), "no server");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    // A request whose body never finishes: in flight until the drain deadline.
    slow.write_all(
        b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
          Content-Length: 100\r\n\r\n{\"sys",
    )
    .await
    .expect("write");
    tokio::time::sleep(Duration::from_millis(300)).await;
    let signalled = Instant::now();
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let exit = loop {
        if let Some(code) = child.try_wait().expect("wait") {
            break code;
        }
        assert!(
            signalled.elapsed() < Duration::from_secs(10),
            "still running 10 s after SIGTERM, past its 1 s drain deadline"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert!(exit.success(), "exit status {exit}");
    assert!(
        signalled.elapsed() >= Duration::from_millis(900),
        "the in-flight request was given its drain time"
    );
    drop(slow);
}
