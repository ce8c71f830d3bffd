//! The closed loop as a stepper: one control period at a time, so that a supervisor can read
//! the monitor's diagnoses as they come, change the reference, and apply a joint's brake while
//! the run goes on. [`crate::simulate`] runs it along one reference.
//!
//! At every tick: locked joints are held (a locked fault from its onset, a brake from when it
//! is applied), the joints are measured (encoder noise, seeded; sensor faults of Eq. 22), the
//! speed is estimated (backward difference through a first-order low-pass filter), the
//! monitor (if any) updates, the controller computes a command, the command is saturated at
//! the effort limits, the actuator faults act on it (Eq. 21), and the plant advances by dt.

use crate::controllers::{Controller, Tick};
use crate::diagnosis::{Diagnosis, Monitor};
use crate::error::{ControlError, Result, input};
use crate::fault::{Fault, FaultKind, actuate, measure};
use crate::plant::Plant;
use crate::rows::Rows;
use crate::simulate::{MAX_DT, SimOptions, SimResult};
use ftarm_model::Model;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::sync::Arc;

/// A run in progress: the plant's state, the estimators' and the record so far.
pub struct ClosedLoop<'a> {
    plant: &'a mut Plant,
    controller: &'a mut dyn Controller,
    faults: Vec<Fault>,
    dt: f64,
    encoder_noise: f64,
    /// The speed filter's weight on the new difference.
    filter_weight: f64,
    noise: Normal<f64>,
    rng: ChaCha8Rng,
    vmax: Vec<f64>,
    monitor: Option<Monitor>,
    /// Joints held by their brake (from the tick it was applied on).
    braked: Vec<bool>,
    k: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    v_est: Vec<f64>,
    tau: Vec<f64>,
    /// The saturated command sent over the last period.
    sent: Vec<f64>,
    record: SimResult,
}

