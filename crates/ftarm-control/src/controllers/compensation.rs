//! The fault compensation the sliding-mode controllers share (Eq. 20's F_hat, Eq. 15's Delta):
//! an estimate of the lumped fault torque, from the controller's own generalised-momentum
//! observer or from the fault monitor's Kalman filter (given with the tick), or an OS-ELM's
//! prediction of it from (q, qd), trained online on that estimate at every tick (Eqs. 7-10).
//! It keeps the saturated torque sent last tick, which the observer needs.

use super::Tick;
use crate::elm::OsElm;
use crate::error::Result;
use crate::observers::MomentumObserver;

pub struct Compensation {
    /// None: the estimate comes with each tick (from the fault monitor).
    observer: Option<MomentumObserver>,
    learner: Option<OsElm>,
    effort: Vec<f64>,
    /// The saturated command sent last tick, once there is one.
    last: Vec<f64>,
    started: bool,
    estimate: Vec<f64>,
    x: Vec<f64>,
}

impl Compensation {
    /// From an observer of `model` (whose effort limits say what was really sent).
    pub fn new(observer: MomentumObserver, model: &ftarm_model::Model) -> Compensation {
        let mut c = Compensation::from_monitor(model);
        c.observer = Some(observer);
        c
    }

    /// Compensating the estimate each tick carries (the fault monitor's).
    pub fn from_monitor(model: &ftarm_model::Model) -> Compensation {
        let dof = model.dof();
        let effort = (0..dof).map(|j| model.limits[j + 1].effort).collect();
        Compensation {
            observer: None,
            learner: None,
            effort,
            last: vec![0.0; dof],
            started: false,
            estimate: vec![0.0; dof],
            x: vec![0.0; 2 * dof],
        }
    }

    /// Predict with an OS-ELM (2 dof inputs: q then qd; dof outputs) trained on the observer.
    pub fn with_learner(mut self, learner: OsElm) -> Result<Compensation> {
        let dof = self.effort.len();
        learner.check_joint_space(dof)?;
        self.learner = Some(learner);
        Ok(self)
    }

    /// The fault torque to compensate at this tick.
    pub fn update(&mut self, tick: &Tick<'_>) -> &[f64] {
        let (q, qd) = (tick.q, tick.qd);
        match (&mut self.observer, tick.disturbance) {
            (Some(o), _) => {
                // On the first tick the observer takes its momentum reference.
                let dt = if self.started { tick.dt } else { 0.0 };
                self.estimate
                    .copy_from_slice(o.update(q, qd, &self.last, dt));
            }
            (None, Some(d)) => self.estimate.copy_from_slice(d),
            (None, None) => self.estimate.iter_mut().for_each(|v| *v = 0.0),
        }
        if let Some(l) = &mut self.learner {
            self.x[..q.len()].copy_from_slice(q);
            self.x[q.len()..].copy_from_slice(qd);
            l.update(&self.x, &self.estimate);
            l.predict(&self.x, &mut self.estimate);
        }
        &self.estimate
    }

    /// Subtract this tick's fault estimate from the command `tau` and record what is sent.
    pub fn apply(&mut self, tick: &Tick<'_>, tau: &mut [f64]) {
        for (ti, di) in tau.iter_mut().zip(self.update(tick)) {
            *ti -= di;
        }
        self.sent(tau);
    }

    /// Record the command sent this tick (saturated here as the drives will).
    pub fn sent(&mut self, tau: &[f64]) {
        for ((l, t), e) in self.last.iter_mut().zip(tau).zip(&self.effort) {
            *l = if e.is_finite() && *e > 0.0 {
                t.clamp(-e, *e)
            } else {
                *t
            };
        }
        self.started = true;
    }

    /// The last estimate compensated.
    pub fn estimate(&self) -> &[f64] {
        &self.estimate
    }

    pub fn reset(&mut self) {
        if let Some(o) = &mut self.observer {
            o.reset();
        }
        self.last.iter_mut().for_each(|v| *v = 0.0);
        self.started = false;
        self.estimate.iter_mut().for_each(|v| *v = 0.0);
    }
}
