//! The closed loop's parts a scenario names: the plant (with its unknown payload), the
//! controller (with the monitor's fault estimate compensated by the sliding-mode ones) and
//! the simulation options.

use crate::error::Result;
use crate::scenario::{ControllerSpec, SimulationSpec};
use ftarm_control::{
    Compensation, ComputedTorque, Controller, MonitorOptions, Mpc, Ntsm, Payload, Pid, Plant,
    PlantOptions, SimOptions, Smc,
};
use ftarm_model::Model;
use nalgebra::Vector3;
use std::sync::Arc;

/// The plant: the true arm, with the simulation's payload at its tool and its friction.
pub fn plant(
    model: &Model,
    tool: usize,
    sim: &SimulationSpec,
    friction: Friction,
) -> Result<Plant> {
    let o = PlantOptions {
        viscous: friction.viscous,
        coulomb: friction.coulomb,
        payload: (sim.payload != 0.0).then_some(Payload {
            mass: sim.payload,
            offset: Vector3::from(sim.payload_offset),
        }),
        integrator: sim.integrator,
    };
    Ok(Plant::new(model, tool, &o)?)
}

/// The controller on the nominal model; with a monitor, the sliding-mode controllers
/// compensate its fault-torque estimate.
pub fn controller(
    model: &Arc<Model>,
    spec: &ControllerSpec,
    with_monitor: bool,
) -> Result<Box<dyn Controller + Send>> {
    let m = model.clone();
    let compensation = || with_monitor.then(|| Compensation::from_monitor(model));
    Ok(match spec {
        ControllerSpec::Ct(o) => Box::new(ComputedTorque::from_options(m, o)?),
        ControllerSpec::Pid(o) => Box::new(Pid::from_options(m, o)?),
        ControllerSpec::Smc(o) => Box::new(Smc::from_options(m, o, compensation())?),
        ControllerSpec::Ntsm(o) => Box::new(Ntsm::from_options(m, o, compensation())?),
        ControllerSpec::Mpc(o) => Box::new(Mpc::new(m, o)?),
    })
}

/// Whether the controller compensates an actuator fault's estimated torque.
pub fn compensates(spec: &ControllerSpec) -> bool {
    match spec {
        ControllerSpec::Smc(_) | ControllerSpec::Ntsm(_) => true,
        ControllerSpec::Ct(_) | ControllerSpec::Pid(_) | ControllerSpec::Mpc(_) => false,
    }
}

/// The plant's friction per joint: empty, the URDF's (a scenario always takes the URDF's).
#[derive(Clone, Debug, Default)]
pub struct Friction {
    /// Viscous coefficients (N m s/rad).
    pub viscous: Vec<f64>,
    /// Coulomb torques (N m).
    pub coulomb: Vec<f64>,
}

/// The loop's options, with the monitor if there is one.
pub fn sim_options(sim: &SimulationSpec, monitor: Option<MonitorOptions>) -> SimOptions {
    SimOptions {
        dt: sim.dt,
        settle: sim.settle,
        encoder_noise: sim.encoder_noise,
        velocity_cutoff: sim.velocity_cutoff,
        seed: sim.seed,
        monitor,
    }
}
