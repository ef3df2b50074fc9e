//! An answer's way out: problems (RFC 9457), negotiation, and the representations.

pub mod arrow;
pub mod body;
pub mod csv;
pub mod error;
pub mod format;
pub mod json;
pub mod plot;
