//! The closed loop's parts a scenario names: the plant (with its unknown payload), the
//! controller (with the monitor's fault estimate compensated by the sliding-mode ones) and
//! the simulation options.

use crate::error::Result;
use crate::scenario::{ControllerSpec, Scenario};
use ftarm_control::{
    Compensation, ComputedTorque, Controller, Mpc, Ntsm, Payload, Pid, Plant, PlantOptions,
    SimOptions, Smc,
};
use ftarm_model::Model;
use nalgebra::Vector3;
use std::sync::Arc;

/// The plant: the true arm, with the scenario's payload at its tool.
pub fn plant(model: &Model, tool: usize, s: &Scenario) -> Result<Plant> {
    let sim = &s.simulation;
    let o = PlantOptions {
        payload: (sim.payload != 0.0).then_some(Payload {
            mass: sim.payload,
            offset: Vector3::from(sim.payload_offset),
        }),
        integrator: sim.integrator,
        ..PlantOptions::default()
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

/// The loop's options (with the monitor when the supervisor is on).
pub fn sim_options(s: &Scenario) -> SimOptions {
    let sim = &s.simulation;
    SimOptions {
        dt: sim.dt,
        settle: sim.settle,
        encoder_noise: sim.encoder_noise,
        velocity_cutoff: sim.velocity_cutoff,
        seed: sim.seed,
        monitor: s.supervisor.enabled.then(|| s.monitor.clone()),
    }
}
