//! Sliding-mode control, Eqs. 16-20 of the paper, with e = q - q_ref:
//! - sliding surface (Eq. 16): s = e' + lambda e;
//! - tau = tau_eq + tau_sw + tau_fc (Eq. 17);
//! - equivalent control (Eq. 18): tau_eq = M(q) (qdd_ref - lambda e') + C(q, qd) qd + G(q), one
//!   RNEA (the paper's "+ lambda e'" is the same term with e = q_ref - q);
//! - switching (Eq. 19): tau_sw = -K sign(s), here -K sat(s / phi) with a boundary layer phi
//!   against chattering (phi = 0: the pure sign), or the super-twisting algorithm (Levant,
//!   1993), continuous in s: tau_sw = -k1 |s|^(1/2) sign(s) + z, z' = -k2 sign(s) (per joint,
//!   N m; z integrated at the control period), which drives s and s' to zero in finite time
//!   against disturbances of bounded rate without a discontinuous torque;
//! - fault compensation (Eq. 20): tau_fc = -F_hat, the estimate of the lumped fault torque
//!   (Eq. 21's F(t) plus what the nominal model misses; see [`Compensation`]), when given.

use super::compensation::Compensation;
use super::pid::gains;
use super::{Controller, Tick};
use crate::error::{Result, input};
use ftarm_model::{Data, Model};
use std::sync::Arc;

/// The switching term of Eq. 19.
#[derive(Clone, Debug, PartialEq)]
pub enum Switching {
    /// -K sat(s / phi).
    BoundaryLayer,
    /// -k1 |s|^(1/2) sign(s) + z, z' = -k2 sign(s), gains per joint.
    SuperTwisting { k1: Vec<f64>, k2: Vec<f64> },
}

pub struct Smc {
    model: Arc<Model>,
    data: Data,
    lambda: Vec<f64>,
    k: Vec<f64>,
    phi: f64,
    switching: Switching,
    /// The super-twisting integrals.
    z: Vec<f64>,
    compensation: Option<Compensation>,
    a: Vec<f64>,
}

/// sat(s / phi), or sign(s) (0 at 0) when phi = 0.
pub(crate) fn switching(s: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (s / phi).clamp(-1.0, 1.0)
    } else if s == 0.0 {
        0.0
    } else {
        s.signum()
    }
}

impl Smc {
    pub fn new(
        model: Arc<Model>,
        lambda: &[f64],
        k: &[f64],
        phi: f64,
        compensation: Option<Compensation>,
    ) -> Result<Smc> {
        let dof = model.dof();
        if !(phi.is_finite() && phi >= 0.0) {
            return Err(input("phi", format!("must be >= 0, got {phi}")));
        }
        let lambda = gains("lambda", lambda, dof)?;
        if let Some(j) = lambda.iter().position(|l| *l <= 0.0) {
            return Err(input(&format!("lambda[{j}]"), "must be positive"));
        }
        Ok(Smc {
            data: Data::new(&model),
            lambda,
            k: gains("k", k, dof)?,
            phi,
            switching: Switching::BoundaryLayer,
            z: vec![0.0; dof],
            compensation,
            a: vec![0.0; dof],
            model,
        })
    }
}

impl Smc {
    /// Use the super-twisting switching term with gains `k1` (N m / sqrt(rad/s)) and `k2`
    /// (N m / s), positive per joint.
    pub fn with_super_twisting(mut self, k1: &[f64], k2: &[f64]) -> Result<Smc> {
        let dof = self.lambda.len();
        let (k1, k2) = (gains("st_k1", k1, dof)?, gains("st_k2", k2, dof)?);
        if let Some(j) = k1.iter().zip(&k2).position(|(a, b)| *a <= 0.0 || *b <= 0.0) {
            return Err(input(
                &format!("st_k1[{j}]"),
                "super-twisting gains k1 and k2 must be positive",
            ));
        }
        self.switching = Switching::SuperTwisting { k1, k2 };
        Ok(self)
    }
}

impl Controller for Smc {
    fn torque(&mut self, t: &Tick<'_>, tau: &mut [f64]) {
        for j in 0..tau.len() {
            let ed = t.qd[j] - t.qd_ref[j];
            self.a[j] = t.qdd_ref[j] - self.lambda[j] * ed;
        }
        t.inverse_dynamics(&self.model, &mut self.data, &self.a, tau);
        for (j, tj) in tau.iter_mut().enumerate() {
            let s = (t.qd[j] - t.qd_ref[j]) + self.lambda[j] * (t.q[j] - t.q_ref[j]);
            match &self.switching {
                Switching::BoundaryLayer => *tj -= self.k[j] * switching(s, self.phi),
                Switching::SuperTwisting { k1, k2 } => {
                    *tj += -k1[j] * s.abs().sqrt() * s.signum() + self.z[j];
                    self.z[j] -= t.dt * k2[j] * switching(s, 0.0);
                }
            }
        }
        if let Some(c) = &mut self.compensation {
            c.apply(t, tau);
        }
    }

    fn reset(&mut self) {
        self.z.iter_mut().for_each(|v| *v = 0.0);
        if let Some(c) = &mut self.compensation {
            c.reset();
        }
    }

    fn estimate(&self) -> Option<&[f64]> {
        self.compensation.as_ref().map(Compensation::estimate)
    }
}
