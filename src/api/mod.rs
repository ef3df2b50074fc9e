//! The HTTP layer: routes, their OpenAPI description, layers, configuration.
//!
//! Routes are registered with their documentation through utoipa-axum's `OpenApiRouter`, so a
//! route cannot exist undocumented; [`router`] is used by the server and by the tests alike.

pub mod amplitude;
pub mod analysis;
pub mod arrow;
pub mod balancing;
pub mod base_excitation;
pub mod batch;
pub mod csv;
pub mod csv_input;
pub mod damping;
pub mod equivalent;
pub mod error;
pub mod field_balancing;
pub mod forced_response;
pub mod format;
pub mod free_response;
pub mod identify;
pub mod impact;
pub mod input;
pub mod json;
mod names;
pub mod observe;
pub mod plot;
pub mod query;
pub mod random_vibration;
pub mod rotating_imbalance;
pub mod serve;
pub mod severity;
pub mod shock;
mod spec;
pub mod stability;
pub mod sweep;
pub mod system;
pub mod transient;

use crate::solver::cancel;
use axum::extract::{DefaultBodyLimit, Request};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::{Json, Router};
use error::{ApiError, FieldError, Problem};
use serde::Serialize;
use std::sync::Arc;
use std::time::Duration;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::compression::CompressionLayer;
use tower_http::cors::CorsLayer;
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use utoipa::openapi::OpenApi as OpenApiDoc;
use utoipa::{OpenApi, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;
use utoipa_swagger_ui::{Config as SwaggerConfig, SwaggerUi};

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
    /// Connection limits and timeouts (see [`serve`]).
    pub connections: serve::ConnLimits,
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

    fn layer(&self) -> CorsLayer {
        use axum::http::Method;
        use tower_http::cors::{AllowOrigin, Any};
        let base = CorsLayer::new()
            .allow_methods([Method::GET, Method::HEAD, Method::POST])
            .allow_headers(Any)
            .expose_headers(Any)
            .max_age(Duration::from_secs(3600));
        match self {
            CorsOrigins::Any => base.allow_origin(Any),
            CorsOrigins::List(list) => base.allow_origin(AllowOrigin::list(
                list.iter().filter_map(|o| HeaderValue::from_str(o).ok()),
            )),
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
    fn sources(&self) -> String {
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
            connections: serve::ConnLimits::default(),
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
        }
    }
}

/// A slot of heavy work, held while it lives: work that outlives its closure (a body streamed
/// after the handler returns) takes it along.
#[derive(Debug)]
pub struct Slot {
    /// Released when the work (or the body it streams) is done.
    _permit: Option<tokio::sync::OwnedSemaphorePermit>,
    /// Write a streamed body in place, on this thread: a batch item, whose thread the batch
    /// blocks on (a second blocking task could wait behind it in a full pool).
    in_place: bool,
}

impl Slot {
    fn new(permit: Option<tokio::sync::OwnedSemaphorePermit>) -> Slot {
        Slot {
            _permit: permit,
            in_place: false,
        }
    }
}

/// What a handler needs besides the body: the limits and the gate for heavy work.
#[derive(Debug, Clone)]
pub struct Ctx {
    /// The limits in force.
    pub limits: Arc<Limits>,
    heavy: Arc<tokio::sync::Semaphore>,
    /// The representation asked for (`format=` or `Accept`): JSON, or a series or sweep as CSV
    /// or SVG.
    pub format: format::Format,
    /// Whether that representation is insisted on (named by `format=`, or an `Accept` that
    /// takes no JSON): then an analysis with no such representation answers 406, not JSON.
    pub strict: bool,
    /// Whether the request came as a GET query (its errors then name their parameter).
    pub query: bool,
    /// The budget of the batch this request is an item of (computed in the batch's thread and
    /// slot), if it is one.
    pub batch: Option<Arc<std::sync::Mutex<BatchBudget>>>,
    /// The time allowed to receive a request's body.
    pub body_read_timeout: Duration,
    /// The time allowed to answer a request (`REQUEST_TIMEOUT_SECS`): the deadline of its
    /// computation too.
    pub request_timeout: Duration,
    /// A heavy slot taken to parse a large body, kept for the computation it leads to.
    held: Option<Arc<std::sync::Mutex<Option<tokio::sync::OwnedSemaphorePermit>>>>,
}

impl Ctx {
    fn new(limits: &Limits, body_read_timeout: Duration, request_timeout: Duration) -> Ctx {
        Ctx {
            limits: Arc::new(limits.clone()),
            heavy: Arc::new(tokio::sync::Semaphore::new(limits.heavy_concurrency.max(1))),
            format: format::Format::Json,
            strict: false,
            query: false,
            batch: None,
            body_read_timeout,
            request_timeout,
            held: None,
        }
    }

    /// Runs the work of one request, whose cost `points` (samples, sweep values, evaluations of
    /// a closed form: see each analysis) was estimated from all its inputs before it starts:
    ///
    /// - below [`INLINE_POINTS`], at once on the async worker (microseconds);
    /// - otherwise on the blocking pool, stopped (see [`crate::solver::cancel`]) when the
    ///   request is dropped because its client has gone or its time is up;
    /// - at or over the heavy threshold only in one of the heavy slots, else 503 with
    ///   `Retry-After`; this bounds the memory and CPU a burst of large requests can take. A
    ///   request inside a batch runs in the batch's slot.
    pub async fn run<F>(&self, points: u64, work: F) -> Result<Response, ApiError>
    where
        F: FnOnce(Slot) -> Result<Response, ApiError> + Send + 'static,
    {
        if let Some(batch) = &self.batch {
            // A batch item is already on a blocking thread, in the batch's scope; it draws on
            // the batch's budget, and the batch takes a heavy slot once its work makes it heavy.
            let mut budget = batch.lock().map_err(|_| ApiError::internal())?;
            budget.charge(points, self)?;
            drop(budget);
            let result = work(Slot {
                _permit: None,
                in_place: true,
            });
            // Stopped inside the batch's token: this item's answer is incomplete.
            let stop = cancel::current().and_then(|token| stopped(&token, points));
            return stop.map_or(result, Err);
        }
        // Every computation, inline or pooled, runs inside a token that carries its budget
        // (from the estimate) and the request's deadline: a loop the estimate got wrong ends
        // the request with a 500, never a hang.
        let token = cancel::Token::with_budget(
            work_budget(points),
            Some(std::time::Instant::now() + self.request_timeout),
        );
        if points < INLINE_POINTS.min(self.limits.heavy_threshold) {
            let result = cancel::scope(&token, || work(Slot::new(None)));
            return stopped(&token, points).map_or(result, Err);
        }
        let held = self.held.as_ref().and_then(|h| h.lock().ok()?.take());
        let permit = if points >= self.limits.heavy_threshold {
            Some(match held {
                Some(p) => p,
                None => self.acquire_heavy()?,
            })
        } else {
            None
        };
        // Set when this future is dropped: by the time-out layer, or by hyper when the client
        // has gone. A finished computation does not look at it any more.
        let _on_drop = CancelOnDrop(token.clone());
        let result = tokio::task::spawn_blocking(move || {
            let result = cancel::scope(&token, || work(Slot::new(permit)));
            stopped(&token, points).map_or(result, Err)
        })
        .await;
        result.unwrap_or_else(|e| {
            tracing::error!(error = %e, "a blocking task failed");
            Err(ApiError::internal())
        })
    }

    /// Keeps a heavy slot (taken to parse a large body) for this request's computation.
    pub fn hold(&mut self, permit: tokio::sync::OwnedSemaphorePermit) {
        self.held = Some(Arc::new(std::sync::Mutex::new(Some(permit))));
    }

    /// One of the heavy slots, or 503 at once.
    pub fn acquire_heavy(&self) -> Result<tokio::sync::OwnedSemaphorePermit, ApiError> {
        self.heavy
            .clone()
            .try_acquire_owned()
            .map_err(|_| ApiError::busy(self.limits.heavy_concurrency))
    }
}

/// The work one batch may do in all, shared by its items, and the heavy slot it holds once
/// that work reaches the heavy threshold.
#[derive(Debug)]
pub struct BatchBudget {
    limit: u64,
    spent: u64,
    slot: Option<tokio::sync::OwnedSemaphorePermit>,
}

impl BatchBudget {
    /// A budget of `limit` points (see [`Ctx::run`] for what a point is).
    pub fn new(limit: u64) -> BatchBudget {
        BatchBudget {
            limit,
            spent: 0,
            slot: None,
        }
    }

    /// The work spent so far.
    pub fn spent(&self) -> u64 {
        self.spent
    }

    /// Draws `points` for one item: a 422 when the batch would go past its budget, a 503 when
    /// its work makes it heavy and no heavy slot is free.
    fn charge(&mut self, points: u64, ctx: &Ctx) -> Result<(), ApiError> {
        let spent = self.spent.saturating_add(points);
        if spent > self.limit {
            return Err(ApiError::field(
                "",
                format!(
                    "this item's work (about {points} points) would take the batch past the \
                     {} points that one batch may compute in all (MAX_SERIES_POINTS, shared by \
                     its items): send it alone, or split the batch",
                    self.limit
                ),
            ));
        }
        if spent >= ctx.limits.heavy_threshold && self.slot.is_none() {
            self.slot = Some(ctx.acquire_heavy()?);
        }
        self.spent = spent;
        Ok(())
    }
}

/// The steps (see [`cancel::charge`]) a computation estimated at `points` may draw before it
/// is stopped as a wrong estimate: [`BUDGET_STEPS_PER_POINT`] a point, and
/// [`BUDGET_BASE_STEPS`] for any request (on an async worker, that base is at most some
/// 0.2 s of work at 50 ns a step).
pub fn work_budget(points: u64) -> u64 {
    points
        .saturating_mul(BUDGET_STEPS_PER_POINT)
        .saturating_add(BUDGET_BASE_STEPS)
}

/// Steps one point of an estimate may take: the estimates count the evaluations a loop makes
/// up to small factors (root refinements, quadrature nodes), far below this.
pub const BUDGET_STEPS_PER_POINT: u64 = 64;

/// Steps any request may take whatever its estimate.
pub const BUDGET_BASE_STEPS: u64 = 1 << 22;

/// The error a stopped computation ends its request with, if it was stopped: a wrong
/// estimate is a 500 and an error in the log, a deadline or a cancellation a 503.
pub(crate) fn stopped(token: &cancel::Token, points: u64) -> Option<ApiError> {
    match token.stopped()? {
        cancel::Stop::Exhausted => {
            tracing::error!(
                estimated_points = points,
                budget = token.budget(),
                spent = token.spent(),
                "a computation ran past the work its request was estimated at"
            );
            Some(ApiError::budget_exceeded())
        }
        cancel::Stop::Deadline | cancel::Stop::Cancelled => Some(ApiError::cancelled()),
    }
}

/// Work estimated below this many points runs on the async worker (a 4,000-point sweep takes
/// about 0.2 ms): handing it to a thread would cost more than doing it.
pub const INLINE_POINTS: u64 = 4096;

/// Sets a cancellation token when dropped.
pub(crate) struct CancelOnDrop(pub(crate) cancel::Token);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.set();
    }
}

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
8 MiB for the transient route; a declared length over it is a 413 at once), received within \
20 s (then 408); series up to 1,000,000 points, sweeps up to 100,000, tables up to 100,000 \
pairs, batches up to 100 items sharing one budget of 1,000,000 points; 30 s per request \
(`REQUEST_TIMEOUT_SECS`). Each analysis estimates its cost from all its inputs before it runs \
(a transient's exact peak search included: a window of more than 62,500 periods of its fastest \
motion in one force segment is a 422); large requests run in a bounded number of slots \
(`HEAVY_CONCURRENCY`): beyond them, 503 with `Retry-After`. A computation whose client has gone \
is stopped.\n\n\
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
    components(schemas(Problem, FieldError)),
    tags(
        (name = "analyses", description = "Vibration analyses: POST a JSON request, get SI results."),
        (name = "service", description = "Health and documentation."),
    )
)]
struct ApiDoc;

