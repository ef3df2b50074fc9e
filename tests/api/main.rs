//! Integration tests: the real router on a real socket, through reqwest.

mod abuse;
mod batch;
mod browser;
mod cors;
mod csv;
mod damping;
mod equivalent;
mod errors;
mod free_response;
mod get;
mod harmonic;
mod helpers;
mod hostile;
mod impact;
mod limits;
mod meaning;
mod nonviscous;
mod plots;
mod readme;
mod service;
mod shutdown;
mod stability;
mod transient;
