//! # vibration-api
//!
//! Single-degree-of-freedom vibration analysis as an HTTP/JSON service: exact closed forms,
//! units on every input, RFC 9457 errors that name the field.
//!
//! # Layout
//!
//! - [`solver`]: the pure model (no HTTP): [`solver::Sdof`], free, harmonic and transient
//!   response, friction, impact, stability, damping measures, equivalent systems, balancing.
//! - [`units`]: quantities with units (`"100 lbf/in"`), dimensions, exact factors.
//! - [`api`]: the axum router and its layers, the accept loop, request reading and
//!   validation, problem+json errors, the OpenAPI document, JSON, CSV and SVG answers.
//! - `main.rs`: configuration (clap), telemetry, the runtime, bind, serve with graceful
//!   shutdown.
//!
//! `ARCHITECTURE.md` draws a request's path through them.

pub mod api;
pub mod solver;
pub mod units;