/// The shared state of the routes.
#[derive(Clone)]
pub struct AppState {
    openapi_json: Arc<String>,
}

/// Every analysis, once: its type (see [`analysis::Analysis`]) and its documented POST
/// handler. This one list makes its POST and GET routes, its body limit, its batch dispatch
/// and [`ANALYSES`].
macro_rules! analyses {
    ($($module:ident :: $ty:ident => $handler:ident),* $(,)?) => {
        /// The analyses, as their routes `/v1/<analysis>` and batch items name them.
        pub const ANALYSES: [&str; [$(stringify!($ty)),*].len()] =
            [$(<$module::$ty as analysis::Analysis>::NAME),*];

        /// The analyses' routes, POST documented and GET beside it.
        fn analysis_routes(
            router: OpenApiRouter<AppState>,
            config: &Config,
        ) -> OpenApiRouter<AppState> {
            router $(.merge(registered::<$module::$ty>(routes!($module::$handler), config)))*
        }

                /// Each analysis's [`analysis::Analysis::PLOT_DEFAULTS`], by name.
        fn plot_defaults() -> Vec<(&'static str, &'static [(&'static str, &'static str)])> {
            vec![$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::PLOT_DEFAULTS,
            )),*]
        }

        /// Each analysis's [`analysis::Analysis::SUMMARY`], by name.
        fn summaries() -> Vec<(&'static str, &'static [(&'static str, &'static str)])> {
            vec![$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::SUMMARY,
            )),*]
        }

        /// The analyses whose tables need a larger body than the service's default limit, with
        /// the limit each takes (`max(MAX_BODY_BYTES, its own)`): for `--help` and the README,
        /// which a test holds to this list.
        pub fn large_body_routes() -> Vec<(&'static str, usize)> {
            [$((
                <$module::$ty as analysis::Analysis>::NAME,
                <$module::$ty as analysis::Analysis>::MIN_BODY_BYTES,
            )),*]
            .into_iter()
            .filter(|(_, bytes)| *bytes > DEFAULT_MAX_BODY_BYTES)
            .collect()
        }

        /// The answer to a batch item naming `analysis`, or `None` when there is no such
        /// analysis.
        pub fn answer_item(
            analysis: &str,
            body: serde_json::Value,
            ctx: Ctx,
        ) -> Option<futures_util::future::BoxFuture<'static, Result<Response, ApiError>>> {
            $(
                if analysis == <$module::$ty as analysis::Analysis>::NAME {
                    return Some(Box::pin(analysis::answer::<$module::$ty>(body, ctx)));
                }
            )*
            None
        }
    };
}

