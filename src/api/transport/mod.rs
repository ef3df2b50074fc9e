//! Connections, the edge every request passes, request ids, metrics and the access log.

pub mod edge;
pub mod observe;
pub mod serve;
