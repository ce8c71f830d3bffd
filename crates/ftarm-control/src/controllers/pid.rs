//! PID per joint, the paper's weakest baseline: tau = Kp e + Ki int(e) + Kd e' (+ G(q) with
//! gravity compensation), e = q_ref - q. Anti-windup by clamping: the integral term never
//! exceeds the joint's effort limit.

use super::{Controller, Tick};
use crate::error::{Result, input};
use ftarm_model::{Data, Model, gravity};
use std::sync::Arc;

pub struct Pid {
    model: Arc<Model>,
    data: Data,
    kp: Vec<f64>,
    ki: Vec<f64>,
    kd: Vec<f64>,
    gravity_compensation: bool,
    integral: Vec<f64>,
    effort: Vec<f64>,
}

pub(crate) fn gains(name: &str, g: &[f64], dof: usize) -> Result<Vec<f64>> {
    if g.len() != dof {
        return Err(input(
            name,
            format!("expected {dof} gains, got {}", g.len()),
        ));
    }
    if let Some(j) = g.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(input(
            &format!("{name}[{j}]"),
            format!("must be >= 0, got {}", g[j]),
        ));
    }
    Ok(g.to_vec())
}

impl Pid {
    pub fn new(
        model: Arc<Model>,
        kp: &[f64],
        ki: &[f64],
        kd: &[f64],
        gravity_compensation: bool,
    ) -> Result<Pid> {
        let dof = model.dof();
        let effort = (0..dof).map(|j| model.limits[j + 1].effort).collect();
        Ok(Pid {
            data: Data::new(&model),
            kp: gains("kp", kp, dof)?,
            ki: gains("ki", ki, dof)?,
            kd: gains("kd", kd, dof)?,
            gravity_compensation,
            integral: vec![0.0; dof],
            effort,
            model,
        })
    }
}

impl Controller for Pid {
    fn torque(&mut self, k: &Tick<'_>, tau: &mut [f64]) {
        if self.gravity_compensation {
            tau.copy_from_slice(gravity(&self.model, &mut self.data, k.q));
        } else {
            tau.iter_mut().for_each(|v| *v = 0.0);
        }
        for (j, out) in tau.iter_mut().enumerate() {
            let e = k.q_ref[j] - k.q[j];
            let ed = k.qd_ref[j] - k.qd[j];
            if self.ki[j] > 0.0 {
                let cap = self.effort[j] / self.ki[j];
                self.integral[j] = (self.integral[j] + e * k.dt).clamp(-cap, cap);
            }
            *out += self.kp[j] * e + self.ki[j] * self.integral[j] + self.kd[j] * ed;
        }
    }

    fn reset(&mut self) {
        self.integral.iter_mut().for_each(|v| *v = 0.0);
    }
}
