//! The closed loop, run wholly in Rust: at every control period dt, the reference is read,
//! the joints are measured (encoder noise, seeded; sensor faults of Eq. 22), the speed is
//! estimated, the controller computes a command, the command is saturated at the effort limits,
//! the actuator faults act on it (Eq. 21, loss of effectiveness, free-swinging joints), locked
//! joints are held, and the plant advances by dt.
//!
//! The speed estimate is the measured position's backward difference through a first-order
//! low-pass filter (cutoff `velocity_cutoff` Hz), as an encoder-only drive has it. With a fault
//! monitor (see [`crate::diagnosis`]) the controller sees the monitor's estimates instead:
//! positions with sensor faults corrected, the filter's speeds, and its fault-torque estimate.
//! A run whose state turns non-finite, or whose speed exceeds ten times a joint's velocity
//! limit, stops with [`ControlError::Diverged`] and the time it happened.

use crate::closed_loop::{ClosedLoop, validate_options};
use crate::controllers::Controller;
use crate::diagnosis::{Diagnosis, MonitorOptions};
use crate::error::{Result, input};
use crate::fault::{Fault, FaultKind};
use crate::plant::Plant;
use crate::reference::Reference;
use crate::rows::Rows;
use ftarm_model::{Data, Model, frame_forward_kinematics};

/// The longest control period (s): a longer one is no closed loop for an arm (and a period
/// longer than the run would give a run of one tick with perfect "tracking").
pub const MAX_DT: f64 = 0.1;

#[derive(Clone, Debug)]
pub struct SimOptions {
    /// Control period (s), at most [`MAX_DT`].
    pub dt: f64,
    /// Simulated time after the reference ends (s).
    pub settle: f64,
    /// Standard deviation of the encoder noise (rad or m).
    pub encoder_noise: f64,
    /// Cutoff of the speed estimate's low-pass filter (Hz); infinite: the raw difference.
    pub velocity_cutoff: f64,
    pub seed: u64,
    /// Fault detection and isolation, and the estimates the controller then sees.
    pub monitor: Option<MonitorOptions>,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            dt: 1e-3,
            settle: 0.0,
            encoder_noise: 0.0,
            velocity_cutoff: 200.0,
            seed: 0,
            monitor: None,
        }
    }
}

/// One run: every array has a row per tick (N rows of dof). The tool's positions follow from
/// q and q_ref by forward kinematics when asked for, which keeps them out of the loop.
#[derive(Clone, Debug, Default)]
pub struct SimResult {
    pub t: Vec<f64>,
    pub q: Rows,
    pub qd: Rows,
    pub q_measured: Rows,
    pub q_ref: Rows,
    pub tau_command: Rows,
    pub tau_actual: Rows,
    /// The controller's fault-torque estimate per tick (empty when it keeps none).
    pub fault_estimate: Rows,
    /// The nominal model and its tool frame, for the tool's positions (computed when asked).
    pub model: Option<std::sync::Arc<Model>>,
    pub tool_frame: usize,
    /// With a monitor: its diagnoses, and per tick its position estimate and its detector's
    /// residual torque.
    pub diagnoses: Vec<Diagnosis>,
    pub q_estimate: Rows,
    pub residual: Rows,
    /// With a monitor told of an unknown payload (`payload_max`): the payload its model
    /// carried at the end (kg, see `diagnosis::payload`).
    pub payload_estimate: Option<f64>,
    /// The faults the run had.
    pub faults: Vec<Fault>,
}

/// How the monitor did against one fault of the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultOutcome {
    /// The first diagnosis on the fault's joint and of its class (actuator or sensor) from its
    /// onset: its alarm's delay after the onset (s), the type it named, and, when that type is
    /// the fault's, its decision's delay.
    pub detection_delay: Option<f64>,
    pub diagnosed_as: Option<&'static str>,
    pub isolation_delay: Option<f64>,
}

/// The monitor's diagnoses against the run's faults.
#[derive(Clone, Debug, PartialEq)]
pub struct DiagnosisReport {
    /// One per fault, in the order given.
    pub faults: Vec<FaultOutcome>,
    /// Diagnoses that match no fault (no fault of their class on their joint by then).
    pub false_alarms: Vec<Diagnosis>,
}

/// The diagnosed kind a fault should be reported as.
fn kind_name(k: &FaultKind) -> &'static str {
    match k {
        // A state-dependent torque adds to the command, whatever its size.
        FaultKind::Additive { .. } | FaultKind::Gear { .. } | FaultKind::Friction { .. } => {
            "additive"
        }
        FaultKind::LossOfEffectiveness { .. } => "effectiveness",
        FaultKind::Locked => "locked",
        FaultKind::FreeSwinging => "free",
        FaultKind::Sensor { .. } => "sensor",
    }
}

impl SimResult {
    /// Each fault's detection, and the false alarms (see [`DiagnosisReport`]).
    pub fn diagnosis_report(&self) -> DiagnosisReport {
        let sensor = |name: &str| name == "sensor";
        let matches = |d: &Diagnosis, f: &Fault| {
            d.joint == f.joint
                && sensor(d.fault.name()) == sensor(kind_name(&f.kind))
                && d.detected >= f.onset
        };
        let faults = self
            .faults
            .iter()
            .map(|f| {
                let d = self.diagnoses.iter().find(|d| matches(d, f));
                let right = d.filter(|d| d.fault.name() == kind_name(&f.kind));
                FaultOutcome {
                    detection_delay: d.map(|d| d.detected - f.onset),
                    diagnosed_as: d.map(|d| d.fault.name()),
                    isolation_delay: right.map(|d| d.isolated - f.onset),
                }
            })
            .collect();
        let false_alarms = self
            .diagnoses
            .iter()
            .filter(|d| !self.faults.iter().any(|f| matches(d, f)))
            .copied()
            .collect();
        DiagnosisReport {
            faults,
            false_alarms,
        }
    }

