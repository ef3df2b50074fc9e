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
