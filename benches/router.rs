//! The server's own cost per request, without the network: `cargo bench --bench router`.
//!
//! The whole router (every layer: request id, metrics, CORS, compression, time limit, problem
//! mapping, GET handling) answering in-process through `tower::ServiceExt::oneshot`, for
//! `GET /health` (the baseline) and the single-point forced response as POST and as GET. The
//! load run (`scripts/load.sh`) measures the same over loopback, where the kernel and wrk take
//! most of the time; this separates what the service itself spends.

// A benchmark stops at a broken setup rather than measuring it.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use axum::body::{Body, to_bytes};
use axum::http::Request;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tower::ServiceExt;
use vibration_api::api::{Config, router};

const BODY: &str = r#"{"system":{"mass":10,"stiffness":1000,"damping_ratio":0.05},"force":{"amplitude":10,"frequency":1.5}}"#;
const QUERY: &str = "/v1/forced-response?system.mass=10&system.stiffness=1000&system.damping_ratio=0.05&force.amplitude=10&force.frequency=1.5";

fn benches(c: &mut Criterion) {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");
    let app = router(&Config::default());
    let answer = |request: Request<Body>| {
        let app = app.clone();
        rt.block_on(async move {
            let response = app.oneshot(request).await.expect("infallible");
            assert!(response.status().is_success());
            to_bytes(response.into_body(), usize::MAX)
                .await
                .map(|b| b.len())
        })
    };
    let query = QUERY.split_once('?').map_or("", |(_, q)| q);
    c.bench_function("parse_query_5_parameters", |b| {
        b.iter(|| {
            black_box(vibration_api::api::request::query::parse_query(black_box(query)).is_ok())
        })
    });
    c.bench_function("router_baseline_get_health", |b| {
        b.iter(|| {
            black_box(answer(
                Request::get("/health")
                    .header("host", "localhost")
                    .body(Body::empty())
                    .expect("request"),
            ))
        })
    });
    c.bench_function("router_forced_single_point_post", |b| {
        b.iter(|| {
            black_box(answer(
                Request::post("/v1/forced-response")
                    .header("host", "localhost")
                    .header("content-type", "application/json")
                    .body(Body::from(BODY))
                    .expect("request"),
            ))
        })
    });
    c.bench_function("router_forced_single_point_get", |b| {
        b.iter(|| {
            black_box(answer(
                Request::get(QUERY)
                    .header("host", "localhost")
                    .body(Body::empty())
                    .expect("request"),
            ))
        })
    });
}

criterion_group!(router_benches, benches);
criterion_main!(router_benches);
