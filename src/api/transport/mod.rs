//! Connections, request ids and metrics, and the layers every request passes.

pub mod layers;
pub mod observe;
pub mod serve;
