//! # ftarm-system
//!
//! The layer that joins ftarm's robot model, planning and control into the runs a user asks
//! for. This first part is the scenario schema: everything a run needs, as serde structs whose
//! defaults and units are written once, read from TOML (or any serde format, such as the
//! dicts the Python bindings pass), with every error naming the field's path
//! (`planner.iastar.weights[2]`).
#![warn(missing_docs)]

pub mod error;
pub mod run;
pub mod scenario;

pub use error::{Result, SystemError};
pub use run::{RunResult, RunStatus, run};
pub use scenario::Scenario;
