//! `POST /v1/batch`: many analyses in one request, each answered or failed on its own.

use crate::api::observe;
use crate::api::request::body::JsonBody;
use crate::api::request::input::{Reader, kind};
use crate::api::request::pointer::pointer;
use crate::api::request::schema::schema_fields;
use crate::api::response::answer;
use crate::api::response::error::{self, ApiError, ErrorResponses};
use crate::api::response::format::Format;
use crate::api::{ctx::BatchBudget, ctx::CancelOnDrop, ctx::Ctx};
use crate::solver::cancel;
use axum::body::to_bytes;
use axum::http::{HeaderValue, Method, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use serde_json::Value;
use std::sync::LazyLock;
use std::sync::{Arc, Mutex};
use utoipa::ToSchema;

/// Largest answer of one item, bytes: an item past it fails with 413 alone.
pub const MAX_ITEM_RESPONSE_BYTES: usize = 16 * 1024 * 1024;

/// One analysis of the batch.
#[derive(ToSchema)]
pub struct BatchItem {
    /// The analysis, as in its route `/v1/<analysis>`: `free-response`, `forced-response`,
    /// `base-excitation`, `rotating-imbalance`, `balancing-limit`, `damping-conversions`,
    /// `transient-response`, `impact`, `equivalent-system`, `stability`, `root-locus`.
    #[schema(example = "forced-response", value_type = crate::api::analyses::Analysis)]
    pub analysis: String,
    /// Its request body, exactly as that route takes it.
    /// Example: `{"system": {"mass": 10, "stiffness": 1000}, "force": {"amplitude": 10, "frequency": 1.5}}`.
    #[schema(value_type = Object)]
    pub input: Value,
}

/// Request of `POST /v1/batch`.
#[derive(ToSchema)]
#[schema(example = json!({"items": [
    {"analysis": "damping-conversions", "input": {"q_factor": 20}},
    {"analysis": "forced-response", "input": {"system": {"mass": 10, "stiffness": 1000}, "force": {"amplitude": 10, "frequency": 1.5}}}
]}))]
pub struct BatchRequest {
    /// The analyses, answered in order (at most 100 by default, `MAX_BATCH_ITEMS`).
    pub items: Vec<BatchItem>,
}

static REQUEST_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BatchRequest>);
static ITEM_FIELDS: LazyLock<Vec<&'static str>> = LazyLock::new(schema_fields::<BatchItem>);

/// The answer to one item: what its route would have answered.
#[answer]
#[derive(Debug, Serialize, ToSchema)]
pub struct BatchResult {
    /// The analysis asked for.
    #[schema(example = "damping-conversions", value_type = crate::api::analyses::Analysis)]
    pub analysis: String,
    /// The HTTP status its route gives (200, or the problem's status).
    #[schema(example = 200)]
    #[unit("1")]
    pub status: u16,
    /// The route's JSON answer: the analysis, or a problem (RFC 9457, pointers into this
    /// item's `input`).
    /// Example: `{"damping_ratio": 0.025}`.
    #[schema(value_type = Object)]
    pub body: Value,
}

/// Response of `POST /v1/batch`.
#[derive(Debug, Serialize, ToSchema)]
pub struct BatchResponse {
    /// One result per item, in order.
    pub results: Vec<BatchResult>,
    /// Items answered 2xx.
    #[schema(example = 2)]
    pub succeeded: usize,
    /// Items that failed.
    #[schema(example = 0)]
    pub failed: usize,
}