analyses![
    free_response::FreeResponse => free_response,
    forced_response::ForcedResponse => forced_response,
    base_excitation::BaseExcitation => base_excitation,
    rotating_imbalance::RotatingImbalance => rotating_imbalance,
    balancing::BalancingLimit => balancing_limit,
    damping::DampingConversions => damping_conversions,
    transient::TransientAnalysis => transient_response,
    impact::Impact => impact,
    equivalent::EquivalentSystem => equivalent_system,
    stability::Stability => stability,
    stability::RootLocus => root_locus,
    amplitude::AmplitudeConversions => amplitude_conversions,
    shock::ShockResponseSpectrum => shock_response_spectrum,
    random_vibration::RandomVibration => random_vibration,
    severity::VibrationSeverity => vibration_severity,
    field_balancing::FieldBalancing => field_balancing,
    identify::Identify => identify,
];

/// An analysis's routes: its documented POST and its GET, with its body limit (the
/// service's, or the larger one the analysis needs, as a transient's tables do).
fn registered<A: analysis::Analysis>(
    post: utoipa_axum::router::UtoipaMethodRouter<AppState>,
    config: &Config,
) -> OpenApiRouter<AppState> {
    let limit = config.max_body_bytes.max(A::MIN_BODY_BYTES);
    let path = format!("/v1/{}", A::NAME);
    // GET first: a 405's `Allow` lists the methods in the order they were added.
    OpenApiRouter::new()
        .route(&path, axum::routing::get(analysis::get::<A>))
        .routes(post)
        .layer(DefaultBodyLimit::max(limit))
        .layer(middleware::from_fn(move |mut req: Request, next: Next| {
            req.extensions_mut().insert(input::BodyLimit(limit));
            if let Some(from_csv) = A::FROM_CSV {
                req.extensions_mut().insert(csv_input::CsvRoute(from_csv));
            }
            next.run(req)
        }))
}

