//! What several analyses read: the system object, sweeps and frequencies, balance grades, the initial state and the samples of a series.

pub mod frequencies;
pub mod grades;
pub mod kinematic;
pub mod named;
pub mod psd;
pub mod record;
pub mod samples;
pub mod sweep;
pub mod system;
