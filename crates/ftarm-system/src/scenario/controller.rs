//! `[controller.NAME]`: the controller, with the control crate's own options for it.

use ftarm_control::{ComputedTorqueOptions, MpcOptions, NtsmOptions, PidOptions, SmcOptions};
use serde::{Deserialize, Serialize};

/// The controller, named by its table: `[controller.ntsm]`, `[controller.pid]`, ...
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// Computed torque on the nominal model.
    Ct(ComputedTorqueOptions),
    /// Per-joint PID.
    Pid(PidOptions),
    /// Sliding mode (Eqs. 16-20).
    Smc(SmcOptions),
    /// The paper's NTSM fault-tolerant controller (Eqs. 11-15).
    Ntsm(NtsmOptions),
    /// Linear MPC, a QP per tick (Clarabel).
    Mpc(MpcOptions),
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec::Ct(ComputedTorqueOptions::default())
    }
}

impl ControllerSpec {
    /// Its table in a scenario (`controller.ntsm`).
    pub fn section(&self) -> String {
        format!("controller.{}", self.name())
    }

    /// The controller's name, as in `ftarm.simulate(controller=...)`.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerSpec::Ct(_) => "ct",
            ControllerSpec::Pid(_) => "pid",
            ControllerSpec::Smc(_) => "smc",
            ControllerSpec::Ntsm(_) => "ntsm",
            ControllerSpec::Mpc(_) => "mpc",
        }
    }
}