/// The routes with their documentation, before state and layers.
fn documented_routes(config: &Config) -> OpenApiRouter<AppState> {
    let router = OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(playground))
        .routes(routes!(embed))
        .routes(routes!(health))
        .routes(routes!(openapi_document))
        .routes(routes!(metrics_text))
        .routes(routes!(batch::batch));
    analysis_routes(router, config)
}

/// The OpenAPI document of the service, as JSON.
pub fn openapi() -> serde_json::Value {
    spec().clone()
}

/// The spec, built once: the router, its GET forms and the served document all read it.
fn spec() -> &'static serde_json::Value {
    static SPEC: std::sync::LazyLock<serde_json::Value> = std::sync::LazyLock::new(|| {
        let (_, mut doc): (_, OpenApiDoc) = documented_routes(&Config::default()).split_for_parts();
        doc.info.version = env!("CARGO_PKG_VERSION").to_string();
        let mut value = serde_json::to_value(&doc).unwrap_or_default();
        input::finish_quantity_fields(&mut value);
        query::document_get(&mut value);
        spec::finish(&mut value, &plot_defaults(), &summaries());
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

/// The whole service: routes, docs, and layers (problem+json for every error, body limit,
/// time limit, panics caught, gzip, CORS, request tracing).
pub fn router(config: &Config) -> Router {
    let state = AppState {
        openapi_json: Arc::new(openapi_json()),
    };
    let (routes, _) = documented_routes(config).split_for_parts();
    let docs = SwaggerUi::new("/docs").config(
        SwaggerConfig::new(["/openapi.json"])
            .validator_url("none")
            .try_it_out_enabled(true),
    );
    let app = routes.merge(docs).fallback(not_found).with_state(state);
    with_layers(app, config)
}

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
            req.extensions_mut().insert(input::BodyLimit(limit));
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

async fn not_found(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    ApiError::not_found(&method, uri.path())
}

/// Serializes a response body as JSON, refusing (422) an answer with a number that is not
/// finite: serde_json would write it as `null`, passing an overflow off as "does not exist".
pub fn json_response<T: Serialize>(value: &T) -> Result<Response, ApiError> {
    json_response_sized(value, 0)
}

/// [`json_response`] into a buffer sized for about `floats` numbers, so a large series is
/// written without growing and copying its buffer again and again. The numbers are checked as
/// they are written ([`json`]), and the buffer is the body: no second pass, no copy.
pub fn json_response_sized<T: Serialize>(value: &T, floats: usize) -> Result<Response, ApiError> {
    let body = json::to_vec(value, floats).map_err(json_error)?;
    Ok((
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        body,
    )
        .into_response())
}

/// The answer to an answer that could not be written: a 422 naming the number that overflowed,
/// or (a bug) a 500.
pub fn json_error(e: json::Error) -> ApiError {
    match e {
        json::Error::NonFinite(field) => ApiError::field(
            "",
            format!(
                "the result {field} exceeds the range of a double (about 1.8e308) for these \
                 inputs; check their magnitudes and units"
            ),
        ),
        json::Error::Other(message) => {
            tracing::error!(error = %message, "serializing a response failed");
            ApiError::internal()
        }
    }
}

/// Streams a JSON body produced on a blocking thread by `write`, in chunks of about 64 KiB
/// through a bounded channel: the whole body never sits in memory, and sending overlaps
/// formatting. `write` gets a sink; it returns early when the client has gone.
pub fn stream_json<F>(slot: Slot, write: F) -> Response
where
    F: FnOnce(&mut ChunkSink) -> std::io::Result<()> + Send + 'static,
{
    stream_body(slot, "application/json", write)
}

/// [`stream_json`] for any content type.
pub fn stream_body<F>(slot: Slot, content_type: &'static str, write: F) -> Response
where
    F: FnOnce(&mut ChunkSink) -> std::io::Result<()> + Send + 'static,
{
    if slot.in_place {
        let mut sink = ChunkSink {
            buf: json::Buf::with_capacity(CHUNK),
            tx: None,
        };
        if let Err(e) = write(&mut sink) {
            tracing::debug!(error = %e, "writing a response stopped");
        }
        return (
            [(header::CONTENT_TYPE, HeaderValue::from_static(content_type))],
            sink.buf.into_vec(),
        )
            .into_response();
    }
    let (tx, rx) = tokio::sync::mpsc::channel::<Result<axum::body::Bytes, std::io::Error>>(8);
    tokio::task::spawn_blocking(move || {
        let _slot = slot;
        let mut sink = ChunkSink {
            buf: json::Buf::with_capacity(CHUNK + 64),
            tx: Some(tx),
        };
        let result = write(&mut sink).and_then(|()| sink.flush_chunk());
        if let Err(e) = result {
            tracing::debug!(error = %e, "streaming a response stopped");
        }
    });
    // Fused: the compression layer may poll again after the end, which a bare `unfold` panics on.
    let stream =
        futures_util::StreamExt::fuse(futures_util::stream::unfold(rx, |mut rx| async move {
            rx.recv().await.map(|item| (item, rx))
        }));
    (
        [(header::CONTENT_TYPE, HeaderValue::from_static(content_type))],
        axum::body::Body::from_stream(stream),
    )
        .into_response()
}

const CHUNK: usize = 64 * 1024;

/// Values per block of a column formatted on its own ([`ChunkSink::floats`]): about 400 KB of
/// text, a few hundred microseconds of formatting, so that handing blocks between threads
/// costs nothing next to the work.
const BLOCK: usize = 16 * 1024;

/// Where [`stream_json`] writes: bytes are sent in chunks as they fill (or, in place, kept
/// whole). Each chunk is a buffer of its own, handed to hyper as it is (no copy).
pub struct ChunkSink {
    buf: json::Buf,
    tx: Option<tokio::sync::mpsc::Sender<Result<axum::body::Bytes, std::io::Error>>>,
}

impl ChunkSink {
    fn flush_chunk(&mut self) -> std::io::Result<()> {
        if self.tx.is_none() || self.buf.is_empty() {
            return Ok(());
        }
        let chunk = std::mem::replace(&mut self.buf, json::Buf::with_capacity(CHUNK + 64));
        self.send(chunk.into_vec().into())
    }

    fn send(&self, bytes: axum::body::Bytes) -> std::io::Result<()> {
        let Some(tx) = &self.tx else {
            return Ok(());
        };
        tx.blocking_send(Ok(bytes))
            .map_err(|_| std::io::Error::new(std::io::ErrorKind::BrokenPipe, "client gone"))
    }

    /// Sends `bytes` after what is buffered: from `CHUNK` (64 KiB) on (an Arrow column's
    /// values) as a chunk of its own, handed to hyper without a copy; smaller ones (an Arrow
    /// message's framing and padding) gathered into the current chunk.
    pub fn put(&mut self, bytes: axum::body::Bytes) -> std::io::Result<()> {
        if self.tx.is_none() || bytes.len() < CHUNK {
            return std::io::Write::write_all(self, &bytes);
        }
        self.flush_chunk()?;
        self.send(bytes)
    }

    /// Writes `values` as a JSON array (serde_json's number format, [`json`]). A column of a
    /// streamed answer several blocks long is formatted on two threads, alternate blocks each,
    /// and sent in order as each block is ready, while the next ones are formatted: on this
    /// service's two cores a 1,000,000-point answer goes out in about half the time. The
    /// helper is a scoped thread of this request's own (its heavy slot bounds how many run at
    /// once); it stops when the client goes, as soon as the block it has in hand is sent back
    /// and refused. A non-finite value is an error (the streamed series are finite by
    /// construction, checked before the answer starts).
    pub fn floats(&mut self, values: &[f64]) -> std::io::Result<()> {
        let non_finite = |i: usize| {
            std::io::Error::other(format!(
                "non-finite value at index {i} of a streamed column"
            ))
        };
        self.extend(b"[");
        if self.tx.is_none() || values.len() < 4 * BLOCK {
            for (k, block) in values.chunks(BLOCK).enumerate() {
                json::write_f64_elements(&mut self.buf, block, k == 0)
                    .map_err(|i| non_finite(k * BLOCK + i))?;
                if self.buf.len() >= CHUNK {
                    self.flush_chunk()?;
                }
            }
            self.extend(b"]");
            return Ok(());
        }
        self.flush_chunk()?;
        let format = |k: usize, block: &[f64]| {
            let mut out = json::Buf::with_capacity(block.len() * 25);
            json::write_f64_elements(&mut out, block, k == 0)
                .map(|()| out.into_vec())
                .map_err(|i| k * BLOCK + i)
        };
        let blocks: Vec<&[f64]> = values.chunks(BLOCK).collect();
        std::thread::scope(|scope| {
            let (done, ready) = std::sync::mpsc::sync_channel::<Result<Vec<u8>, usize>>(2);
            let odd = &blocks;
            scope.spawn(move || {
                for (k, block) in odd.iter().enumerate().skip(1).step_by(2) {
                    if done.send(format(k, block)).is_err() {
                        return;
                    }
                }
            });
            for (k, block) in blocks.iter().enumerate() {
                let bytes = if k % 2 == 0 {
                    format(k, block)
                } else {
                    ready
                        .recv()
                        .map_err(|_| std::io::Error::other("a formatting thread stopped"))?
                };
                self.send(bytes.map_err(non_finite)?.into())?;
            }
            Ok::<(), std::io::Error>(())
        })?;
        self.extend(b"]");
        Ok(())
    }

    fn extend(&mut self, bytes: &[u8]) {
        self.buf.extend(bytes);
    }
}

impl std::io::Write for ChunkSink {
    /// Large writes (an Arrow column's 8 MB buffer) are cut into chunks, so that each goes
    /// out while the next is copied.
    fn write(&mut self, data: &[u8]) -> std::io::Result<usize> {
        if self.tx.is_none() {
            self.buf.extend(data);
            return Ok(data.len());
        }
        let mut rest = data;
        while !rest.is_empty() {
            let room = CHUNK.saturating_sub(self.buf.len()).max(1);
            let (now, later) = rest.split_at(room.min(rest.len()));
            self.buf.extend(now);
            if self.buf.len() >= CHUNK {
                self.flush_chunk()?;
            }
            rest = later;
        }
        Ok(data.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Health of the service.
#[derive(Serialize, ToSchema)]
pub struct Health {
    /// Always `ok` while the service answers.
    #[schema(example = "ok")]
    status: &'static str,
    /// The crate version.
    #[schema(example = "0.1.0")]
    version: &'static str,
}

/// The playground: a page with a form per analysis, a live plot and the request to copy.
///
/// Served from the binary (no CDN, no network at run time); it reads `/openapi.json` and calls
/// the analyses as `GET` URLs.
#[utoipa::path(
    get,
    path = "/",
    tag = "service",
    responses((status = 200, description = "The playground page.", content_type = "text/html", body = String))
)]
async fn playground() -> Response {
    (
        [
            (
                header::CONTENT_TYPE,
                HeaderValue::from_static("text/html; charset=utf-8"),
            ),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        ],
        PLAYGROUND,
    )
        .into_response()
}

/// The Content-Security-Policy of the service's pages (the playground, `/docs`): everything
/// from the service itself, inline scripts and styles (both pages have them), no other origin;
/// framed only by the pages [`FrameAncestors`] allows.
fn page_policy(frame_ancestors: &FrameAncestors) -> HeaderValue {
    let policy = format!(
        "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; \
         script-src 'self' 'unsafe-inline'; connect-src 'self'; frame-ancestors {}",
        frame_ancestors.sources()
    );
    HeaderValue::from_str(&policy).unwrap_or(HeaderValue::from_static(
        "default-src 'self'; frame-ancestors 'self'",
    ))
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

const PLAYGROUND: &str = include_str!("playground.html");

const EMBED: &str = include_str!("embed.html");

/// A compact view of an analysis for a portal's `<iframe>`: its key results and its plot, no
/// page chrome, sized to the frame.
///
/// The query is the analysis's `GET` query. Framing is allowed to the pages `FRAME_ANCESTORS`
/// names (the page's Content-Security-Policy `frame-ancestors`).
#[utoipa::path(
    get,
    path = "/embed/{analysis}",
    tag = "service",
    params(("analysis" = names::Analysis, Path, description = "The analysis, as in `/v1/<analysis>`.")),
    responses(
        (status = 200, description = "The embeddable page.", content_type = "text/html", body = String),
        (status = 404, description = "No such analysis.", content_type = "application/problem+json", body = Problem)
    )
)]
async fn embed(
    axum::extract::Path(analysis): axum::extract::Path<String>,
    uri: axum::http::Uri,
) -> Result<Response, ApiError> {
    if !ANALYSES.contains(&analysis.as_str()) {
        return Err(ApiError::not_found(&axum::http::Method::GET, uri.path()));
    }
    Ok((
        [
            (
                header::CONTENT_TYPE,
                HeaderValue::from_static("text/html; charset=utf-8"),
            ),
            (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        ],
        EMBED,
    )
        .into_response())
}

/// Liveness and readiness.
#[utoipa::path(
    get,
    path = "/health",
    tag = "service",
    responses((status = 200, description = "The service is up.", body = Health))
)]
async fn health() -> Json<Health> {
    Json(Health {
        status: "ok",
        version: env!("CARGO_PKG_VERSION"),
    })
}

/// The media type of `/metrics`, as served and as documented.
const METRICS_CONTENT_TYPE: &str = "text/plain; version=0.0.4; charset=utf-8";

/// Request counts and latency histograms per route, method and status, in the Prometheus
/// text format (`http_requests_total`, `http_request_duration_seconds`).
#[utoipa::path(
    get,
    path = "/metrics",
    tag = "service",
    responses((status = 200, description = "Prometheus text exposition, version 0.0.4.",
               content_type = METRICS_CONTENT_TYPE))
)]
async fn metrics_text(
    axum::extract::Extension(metrics): axum::extract::Extension<Arc<observe::Metrics>>,
) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static(METRICS_CONTENT_TYPE),
        )],
        metrics.render() + &serve::render_metrics(),
    )
        .into_response()
}

