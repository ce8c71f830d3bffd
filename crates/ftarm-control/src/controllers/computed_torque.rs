//! Computed torque (feedback linearisation) on the nominal model:
//! tau = M(q) (qdd_ref + Kd e' + Kp e) + C(q, qd) qd + G(q), evaluated as one RNEA.

use super::pid::gains;
use super::{Controller, Tick};
use crate::error::Result;
use ftarm_model::{Data, Model, rnea};
use std::sync::Arc;

pub struct ComputedTorque {
    model: Arc<Model>,
    data: Data,
    kp: Vec<f64>,
    kd: Vec<f64>,
    a: Vec<f64>,
}

impl ComputedTorque {
    pub fn new(model: Arc<Model>, kp: &[f64], kd: &[f64]) -> Result<ComputedTorque> {
        let dof = model.dof();
        Ok(ComputedTorque {
            data: Data::new(&model),
            kp: gains("kp", kp, dof)?,
            kd: gains("kd", kd, dof)?,
            a: vec![0.0; dof],
            model,
        })
    }
}

impl Controller for ComputedTorque {
    fn torque(&mut self, k: &Tick<'_>, tau: &mut [f64]) {
        for j in 0..tau.len() {
            self.a[j] = k.qdd_ref[j]
                + self.kd[j] * (k.qd_ref[j] - k.qd[j])
                + self.kp[j] * (k.q_ref[j] - k.q[j]);
        }
        tau.copy_from_slice(rnea(&self.model, &mut self.data, k.q, k.qd, &self.a));
    }

    fn reset(&mut self) {}
}
