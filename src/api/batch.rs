//! `POST /v1/batch`: many analyses in one request, each answered or failed on its own.

use super::error::{ApiError, ErrorResponses};
use super::input::{BodyLimit, JsonBody, Reader, kind, pointer, schema_fields};
use super::{AppState, json_response};
use axum::body::{Body, to_bytes};
use axum::extract::{Request, State};
use axum::http::{Method, header};
use axum::response::Response;
use serde::Serialize;
use serde_json::Value;
use std::sync::LazyLock;
use tower::ServiceExt;
use utoipa::ToSchema;

/// Largest answer of one item, bytes: an item past it fails with 413 alone.
pub const MAX_ITEM_RESPONSE_BYTES: usize = 16 * 1024 * 1024;

/// One analysis of the batch.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct BatchItem {
    /// The analysis, as in its route `/v1/<analysis>`: `free-response`, `forced-response`,
    /// `base-excitation`, `rotating-imbalance`, `balancing-limit`, `damping-conversions`,
    /// `transient-response`, `impact`, `equivalent-system`, `stability`, `root-locus`.
    #[schema(example = "forced-response")]
    analysis: String,
    /// Its request body, exactly as that route takes it.
    /// Example: `{"system": {"mass": 10, "stiffness": 1000}, "force": {"amplitude": 10, "frequency": 1.5}}`.
    #[schema(value_type = Object)]
    input: Value,
}

/// Request of `POST /v1/batch`.
#[derive(ToSchema)]
#[schema(example = json!({"items": [
    {"analysis": "damping-conversions", "input": {"q_factor": 20}},
    {"analysis": "forced-response", "input": {"system": {"mass": 10, "stiffness": 1000}, "force": {"amplitude": 10, "frequency": 1.5}}}
]}))]
#[allow(dead_code)]
pub struct BatchRequest {
    /// The analyses, answered in order (at most 100 by default, `MAX_BATCH_ITEMS`).
    items: Vec<BatchItem>,
}

static REQUEST_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<BatchRequest>);
static ITEM_FIELDS: LazyLock<Vec<String>> = LazyLock::new(schema_fields::<BatchItem>);

/// The answer to one item: what its route would have answered.
#[derive(Debug, Serialize, ToSchema)]
pub struct BatchResult {
    /// The analysis asked for.
    #[schema(example = "damping-conversions")]
    pub analysis: String,
    /// The HTTP status its route gives (200, or the problem's status).
    #[schema(example = 200)]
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
pub async fn batch(
    State(state): State<AppState>,
    JsonBody(body, ctx): JsonBody,
) -> Result<Response, ApiError> {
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
                                    items.push((a.clone(), input.clone()))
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
    let router = state.routes.get().cloned().ok_or_else(ApiError::internal)?;
    let mut results = Vec::with_capacity(items.len());
    for (analysis, input) in items {
        let bytes = serde_json::to_vec(&input).map_err(|_| ApiError::internal())?;
        let mut request = Request::builder()
            .method(Method::POST)
            .uri(format!("/v1/{analysis}"))
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(bytes))
            .map_err(|_| ApiError::internal())?;
        request.extensions_mut().insert(ctx.clone());
        request.extensions_mut().insert(BodyLimit(usize::MAX));
        let response = match router.clone().oneshot(request).await {
            Ok(r) => r,
            Err(never) => match never {},
        };
        let status = response.status().as_u16();
        let body = match to_bytes(response.into_body(), MAX_ITEM_RESPONSE_BYTES).await {
            Ok(b) => serde_json::from_slice(&b).unwrap_or(Value::Null),
            Err(_) => {
                serde_json::to_value(ApiError::payload_too_large(MAX_ITEM_RESPONSE_BYTES).problem())
                    .unwrap_or(Value::Null)
            }
        };
        let status = if body.is_null() && status == 200 {
            413
        } else {
            status
        };
        results.push(BatchResult {
            analysis,
            status,
            body,
        });
    }
    let succeeded = results
        .iter()
        .filter(|r| (200..300).contains(&r.status))
        .count();
    json_response(&BatchResponse {
        failed: results.len() - succeeded,
        succeeded,
        results,
    })
}
