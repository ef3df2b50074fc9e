//! The solver's enums that requests name, read by their names (see
//! [`crate::api::request::declare::Named`]).

use crate::api::request::declare::{Named, named_field};
use crate::solver::harmonic::Measure;

impl Named for Measure {
    const ALL: &'static [Measure] = &Measure::ALL;
    fn name(self) -> &'static str {
        self.as_str()
    }
}
named_field!(Measure);
