//! The controllers' options as typed structs, their defaults written once: what a scenario's
//! `[controller.NAME]` table and the Python bindings fill in. Gains are given once for every
//! joint (`kp = 400.0`) or per joint (`kp = [400, 400, 300, 100, 100, 100]`).

use super::{Compensation, ComputedTorque, Ntsm, Pid, Smc};
use crate::error::{Result, input};
use ftarm_model::Model;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A gain for every joint: one value for all of them, or one per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Gains {
    /// The same value on every joint.
    All(f64),
    /// One value per joint, in the robot's joint order.
    PerJoint(Vec<f64>),
}

impl Gains {
    /// The values for `dof` joints; `arg` names the gain when a per-joint list has another
    /// length (the controllers check the values themselves).
    pub fn for_joints(&self, arg: &str, dof: usize) -> Result<Vec<f64>> {
        match self {
            Gains::All(v) => Ok(vec![*v; dof]),
            Gains::PerJoint(v) if v.len() == dof => Ok(v.clone()),
            Gains::PerJoint(v) => Err(input(
                arg,
                format!(
                    "expected {dof} gains (one per joint) or one for all, got {}",
                    v.len()
                ),
            )),
        }
    }
}

/// Computed torque: tau = M(q) (qdd_ref + kp e + kd e') + C qd + G on the nominal model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ComputedTorqueOptions {
    /// Position gain (1/s^2).
    pub kp: Gains,
    /// Speed gain (1/s).
    pub kd: Gains,
}

impl Default for ComputedTorqueOptions {
    fn default() -> Self {
        ComputedTorqueOptions {
            kp: Gains::All(400.0),
            kd: Gains::All(40.0),
        }
    }
}

/// Per-joint PID with anti-windup.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidOptions {
    /// Proportional gain (N m / rad).
    pub kp: Gains,
    /// Integral gain (N m / (rad s)).
    pub ki: Gains,
    /// Derivative gain (N m s / rad).
    pub kd: Gains,
    /// Add the nominal model's gravity torque.
    pub gravity_compensation: bool,
}

impl Default for PidOptions {
    fn default() -> Self {
        PidOptions {
            kp: Gains::All(400.0),
            ki: Gains::All(50.0),
            kd: Gains::All(30.0),
            gravity_compensation: true,
        }
    }
}

/// The sliding-mode controller's switching term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SwitchingOptions {
    /// k sat(s / phi): a boundary layer of width `phi`.
    Boundary,
    /// The super-twisting term (continuous, finite time), gains k1 and k2 per joint.
    SuperTwisting {
        /// Gain of the |s|^(1/2) term (default 20).
        #[serde(default = "super_twisting_k1")]
        k1: Gains,
        /// Gain of the integral term (default 400).
        #[serde(default = "super_twisting_k2")]
        k2: Gains,
    },
}

fn super_twisting_k1() -> Gains {
    Gains::All(20.0)
}

fn super_twisting_k2() -> Gains {
    Gains::All(400.0)
}

/// Sliding mode (Eqs. 16-20).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SmcOptions {
    /// Surface slope (1/s).
    pub lambda: Gains,
    /// Switching gain (N m).
    pub k: Gains,
    /// Boundary layer (rad/s).
    pub phi: f64,
    /// The switching term.
    pub switching: SwitchingOptions,
}

impl Default for SmcOptions {
    fn default() -> Self {
        SmcOptions {
            lambda: Gains::All(20.0),
            k: Gains::All(5.0),
            phi: 0.05,
            switching: SwitchingOptions::Boundary,
        }
    }
}

impl SmcOptions {
    /// The super-twisting term with its default gains (k1 = 20, k2 = 400 per joint).
    pub fn super_twisting() -> SwitchingOptions {
        SwitchingOptions::SuperTwisting {
            k1: super_twisting_k1(),
            k2: super_twisting_k2(),
        }
    }
}

/// The paper's non-singular terminal sliding-mode FT controller (Eqs. 11-15).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NtsmOptions {
    /// Gain of the linear term of the surface.
    pub eta1: Gains,
    /// Gain of the terminal term.
    pub eta2: Gains,
    /// Reaching gain (N m).
    pub k: Gains,
    /// Terminal exponent (> 1).
    pub p: f64,
    /// Its companion exponent (> 0).
    pub l: f64,
    /// Boundary layer of the reaching term.
    pub phi: f64,
    /// Scale each joint's `k` and `phi` by its authority (effort limit over M_jj at the first
    /// tick's configuration) over the least of the joints' (see [`Ntsm`]): the reaching term
    /// saturates at the same share of every joint's rating instead of the same acceleration.
    /// Off by default (the paper's Eq. 13: one K for every joint).
    pub reach_by_authority: bool,
}

impl Default for NtsmOptions {
    fn default() -> Self {
        NtsmOptions {
            eta1: Gains::All(20.0),
            eta2: Gains::All(10.0),
            k: Gains::All(5.0),
            p: 2.0,
            l: 1.0,
            phi: 0.05,
            reach_by_authority: false,
        }
    }
}

impl ComputedTorque {
    /// From its options.
    pub fn from_options(model: Arc<Model>, o: &ComputedTorqueOptions) -> Result<ComputedTorque> {
        let dof = model.dof();
        ComputedTorque::new(
            model,
            &o.kp.for_joints("kp", dof)?,
            &o.kd.for_joints("kd", dof)?,
        )
    }
}

impl Pid {
    /// From its options.
    pub fn from_options(model: Arc<Model>, o: &PidOptions) -> Result<Pid> {
        let dof = model.dof();
        Pid::new(
            model,
            &o.kp.for_joints("kp", dof)?,
            &o.ki.for_joints("ki", dof)?,
            &o.kd.for_joints("kd", dof)?,
            o.gravity_compensation,
        )
    }
}

impl Smc {
    /// From its options, with an optional fault compensation (Eq. 20).
    pub fn from_options(
        model: Arc<Model>,
        o: &SmcOptions,
        compensation: Option<Compensation>,
    ) -> Result<Smc> {
        let dof = model.dof();
        let smc = Smc::new(
            model,
            &o.lambda.for_joints("lambda", dof)?,
            &o.k.for_joints("k", dof)?,
            o.phi,
            compensation,
        )?;
        match &o.switching {
            SwitchingOptions::Boundary => Ok(smc),
            SwitchingOptions::SuperTwisting { k1, k2 } => smc
                .with_super_twisting(&k1.for_joints("st_k1", dof)?, &k2.for_joints("st_k2", dof)?),
        }
    }
}

impl Ntsm {
    /// From its options, with an optional fault compensation.
    pub fn from_options(
        model: Arc<Model>,
        o: &NtsmOptions,
        compensation: Option<Compensation>,
    ) -> Result<Ntsm> {
        let dof = model.dof();
        let ntsm = Ntsm::new(
            model,
            &o.eta1.for_joints("eta1", dof)?,
            &o.eta2.for_joints("eta2", dof)?,
            &o.k.for_joints("k", dof)?,
            o.p,
            o.l,
            o.phi,
            compensation,
        )?;
        Ok(if o.reach_by_authority {
            ntsm.with_reach_by_authority()
        } else {
            ntsm
        })
    }
}