/// Many analyses in one request (parameter studies): each item is answered by its route as if
/// sent alone — same validation, limits and problem details — and fails on its own.
#[utoipa::path(
    post,
    path = "/v1/batch",
    tag = "analyses",
    request_body(content = BatchRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "One result per item; per-item failures are in the results.",
         body = BatchResponse, content_type = "application/json"),
        ErrorResponses
    )
)]
pub async fn batch(body: JsonBody) -> Result<Response, ApiError> {
    let (body, ctx) = body.read(Default::default()).await?;
    // As every JSON-only analysis: a representation insisted on that a batch has not is a 406.
    if ctx.format != Format::Json && ctx.strict {
        return Err(crate::api::response::csv::nothing_to_show(
            ctx.format,
            "a batch answers with JSON only (each item's answer is JSON)",
        ));
    }
    let mut r = Reader::new();
    let mut items = Vec::new();
    if let Some(map) = r.object(&body, "", &REQUEST_FIELDS) {
        match map.get("items") {
            Some(Value::Array(list)) if list.len() <= ctx.limits.max_batch_items => {
                for (i, item) in list.iter().enumerate() {
                    let at = pointer("/items", &i.to_string());
                    let Some(obj) = r.object(item, &at, &ITEM_FIELDS) else {
                        continue;
                    };
                    match obj.get("analysis") {
                        Some(Value::String(a))
                            if a != "batch"
                                && !a.is_empty()
                                && a.bytes().all(|b| b.is_ascii_lowercase() || b == b'-') =>
                        {
                            match obj.get("input") {
                                Some(input @ Value::Object(_)) => {
                                    items.push(BatchItem {
                                        analysis: a.clone(),
                                        input: input.clone(),
                                    })
                                }
                                Some(other) => r.error(
                                    pointer(&at, "input"),
                                    format!("expected the analysis's request body, a JSON object, got {}", kind(other)),
                                ),
                                None => r.error(
                                    pointer(&at, "input"),
                                    "required: the analysis's request body",
                                ),
                            }
                        }
                        Some(Value::String(a)) if a == "batch" => {
                            r.error(pointer(&at, "analysis"), "a batch cannot contain a batch");
                        }
                        other => r.error(
                            pointer(&at, "analysis"),
                            format!(
                                "expected the name of an analysis such as \"free-response\", got {}",
                                other.map_or("nothing", kind)
                            ),
                        ),
                    }
                }
            }
            Some(Value::Array(list)) => r.error(
                "/items",
                format!(
                    "at most {} items, got {}",
                    ctx.limits.max_batch_items,
                    list.len()
                ),
            ),
            other => r.error(
                "/items",
                format!(
                    "required: an array of {{analysis, input}}, got {}",
                    other.map_or("nothing", kind)
                ),
            ),
        }
    }
    r.finish()?;
    // One budget for the whole batch: what its items declare is checked before anything runs,
    // and what they really cost is drawn from it as they run (see `BatchBudget`).
    let limit = ctx.limits.max_series_points;
    let declared: u64 = items
        .iter()
        .map(|item| declared_points(&item.input))
        .fold(0, u64::saturating_add);
    if declared > limit {
        return Err(ApiError::field(
            "/items",
            format!(
                "the items ask for about {declared} points in all (samples, sweep values, \
                 table pairs); one batch may compute {limit} (MAX_SERIES_POINTS, shared by its \
                 items): split the batch"
            ),
        ));
    }
    let mut item_ctx = ctx.clone();
    item_ctx.batch = Some(Arc::new(Mutex::new(BatchBudget::new(limit))));
    // Each item is answered in JSON, as if sent alone by POST.
    (item_ctx.format, item_ctx.strict, item_ctx.query) = (Format::Json, false, false);
    let token = cancel::Token::with_budget(
        crate::api::ctx::work_budget(limit),
        Some(std::time::Instant::now() + ctx.request_timeout),
    );
    let _on_drop = CancelOnDrop(token.clone());
    let runtime = tokio::runtime::Handle::current();
    // The items run one after another on one blocking thread, in one cancellation scope; their
    // answers are copied into the batch's answer as they come, never parsed again.
    let answered = observe::spawn_blocking(move || {
        cancel::scope(&token, || {
            answer_items(&runtime, item_ctx, BatchRequest { items }, &token)
        })
    })
    .await
    .map_err(|e| {
        tracing::error!(request_id = %observe::request_id(), error = %e, "a batch failed");
        ApiError::internal()
    })??;
    Ok((
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        answered,
    )
        .into_response())
}

