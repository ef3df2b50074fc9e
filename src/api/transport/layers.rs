//! The layers every request passes, outermost last: request id and metrics, tracing, CORS,
//! compression, the problem mapping, the edge checks, the time limit, panics, the context.

use crate::api::config::Config;
use crate::api::config::page_policy;
use crate::api::ctx::Ctx;
use crate::api::response::error;
use crate::api::response::error::ApiError;
use crate::api::transport::observe;
use axum::Router;
use axum::extract::{DefaultBodyLimit, Request};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::compression::CompressionLayer;
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};

/// Wraps routes in the service's layers: body limit, panics → 500 problem, time limit,
/// problem+json for every plain error, gzip, CORS, tracing. Public so tests can put a route
/// of their own (one that panics, one that sleeps) behind exactly the same stack.
pub fn with_layers(app: Router, config: &Config) -> Router {
    let limit = config.max_body_bytes;
    let ctx = Ctx::new(
        &config.limits,
        config.connections.body_read_timeout,
        config.request_timeout,
    );
    let ids = Arc::new(observe::IdSource::new());
    let metrics = Arc::new(observe::Metrics::default());
    let policy = page_policy(&config.frame_ancestors);
    let app = app
        .layer(DefaultBodyLimit::max(limit))
        .layer(middleware::from_fn(move |mut req: Request, next: Next| {
            req.extensions_mut()
                .insert(crate::api::request::body::BodyLimit(limit));
            req.extensions_mut().insert(ctx.clone());
            next.run(req)
        }))
        .layer(CatchPanicLayer::custom(error::panic_response))
        .layer(middleware::from_fn(observe::mark_route));
    // `Router::layer` wraps each route inside its method router, before axum adds `Allow` to
    // a 405: the layers that must see the final response wrap the whole app as one service.
    Router::new()
        .fallback_service(app)
        .layer(TimeoutLayer::with_status_code(
            StatusCode::SERVICE_UNAVAILABLE,
            config.request_timeout,
        ))
        .layer(middleware::from_fn(move |req: Request, next: Next| {
            edge(policy.clone(), req, next)
        }))
        // Outside `edge`, so that its refusals (a missing Host, a declared body too large)
        // get their `instance` too.
        .layer(middleware::from_fn(error::problem_for_plain_errors))
        .layer(CompressionLayer::new().compress_when(SmallEnoughToCompress))
        .layer(config.cors.layer())
        .layer(
            TraceLayer::new_for_http()
                .make_span_with(|req: &Request| {
                    let id = req
                        .headers()
                        .get(&observe::REQUEST_ID)
                        .and_then(|v| v.to_str().ok())
                        .unwrap_or("-");
                    tracing::info_span!("request", method = %req.method(), uri = %req.uri(), request_id = %id)
                })
                .on_response(DefaultOnResponse::new().level(tracing::Level::INFO)),
        )
        .layer(middleware::from_fn(move |req: Request, next: Next| {
            observe::observe(ids.clone(), metrics.clone(), req, next)
        }))
}

/// Largest answer compressed (gzip, on the async workers: about 3 ms at this size). Larger
/// answers, and streamed ones, go out as they are: compressing 85 MB would hold a worker for
/// seconds, and the large answers that services exchange are better asked as CSV or read
/// whole over a fast link.
pub const MAX_COMPRESSED_BYTES: u64 = 256 * 1024;

/// tower-http's default rule (not tiny, not an image or event stream) for bodies of a known
/// size up to [`MAX_COMPRESSED_BYTES`].
#[derive(Clone, Copy, Debug, Default)]
struct SmallEnoughToCompress;

impl tower_http::compression::Predicate for SmallEnoughToCompress {
    fn should_compress<B: http_body::Body>(&self, response: &axum::http::Response<B>) -> bool {
        let small = http_body::Body::size_hint(response.body())
            .exact()
            .is_some_and(|n| n <= MAX_COMPRESSED_BYTES);
        small && tower_http::compression::DefaultPredicate::new().should_compress(response)
    }
}

pub(crate) async fn not_found(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    ApiError::not_found(&method, uri.path())
}

/// The protocol checks and headers of every exchange (one middleware: each costs a boxed
/// future per request):
///
/// - RFC 9112 §3.2: an HTTP/1.1 request without a `Host` header, or any request with more than
///   one, is answered 400;
/// - `X-Content-Type-Options: nosniff` on every answer (a CSV or JSON answer is never run as a
///   script or page), and the pages' CSP on HTML.
async fn edge(policy: HeaderValue, req: Request, next: Next) -> Response {
    let hosts = req.headers().get_all(header::HOST).iter().count();
    let http11 = req.version() == axum::http::Version::HTTP_11;
    let mut response = if hosts > 1 || (hosts == 0 && http11) {
        let detail = if hosts > 1 {
            format!("the request has {hosts} Host headers; send exactly one (RFC 9112 §3.2)")
        } else {
            "an HTTP/1.1 request needs a Host header (RFC 9112 §3.2)".to_string()
        };
        ApiError::bad_request(detail).into_response()
    } else {
        next.run(req).await
    };
    let headers = response.headers_mut();
    headers.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    let html = headers
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(b"text/html"));
    if html {
        headers.insert(header::CONTENT_SECURITY_POLICY, policy);
    }
    response
}
