//! The server settings that shape the router: limits, CORS origins, frame ancestors.

use axum::http::HeaderValue;
use std::time::Duration;

/// The body limit of the routes that take tables (a transient's forces, a shock's or a
/// severity record's accelerations, an identified record): 100,000 pairs as JSON numbers or
/// strings with units fit in it.
pub const TABLE_MAX_BODY_BYTES: usize = 8 * 1024 * 1024;

/// The body limit of an analysis that takes a measured record of up to `MAX_SERIES_POINTS`
/// samples (a million samples of 20 characters, with their times as CSV: some 30 MB).
pub const RECORD_MAX_BODY_BYTES: usize = 48 * 1024 * 1024;

/// The body limit of an analysis that takes two records of up to `MAX_SERIES_POINTS` samples
/// on one clock (an FRF's input and output): twice a record's.
pub const PAIRED_RECORD_MAX_BODY_BYTES: usize = 2 * RECORD_MAX_BODY_BYTES;

/// The most header fields a request may carry (hyper's default, set here so that the 431's
/// detail states it).
pub const MAX_HEADERS: usize = 100;

/// The longest query string read, bytes (a GET's; the edge and the accept loop hold a head
/// to room for it).
pub const MAX_QUERY_BYTES: usize = 16 * 1024;

/// The largest request head read, bytes: the request line and headers, buffered until the
/// head is complete. Room for a GET's longest query (`MAX_QUERY_BYTES`, 16 KiB) and 16 KiB
/// of headers. hyper's default, 408 KiB, let 4,096 connections that each send a large head
/// slowly (within the header-read timeout) hold 1.6 GB, past the 1 GiB the deployment gives
/// the service (measured: 300 connections, +118 MB). hyper looks at the limit when a read
/// leaves the head incomplete, so a head that arrives in one piece may pass it by one read
/// (a 40 KB one does); one held open is refused past it (300 connections holding 30 KB heads:
/// +11 MB; sending 400 KB: refused, +1 MB). hyper's own limit on the target alone, 65,534
/// bytes, is beyond it.
pub const MAX_HEAD_BYTES: usize = 32 * 1024;

/// Default limit on a request body: 1 MiB.
pub const DEFAULT_MAX_BODY_BYTES: usize = 1024 * 1024;
/// Default limit on the time to answer one request.
pub const DEFAULT_REQUEST_TIMEOUT: Duration = Duration::from_secs(30);

/// Server settings that shape the router.
#[derive(Debug, Clone)]
pub struct Config {
    /// Largest accepted request body, bytes (`MAX_BODY_BYTES`).
    pub max_body_bytes: usize,
    /// Longest time to answer a request before a 503 (`REQUEST_TIMEOUT_SECS`).
    pub request_timeout: Duration,
    /// Sizes and concurrency of the work one request may ask for.
    pub limits: Limits,
    /// The origins whose browser pages may call the service (CORS): any origin by default.
    pub cors: CorsOrigins,
    /// Connection limits and timeouts (see [`crate::api::transport::serve`]).
    pub connections: ConnLimits,
    /// Which pages may frame the playground and `/docs`.
    pub frame_ancestors: FrameAncestors,
}

/// Which web origins may call the service from a browser (`CORS_ALLOWED_ORIGINS`). Never with
/// credentials: the service has no cookies or authentication to share.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum CorsOrigins {
    /// Any origin (`*`), the default.
    #[default]
    Any,
    /// Only these, such as `https://lab.example.org`.
    List(Vec<String>),
}

