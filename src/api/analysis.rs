//! One shape for every analysis: the [`Analysis`] trait, and the one path that answers it.
//!
//! An analysis says what it is (its name), how to read its request (every error collected,
//! with pointers), what the request costs, and how to answer it in a format. Everything else
//! is done here, once, for POST, GET and batch items alike:
//!
//! ```text
//! POST body ─ JsonBody ──┐
//! GET query ─ QueryRequest (ETag, 304) ─┼─ answer::<A>: 406 when the format cannot be had,
//! batch item (parsed) ───┘   read (Reader: all errors → 422), cost → Ctx::run (inline, blocking
//!                            pool or heavy slot; cancelled with its client), A::answer
//! ```

use crate::api::observe;
use crate::api::request::body::JsonBody;
use crate::api::request::declare::Declared;
use crate::api::request::input::Reader;
use crate::api::request::query::QueryRequest;
use crate::api::response::csv::Table;
use crate::api::response::error::ApiError;
use crate::api::response::format::Format;
use crate::api::response::plot::{Figure, figure_response, svg_response};
use crate::api::{ctx::Ctx, ctx::Slot};
use axum::response::Response;
use serde_json::Value;

/// A query parameter the playground adds for a plot: the field's path by its declared names
/// (`[Request::KEYS.sweep, SweepInput::KEYS.points]` is `sweep.points`), and its value.
pub type PlotDefault = (&'static [&'static str], &'static str);

/// The base units an answer follows when it reads an absolute standard ([`Analysis::SCALES`]).
#[derive(Debug, Clone, Copy)]
pub struct Scales {
    /// The base units (`"M"`, `"L"`, `"T"`) whose change the answer still follows exactly.
    pub axes: &'static [&'static str],
    /// The request's top-level fields that bring the standard in; empty: it always reads it.
    pub fields: &'static [&'static str],
    /// The standard, and what in the answer depends on it.
    pub why: &'static str,
}

/// What an analysis's request is read as: valid, typed, and whole (its `Request`'s
/// [`Declared::Valid`]).
pub type Input<A> = <<A as Analysis>::Request as Declared>::Valid;

/// An analysis of the service, answered at `/v1/<NAME>`.
pub trait Analysis: Send + Sync + 'static {
    /// Its name: the route `/v1/<NAME>`, and a batch item's `analysis`.
    const NAME: &'static str;
    /// Whether it has a table and a figure (a series or a sweep, as CSV and SVG); without,
    /// CSV or SVG insisted on is a 406, and merely preferred is answered with JSON.
    const TABLES: bool;
    /// The largest body it needs to take, if larger than the service's limit
    /// (`MAX_BODY_BYTES`): a transient's force tables.
    const MIN_BODY_BYTES: usize = 0;
    /// What the playground adds to the example to draw a useful plot (a sweep, more samples),
    /// as query parameters; in the spec as the operation's `x-plot-defaults`.
    const PLOT_DEFAULTS: &'static [PlotDefault] = &[];
    /// Why a request of it may have no table, for the 406.
    const NO_TABLE: &'static str = "this request has no series or sweep";
    /// Why a request of it may have no figure (SVG, `format=figure`), for the 406.
    const NO_FIGURE: &'static str = Self::NO_TABLE;
    /// The key answers a person came for, as (JSON pointer in the answer, label with unit):
    /// the playground's and the embeds' results, from the spec's `x-summary`.
    const SUMMARY: &'static [(&'static str, &'static str)] = &[];
    /// `None` when a change of the base units (kg, m, s) changes every number of the answer
    /// exactly as its `x-unit` says; an analysis that reads an absolute standard (ISO zones in
    /// mm/s, IEC band centres in Hz) says which base units it still follows, and why. In the
    /// spec as the operation's `x-scales`; the dimension sweep holds it to that.
    const SCALES: Option<Scales> = None;
    /// How a `text/csv` body becomes the request (an analysis that takes a table); `None`:
    /// JSON only.
    const FROM_CSV: Option<crate::api::request::csv_input::FromCsv> = None;
    /// The most rows such a CSV body may have (the limit of the columns it fills).
    const CSV_ROWS: fn(&crate::api::config::Limits) -> usize = |l| l.max_table_pairs;
    /// The request as declared once with `#[request]` (its fields, their reading and their
    /// schema; see [`crate::api::request::declare`]); it is read as its [`Input`]: itself, or
    /// the domain type it is turned into.
    type Request: Declared<Valid: Send + 'static>;
    /// What answering costs, in points (samples, sweep values, evaluations): estimated from
    /// all the inputs before any work starts.
    fn cost(request: &Input<Self>) -> u64;
    /// The answer to a request.
    type Answer: serde::Serialize + Send + 'static;
    /// Computes the answer (the solver's work).
    fn solve(request: Input<Self>) -> Result<Self::Answer, ApiError>;
    /// The answer as a table (CSV); `None` when it has no series or sweep (a forced response
    /// at one frequency).
    fn table(_answer: Self::Answer) -> Option<Table> {
        None
    }
    /// The answer drawn (SVG); `None` as for [`Self::table`].
    fn figure(_answer: &Self::Answer) -> Option<Figure<'_>> {
        None
    }
    /// The answer as JSON (a large series may be streamed into `slot`).
    fn json(answer: Self::Answer, _slot: Slot) -> Result<Response, ApiError> {
        crate::api::response::body::json_response(&answer)
    }
    /// The answer as an Arrow IPC stream: its [`Self::table`], the scalars in the schema's
    /// metadata (an analysis may stream a long series it samples as it sends it instead).
    fn arrow(answer: Self::Answer, slot: Slot, stream_from: usize) -> Result<Response, ApiError> {
        arrow_of_table::<Self>(answer, slot, stream_from)
    }
}

