//! The HTTP layer over the solver: a request's way in, its reading, the analyses, and its
//! answer's way out. Each folder is one part, and the arrows between them point one way:
//!
//! ```text
//! transport (serve ──▶ edge) ──▶ router ──▶ analyses (the registry) ──▶ <one file each>
//!                                           │              │
//!                                           ▼              ▼
//!   analysis (the one path: read by declaration, cost, run, answer) ◀── inputs (system, sweep)
//!                                           │
//!                     request (reader, query, csv)   response (error, format, json, csv,
//!                                           │          arrow, plot, body)
//!                                           ▼
//!                                        solver
//! ```
//!
//! | module | what it owns |
//! | --- | --- |
//! | [`transport`] | connections ([`transport::serve`]) and the edge every request passes ([`transport::edge`]: ids, Host check, CORS, compression, time limit, problems, metrics, access log) |
//! | [`observe`] | request ids (the thread's current one), metrics, the access log's queue and thread: what every part reports to, importing none of them |
//! | [`analyses`] | the registry (`analyses![]`: every analysis once, its routes, body limit and batch dispatch, [`ANALYSES`]), the only importer of its modules, one file per analysis: its request and answer types, its `impl Analysis` |
//! | [`router`](mod@router) | the router and the spec built from the registry's routes and the service's own |
//! | [`analysis`] | the `Analysis` trait and the one path that answers it (POST, GET, batch item) |
//! | [`inputs`] | what several analyses read: the system object, sweeps and frequencies |
//! | [`request`] | the declarations' runtime ([`request::declare`]: each request type says each field once, with `#[request]`), the reader (every error with its pointer), GET queries, CSV bodies |
//! | [`response`] | problems, negotiation, and the representations: JSON, CSV, Arrow, SVG, bodies |
//! | [`config`], [`ctx`] | the settings, and what a handler needs besides its body: limits, heavy slots, the budgeted run |
//! | [`batch`], [`pages`] | `POST /v1/batch`; the service's own routes (playground, embeds, health, metrics, spec) |
//! | `spec` | the last pass over the generated OpenAPI document, and the enums it names |
//!
//! Routes are registered with their documentation through utoipa-axum's `OpenApiRouter`, so a
//! route cannot exist undocumented; [`router()`] is used by the server and by the tests alike.

pub mod analyses;
pub mod analysis;
pub mod batch;
pub mod config;
pub mod ctx;
pub mod inputs;
pub mod observe;
pub mod pages;
pub mod request;
pub mod response;
pub mod router;
mod spec;
pub mod transport;

pub use analyses::{ANALYSES, large_body_routes};
pub use config::{
    Config, CorsOrigins, DEFAULT_MAX_BODY_BYTES, DEFAULT_REQUEST_TIMEOUT, FrameAncestors, Limits,
};
pub use ctx::Ctx;
pub use router::{openapi, openapi_json, router};
pub use transport::edge::App;
