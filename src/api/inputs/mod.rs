//! What several analyses read: the system object, sweeps and frequencies.

pub mod sweep;
pub mod system;