/// [`Analysis::arrow`] from the table.
pub fn arrow_of_table<A: Analysis + ?Sized>(
    answer: A::Answer,
    slot: Slot,
    stream_from: usize,
) -> Result<Response, ApiError> {
    let scalars = crate::api::response::arrow::scalars(&answer);
    A::table(answer).map_or_else(
        || {
            Err(crate::api::response::csv::nothing_to_show(
                Format::Arrow,
                A::NO_TABLE,
            ))
        },
        |t| crate::api::response::arrow::response(t, scalars, slot, stream_from),
    )
}

/// Answers an analysis's request, given as the JSON value of its body.
pub async fn answer<A: Analysis>(body: Value, mut ctx: Ctx) -> Result<Response, ApiError> {
    if !A::TABLES && ctx.format != Format::Json {
        if ctx.strict {
            return Err(crate::api::response::csv::nothing_to_show(
                ctx.format,
                "this analysis answers with JSON only",
            ));
        }
        ctx.format = Format::Json;
    }
    let mut r = if ctx.query {
        Reader::for_query()
    } else {
        Reader::new()
    }
    .of_system(crate::api::inputs::system::is_torsional(&body));
    let request = r
        .object(&body, "", A::Request::KNOWN)
        .and_then(|map| A::Request::read_fields(&mut r, map, "", &ctx));
    r.finish()?;
    let Some(request) = request else {
        tracing::error!(request_id = %observe::request_id(),
            analysis = A::NAME,
            "a request was refused without saying why"
        );
        return Err(ApiError::internal());
    };
    let (format, stream_from) = (ctx.format, ctx.limits.heavy_threshold as usize);
    let cost = A::cost(&request);
    // A GET (an <img>, a crawler) has a ceiling of its own; a batch item is its batch's.
    if ctx.query && ctx.batch.is_none() && cost > ctx.limits.max_get_cost {
        return Err(ApiError::too_costly_for_get(cost, ctx.limits.max_get_cost));
    }
    ctx.run(cost, move |slot| {
        let answer = A::solve(request)?;
        if format != Format::Json {
            // The refusal the JSON writer would make, made for every representation alike.
            crate::api::response::json::check_finite(&answer)
                .map_err(crate::api::response::body::json_error)?;
        }
        let none = || crate::api::response::csv::nothing_to_show(format, A::NO_TABLE);
        let undrawn = || crate::api::response::csv::nothing_to_show(format, A::NO_FIGURE);
        match format {
            Format::Json => A::json(answer, slot),
            Format::Svg => A::figure(&answer).map_or_else(|| Err(undrawn()), |f| svg_response(&f)),
            Format::Figure => {
                A::figure(&answer).map_or_else(|| Err(undrawn()), |f| figure_response(&f))
            }
            Format::Csv => {
                A::table(answer).map_or_else(|| Err(none()), |t| t.response(slot, stream_from))
            }
            Format::Arrow => A::arrow(answer, slot, stream_from),
        }
    })
    .await
}

/// `POST /v1/<analysis>`.
pub async fn post<A: Analysis>(body: JsonBody) -> Result<Response, ApiError> {
    let route = crate::api::request::body::BodyRoute {
        min_body_bytes: A::MIN_BODY_BYTES,
        csv: A::FROM_CSV.map(|from| crate::api::request::csv_input::CsvRoute(from, A::CSV_ROWS)),
    };
    let (body, ctx) = body.read(route).await?;
    answer::<A>(body, ctx).await
}

/// `GET /v1/<analysis>?<query>` (and `HEAD`): the same analysis, cached by its URL; each
/// field error names its query parameter.
pub async fn get<A: Analysis>(query: QueryRequest) -> Response {
    query
        .respond(|body, ctx| async move {
            answer::<A>(body, ctx)
                .await
                .map_err(ApiError::with_parameters)
        })
        .await
}
