//! One amplitude of three (displacement, velocity, acceleration), as a request's "exactly one
//! of" group gives it: the amplitude conversions and the balancing limit read one.

use crate::solver::harmonic::Kinematic;

/// Which amplitude is given, and its value (SI).
#[derive(Debug, Clone, Copy)]
pub struct Given(pub Kinematic, pub f64);

impl Given {
    /// The one given of a displacement, a velocity and an acceleration; found by a request's
    /// `validate`, which runs only once its group has found exactly one.
    pub fn of(
        displacement: Option<f64>,
        velocity: Option<f64>,
        acceleration: Option<f64>,
    ) -> Given {
        [
            (Kinematic::Displacement, displacement),
            (Kinematic::Velocity, velocity),
            (Kinematic::Acceleration, acceleration),
        ]
        .into_iter()
        .find_map(|(which, value)| Some(Given(which, value?)))
        .unwrap_or_default()
    }
}

/// A placeholder while a request's fields are read, replaced by its `validate` ([`Given::of`]).
impl Default for Given {
    fn default() -> Given {
        Given(Kinematic::Displacement, 0.0)
    }
}
