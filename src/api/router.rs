//! The router: the analyses' routes from the registry ([`crate::api::analyses`]), the
//! service's own routes, the spec built from them, and the edge around them.

use crate::api::analyses::{analysis_routes, plot_defaults, scales, summaries, variants};
use crate::api::config::Config;
use crate::api::ctx::AppState;
use crate::api::ctx::Ctx;
use crate::api::observe;
use crate::api::observe::{Metrics, Routes};
use crate::api::pages::{
    __path_answer_worker, __path_embed, __path_figure_script, __path_health, __path_metrics_text,
    __path_openapi_document, __path_playground, __path_uplot_script, __path_uplot_style,
    answer_worker, embed, figure_script, health, metrics_text, openapi_document, playground,
    uplot_script, uplot_style,
};
use crate::api::request::query;
use crate::api::response::error::{ApiError, FieldError, Problem};
use crate::api::transport::edge::{App, not_found};
use crate::api::{batch, spec};
use axum::response::IntoResponse;
use std::sync::Arc;
use utoipa::OpenApi;
use utoipa::openapi::OpenApi as OpenApiDoc;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;
use utoipa_swagger_ui::Config as SwaggerConfig;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "vibration-api",
        description = "Single-degree-of-freedom vibration analysis: exact closed forms, units on \
every input, RFC 9457 errors naming the field.\n\n\
**Units.** Every dimensional input is a number in SI coherent units (kg, m, s, N, N/m, N·s/m, \
kg·m; a bare number for a *frequency* is in Hz) or a string `\"<number> <unit>\"` read against \
the field's dimension: `\"100 lbf/in\"`, `\"3600 rpm\"`, `\"0.25 g\"` (gravity in an acceleration \
field, grams in a mass field), `\"554 N*s/m\"`. Outputs are SI; a name carries a unit suffix \
(`_hz`, `_rad_s`, `_s`, `_deg`, ...) where the unit is not SI or is ambiguous. A value that does \
not exist is `null`, never NaN.\n\n\
**Errors** are `application/problem+json` with `type`, `title`, `status`, `detail`; a 422 has \
`errors: [{pointer, detail}]`, one per invalid field, each a JSON Pointer into the request.\n\n\
**Limits** (configurable, see the README): request bodies up to 1 MiB (`MAX_BODY_BYTES`; \
8 MiB for the routes that take tables: transient-response, shock-response-spectrum, \
vibration-severity, identify; a declared length over it is a 413 at once), received within \
20 s (then 408); series up to 1,000,000 points, sweeps up to 100,000, tables up to 100,000 \
pairs, batches up to 100 items sharing one budget of 1,000,000 points; 30 s per request \
(`REQUEST_TIMEOUT_SECS`). Every number a request gives is 0 or of a magnitude from 1e-100 to \
1e100 in SI units (else a 422 at its field). Each analysis estimates its cost from all its \
inputs before it runs (a transient's exact peak search included: a window of more than 62,500 \
periods of its fastest motion in one force segment is a 422), and its computation draws from a \
budget fixed by that estimate (past it, a 500 `budget-exceeded`, never a hang); large requests \
run in a bounded number of slots (`HEAVY_CONCURRENCY`): beyond them, 503 with `Retry-After`. A \
computation whose client has gone, or whose time is up, is stopped.\n\n\
**CSV and plots.** Series and sweeps answer CSV (`Accept: text/csv` or `format=csv`: one \
header row whose names carry units) or an SVG plot (`Accept: image/svg+xml` or `format=svg`).\n\n\
**GET.** Every analysis but the batch also answers `GET /v1/<analysis>?<query>`, its request \
flattened with dots (`?system.mass=10&system.stiffness=1000&force.amplitude=10`), for \
`<img src>` and links: same validation (each error names its `parameter`), `ETag` and \
`Cache-Control: public, max-age=86400`.\n\n\
**Tracing.** Every answer carries `x-request-id` (the client's, or a generated one); \
`GET /metrics` gives Prometheus counters and latency histograms.",
        license(name = "MIT", identifier = "MIT"),
    ),
    components(schemas(
        Problem,
        FieldError,
        crate::api::response::plot::FigureData,
        crate::api::response::plot::PanelData,
        crate::api::response::plot::LineData,
        crate::api::response::plot::Mark
    )),
    tags(
        (name = "analyses", description = "Vibration analyses: POST a JSON request, get SI results."),
        (name = "service", description = "Health and documentation."),
    )
)]
struct ApiDoc;

