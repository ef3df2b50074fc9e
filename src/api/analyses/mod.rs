//! One file per analysis: its request and answer types, documented, and its `impl Analysis`.
//! Only the registry imports them; none imports another.

pub mod amplitude;
pub mod balancing;
pub mod base_excitation;
pub mod damping;
pub mod equivalent;
pub mod field_balancing;
pub mod forced_response;
pub mod free_response;
pub mod identify;
pub mod impact;
pub mod random_vibration;
pub mod rotating_imbalance;
pub mod severity;
pub mod shock;
pub mod stability;
pub mod transient;
