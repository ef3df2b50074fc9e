//! # vibration-api
//!
//! Single-degree-of-freedom vibration analysis as an HTTP/JSON service: exact closed forms,
//! units on every input, RFC 9457 errors that name the field.
//!
//! # Layout
//!
//! - [`solver`]: the pure model, the workspace crate `vibration-solver` (no HTTP: the compiler
//!   keeps it so): [`solver::Sdof`], free, harmonic and transient response, friction, impact,
//!   stability, damping measures, equivalent systems, balancing, shock and random vibration,
//!   fatigue, identification.
//! - [`units`]: quantities with units (`"100 lbf/in"`), dimensions, exact factors (the
//!   solver crate's).
//! - [`api`]: the HTTP layer, one folder a part: [`api::transport`] (the accept loop, ids
//!   and metrics, the edge), [`api::request`] (reading and validation), [`api::response`]
//!   (problem+json, negotiation, JSON, CSV, Arrow, SVG), [`api::inputs`] (what several
//!   analyses read), [`api::analyses`] (one file each; the registry), the router and the spec.
//! - `main.rs`: configuration (clap), telemetry, the runtime, bind, serve with graceful
//!   shutdown.
//!
//! `ARCHITECTURE.md` draws a request's path through them.

pub mod api;
pub use vibration_solver as solver;
pub use vibration_solver::units;

// The code `#[request]` generates names the service's runtime by `::vibration_api::…`, which
// this makes resolve inside the crate too (as it does for a crate that depends on it).
extern crate self as vibration_api;

/// What the code that `#[request]` generates names, by one path (`::vibration_api::declared`):
/// a module the declarations need that moves is re-exported here from its new place, and no
/// declaration changes. Not an API of its own.
#[doc(hidden)]
pub mod declared {
    pub use crate::api::config::Limits;
    pub use crate::api::ctx::Ctx;
    pub use crate::api::request::declare::*;
    pub use crate::api::request::input::Reader;
    pub use crate::api::request::schema::{
        column_schema, dimension_extensions, dimension_json, quantity_schema,
    };
    pub use crate::units::Dimension;
    pub use serde_json;
    pub use utoipa;
}
