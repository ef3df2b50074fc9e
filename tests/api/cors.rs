//! CORS: any origin by default (no credentials); a configured list otherwise.

use crate::helpers::{TestApp, spawn_app, spawn_app_with};
use vibration_api::api::{Config, CorsOrigins};

async fn preflight(app: &TestApp, origin: &str) -> reqwest::Response {
    app.client
        .request(
            reqwest::Method::OPTIONS,
            format!("{}/v1/forced-response", app.base),
        )
        .header("origin", origin)
        .header("access-control-request-method", "POST")
        .header("access-control-request-headers", "content-type")
        .send()
        .await
        .expect("request sent")
}

#[tokio::test]
async fn any_origin_may_call_by_default_without_credentials() {
    let app = spawn_app().await;
    let r = preflight(&app, "https://portal.example.org").await;
    assert!(r.status().is_success(), "{}", r.status());
    let h = r.headers();
    assert_eq!(h["access-control-allow-origin"], "*");
    assert!(
        h["access-control-allow-methods"]
            .to_str()
            .unwrap()
            .contains("POST")
    );
    assert!(h.get("access-control-allow-credentials").is_none());
    // A simple GET from a page: the answer is readable, with its validators exposed.
    let r = app
        .client
        .get(format!(
            "{}/v1/damping-conversions?damping_ratio=0.1",
            app.base
        ))
        .header("origin", "https://portal.example.org")
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["access-control-allow-origin"], "*");
    assert_eq!(r.headers()["access-control-expose-headers"], "*");
}

/// The edge's own answers carry CORS too: a preflight (with an id, in the metrics under its
/// route), an error, and the refusal of a request with two Host headers.
#[tokio::test]
async fn every_answer_is_readable_by_a_page_errors_and_preflights_included() {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let app = spawn_app().await;
    let r = preflight(&app, "https://portal.example.org").await;
    assert!(r.headers().get("x-request-id").is_some());
    assert_eq!(r.headers()["access-control-max-age"], "3600");
    assert_eq!(r.headers()["access-control-allow-headers"], "*");
    let vary = r.headers()["vary"].to_str().unwrap().to_string();
    assert!(
        vary.contains("origin") && vary.contains("access-control-request-method"),
        "{vary}"
    );
    let metrics = app.get("/metrics").await.text;
    assert!(
        metrics.contains(
            r#"http_requests_total{route="/v1/forced-response",method="OPTIONS",status="200"} 1"#
        ),
        "{metrics}"
    );
    let invalid = app
        .client
        .post(format!("{}/v1/forced-response", app.base))
        .header("origin", "https://portal.example.org")
        .json(&serde_json::json!({"system": {"mass": -1}}))
        .send()
        .await
        .unwrap();
    assert_eq!(invalid.status(), 422);
    assert_eq!(invalid.headers()["access-control-allow-origin"], "*");
    let addr = app.base.trim_start_matches("http://").to_string();
    let mut s = tokio::net::TcpStream::connect(&addr).await.unwrap();
    s.write_all(b"GET /health HTTP/1.1\r\nHost: a\r\nHost: b\r\nOrigin: https://x.org\r\nConnection: close\r\n\r\n")
        .await
        .unwrap();
    let mut bytes = Vec::new();
    tokio::time::timeout(
        std::time::Duration::from_secs(10),
        s.read_to_end(&mut bytes),
    )
    .await
    .expect("answered and closed")
    .unwrap();
    let answer = String::from_utf8_lossy(&bytes);
    assert!(answer.starts_with("HTTP/1.1 400"), "{answer}");
    assert!(
        answer
            .to_ascii_lowercase()
            .contains("access-control-allow-origin: *"),
        "{answer}"
    );
    assert!(answer.contains("\"instance\":\"/health\""), "{answer}");
}

#[tokio::test]
async fn a_configured_list_admits_only_its_origins() {
    let cors = CorsOrigins::parse("https://lab.example.org, http://localhost:3000/").unwrap();
    let app = spawn_app_with(Config {
        cors,
        ..Config::default()
    })
    .await;
    let ok = preflight(&app, "https://lab.example.org").await;
    assert_eq!(
        ok.headers()["access-control-allow-origin"],
        "https://lab.example.org"
    );
    let local = preflight(&app, "http://localhost:3000").await;
    assert_eq!(
        local.headers()["access-control-allow-origin"],
        "http://localhost:3000"
    );
    let other = preflight(&app, "https://evil.example.com").await;
    assert!(other.headers().get("access-control-allow-origin").is_none());
}

#[test]
fn origin_lists_are_checked() {
    assert_eq!(CorsOrigins::parse(" * ").unwrap(), CorsOrigins::Any);
    assert!(
        CorsOrigins::parse("lab.example.org")
            .unwrap_err()
            .contains("scheme://host")
    );
    assert!(CorsOrigins::parse("https://a.org/path").is_err());
    assert!(CorsOrigins::parse(" , ").is_err());
}