impl CorsOrigins {
    /// Reads `*` or a comma-separated list of origins (`scheme://host[:port]`, no path).
    pub fn parse(text: &str) -> Result<CorsOrigins, String> {
        let text = text.trim();
        if text == "*" {
            return Ok(CorsOrigins::Any);
        }
        let mut origins = Vec::new();
        for origin in text.split(',').map(str::trim).filter(|o| !o.is_empty()) {
            let origin = origin.trim_end_matches('/');
            let rest = origin
                .strip_prefix("https://")
                .or_else(|| origin.strip_prefix("http://"));
            match rest {
                Some(host)
                    if !host.is_empty()
                        && host
                            .chars()
                            .all(|c| c.is_ascii_alphanumeric() || ".-:[]".contains(c)) =>
                {
                    origins.push(origin.to_ascii_lowercase())
                }
                _ => {
                    return Err(format!(
                        "invalid origin {origin:?}: expected scheme://host[:port], such as \
                         https://lab.example.org, or * for any origin"
                    ));
                }
            }
        }
        if origins.is_empty() {
            return Err("no origin given: a comma-separated list, or * for any origin".into());
        }
        Ok(CorsOrigins::List(origins))
    }

    /// The origins as header values, `None` for any origin.
    pub(crate) fn header_values(&self) -> Option<Vec<HeaderValue>> {
        match self {
            CorsOrigins::Any => None,
            CorsOrigins::List(list) => Some(
                list.iter()
                    .filter_map(|o| HeaderValue::from_str(o).ok())
                    .collect(),
            ),
        }
    }
}

/// Which pages may put the service's own pages (the playground, `/docs`) in a frame: the CSP
/// `frame-ancestors` directive (`FRAME_ANCESTORS`). Plots embedded with `<img>` and answers
/// fetched by a portal's script are not framing and need no entry here (they follow CORS).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum FrameAncestors {
    /// Only the service's own pages (`'self'`), the default.
    #[default]
    SelfOnly,
    /// Any page (`*`).
    Any,
    /// The service's own pages and these origins.
    List(Vec<String>),
}

impl FrameAncestors {
    /// Reads `'self'` (or `self`), `*`, or a comma-separated list of origins.
    pub fn parse(text: &str) -> Result<FrameAncestors, String> {
        match text.trim() {
            "'self'" | "self" => Ok(FrameAncestors::SelfOnly),
            "*" => Ok(FrameAncestors::Any),
            list => match CorsOrigins::parse(list)? {
                CorsOrigins::List(origins) => Ok(FrameAncestors::List(origins)),
                CorsOrigins::Any => Ok(FrameAncestors::Any),
            },
        }
    }

    /// The directive's sources.
    pub(crate) fn sources(&self) -> String {
        match self {
            FrameAncestors::SelfOnly => "'self'".into(),
            FrameAncestors::Any => "*".into(),
            FrameAncestors::List(list) => format!("'self' {}", list.join(" ")),
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Config {
            max_body_bytes: DEFAULT_MAX_BODY_BYTES,
            request_timeout: DEFAULT_REQUEST_TIMEOUT,
            limits: Limits::default(),
            cors: CorsOrigins::Any,
            connections: ConnLimits::default(),
            frame_ancestors: FrameAncestors::default(),
        }
    }
}

/// How much work one request may ask for, and how much heavy work runs at once.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Limits {
    /// Most samples in a series (`MAX_SERIES_POINTS`, default 1,000,000).
    pub max_series_points: u64,
    /// Most frequencies in a sweep, values in a root locus or damping sweep
    /// (`MAX_SWEEP_POINTS`, default 100,000).
    pub max_sweep_points: u64,
    /// Most (time, force) pairs in a tabulated force (`MAX_TABLE_PAIRS`, default 100,000).
    pub max_table_pairs: usize,
    /// Most items in one batch (`MAX_BATCH_ITEMS`, default 100).
    pub max_batch_items: usize,
    /// Heavy requests computed at once (`HEAVY_CONCURRENCY`, default: the number of CPUs);
    /// beyond it a heavy request is answered 503 with `Retry-After`.
    pub heavy_concurrency: usize,
    /// Points (samples, sweep values, table pairs) from which a request is heavy
    /// (`HEAVY_THRESHOLD`, default 20,000).
    pub heavy_threshold: u64,
    /// The most points (samples, sweep values, evaluations) a GET may cost (`MAX_GET_COST`,
    /// default 4,000,000: at some 50 ns a point, about 0.2 s of one core): a GET is what an
    /// `<img>` tag, a link preview or a crawler sends, and two of them holding both heavy
    /// slots for seconds would turn every other heavy request away. A POST takes up to its
    /// analysis's own limits.
    pub max_get_cost: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_series_points: 1_000_000,
            max_sweep_points: 100_000,
            max_table_pairs: 100_000,
            max_batch_items: 100,
            heavy_concurrency: std::thread::available_parallelism().map_or(2, |n| n.get()),
            heavy_threshold: 20_000,
            max_get_cost: 4_000_000,
        }
    }
}

