//! Iterative learning control, Eqs. 5-6: over repeated trials of the same trajectory, a
//! feed-forward torque is learnt tick by tick, u_{k+1}(t) = u_k(t) + Gamma_p e_k(t) +
//! Gamma_d e_k'(t), with e = q_ref - q measured in trial k; it is added to a feedback
//! controller's command (a PD here, so the first trial is a plain PD run). Every trial is a
//! whole closed-loop run (same faults, same seed), and every trial's error is reported, so
//! that convergence can be seen.

use crate::controllers::pid::gains;
use crate::controllers::{Controller, Pid, Tick};
use crate::error::Result;
use crate::fault::Fault;
use crate::plant::Plant;
use crate::reference::Reference;
use crate::simulate::{SimOptions, SimResult, simulate};
use ftarm_model::Model;
use std::sync::Arc;

/// A feedback controller plus a feed-forward torque per tick.
struct WithFeedForward<'a> {
    feedback: &'a mut dyn Controller,
    u: &'a [Vec<f64>],
    tick: usize,
}

impl Controller for WithFeedForward<'_> {
    fn torque(&mut self, t: &Tick<'_>, tau: &mut [f64]) {
        self.feedback.torque(t, tau);
        if let Some(u) = self.u.get(self.tick) {
            for (a, b) in tau.iter_mut().zip(u) {
                *a += b;
            }
        }
        self.tick += 1;
    }

    fn reset(&mut self) {
        self.feedback.reset();
        self.tick = 0;
    }
}

/// The most trials one call may run.
pub const MAX_TRIALS: usize = 1000;

/// The trials: every trial's RMS error per joint, the first and the last trial's run, and
/// the learnt feed-forward.
pub struct IlcResult {
    pub rms_error: Vec<Vec<f64>>,
    pub first: SimResult,
    pub last: SimResult,
    pub feed_forward: Vec<Vec<f64>>,
}

/// Run `trials` trials of `reference` with a PD (`kp`, `kd`, no gravity compensation: the
/// learning has to find it) and the learning gains `gamma_p`, `gamma_d` per joint.
#[allow(clippy::too_many_arguments)]
pub fn ilc(
    model: &Arc<Model>,
    plant: &mut Plant,
    reference: &Reference,
    faults: &[Fault],
    tool: usize,
    o: &SimOptions,
    trials: usize,
    kp: &[f64],
    kd: &[f64],
    gamma_p: &[f64],
    gamma_d: &[f64],
) -> Result<IlcResult> {
    let dof = model.dof();
    if trials == 0 || trials > MAX_TRIALS {
        return Err(crate::error::input(
            "trials",
            format!("must be in 1..={MAX_TRIALS}, got {trials}"),
        ));
    }
    let (gp, gd) = (
        gains("gamma_p", gamma_p, dof)?,
        gains("gamma_d", gamma_d, dof)?,
    );
    let mut pd = Pid::new(model.clone(), kp, &vec![0.0; dof], kd, false)?;
    let mut u: Vec<Vec<f64>> = Vec::new();
    let mut rms_error = Vec::new();
    let mut first = None;
    let mut last = None;
    for _ in 0..trials {
        let mut c = WithFeedForward {
            feedback: &mut pd,
            u: &u,
            tick: 0,
        };
        let r = simulate(model, plant, &mut c, reference, faults, tool, o)?;
        rms_error.push(r.rms_error(0.0));
        // Eq. 6: the update from this trial's measured error and its rate.
        let n = r.t.len();
        if u.len() != n {
            u = vec![vec![0.0; dof]; n];
        }
        let e = |k: usize, j: usize| r.q_ref[k][j] - r.q_measured[k][j];
        for (k, uk) in u.iter_mut().enumerate() {
            for (j, ukj) in uk.iter_mut().enumerate() {
                let ed = if k + 1 < n {
                    (e(k + 1, j) - e(k, j)) / o.dt
                } else {
                    0.0
                };
                *ukj += gp[j] * e(k, j) + gd[j] * ed;
            }
        }
        if first.is_none() {
            first = Some(r);
        } else {
            last = Some(r);
        }
    }
    let first = first.expect("at least one trial");
    Ok(IlcResult {
        rms_error,
        last: last.unwrap_or_else(|| first.clone()),
        first,
        feed_forward: u,
    })
}
