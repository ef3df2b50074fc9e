//! The body of a request: JSON (or a CSV table for an analysis that takes one) with
//! problem+json rejections, read within its limit and time, and the representation asked for.

use crate::api::request::json::parse_json;
use crate::api::request::query::form_urlencoded_pairs;
use crate::api::response::error::ApiError;
use crate::api::response::format::Format;

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::header;
use serde_json::Value;

/// The body of a JSON request, not yet read: its handler reads it with [`JsonBody::read`],
/// within its route's limit, as JSON or as the CSV its route takes.
pub struct JsonBody(Request, crate::api::ctx::Ctx);

impl<S: Send + Sync> FromRequest<S> for JsonBody
where
    crate::api::ctx::Ctx: axum::extract::FromRef<S>,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        Ok(JsonBody(req, axum::extract::FromRef::from_ref(state)))
    }
}

/// What a route takes as a body besides JSON within the service's limit.
#[derive(Debug, Clone, Copy, Default)]
pub struct BodyRoute {
    /// The largest body it needs, when more than the service's limit (a transient's tables).
    pub min_body_bytes: usize,
    /// The CSV it takes, if any (see `csv_input`).
    pub csv: Option<crate::api::request::csv_input::CsvRoute>,
}

impl JsonBody {
    /// The body as a `Value`, with problem+json refusals, and the request's context (limits,
    /// heavy-work gate, the representation asked for).
    pub async fn read(self, route: BodyRoute) -> Result<(Value, crate::api::ctx::Ctx), ApiError> {
        let JsonBody(req, mut ctx) = self;
        (ctx.format, ctx.strict) = requested_format(&req)?;
        let content_type = req
            .headers()
            .get(header::CONTENT_TYPE)
            .map(|v| String::from_utf8_lossy(v.as_bytes()));
        // A route that takes a table takes it as CSV too (see `csv_input`).
        let takes_csv = route.csv;
        let csv = takes_csv.filter(|_| content_type.as_deref().is_some_and(is_csv));
        let or_csv = if takes_csv.is_some() {
            " (or text/csv, a table with a header row)"
        } else {
            ""
        };
        // The query, for a CSV body only (its other fields come from it).
        let query = csv.map(|_| req.uri().query().unwrap_or("").to_string());
        if let Some(coding) = req
            .headers()
            .get(header::CONTENT_ENCODING)
            .map(|v| String::from_utf8_lossy(v.as_bytes()).trim().to_string())
            .filter(|c| !c.eq_ignore_ascii_case("identity"))
        {
            // RFC 9110 §15.5.16: a content coding the server does not decode is a 415.
            return Err(ApiError::unsupported_media_type(format!(
                "request bodies are read as sent, uncompressed; got Content-Encoding: {}: send \
                 the body without it (answers are compressed on request, with Accept-Encoding)",
                coding.chars().take(40).collect::<String>()
            )));
        }
        match content_type.as_deref() {
            Some(ct) if csv.is_some() => {
                if let Some(charset) = charset(ct).filter(|c| !c.eq_ignore_ascii_case("utf-8")) {
                    return Err(ApiError::unsupported_media_type(format!(
                        "expected a CSV body in UTF-8, got charset={charset}; send UTF-8, with \
                         no charset parameter or charset=utf-8"
                    )));
                }
            }
            Some(ct) if is_json(ct) => {
                if let Some(charset) = charset(ct).filter(|c| !c.eq_ignore_ascii_case("utf-8")) {
                    return Err(ApiError::unsupported_media_type(format!(
                        "expected JSON in UTF-8 (RFC 8259), got charset={charset}; send UTF-8, \
                         with no charset parameter or charset=utf-8"
                    )));
                }
            }
            Some(ct) => {
                return Err(ApiError::unsupported_media_type(format!(
                    "expected Content-Type: application/json{or_csv}, got {ct} (with curl: -H 'Content-Type: application/json')"
                )));
            }
            None => {
                return Err(ApiError::unsupported_media_type(format!(
                    "expected Content-Type: application/json{or_csv}, got no Content-Type header"
                )));
            }
        }
        let limit = ctx.max_body_bytes.max(route.min_body_bytes);
        // A declared length over the limit is refused before a byte is read (and before hyper
        // would send `100 Continue`).
        let declared = req
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.trim().parse::<u64>().ok());
        if declared.is_some_and(|n| n > limit as u64) {
            return Err(ApiError::payload_too_large(limit));
        }
        // A large body is read only inside a heavy slot (kept for its parse and its
        // computation): the memory bodies take is then bounded by the slots times the limit,
        // not by the connections. A body of unknown length counts as large on a route whose
        // limit is.
        let large = declared.map_or(limit > LARGE_BODY_BYTES, |n| n >= LARGE_BODY_BYTES as u64);
        let early = large && ctx.batch.is_none();
        if early {
            ctx.hold(ctx.acquire_heavy()?);
        }
        let timeout = ctx.body_read_timeout;
        // Polled once before its timer is made: a small body has nearly always arrived with its
        // head, and the timer (the runtime's handle cloned, the clock read) is then not needed.
        let mut read = std::pin::pin!(read_within(req.into_body(), limit));
        let first = std::future::poll_fn(|cx| {
            std::task::Poll::Ready(std::future::Future::poll(read.as_mut(), cx))
        })
        .await;
        let read = match first {
            std::task::Poll::Ready(read) => Ok(read),
            std::task::Poll::Pending => tokio::time::timeout(timeout, read).await,
        };
        let bytes = match read {
            Err(_) => return Err(ApiError::request_timeout(timeout.as_secs_f64())),
            Ok(Ok(bytes)) => bytes,
            Ok(Err(Unread::TooLarge)) => return Err(ApiError::payload_too_large(limit)),
            Ok(Err(Unread::Failed(e))) => {
                return Err(ApiError::bad_request(format!(
                    "could not read the request body: {e}"
                )));
            }
        };
        if let Some(crate::api::request::csv_input::CsvRoute(from_csv, rows)) = csv {
            // The other fields from the query, as a GET gives them.
            let (fields, _) =
                crate::api::request::query::parse_query(query.as_deref().unwrap_or(""))
                    .map_err(ApiError::validation)?;
            let Value::Object(fields) = fields else {
                return Err(ApiError::internal());
            };
            let max_rows = rows(&ctx.limits);
            let value = if bytes.len() < LARGE_BODY_BYTES {
                from_csv(&bytes, max_rows, fields)?
            } else {
                if !early {
                    ctx.hold(ctx.acquire_heavy()?);
                }
                crate::api::observe::spawn_blocking(move || from_csv(&bytes, max_rows, fields))
                    .await
                    .map_err(|_| ApiError::internal())??
            };
            return Ok((value, ctx));
        }
        if bytes.len() < LARGE_BODY_BYTES || ctx.batch.is_some() {
            return parse_json(&bytes).map(|v| (v, ctx));
        }
        // A large body's parse tree takes about 20 times its size: parsed in a heavy slot, off
        // the async workers, and the slot is kept for the computation.
        if !early {
            ctx.hold(ctx.acquire_heavy()?);
        }
        let parsed = crate::api::observe::spawn_blocking(move || parse_json(&bytes))
            .await
            .map_err(|_| ApiError::internal())?;
        parsed.map(|v| (v, ctx))
    }
}

