//! Observability: request ids and Prometheus metrics.
//!
//! - Every request gets an id: the client's `x-request-id` when it is a sane token (1–128
//!   visible ASCII characters), otherwise a generated one. It is in the request's log span and
//!   returned in the response's `x-request-id`.
//! - [`Metrics`] counts requests and their latency per route template, method and status, and
//!   renders them at `GET /metrics` in the Prometheus text format (version 0.0.4).
//!
//! Hand-written, and why: tower-http's request-id layers keep whatever id a client sends (no
//! length cap, no check that it is a visible token fit for a log line) and the feature pulls
//! in `uuid` for ids we would not use; `prometheus-client` renders OpenMetrics rather than the
//! 0.0.4 text format the dashboards and the spec use, and the `metrics` exporters bring an
//! HTTP listener of their own. What is needed here — two counters, one histogram, fixed label
//! sets (route templates, nine methods and `other`) — is the sixty lines below.

use axum::extract::{MatchedPath, Request};
use axum::http::{HeaderName, HeaderValue};
use axum::middleware::Next;
use axum::response::Response;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The header that carries the request id.
pub static REQUEST_ID: HeaderName = HeaderName::from_static("x-request-id");

/// Upper bounds of the latency histogram buckets, s.
const BUCKETS: [f64; 11] = [
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0, 5.0,
];

/// The id of one request, in its extensions.
#[derive(Debug, Clone)]
pub struct RequestId(pub String);

/// Generates ids: a prefix unique to this process start, then a counter.
#[derive(Debug)]
pub struct IdSource {
    prefix: String,
    next: AtomicU64,
}

impl IdSource {
    /// A source whose ids start with this process's start time (ns, hex) and pid.
    pub fn new() -> IdSource {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64);
        IdSource {
            prefix: format!("{:x}-{:x}", nanos, std::process::id()),
            next: AtomicU64::new(1),
        }
    }

    fn generate(&self) -> String {
        format!(
            "{}-{}",
            self.prefix,
            self.next.fetch_add(1, Ordering::Relaxed)
        )
    }
}

impl Default for IdSource {
    fn default() -> Self {
        IdSource::new()
    }
}

fn acceptable(id: &str) -> bool {
    (1..=128).contains(&id.len()) && id.bytes().all(|b| b.is_ascii_graphic())
}

/// Request and latency counts per (route, method, status).
#[derive(Debug, Default)]
pub struct Metrics {
    series: Mutex<BTreeMap<(String, String, u16), Series>>,
}

#[derive(Debug, Default, Clone)]
struct Series {
    count: u64,
    sum: f64,
    buckets: [u64; BUCKETS.len()],
}

impl Metrics {
    fn record(&self, route: &str, method: &str, status: u16, seconds: f64) {
        let Ok(mut map) = self.series.lock() else {
            return;
        };
        let s = map
            .entry((route.to_string(), method.to_string(), status))
            .or_default();
        s.count += 1;
        s.sum += seconds;
        for (bucket, bound) in s.buckets.iter_mut().zip(BUCKETS) {
            if seconds <= bound {
                *bucket += 1;
            }
        }
    }

    /// The Prometheus text exposition of every series.
    pub fn render(&self) -> String {
        let map = match self.series.lock() {
            Ok(m) => m.clone(),
            Err(_) => return String::new(),
        };
        let mut out = String::new();
        out.push_str(
            "# HELP http_requests_total Requests answered, by route, method and status.\n",
        );
        out.push_str("# TYPE http_requests_total counter\n");
        for ((route, method, status), s) in &map {
            let _ = writeln!(
                out,
                "http_requests_total{{route=\"{route}\",method=\"{method}\",status=\"{status}\"}} {}",
                s.count
            );
        }
        out.push_str(
            "# HELP http_request_duration_seconds Time to answer, by route, method and status.\n",
        );
        out.push_str("# TYPE http_request_duration_seconds histogram\n");
        for ((route, method, status), s) in &map {
            let labels = format!("route=\"{route}\",method=\"{method}\",status=\"{status}\"");
            for (bound, n) in BUCKETS.iter().zip(s.buckets) {
                let _ = writeln!(
                    out,
                    "http_request_duration_seconds_bucket{{{labels},le=\"{bound}\"}} {n}"
                );
            }
            let _ = writeln!(
                out,
                "http_request_duration_seconds_bucket{{{labels},le=\"+Inf\"}} {}",
                s.count
            );
            let _ = writeln!(
                out,
                "http_request_duration_seconds_sum{{{labels}}} {}",
                s.sum
            );
            let _ = writeln!(
                out,
                "http_request_duration_seconds_count{{{labels}}} {}",
                s.count
            );
        }
        out
    }
}

