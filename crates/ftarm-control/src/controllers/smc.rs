//! Sliding-mode control, Eqs. 16-20 of the paper, with e = q - q_ref:
//! - sliding surface (Eq. 16): s = e' + lambda e;
//! - tau = tau_eq + tau_sw + tau_fc (Eq. 17);
//! - equivalent control (Eq. 18): tau_eq = M(q) (qdd_ref - lambda e') + C(q, qd) qd + G(q), one
//!   RNEA (the paper's "+ lambda e'" is the same term with e = q_ref - q);
//! - switching (Eq. 19): tau_sw = -K sign(s), here -K sat(s / phi) with a boundary layer phi
//!   against chattering (phi = 0: the pure sign);
//! - fault compensation (Eq. 20): tau_fc = -F_hat, the estimate of the lumped fault torque
//!   (Eq. 21's F(t) plus what the nominal model misses): the disturbance observer's, or, with
//!   an OS-ELM, the machine's prediction F_hat(q, qd), trained online on the observer's
//!   estimate at every tick (Eqs. 7-10).

use super::pid::gains;
use super::{Controller, Tick};
use crate::elm::OsElm;
use crate::error::{Result, input};
use crate::observers::MomentumObserver;
use ftarm_model::{Data, Model, rnea};
use std::sync::Arc;

pub struct Smc {
    model: Arc<Model>,
    data: Data,
    lambda: Vec<f64>,
    k: Vec<f64>,
    phi: f64,
    observer: Option<MomentumObserver>,
    learner: Option<OsElm>,
    /// The fault torque compensated last tick (the observer's or the machine's).
    compensated: Vec<f64>,
    effort: Vec<f64>,
    /// The saturated torque sent last tick (what the observer needs).
    last: Option<Vec<f64>>,
    a: Vec<f64>,
}

impl Smc {
    pub fn new(
        model: Arc<Model>,
        lambda: &[f64],
        k: &[f64],
        phi: f64,
        observer: Option<MomentumObserver>,
    ) -> Result<Smc> {
        let dof = model.dof();
        if !(phi.is_finite() && phi >= 0.0) {
            return Err(input("phi", format!("must be >= 0, got {phi}")));
        }
        let lambda = gains("lambda", lambda, dof)?;
        if let Some(j) = lambda.iter().position(|l| *l <= 0.0) {
            return Err(input(&format!("lambda[{j}]"), "must be positive"));
        }
        let effort = (0..dof).map(|j| model.limits[j + 1].effort).collect();
        Ok(Smc {
            data: Data::new(&model),
            lambda,
            k: gains("k", k, dof)?,
            phi,
            observer,
            learner: None,
            compensated: vec![0.0; dof],
            effort,
            last: None,
            a: vec![0.0; dof],
            model,
        })
    }
}

impl Smc {
    /// Compensate with an OS-ELM's prediction from (q, qd), trained on the observer's
    /// estimate (an observer is needed; its inputs: 2 dof, outputs: dof).
    pub fn with_learner(mut self, learner: OsElm) -> Result<Smc> {
        let dof = self.lambda.len();
        if self.observer.is_none() {
            return Err(input("elm", "needs a disturbance observer to learn from"));
        }
        if learner.elm.rho.ncols() != dof || learner.input_count() != 2 * dof {
            return Err(input(
                "elm",
                format!("must map {} inputs (q, qd) to {dof} outputs", 2 * dof),
            ));
        }
        self.learner = Some(learner);
        Ok(self)
    }
}

impl Controller for Smc {
    fn torque(&mut self, t: &Tick<'_>, tau: &mut [f64]) {
        let n = tau.len();
        let mut estimate: Option<Vec<f64>> = match (&mut self.observer, &self.last) {
            (Some(o), Some(last)) => Some(o.update(t.q, t.qd, last, t.dt).to_vec()),
            (Some(o), None) => {
                // The first tick: start the observer's momentum reference.
                Some(o.update(t.q, t.qd, &vec![0.0; n], 0.0).to_vec())
            }
            _ => None,
        };
        if let (Some(l), Some(d)) = (&mut self.learner, &mut estimate) {
            let x: Vec<f64> = t.q.iter().chain(t.qd).copied().collect();
            l.update(&x, d);
            l.predict(&x, d);
        }
        for j in 0..n {
            let ed = t.qd[j] - t.qd_ref[j];
            self.a[j] = t.qdd_ref[j] - self.lambda[j] * ed;
        }
        tau.copy_from_slice(rnea(&self.model, &mut self.data, t.q, t.qd, &self.a));
        for (j, tj) in tau.iter_mut().enumerate() {
            let e = t.q[j] - t.q_ref[j];
            let s = (t.qd[j] - t.qd_ref[j]) + self.lambda[j] * e;
            let sw = if self.phi > 0.0 {
                (s / self.phi).clamp(-1.0, 1.0)
            } else {
                s.signum() * (s != 0.0) as u8 as f64
            };
            *tj -= self.k[j] * sw;
        }
        if let Some(d) = &estimate {
            for (tj, dj) in tau.iter_mut().zip(d) {
                *tj -= dj;
            }
            self.compensated.copy_from_slice(d);
        }
        let mut sent = tau.to_vec();
        for (v, e) in sent.iter_mut().zip(&self.effort) {
            if e.is_finite() && *e > 0.0 {
                *v = v.clamp(-e, *e);
            }
        }
        self.last = Some(sent);
    }

    fn reset(&mut self) {
        self.last = None;
        self.compensated.iter_mut().for_each(|v| *v = 0.0);
        if let Some(o) = &mut self.observer {
            o.reset();
        }
    }

    fn estimate(&self) -> Option<&[f64]> {
        self.observer.as_ref().map(|_| &self.compensated[..])
    }
}