/// Connection limits and timeouts (see `transport::serve`'s documentation).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConnLimits {
    /// Time to receive a request's headers (`HEADER_READ_TIMEOUT_SECS`, default 10 s).
    pub header_read_timeout: Duration,
    /// Time an idle connection is kept for the next request (`KEEP_ALIVE_TIMEOUT_SECS`,
    /// default 75 s).
    pub keep_alive_timeout: Duration,
    /// Time a client may take none of a pending answer (`WRITE_TIMEOUT_SECS`, default 10 s).
    pub write_timeout: Duration,
    /// Time to receive a request's whole body (`BODY_READ_TIMEOUT_SECS`, default 20 s); past
    /// it, 408.
    pub body_read_timeout: Duration,
    /// Connections open at once (`MAX_CONNECTIONS`, default 4096).
    pub max_connections: usize,
    /// Time given to in-flight requests on shutdown (`DRAIN_TIMEOUT_SECS`, default 30 s).
    pub drain_timeout: Duration,
}

impl Default for ConnLimits {
    fn default() -> Self {
        ConnLimits {
            header_read_timeout: Duration::from_secs(10),
            keep_alive_timeout: Duration::from_secs(75),
            write_timeout: Duration::from_secs(10),
            body_read_timeout: Duration::from_secs(20),
            max_connections: 4096,
            drain_timeout: Duration::from_secs(30),
        }
    }
}

/// The Content-Security-Policy of the service's pages (the playground, `/docs`): everything
/// from the service itself, inline scripts and styles (both pages have them), no other origin;
/// framed only by the pages [`FrameAncestors`] allows.
pub fn page_policy(frame_ancestors: &FrameAncestors) -> HeaderValue {
    let policy = format!(
        "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; \
         script-src 'self' 'unsafe-inline'; connect-src 'self'; frame-ancestors {}",
        frame_ancestors.sources()
    );
    HeaderValue::from_str(&policy).unwrap_or(HeaderValue::from_static(
        "default-src 'self'; frame-ancestors 'self'",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_ancestors_are_self_any_or_a_checked_list() {
        assert_eq!(
            FrameAncestors::parse("'self'"),
            Ok(FrameAncestors::SelfOnly)
        );
        assert_eq!(
            FrameAncestors::parse(" self "),
            Ok(FrameAncestors::SelfOnly)
        );
        assert_eq!(FrameAncestors::parse("*"), Ok(FrameAncestors::Any));
        let list = FrameAncestors::parse("https://lab.example.org, http://localhost:3000")
            .expect("a list");
        assert_eq!(
            list.sources(),
            "'self' https://lab.example.org http://localhost:3000"
        );
        assert!(FrameAncestors::parse("lab.example.org").is_err());
        assert!(FrameAncestors::parse("https://a.org; script-src *").is_err());
        assert!(FrameAncestors::parse("https://a.org;script-src").is_err());
        let policy = page_policy(&list);
        assert!(policy.to_str().is_ok_and(|p| {
            p.ends_with("frame-ancestors 'self' https://lab.example.org http://localhost:3000")
        }));
    }
}
