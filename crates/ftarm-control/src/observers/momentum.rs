//! The generalised-momentum disturbance observer (De Luca and Mattone, 2003).
//!
//! With p = M(q) qd and the model M qdd + C qd + G = tau + d (d: everything the nominal model
//! does not know: actuator faults, payload, friction), pdot = tau + C^T qd - G + d, so
//! r(t) = K_O (p(t) - p(0) - int_0^t (tau + C^T qd - G + r) ds) obeys rdot = K_O (d - r): a
//! first-order estimate of d per joint with time constant 1 / K_O, needing no acceleration.
//! `tau` is the torque the controller asked for after saturation (what it knows was sent).

use ftarm_model::{Data, Model, coriolis_matrix, crba, gravity};
use std::sync::Arc;

pub struct MomentumObserver {
    model: Arc<Model>,
    data: Data,
    gain: Vec<f64>,
    integral: Vec<f64>,
    p0: Option<Vec<f64>>,
    r: Vec<f64>,
    beta: Vec<f64>,
    p: Vec<f64>,
}

impl MomentumObserver {
    /// `gain`: K_O per joint (1/s), positive.
    pub fn new(model: Arc<Model>, gain: &[f64]) -> crate::Result<MomentumObserver> {
        let dof = model.dof();
        let gain = crate::controllers::pid::gains("observer_gain", gain, dof)?;
        if let Some(j) = gain.iter().position(|g| *g <= 0.0) {
            return Err(crate::error::input(
                &format!("observer_gain[{j}]"),
                "must be positive",
            ));
        }
        Ok(MomentumObserver {
            data: Data::new(&model),
            gain,
            integral: vec![0.0; dof],
            p0: None,
            r: vec![0.0; dof],
            beta: vec![0.0; dof],
            p: vec![0.0; dof],
            model,
        })
    }

    pub fn reset(&mut self) {
        self.integral.iter_mut().for_each(|v| *v = 0.0);
        self.r.iter_mut().for_each(|v| *v = 0.0);
        self.p0 = None;
    }

    /// The estimate d_hat (N m per joint).
    pub fn estimate(&self) -> &[f64] {
        &self.r
    }

    /// One update at (q, qd) with the torque `tau` applied over the last period `dt`.
    pub fn update(&mut self, q: &[f64], qd: &[f64], tau: &[f64], dt: f64) -> &[f64] {
        let n = q.len();
        let m = crba(&self.model, &mut self.data, q);
        for (i, pi) in self.p.iter_mut().enumerate() {
            *pi = (0..n).map(|j| m[(i, j)] * qd[j]).sum();
        }
        let c = coriolis_matrix(&self.model, &mut self.data, q, qd);
        // beta = G - C^T qd
        for i in 0..n {
            self.beta[i] = -(0..n).map(|j| c[(j, i)] * qd[j]).sum::<f64>();
        }
        let g = gravity(&self.model, &mut self.data, q);
        for (b, gi) in self.beta.iter_mut().zip(g) {
            *b += gi;
        }
        let p0 = self.p0.get_or_insert_with(|| self.p.clone());
        for i in 0..n {
            self.integral[i] += dt * (tau[i] - self.beta[i] + self.r[i]);
            self.r[i] = self.gain[i] * (self.p[i] - p0[i] - self.integral[i]);
        }
        &self.r
    }
}