    /// Per joint, the largest |q - q_ref| (rad or m) over ticks with t >= `from`.
    pub fn max_error(&self, from: f64) -> Vec<f64> {
        let dof = self.q.width();
        let mut m = vec![0.0f64; dof];
        for (k, t) in self.t.iter().enumerate() {
            if *t >= from {
                for (j, mj) in m.iter_mut().enumerate() {
                    *mj = mj.max((self.q[k][j] - self.q_ref[k][j]).abs());
                }
            }
        }
        m
    }

    /// Per joint, the RMS of q - q_ref over the ticks at or after `from` (s); zeros when no
    /// tick is that late.
    pub fn rms_error(&self, from: f64) -> Vec<f64> {
        let dof = self.q.width();
        let first = self.t.partition_point(|t| *t < from);
        let n = (self.t.len() - first).max(1) as f64;
        (0..dof)
            .map(|j| {
                (self
                    .q
                    .iter()
                    .zip(self.q_ref.iter())
                    .skip(first)
                    .map(|(a, b)| (a[j] - b[j]).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt()
            })
            .collect()
    }

    /// Check a metrics window's start (s): finite and no later than the run's last tick (an
    /// earlier start than the first tick takes the whole run).
    pub fn check_start(&self, start: f64) -> Result<()> {
        let end = self.t.last().copied().unwrap_or(0.0);
        if !(start.is_finite() && start <= end) {
            return Err(input(
                "start",
                format!("must be finite and no later than the run's end ({end} s), got {start}"),
            ));
        }
        Ok(())
    }

    /// The tool point (m, base frame) at every tick's positions in `rows` (q or q_ref).
    fn tool_along(&self, rows: &Rows) -> Vec<[f64; 3]> {
        let Some(model) = &self.model else {
            return Vec::new();
        };
        let mut data = Data::new(model);
        rows.iter()
            .map(|q| {
                let x = frame_forward_kinematics(model, &mut data, q, self.tool_frame).translation;
                [x.x, x.y, x.z]
            })
            .collect()
    }

    /// The tool point per tick (m, base frame).
    pub fn tool(&self) -> Vec<[f64; 3]> {
        self.tool_along(&self.q)
    }

    /// Where the reference puts the tool point, per tick.
    pub fn tool_ref(&self) -> Vec<[f64; 3]> {
        self.tool_along(&self.q_ref)
    }

    /// Per axis (x, y, z), the largest |tool - tool_ref| (m) over ticks with t >= `from`.
    pub fn max_tool_deviation(&self, from: f64) -> [f64; 3] {
        let (tool, tool_ref) = (self.tool(), self.tool_ref());
        let mut m = [0.0f64; 3];
        for (k, t) in self.t.iter().enumerate() {
            if *t >= from {
                for (a, ma) in m.iter_mut().enumerate() {
                    *ma = ma.max((tool[k][a] - tool_ref[k][a]).abs());
                }
            }
        }
        m
    }
}

/// Run `controller` on `plant` along `reference` with `faults`; `model` is the nominal model
/// (for the tool positions), `tool` the tool frame. The run starts at the reference's first
/// configuration, at rest (see [`ClosedLoop`] for what happens at each tick).
pub fn simulate(
    model: &Model,
    plant: &mut Plant,
    controller: &mut dyn Controller,
    reference: &Reference,
    faults: &[Fault],
    tool: usize,
    o: &SimOptions,
) -> Result<SimResult> {
    let dof = model.dof();
    validate_options(o)?;
    // Enough ticks to cover the whole reference and the settling time.
    let ticks = ((reference.duration() + o.settle) / o.dt - 1e-9)
        .ceil()
        .max(0.0);
    // Every tick is kept: its time and seven joint series (two more with a monitor).
    let series = 7 + if o.monitor.is_some() { 2 } else { 0 };
    let steps =
        ftarm_model::limits::check_samples(ticks + 1.0, 8 + 8 * series * dof).map_err(|e| {
            input(
                "dt",
                format!(
                    "a run of {:.3e} s (the reference plus settle) at dt = {} s {e}",
                    reference.duration() + o.settle,
                    o.dt
                ),
            )
        })? - 1;
    let mut run = ClosedLoop::new(
        std::sync::Arc::new(model.clone()),
        plant,
        controller,
        &reference.q[0],
        faults,
        tool,
        o,
        steps + 1,
    )?;
    let (mut q_ref, mut qd_ref, mut qdd_ref) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    for k in 0..=steps {
        reference.at(k as f64 * o.dt, &mut q_ref, &mut qd_ref, &mut qdd_ref);
        if k == steps {
            run.tick(&q_ref, &qd_ref, &qdd_ref)?;
        } else {
            run.step(&q_ref, &qd_ref, &qdd_ref)?;
        }
    }
    Ok(run.finish())
}