/// The route template a request matched, carried out on the response for the outer layer.
#[derive(Debug, Clone)]
pub struct Route(pub String);

/// Inner (per-route) layer: copies the matched route onto the response.
pub async fn mark_route(req: Request, next: Next) -> Response {
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map(|m| m.as_str().to_string());
    let mut response = next.run(req).await;
    if let Some(route) = route {
        response.extensions_mut().insert(Route(route));
    }
    response
}

/// The method as a metrics label: the methods of RFC 9110 and PATCH by name, any other as
/// `other`, so that invented methods cannot grow the label set.
fn method_label(method: &axum::http::Method) -> &'static str {
    use axum::http::Method;
    const KNOWN: [(Method, &str); 9] = [
        (Method::GET, "GET"),
        (Method::HEAD, "HEAD"),
        (Method::POST, "POST"),
        (Method::PUT, "PUT"),
        (Method::DELETE, "DELETE"),
        (Method::CONNECT, "CONNECT"),
        (Method::OPTIONS, "OPTIONS"),
        (Method::TRACE, "TRACE"),
        (Method::PATCH, "PATCH"),
    ];
    KNOWN
        .iter()
        .find(|(m, _)| m == method)
        .map_or("other", |(_, name)| name)
}

/// Outer layer: the request id, and the metrics of every answer (including 404s and
/// time-outs, as route `unmatched` when no route matched).
pub async fn observe(
    ids: Arc<IdSource>,
    metrics: Arc<Metrics>,
    mut req: Request,
    next: Next,
) -> Response {
    let id = req
        .headers()
        .get(&REQUEST_ID)
        .and_then(|v| v.to_str().ok())
        .filter(|v| acceptable(v))
        .map_or_else(|| ids.generate(), str::to_string);
    if let Ok(value) = HeaderValue::from_str(&id) {
        req.headers_mut().insert(REQUEST_ID.clone(), value);
    }
    req.extensions_mut().insert(RequestId(id.clone()));
    req.extensions_mut().insert(metrics.clone());
    let method = method_label(req.method());
    let started = Instant::now();
    let mut response = next.run(req).await;
    let route = response
        .extensions()
        .get::<Route>()
        .map_or("unmatched", |r| r.0.as_str())
        .to_string();
    metrics.record(
        &route,
        method,
        response.status().as_u16(),
        started.elapsed().as_secs_f64(),
    );
    if let Ok(value) = HeaderValue::from_str(&id) {
        response.headers_mut().insert(REQUEST_ID.clone(), value);
    }
    response
}

/// The log writer's count of lines it dropped (its queue full), for /metrics; unset where
/// nothing writes logs that way (tests, benchmarks).
static DROPPED_LOG_LINES: std::sync::OnceLock<tracing_appender::non_blocking::ErrorCounter> =
    std::sync::OnceLock::new();

/// Makes /metrics report `counter` as `log_lines_dropped_total` (once; later calls are
/// ignored).
pub fn count_dropped_log_lines(counter: tracing_appender::non_blocking::ErrorCounter) {
    let _ = DROPPED_LOG_LINES.set(counter);
}

/// `log_lines_dropped_total` in the Prometheus text format.
pub fn render_log_metrics() -> String {
    format!(
        "# HELP log_lines_dropped_total Log lines dropped because the log writer's queue was full.\n\
         # TYPE log_lines_dropped_total counter\n\
         log_lines_dropped_total {}\n",
        DROPPED_LOG_LINES.get().map_or(0, |c| c.dropped_lines())
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_buckets_are_cumulative() {
        let m = Metrics::default();
        m.record("/x", "GET", 200, 0.003);
        m.record("/x", "GET", 200, 0.3);
        let text = m.render();
        assert!(text.contains("http_requests_total{route=\"/x\",method=\"GET\",status=\"200\"} 2"));
        assert!(text.contains("le=\"0.005\"} 1"), "{text}");
        assert!(text.contains("le=\"1\"} 2"), "{text}");
        assert!(text.contains("le=\"+Inf\"} 2"), "{text}");
    }

    #[test]
    fn client_ids_are_kept_only_when_sane() {
        assert!(acceptable("abc-123"));
        assert!(!acceptable(""));
        assert!(!acceptable("has space"));
        assert!(!acceptable(&"x".repeat(129)));
    }
}
