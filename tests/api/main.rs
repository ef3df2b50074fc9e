//! Integration tests: the real router on a real socket, through reqwest.

// A test stops at its first broken expectation, with a message.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod abuse;
mod batch;
mod browser;
mod cors;
mod csv;
mod damping;
mod declared;
mod dimensions;
mod equivalent;
mod errors;
mod extremes;
mod fatigue;
mod free_response;
mod frf;
mod get;
mod harmonic;
mod helpers;
mod hostile;
mod impact;
mod lab;
mod limits;
mod meaning;
mod nonviscous;
mod plots;
mod readme;
mod reliability;
mod scale;
mod service;
mod shock_synthesis;
mod shutdown;
mod spectra;
mod spectral_density;
mod stability;
mod synthesis;
mod transient;