/// The routes with their documentation, before state and the edge.
fn documented_routes() -> OpenApiRouter<AppState> {
    let router = OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(playground))
        .routes(routes!(answer_worker))
        .routes(routes!(figure_script))
        .routes(routes!(uplot_script))
        .routes(routes!(uplot_style))
        .routes(routes!(embed))
        .routes(routes!(health))
        .routes(routes!(openapi_document))
        .routes(routes!(metrics_text))
        .routes(routes!(batch::batch));
    analysis_routes(router)
}

/// The OpenAPI document of the service, as JSON.
pub fn openapi() -> serde_json::Value {
    spec().clone()
}

/// The spec, built once: the router, its GET forms and the served document all read it.
fn spec() -> &'static serde_json::Value {
    static SPEC: std::sync::LazyLock<serde_json::Value> = std::sync::LazyLock::new(|| {
        let (_, mut doc): (_, OpenApiDoc) = documented_routes().split_for_parts();
        doc.info.version = env!("CARGO_PKG_VERSION").to_string();
        let mut value = serde_json::to_value(&doc).unwrap_or_default();
        crate::api::request::schema::finish_quantity_fields(&mut value);
        query::document_get(&mut value);
        spec::finish(
            &mut value,
            &plot_defaults(),
            &summaries(),
            &variants(),
            &scales(),
        );
        value
    });
    &SPEC
}

/// The OpenAPI document as served at `/openapi.json` and committed in `openapi/openapi.json`.
pub fn openapi_json() -> String {
    let mut text = serde_json::to_string_pretty(spec()).unwrap_or_default();
    text.push('\n');
    text
}

/// The docs' routes ([`docs`]: the page, and utoipa-swagger-ui's files under it).
const DOCS_ROUTES: [&str; 3] = ["/docs", "/docs/", "/docs/{*rest}"];

/// `/docs`: Swagger UI (utoipa-swagger-ui's files) with a page of our own around it — a phone's
/// viewport and a way back to the playground, which its stock `index.html` lacks. The routes
/// are those `SwaggerUi` registers ([`DOCS_ROUTES`]); every file but the page is its.
fn docs() -> axum::Router<AppState> {
    let config = Arc::new(
        SwaggerConfig::new(["/openapi.json"])
            .validator_url("none")
            .try_it_out_enabled(true),
    );
    let file = move |axum::extract::Path(rest): axum::extract::Path<String>| {
        let config = Arc::clone(&config);
        async move {
            if rest == "index.html" {
                return docs_page().into_response();
            }
            match utoipa_swagger_ui::serve(&rest, config) {
                Ok(Some(file)) => {
                    let mut answer = (
                        [(axum::http::header::CONTENT_TYPE, file.content_type)],
                        file.bytes.into_owned(),
                    )
                        .into_response();
                    // Stored compressed, sent so (as utoipa-swagger-ui's own handler does).
                    if file.gzpipped {
                        answer.headers_mut().insert(
                            axum::http::header::CONTENT_ENCODING,
                            axum::http::HeaderValue::from_static("gzip"),
                        );
                    }
                    answer
                }
                Ok(None) => ApiError::not_found(&axum::http::Method::GET, &format!("/docs/{rest}"))
                    .into_response(),
                Err(e) => {
                    tracing::error!(request_id = %observe::request_id(), error = %e, "the docs' files");
                    ApiError::internal().into_response()
                }
            }
        }
    };
    axum::Router::new()
        .route(
            DOCS_ROUTES[0],
            axum::routing::get(|| async { axum::response::Redirect::to(DOCS_ROUTES[1]) }),
        )
        .route(DOCS_ROUTES[1], axum::routing::get(|| async { docs_page() }))
        .route(DOCS_ROUTES[2], axum::routing::get(file))
}

/// The docs' page: Swagger UI's `index.html` with a viewport, a title and a link back.
fn docs_page() -> axum::response::Response {
    (
        [(
            axum::http::header::CONTENT_TYPE,
            axum::http::HeaderValue::from_static("text/html; charset=utf-8"),
        )],
        include_str!("docs.html"),
    )
        .into_response()
}

/// The whole service: routes, docs, and the edge (request ids, problem+json for every error,
/// time limit, panics caught, gzip, CORS, metrics, the access log).
pub fn router(config: &Config) -> App {
    // The routes' templates for the metrics: the spec's paths are the routes (GET and POST of
    // an analysis share theirs), and the docs'.
    let templates = spec()["paths"]
        .as_object()
        .into_iter()
        .flat_map(|paths| paths.keys().map(String::as_str))
        .chain(DOCS_ROUTES);
    let metrics = Arc::new(Metrics::new(Routes::new(templates)));
    let state = AppState::new(openapi_json(), Ctx::of_service(config, metrics.clone()));
    let (routes, _) = documented_routes().split_for_parts();
    let app = routes.merge(docs()).fallback(not_found).with_state(state);
    App::with_metrics(app, config, metrics)
}
