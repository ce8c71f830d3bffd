//! ftarm's control side: a rigid-body plant (ABA, friction, an unknown payload, torque
//! saturation, hard stops), the faults of Eqs. 21-22 and joint failures, controllers, and the
//! closed loop that runs them all in Rust behind one call.

pub mod closed_loop;
pub mod controllers;
pub mod diagnosis;
pub mod elm;
pub mod error;
pub mod fault;
pub mod ilc;
pub mod observers;
pub mod plant;
pub mod reference;
pub mod rows;
pub mod simulate;

pub use closed_loop::ClosedLoop;
pub use controllers::{
    Compensation, ComputedTorque, ComputedTorqueOptions, Controller, Gains, Mpc, MpcOptions, Ntsm,
    NtsmOptions, Pid, PidOptions, Smc, SmcOptions, SwitchingOptions,
};
pub use diagnosis::{Diagnosed, Diagnosis, Monitor, MonitorOptions};
pub use elm::{Elm, OsElm, OsElmOptions};
pub use error::{ControlError, Result};
pub use fault::{Fault, FaultKind, Profile};
pub use ilc::{IlcResult, ilc};
pub use observers::MomentumObserver;
pub use plant::{Integrator, Payload, Plant, PlantOptions};
pub use reference::Reference;
pub use rows::Rows;
pub use simulate::{DiagnosisReport, FaultOutcome, SimOptions, SimResult, simulate};