/// This OpenAPI 3.1 document (identical to `openapi/openapi.json` in the repository).
#[utoipa::path(
    get,
    path = "/openapi.json",
    tag = "service",
    responses((status = 200, description = "The OpenAPI document.", content_type = "application/json"))
)]
async fn openapi_document(axum::extract::State(state): axum::extract::State<AppState>) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        state.openapi_json.as_str().to_owned(),
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A computation whose loop the estimate got wrong, inline or on the pool: stopped when
    /// its budget is drawn, and answered 500 budget-exceeded (a hang before the budget).
    #[tokio::test]
    async fn work_past_its_estimate_ends_with_a_500_not_a_hang() {
        let ctx = Ctx::new(
            &Limits::default(),
            Duration::from_secs(10),
            Duration::from_secs(30),
        );
        for points in [1, INLINE_POINTS, 30_000] {
            let steps = Arc::new(std::sync::atomic::AtomicU64::new(0));
            let counted = steps.clone();
            let answer = ctx
                .run(points, move |_| {
                    // A loop that would never end: only the budget stops it.
                    let mut i = 0usize;
                    while !cancel::requested_at(i) {
                        i += 1;
                    }
                    counted.store(i as u64, std::sync::atomic::Ordering::Relaxed);
                    Ok(axum::http::StatusCode::OK.into_response())
                })
                .await;
            let e = answer.expect_err("stopped");
            assert_eq!(e.status(), axum::http::StatusCode::INTERNAL_SERVER_ERROR);
            assert_eq!(e.problem().type_, "/problems/budget-exceeded");
            let ran = steps.load(std::sync::atomic::Ordering::Relaxed);
            assert!(
                ran > work_budget(points) && ran <= work_budget(points) + 2 * 4096,
                "{points} points: stopped after {ran} steps"
            );
        }
    }

    /// Work within its estimate is answered, and one stopped by its deadline is a 503.
    #[tokio::test]
    async fn work_within_its_estimate_is_answered_and_a_deadline_stops_it() {
        let ctx = Ctx::new(
            &Limits::default(),
            Duration::from_secs(10),
            Duration::from_millis(50),
        );
        let fine = ctx
            .run(10, |_| {
                let steps = (0..100_000usize).take_while(|i| !cancel::requested_at(*i));
                assert_eq!(steps.count(), 100_000);
                Ok(axum::http::StatusCode::OK.into_response())
            })
            .await;
        assert_eq!(
            fine.map(|r| r.status()).ok(),
            Some(axum::http::StatusCode::OK)
        );
        let slow = ctx
            .run(u64::MAX / 128, |_| {
                while !cancel::charge(1) {
                    std::hint::spin_loop();
                }
                Ok(axum::http::StatusCode::OK.into_response())
            })
            .await;
        let e = slow.expect_err("stopped at the deadline");
        assert_eq!(e.problem().type_, "/problems/cancelled");
    }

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