impl<'a> ClosedLoop<'a> {
    /// A run of `controller` on `plant` from `q0` at rest, with `faults`; `model` is the
    /// nominal model (the monitor's, and the tool's for the record), `tool` its tool frame,
    /// `ticks` the record's expected length (it grows past it if needed).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Arc<Model>,
        plant: &'a mut Plant,
        controller: &'a mut dyn Controller,
        q0: &[f64],
        faults: &[Fault],
        tool: usize,
        o: &SimOptions,
        ticks: usize,
    ) -> Result<ClosedLoop<'a>> {
        let dof = model.dof();
        if plant.dof() != dof {
            return Err(input("plant", "built for another robot"));
        }
        model.check_vector("q0", q0)?;
        validate_options(o)?;
        for (k, f) in faults.iter().enumerate() {
            f.validate(dof, &format!("faults[{k}]"))?;
        }
        controller.reset();
        let filter_weight = if o.velocity_cutoff.is_finite() {
            let rc = 1.0 / (2.0 * std::f64::consts::PI * o.velocity_cutoff);
            o.dt / (rc + o.dt)
        } else {
            1.0
        };
        let monitor = match &o.monitor {
            Some(m) => Some(Monitor::new(model.clone(), o.dt, m)?),
            None => None,
        };
        let with_monitor = if monitor.is_some() { ticks } else { 0 };
        let rows = || Rows::with_capacity(dof, ticks);
        let record = SimResult {
            t: Vec::with_capacity(ticks),
            q: rows(),
            qd: rows(),
            q_measured: rows(),
            q_ref: rows(),
            tau_command: rows(),
            tau_actual: rows(),
            fault_estimate: Rows::with_capacity(dof, 0),
            model: Some(model.clone()),
            tool_frame: tool,
            diagnoses: Vec::new(),
            q_estimate: Rows::with_capacity(dof, with_monitor),
            residual: Rows::with_capacity(dof, with_monitor),
            payload_estimate: None,
            faults: faults.to_vec(),
        };
        Ok(ClosedLoop {
            plant,
            controller,
            faults: faults.to_vec(),
            dt: o.dt,
            encoder_noise: o.encoder_noise,
            filter_weight,
            noise: Normal::new(0.0, o.encoder_noise.max(1e-300)).expect("a valid deviation"),
            rng: ChaCha8Rng::seed_from_u64(o.seed),
            vmax: (0..dof).map(|j| model.limits[j + 1].velocity).collect(),
            monitor,
            braked: vec![false; dof],
            k: 0,
            q: q0.to_vec(),
            qd: vec![0.0; dof],
            y: vec![0.0; dof],
            y_prev: vec![0.0; dof],
            v_est: vec![0.0; dof],
            tau: vec![0.0; dof],
            sent: vec![0.0; dof],
            record,
        })
    }

    /// The time of the next tick (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// The control period (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The plant's true positions and speeds (for the record and for reports; the controller
    /// and a supervisor see [`Self::q_estimate`]).
    pub fn true_state(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.qd)
    }

    /// What the controller sees of the positions: the monitor's estimate (sensor faults
    /// corrected) or the measurement, as of the last tick.
    pub fn q_estimate(&self) -> &[f64] {
        match &self.monitor {
            Some(m) => m.q(),
            None => &self.y,
        }
    }

    /// What the controller sees of the speeds, as of the last tick.
    pub fn qd_estimate(&self) -> &[f64] {
        match &self.monitor {
            Some(m) => m.qd(),
            None => &self.v_est,
        }
    }

    /// The record so far (one row per tick stepped).
    pub fn record(&self) -> &SimResult {
        &self.record
    }

    /// The monitor's diagnoses so far (none without a monitor).
    pub fn diagnoses(&self) -> &[Diagnosis] {
        self.monitor.as_ref().map_or(&[], |m| m.diagnoses())
    }

    /// Apply joint j's brake: from the next tick on it is held where it is, for good.
    pub fn apply_brake(&mut self, j: usize) {
        self.braked[j] = true;
        self.plant.lock(j, &self.q, &mut self.qd);
    }

    /// Whether joint j is held (locked by a fault, or braked).
    pub fn is_held(&self, j: usize) -> bool {
        self.plant.is_locked(j)
    }

    /// The effort limits the commands are saturated at (N m or N; infinite: none).
    pub fn effort_limits(&self) -> &[f64] {
        self.plant.effort_limits()
    }

    /// One tick at [`Self::time`] along the reference sample (q, qd, qdd), recorded; then the
    /// plant advances by dt.
    pub fn step(&mut self, q_ref: &[f64], qd_ref: &[f64], qdd_ref: &[f64]) -> Result<()> {
        self.tick(q_ref, qd_ref, qdd_ref)?;
        self.advance()
    }

    /// Measure, estimate, command and record one tick (the plant does not move).
    pub fn tick(&mut self, q_ref: &[f64], qd_ref: &[f64], qdd_ref: &[f64]) -> Result<()> {
        let dof = self.q.len();
        let t = self.time();
        // Joints that lock now stay where they are (and a braked one stays held).
        for f in &self.faults {
            if f.kind == FaultKind::Locked && !self.braked[f.joint] {
                let on = f.level(t) > 0.0;
                if on && !self.plant.is_locked(f.joint) {
                    self.plant.lock(f.joint, &self.q, &mut self.qd);
                } else if !on && self.plant.is_locked(f.joint) {
                    self.plant.release(f.joint);
                }
            }
        }
        self.y.copy_from_slice(&self.q);
        measure(&self.faults, t, &mut self.y);
        if self.encoder_noise > 0.0 {
            for v in self.y.iter_mut() {
                *v += self.noise.sample(&mut self.rng);
            }
        }
        if self.k > 0 {
            for j in 0..dof {
                self.v_est[j] +=
                    self.filter_weight * ((self.y[j] - self.y_prev[j]) / self.dt - self.v_est[j]);
            }
        }
        self.y_prev.copy_from_slice(&self.y);
        if let Some(m) = &mut self.monitor {
            m.update(t, &self.y, &self.sent, q_ref, qdd_ref);
            self.record.q_estimate.push(m.q());
            self.record.residual.push(m.residual());
        }
        let tick = match &self.monitor {
            Some(m) => Tick {
                t,
                dt: self.dt,
                q: m.q(),
                qd: m.qd(),
                q_ref,
                qd_ref,
                qdd_ref,
                disturbance: Some(m.disturbance()),
                mass: Some(m.mass()),
                bias: Some(m.bias()),
                effective: Some(m.effective()),
            },
            None => Tick {
                t,
                dt: self.dt,
                q: &self.y,
                qd: &self.v_est,
                q_ref,
                qd_ref,
                qdd_ref,
                disturbance: None,
                mass: None,
                bias: None,
                effective: None,
            },
        };
        self.controller.torque(&tick, &mut self.tau);
        if let Some(j) = self.tau.iter().position(|v| !v.is_finite()) {
            return Err(ControlError::Diverged {
                t,
                message: format!("the controller commanded a non-finite torque on joint {j}"),
            });
        }
        if let Some(m) = &self.monitor {
            m.add_probe(&mut self.tau);
        }
        let r = &mut self.record;
        r.tau_command.push(&self.tau);
        if let Some(e) = self.controller.estimate() {
            r.fault_estimate.push(e);
        }
        self.plant.saturate(&mut self.tau);
        self.sent.copy_from_slice(&self.tau);
        actuate(&self.faults, t, &self.q, &self.qd, &mut self.tau);
        r.t.push(t);
        r.q.push(&self.q);
        r.qd.push(&self.qd);
        r.q_measured.push(&self.y);
        r.q_ref.push(q_ref);
        r.tau_actual.push(&self.tau);
        Ok(())
    }

    /// Advance the plant by dt under the last tick's torque; a state that turns non-finite,
    /// or a speed ten times a joint's velocity limit, is [`ControlError::Diverged`].
    pub fn advance(&mut self) -> Result<()> {
        self.plant
            .step(&mut self.q, &mut self.qd, &self.tau, self.dt);
        self.k += 1;
        let t = self.time();
        for j in 0..self.q.len() {
            if !(self.q[j].is_finite() && self.qd[j].is_finite()) {
                return Err(ControlError::Diverged {
                    t,
                    message: format!("joint {j}'s state is not finite"),
                });
            }
            let vmax = self.vmax[j];
            if vmax.is_finite() && self.qd[j].abs() > 10.0 * vmax {
                return Err(ControlError::Diverged {
                    t,
                    message: format!(
                        "joint {j} runs at {:.1} rad/s, ten times its velocity limit",
                        self.qd[j]
                    ),
                });
            }
        }
        Ok(())
    }

    /// The record of the run so far, with the monitor's diagnoses.
    pub fn finish(self) -> SimResult {
        let mut r = self.record;
        if let Some(m) = self.monitor {
            r.diagnoses = m.diagnoses().to_vec();
            r.payload_estimate = m.payload_learnt().then(|| m.payload_mass());
        }
        r
    }
}

/// The options' own checks (period, settling time, noise, filter cutoff).
pub(crate) fn validate_options(o: &SimOptions) -> Result<()> {
    if !(o.dt.is_finite() && o.dt > 0.0 && o.dt <= MAX_DT) {
        return Err(input(
            "dt",
            format!("must be positive and at most {MAX_DT} s, got {}", o.dt),
        ));
    }
    if !(o.settle.is_finite() && o.settle >= 0.0) {
        return Err(input("settle", format!("must be >= 0, got {}", o.settle)));
    }
    if !(o.encoder_noise.is_finite() && o.encoder_noise >= 0.0) {
        return Err(input(
            "encoder_noise",
            format!("must be >= 0, got {}", o.encoder_noise),
        ));
    }
    if o.velocity_cutoff.is_nan() || o.velocity_cutoff <= 0.0 {
        return Err(input(
            "velocity_cutoff",
            format!("must be positive, got {}", o.velocity_cutoff),
        ));
    }
    Ok(())
}