/// Why a body could not be read.
enum Unread {
    /// More than the route's limit.
    TooLarge,
    /// The connection's error.
    Failed(axum::Error),
}

/// The body's bytes, refused once they pass `limit`. A body that arrives in one frame (a small
/// request nearly always does) is that frame's bytes, without a copy; more frames are gathered
/// into one vector as they come (never reserved ahead from the declared length, which a
/// client could state and not send).
///
/// Written here rather than `http_body_util`'s `Limited` and `collect`, which queue every frame
/// in a list before copying them out: two allocations and a copy for the one frame of a small
/// body.
async fn read_within(mut body: axum::body::Body, limit: usize) -> Result<Bytes, Unread> {
    use http_body_util::BodyExt;
    let mut first: Option<Bytes> = None;
    let mut gathered: Vec<u8> = Vec::new();
    let mut total = 0usize;
    while let Some(frame) = body.frame().await {
        let Ok(data) = frame.map_err(Unread::Failed)?.into_data() else {
            continue; // trailers
        };
        total = total.saturating_add(data.len());
        if total > limit {
            return Err(Unread::TooLarge);
        }
        match first.take() {
            None if gathered.is_empty() => first = Some(data),
            earlier => {
                if let Some(earlier) = earlier {
                    gathered.extend_from_slice(&earlier);
                }
                gathered.extend_from_slice(&data);
            }
        }
    }
    Ok(first.unwrap_or_else(|| Bytes::from(gathered)))
}

/// Bodies from this size are parsed in a heavy slot on the blocking pool.
pub const LARGE_BODY_BYTES: usize = 256 * 1024;

/// The `charset` parameter of a media type, if any.
fn charset(content_type: &str) -> Option<&str> {
    content_type.split(';').skip(1).find_map(|p| {
        let (name, value) = p.split_once('=')?;
        name.trim()
            .eq_ignore_ascii_case("charset")
            .then(|| value.trim().trim_matches('"'))
    })
}

/// The representation a request asks for, `format=json|csv|svg|arrow|figure` in the query overriding
/// `Accept`, and whether it insists on it (see [`Format::negotiate`]).
pub fn requested_format(req: &Request) -> Result<(Format, bool), ApiError> {
    let query = req.uri().query().unwrap_or("");
    let named = form_urlencoded_pairs(query)
        .find(|(key, _)| key == "format")
        .map(|(_, value)| {
            Format::from_name(&value).ok_or_else(|| {
                ApiError::invalid_parameter(format!(
                    "the query parameter format must be one of {}; got \"{}\"",
                    Format::NAMES.join(", "),
                    value.chars().take(40).collect::<String>()
                ))
            })
        })
        .transpose()?;
    Ok(Format::negotiate(named, accept_header(req)))
}

/// The `Accept` header, if any (and readable).
pub fn accept_header(req: &Request) -> Option<&str> {
    req.headers()
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
}

fn is_csv(content_type: &str) -> bool {
    content_type.split(';').next().is_some_and(|essence| {
        essence
            .trim()
            .eq_ignore_ascii_case(crate::api::request::csv_input::TEXT_CSV)
    })
}

fn is_json(content_type: &str) -> bool {
    let essence = content_type.split(';').next().unwrap_or("").trim();
    let starts = |prefix: &str| {
        essence
            .get(..prefix.len())
            .is_some_and(|p| p.eq_ignore_ascii_case(prefix))
    };
    let ends = |suffix: &str| {
        essence.len() >= suffix.len()
            && essence
                .get(essence.len() - suffix.len()..)
                .is_some_and(|s| s.eq_ignore_ascii_case(suffix))
    };
    essence.eq_ignore_ascii_case("application/json") || (starts("application/") && ends("+json"))
}
