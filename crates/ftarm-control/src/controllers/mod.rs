//! Controllers: each turns the measured state and the reference into a torque command, on the
//! nominal model (it knows nothing of the payload, the friction or the faults).

pub mod compensation;
pub mod computed_torque;
pub mod mpc;
pub mod ntsm;
pub mod pid;
pub mod smc;

pub use compensation::Compensation;
pub use computed_torque::ComputedTorque;
pub use mpc::{Mpc, MpcOptions};
pub use ntsm::Ntsm;
pub use pid::Pid;
pub use smc::{Smc, Switching};

/// What a controller sees at one tick.
pub struct Tick<'a> {
    pub t: f64,
    pub dt: f64,
    /// Measured positions and the speed estimate (the fault monitor's estimates, sensor faults
    /// corrected, when a monitor runs).
    pub q: &'a [f64],
    pub qd: &'a [f64],
    /// The reference.
    pub q_ref: &'a [f64],
    pub qd_ref: &'a [f64],
    pub qdd_ref: &'a [f64],
    /// The fault monitor's estimate of the lumped fault torque, when a monitor runs.
    pub disturbance: Option<&'a [f64]>,
    /// The nominal mass matrix at `q`, when a monitor has it (saves the controller a CRBA).
    pub mass: Option<&'a nalgebra::DMatrix<f64>>,
}

pub trait Controller {
    /// The torque command for this tick, into `tau`.
    fn torque(&mut self, tick: &Tick<'_>, tau: &mut [f64]);
    /// Back to the state before the first tick (integrators, filters).
    fn reset(&mut self);
    /// The controller's current estimate of the fault torque per joint, if it keeps one.
    fn estimate(&self) -> Option<&[f64]> {
        None
    }
}
