//! # vibration-api
//!
//! Single-degree-of-freedom vibration analysis as an HTTP/JSON service: exact closed forms,
//! units on every input, RFC 9457 errors that name the field.
//!
//! # Layout
//!
//! - [`solver`]: the pure model (no HTTP): [`solver::Sdof`], free response, damping measures.
//! - [`units`]: quantities with units (`"100 lbf/in"`), dimensions, exact factors.
//! - [`api`]: the axum router, request reading and validation, problem+json errors, OpenAPI.
//! - `main.rs`: configuration, telemetry, bind, serve with graceful shutdown.

pub mod api;
pub mod solver;
pub mod units;