/// The points an item's input asks for, about: every `points` it gives, and the length of
/// every array in it (a force table, a list of springs), at least 1.
fn declared_points(input: &Value) -> u64 {
    match input {
        Value::Object(map) => map
            .iter()
            .map(|(k, v)| match (k.as_str(), v) {
                ("points", Value::Number(n)) => n.as_u64().unwrap_or(u64::MAX),
                _ => declared_points(v),
            })
            .fold(1, u64::saturating_add),
        Value::Array(list) => list
            .iter()
            .map(declared_points)
            .fold(list.len() as u64, u64::saturating_add),
        _ => 0,
    }
}

/// Answers the items in order, each by its analysis (a panic in one is that item's 500), and
/// writes the batch's JSON answer.
fn answer_items(
    runtime: &tokio::runtime::Handle,
    ctx: Ctx,
    batch: BatchRequest,
    token: &cancel::Token,
) -> Result<Vec<u8>, ApiError> {
    let mut out = Vec::with_capacity(256 * batch.items.len());
    out.extend_from_slice(b"{\"results\":[");
    let (mut succeeded, mut failed) = (0usize, 0usize);
    for (n, BatchItem { analysis, input }) in batch.items.into_iter().enumerate() {
        if token.is_set() {
            let points = ctx.limits.max_series_points;
            return Err(crate::api::ctx::stopped(token, points).unwrap_or_else(ApiError::cancelled));
        }
        let path = format!("/v1/{analysis}");
        let answered = match crate::api::analyses::answer_item(&analysis, input, ctx.clone()) {
            Some(answer) => std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                runtime.block_on(async {
                    let response = answer.await.unwrap_or_else(IntoResponse::into_response);
                    let status = response.status().as_u16();
                    (
                        status,
                        to_bytes(response.into_body(), MAX_ITEM_RESPONSE_BYTES).await,
                    )
                })
            }))
            .unwrap_or_else(|_| {
                tracing::error!(request_id = %observe::request_id(), analysis, "a batch item panicked");
                (500, Ok(problem_bytes(&ApiError::internal(), &path)))
            }),
            None => {
                let e = ApiError::not_found(&Method::POST, &path);
                (404, Ok(problem_bytes(&e, &path)))
            }
        };
        let (mut status, body) = answered;
        let body = match body {
            Ok(b) if status >= 400 && is_json(&b) => error::with_instance(b, &path),
            Ok(b) if is_json(&b) => b,
            Ok(_) => {
                status = 500;
                problem_bytes(&ApiError::internal(), &path)
            }
            Err(_) => {
                status = 413;
                problem_bytes(&ApiError::payload_too_large(MAX_ITEM_RESPONSE_BYTES), &path)
            }
        };
        if (200..300).contains(&status) {
            succeeded += 1;
        } else {
            failed += 1;
        }
        if n > 0 {
            out.push(b',');
        }
        out.extend_from_slice(b"{\"analysis\":");
        serde_json::to_writer(&mut out, &analysis).map_err(|_| ApiError::internal())?;
        out.extend_from_slice(format!(",\"status\":{status},\"body\":").as_bytes());
        out.extend_from_slice(&body);
        out.push(b'}');
    }
    out.extend_from_slice(format!("],\"succeeded\":{succeeded},\"failed\":{failed}}}").as_bytes());
    Ok(out)
}

/// Whether bytes are one JSON value (checked without building it).
fn is_json(bytes: &[u8]) -> bool {
    serde_json::from_slice::<serde::de::IgnoredAny>(bytes).is_ok()
}

fn problem_bytes(e: &ApiError, path: &str) -> axum::body::Bytes {
    error::with_instance(
        serde_json::to_vec(e.problem()).unwrap_or_default().into(),
        path,
    )
}
