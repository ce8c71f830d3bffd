//! Fault detection, isolation and identification from residuals, and the state estimate a
//! controller can use in their presence.
//!
//! Every tick the [`Monitor`] takes the measured positions and the torque sent over the last
//! period, and:
//! 1. runs the model-based Kalman filter (see [`JointKalman`]): q, qd and the unexplained
//!    acceleration w per joint, whose torque M(q) w is the lumped fault estimate;
//! 2. tests each joint's innovation for a jump no motion can make within a period (more than
//!    `jump_sigma` innovation deviations plus 1.5 |qd| dt, the most a joint that stops dead
//!    can leave) after a tick that was not already off (a torque's deviation grows over ticks,
//!    a sensor's comes at once). Such a measurement is held back for a tick (the filter
//!    predicts through it), and the next one decides: a jump that stays within half of what
//!    it was is a sensor fault (Eq. 22); one that grows (an impulse's doubles, as t; a
//!    torque's grows at least fourfold, as t^2) is left to the residuals. A faulty sensor's filter then estimates alpha and beta by analytical
//!    redundancy (the model's motion against the measured one) and the corrected position
//!    (y - beta) / (1 - alpha) replaces the measurement;
//! 3. estimates each joint's unexplained acceleration over a sliding window (see `window`),
//!    maps it to torques by M(q) and subtracts a slow baseline (the payload, friction and
//!    whatever else the model misses before any fault): the residual r. A joint whose |r|
//!    exceeds `threshold_sigma` of its noise plus `threshold_floor` N m, plus what an inertia
//!    error of `inertia_uncertainty` M can do while the reference's acceleration changes and
//!    what an unknown payload at the tool can do as its gravity torque changes (up to
//!    `payload_max` until it is weighed, then the estimate's uncertainty), for
//!    `persistence` ticks is in alarm; the joint with the largest r over its threshold is isolated (an
//!    actuator fault puts its torque on its own joint's row). With `joint_test`, each joint is
//!    tested instead along the accelerations a torque on it causes on every joint (see
//!    [`torque_test`]);
//! 4. from `classify_min` ticks after the alarm, names the fault as soon as one type wins the fit
//!    by `type_margin` (and at `classify_after` ticks whatever the fit says): locked (the joint holds still while its
//!    reference moves), otherwise additive (a step or a growing torque) or loss of
//!    effectiveness (see `classify`), rho above 0.9 being reported as free swinging. From then
//!    on the model applies only 1 - rho of that joint's command (none of a free-swinging
//!    one's), so that a torque that no longer follows the command does not leave the model
//!    wrong for the other joints, and the fault-torque estimate adds the share it takes.
//!
//! An unknown payload (`payload_max` > 0) is weighed while the detector warms up (see
//! [`payload`]: a least-squares fit of its mass to the torque the model misses); the model
//! then carries it (M + m J^T J, and its weight and inertial forces in C qd + G), and the
//! detector starts over on the new model.
//!
//! Each joint's actuator and sensor are diagnosed once; faults that come and go are reported
//! at their first onset.
//!
//! With a learner (an OS-ELM, Eqs. 7-10), the fault torque is learnt as a function of (q, qd):
//! its prediction p enters the Kalman filter as a known torque (the nominal acceleration is
//! then ABA(q, qd, tau_sent + p)), the filter estimates only what p misses, and the estimate
//! given to the controller is p + M w, on which the learner trains at every tick. Detection
//! keeps using the model alone, so what the learner has absorbed still raises alarms.

pub mod classify;
pub mod payload;
pub mod torque_test;
pub mod window;

use crate::elm::{OsElm, OsElmOptions};
use crate::error::{Result, input};
use crate::observers::JointKalman;
use crate::observers::kalman::ENCODER_RESOLUTION;
use classify::{Hypothesis, classify};
use ftarm_model::{Model, crba, ltdl, ltdl_solve, nonlinear_effects};
use nalgebra::DMatrix;
use payload::PayloadEstimate;
use std::collections::VecDeque;
use std::sync::Arc;
use torque_test::{Nuisance, TorqueTest};
use window::{Kernel, Window};

/// How much a held-back jump may grow from its first period to its second and still be a
/// sensor's: a sensor's jump stays (growth 0), an impulse's doubles (growth 1: a velocity
/// step, as when a joint meets its hard stop), a torque's at least quadruples. Half-way
/// between the sensor's and the impulse's (at 1, impulses sat on the line and were named
/// sensor faults about half the time).
const SENSOR_JUMP_GROWTH: f64 = 0.5;

/// A loss of effectiveness above this rho is reported as a joint swinging free.
const FREE_RHO: f64 = 0.9;

/// How many standard errors of the measured line's travel the reference must travel beyond it
/// for a still joint to be named locked: far beyond noise, as `jump_sigma` is.
const LOCK_SIGMA: f64 = 8.0;

/// The travel from first to last sample of the least-squares line through `values` (one per
/// tick).
fn fitted_travel<'a>(values: impl ExactSizeIterator<Item = &'a f64> + Clone) -> f64 {
    let n = values.len() as f64;
    if n < 2.0 {
        return 0.0;
    }
    let mid = (n - 1.0) / 2.0;
    let mean = values.clone().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, v) in values.enumerate() {
        let x = k as f64 - mid;
        sxy += x * (v - mean);
        sxx += x * x;
    }
    sxy / sxx * (n - 1.0)
}

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MonitorOptions {
    /// The encoder noise the filters assume (rad or m, standard deviation).
    pub noise: f64,
    /// How fast the unexplained acceleration may change in the Kalman filter (rad/s^2/sqrt(s)).
    pub disturbance_rate: f64,
    /// The prior standard deviation of a faulty sensor's gain error alpha: how far the filter
    /// may attribute the measured motion to alpha rather than to the joint moving. 0 (the
    /// default): the gain is not estimated, only the offset the fault made at its onset is
    /// corrected, and a gain error is left as an error in proportion to the joint's travel
    /// since. The filter sees alpha only through the model's motion against the measured one,
    /// and its unexplained acceleration, a fast random walk, explains the same difference: on
    /// the randomised benchmark's tuning seeds an estimated gain (0.02) drifted on pure offsets
    /// and left the joint further from its reference than none (joint error below 4 mrad in 4
    /// of 59 runs with a sensor fault, against 24 of 59).
    pub sensor_alpha_std: f64,
    /// The largest gain error |alpha| a faulty sensor's filter may estimate (below 1, where the
    /// corrected measurement (y - beta) / (1 - alpha) would divide by nothing): a bound on
    /// the sensor, so that an estimate the motion has not pinned down cannot run away.
    pub sensor_alpha_max: f64,
    /// Samples of the window whose constant unexplained acceleration is detected without a
    /// step detector; with one (and always) the onsets the type is fitted for span the last
    /// `window + persistence` samples before the alarm.
    pub window: usize,
    /// Samples before the earliest onset that the fault's type is fitted over (see `classify`),
    /// from which the fit learns the motion the model misses without the fault.
    pub identify_span: usize,
    /// Some(k): detect with a test for a fresh step of unexplained acceleration k samples
    /// before the end of a `step_window`-sample window ([`Kernel::step`]), which sees a fault
    /// sooner than the constant fit; None: detect with the constant fit (written 0 in a
    /// scenario file, which has no null).
    #[serde(with = "zero_is_none")]
    pub step_onset: Option<usize>,
    pub step_window: usize,
    pub threshold_sigma: f64,
    /// N m (or N) per joint; one value for all, or one per joint (a number is read as one).
    /// With `floor_by_effort`, each is scaled by its joint's share of the largest effort limit.
    #[serde(deserialize_with = "one_or_many")]
    pub threshold_floor: Vec<f64>,
    /// Scale each joint's `threshold_floor` by its effort limit over the arm's largest (joints
    /// without a limit keep theirs): a wrist rated at 28 N m then alarms at a fifth of the
    /// floor a 150 N m shoulder does, as the faults it can suffer are a fifth as large. Off by
    /// default: it needs a model that misses little on the light joints, and on the fixed
    /// fault-tolerance benchmark, whose monitor is not told of a payload, it raised 8
    /// diagnoses in 30 fault-free runs (none off). The randomised benchmark's scenarios, whose
    /// monitor weighs the payload, turn it on: on their tuning seeds 0-399, faults detected
    /// within 20 ms 629 -> 642 of about 706, named right 641 -> 656 (losses of effectiveness
    /// 59 -> 68); no false alarm in fault-free tuning seeds 0-999, as before.
    pub floor_by_effort: bool,
    /// The share of the mass matrix the model may miss (an unknown payload's inertia, say): while
    /// the reference's acceleration is D away from its own baseline (the residual's time
    /// constant), the thresholds rise by inertia_uncertainty sum_k |M_ik| D_k (times the
    /// kernel's largest step response), the most such a model error can move the residual.
    pub inertia_uncertainty: f64,
    /// The largest payload at the tool (the model's default frame) the model does not know
    /// (kg; 0: none). The torque m u(q, qd) it takes (u: a 1 kg point mass's there, its weight
    /// and the centripetal and Coriolis force of the arm's motion, J^T (a_tool - g) at qdd = 0)
    /// changes as the arm moves, faster than the residual's baseline follows; the thresholds
    /// rise by payload_max |u - baseline(u)| (times the kernel's largest step response), the
    /// most such a payload moves the residual (its inertia is `inertia_uncertainty`'s). With
    /// `identify_payload`, once the payload is weighed the thresholds take the estimate's
    /// uncertainty (`threshold_sigma` of its standard deviation, at most payload_max) in its
    /// place.
    pub payload_max: f64,
    /// With `payload_max` > 0: weigh the payload while the detector warms up (see [`payload`])
    /// and give the model its estimate, so that the residuals, the Kalman filters (a faulty
    /// sensor's gain among them) and a controller using the monitor's model all allow for it.
    pub identify_payload: bool,
    /// Time constant of the residual's baseline (s).
    pub baseline_time: f64,
    pub persistence: usize,
    /// Ticks after the alarm at which the type is named, whatever the fit says (see
    /// `type_margin` for sooner).
    pub classify_after: usize,
    /// From this many ticks after the alarm (default 10, chosen on the randomised benchmark's
    /// tuning seeds), the type is named as soon as the fit is decisive:
    /// the other hypothesis fits worse by an F statistic of at least `type_margin` (and a loss
    /// of effectiveness' rho lies sqrt(type_margin) standard errors from 0.9, the line between
    /// it and a free joint), and the joint has moved since the alarm (a joint that holds still
    /// may be locked, which only the full `classify_after` ticks tell).
    pub classify_min: usize,
    /// The F statistic (one degree of freedom) a fit must win by to be named before
    /// `classify_after`: 25 is a five-sigma difference (`classify_min = classify_after`: never
    /// before).
    pub type_margin: f64,
    pub jump_sigma: f64,
    /// Test each joint for a torque on its row along the accelerations that torque causes on
    /// every joint (a likelihood-ratio test, see [`torque_test`]), the joints already
    /// diagnosed with an actuator fault being nuisances, rather than on the row of M c2 alone;
    /// an alarm's joint is then the one whose test stands highest above its noise until the
    /// type is named. On the UR5 the test's noise is 1.6-3.5 times less (median over random
    /// configurations). It weighs the rows of a model error by up to 20 times where the
    /// row test weighs them by 1, so it needs a model that misses little: on the fixed
    /// fault-tolerance benchmark, whose monitor is not told of a payload, it raised 10
    /// diagnoses in 30 fault-free runs of the PID and SMC rows (none with the NTSM rows); off by
    /// default. The randomised benchmark's scenarios, whose monitor weighs the payload, turn
    /// it on: on their tuning seeds 0-399, faults detected within 20 ms 642 -> 670 of about
    /// 707, named right 656 -> 661, detection 6.1 -> 4.5 ms median; no false alarm in
    /// fault-free tuning seeds 0-999.
    pub joint_test: bool,
    /// After an alarm and until its type is named, a probing torque on the alarm's joint
    /// (active isolation), so large that alone it would move the joint by up to
    /// `probe_excursion` (rad or m; 0: off). A loss of effectiveness takes its share of the
    /// probe and an additive torque does not, so the probe tells them apart where the command
    /// alone changes too little; the fit sees it as part of the command sent. Its shape is a
    /// doublet pair, + - - +, each a quarter of `probe_period`: a constant acceleration a
    /// (the model's inertia on the joint's diagonal times it gives the torque) moves the joint
    /// by a tau^2 at most over a period (tau its quarter) and leaves its speed and position
    /// where they were at the period's end. Off by default (it moves the arm); the randomised
    /// fault benchmark's scenarios set 5 encoder noise standard deviations (`noise`, as
    /// `threshold_sigma` does): see BENCHMARKS.md for what it costs in tracking.
    pub probe_excursion: f64,
    /// The probe's full period (s).
    pub probe_period: f64,
    /// An OS-ELM learning the fault torque from (q, qd) (see the module's docs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learner: Option<OsElmOptions>,
}

impl Default for MonitorOptions {
    fn default() -> Self {
        MonitorOptions {
            noise: 1e-4,
            disturbance_rate: 80.0,
            sensor_alpha_std: 0.0,
            sensor_alpha_max: 0.5,
            window: 25,
            identify_span: 100,
            step_onset: Some(15),
            step_window: 60,
            threshold_sigma: 5.0,
            threshold_floor: vec![1.0],
            floor_by_effort: false,
            inertia_uncertainty: 1.0,
            payload_max: 0.0,
            identify_payload: true,
            baseline_time: 0.2,
            persistence: 1,
            classify_after: 60,
            classify_min: 10,
            type_margin: 25.0,
            jump_sigma: 8.0,
            joint_test: false,
            probe_excursion: 0.0,
            probe_period: 0.02,
            learner: None,
        }
    }
}

/// `Option<usize>` as a whole number with 0 for None (TOML has no null; 0 is no valid onset).
mod zero_is_none {
    use serde::{Deserialize, Deserializer, Serializer};
    pub fn serialize<S: Serializer>(v: &Option<usize>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(v.unwrap_or(0) as u64)
    }
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
        // A null (from Python's None) is None too.
        Ok(Option::<usize>::deserialize(d)?.filter(|&k| k > 0))
    }
}

/// A list of numbers, or one number as a list of one.
fn one_or_many<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Vec<f64>, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum OneOrMany {
        One(f64),
        Many(Vec<f64>),
    }
    use serde::Deserialize;
    Ok(match OneOrMany::deserialize(d)? {
        OneOrMany::One(x) => vec![x],
        OneOrMany::Many(v) => v,
    })
}

/// What a diagnosis says the fault is, with its estimated size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Diagnosed {
    Additive {
        magnitude: f64,
    },
    Effectiveness {
        rho: f64,
    },
    FreeSwinging,
    Locked,
    /// alpha, beta and their standard deviations (the latest estimates).
    Sensor {
        alpha: f64,
        beta: f64,
        alpha_std: f64,
        beta_std: f64,
    },
}

impl Diagnosed {
    /// The kind's name, as in the fault descriptions.
    pub fn name(&self) -> &'static str {
        match self {
            Diagnosed::Additive { .. } => "additive",
            Diagnosed::Effectiveness { .. } => "effectiveness",
            Diagnosed::FreeSwinging => "free",
            Diagnosed::Locked => "locked",
            Diagnosed::Sensor { .. } => "sensor",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnosis {
    /// When the alarm was raised (s).
    pub detected: f64,
    /// When the joint and the type were decided (s).
    pub isolated: f64,
    pub joint: usize,
    pub fault: Diagnosed,
}

/// A jump in a joint's measurement that no motion makes within a period, held back for a tick.
#[derive(Clone, Copy, Debug)]
struct PendingJump {
    /// When it was seen (s).
    t: f64,
    /// Measured less predicted.
    size: f64,
}

/// The last few ticks of one joint, for classification.
#[derive(Default)]
struct History {
    /// The measured position (a sensor fault's correction applied) and the model's
    /// acceleration over the period before it.
    measured: VecDeque<f64>,
    nominal: VecDeque<f64>,
    tau: VecDeque<f64>,
    y: VecDeque<f64>,
    q_ref: VecDeque<f64>,
}

const HISTORY: usize = 512;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// sum |a_k b_k|.
fn dot_abs(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x * y).abs()).sum()
}

/// Joint j's effort limit (N m or N), where the model gives a finite positive one.
fn effort_limit(model: &Model, j: usize) -> Option<f64> {
    Some(model.limits[j + 1].effort).filter(|e| e.is_finite() && *e > 0.0)
}

fn slices(v: &[Vec<f64>]) -> Vec<&[f64]> {
    v.iter().map(Vec::as_slice).collect()
}

struct Alarm {
    joint: usize,
    detected: f64,
    /// Tick index of the alarm.
    tick: usize,
    /// Ticks since the alarm.
    age: usize,
    /// The tick from which the test has stood over its threshold without a break: the alarm's
    /// own, unless an earlier alarm held it back (the onsets fitted reach back to it).
    over_since: usize,
    /// Named before `classify_after`: the alarm stays until then, so that the fault's pull on
    /// the other joints' residuals raises no alarm of theirs sooner than it did before.
    named: bool,
}

pub struct Monitor {
    model: Arc<Model>,
    data: ftarm_model::Data,
    o: MonitorOptions,
    dt: f64,
    kalman: JointKalman,
    /// The detection kernel.
    detector: Kernel,
    /// Samples every window keeps (the longer kernel's).
    span: usize,
    windows: Vec<Window>,
    /// The acceleration the thresholds' inertia term follows, and its baseline: the
    /// reference's, but the estimate's on a joint named as losing effectiveness, whose motion
    /// need not follow its reference (one swinging free least of all).
    qdd_ref: Vec<f64>,
    reference_baseline: Vec<f64>,
    floor: Vec<f64>,
    m: DMatrix<f64>,
    a: Vec<f64>,
    /// The Kalman filter's acceleration input (a, plus the learner's prediction's).
    a_filter: Vec<f64>,
    /// C qd + G at the estimate.
    bias: Vec<f64>,
    w: Vec<f64>,
    learner: Option<OsElm>,
    prediction: Vec<f64>,
    features: Vec<f64>,
    c2: Vec<f64>,
    /// Per joint: a jump seen last tick, not yet told a sensor's or a torque's.
    pending_jump: Vec<Option<PendingJump>>,
    /// Per joint: the share of the torque sent that the actuator applies, as diagnosed (1 - rho;
    /// 1 until a loss of effectiveness is named, 0 for a joint that swings free).
    effective: Vec<f64>,
    /// Per joint: the last tick's measured less predicted position (a healthy sensor's).
    innovation: Vec<f64>,
    /// Per joint: this tick's measurement was held back (see `pending_jump`).
    held: Vec<bool>,
    q: Vec<f64>,
    qd: Vec<f64>,
    disturbance: Vec<f64>,
    baseline: Vec<f64>,
    /// This tick's measured positions, corrected.
    measured: Vec<f64>,
    baseline_count: Vec<usize>,
    residual: Vec<f64>,
    /// Per joint: the reference's acceleration, and the unit payload's torque, less their
    /// baselines (what the thresholds' model and payload errors follow).
    reference_change: Vec<f64>,
    payload_change: Vec<f64>,
    /// Per joint: the detector's statistic and its threshold (see `joint_statistics`).
    statistic: Vec<f64>,
    threshold: Vec<f64>,
    /// Per joint: the statistic's noise (standard deviation, N m).
    statistic_noise: Vec<f64>,
    nuisance: Vec<Nuisance>,
    torque_test: TorqueTest,
    over: Vec<usize>,
    actuator_done: Vec<bool>,
    history: Vec<History>,
    tick: usize,
    alarm: Option<Alarm>,
    /// Per joint, the sum of its test's squared z (the statistic over its noise) since the
    /// open alarm was raised: with `joint_test`, the alarm's joint is the one with the most,
    /// not the one highest at a single tick (which wandered to neighbours while the probe ran:
    /// BENCHMARKS.md).
    evidence: Vec<f64>,
    diagnoses: Vec<Diagnosis>,
    /// For each joint with a sensor diagnosis, its index in `diagnoses`.
    sensor_event: Vec<Option<usize>>,
    /// The tool frame, where an unknown payload sits.
    tool: usize,
    /// Scratch: the tool's Jacobian (6 x dof, column-major).
    jac: Vec<f64>,
    /// The gravity torque of 1 kg at the tool, and its baseline (the residual's filter).
    unit_payload: Vec<f64>,
    unit_payload_baseline: Vec<f64>,
    /// The payload learnt so far, and the mass the model carries.
    payload: PayloadEstimate,
    payload_mass: f64,
    payload_applied: bool,
    /// The most the payload may differ from the model's (kg): `payload_max` until it is weighed.
    payload_unknown: f64,
    /// The tick from which the windows hold the current model's accelerations.
    detector_start: usize,
    /// Scratch of the payload's least squares: regressor, measurement, weight per joint.
    payload_v: Vec<f64>,
    payload_y: Vec<f64>,
    payload_s: Vec<f64>,
}

impl Monitor {
    pub fn new(model: Arc<Model>, dt: f64, o: &MonitorOptions) -> Result<Monitor> {
        let dof = model.dof();
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(input(name, format!("must be positive, got {v}")))
            }
        };
        positive("dt", dt)?;
        positive("diagnosis.disturbance_rate", o.disturbance_rate)?;
        if !(o.sensor_alpha_std.is_finite() && o.sensor_alpha_std >= 0.0) {
            return Err(input(
                "diagnosis.sensor_alpha_std",
                format!("must be >= 0, got {}", o.sensor_alpha_std),
            ));
        }
        if !(o.sensor_alpha_max > 0.0 && o.sensor_alpha_max < 1.0) {
            return Err(input(
                "diagnosis.sensor_alpha_max",
                format!("must be in (0, 1), got {}", o.sensor_alpha_max),
            ));
        }
        positive("diagnosis.threshold_sigma", o.threshold_sigma)?;
        positive("diagnosis.baseline_time", o.baseline_time)?;
        if !(o.inertia_uncertainty.is_finite() && o.inertia_uncertainty >= 0.0) {
            return Err(input(
                "diagnosis.inertia_uncertainty",
                format!("must be >= 0, got {}", o.inertia_uncertainty),
            ));
        }
        if !(o.payload_max.is_finite() && o.payload_max >= 0.0) {
            return Err(input(
                "diagnosis.payload_max",
                format!("must be >= 0 (kg), got {}", o.payload_max),
            ));
        }
        positive("diagnosis.jump_sigma", o.jump_sigma)?;
        // A probe is a small motion: 5 cm or 50 mrad is already far beyond one.
        if !(o.probe_excursion.is_finite() && (0.0..=0.05).contains(&o.probe_excursion)) {
            return Err(input(
                "diagnosis.probe_excursion",
                format!("must be in [0, 0.05] (rad or m), got {}", o.probe_excursion),
            ));
        }
        if o.probe_excursion > 0.0
            && !(o.probe_period.is_finite() && o.probe_period >= 4.0 * dt && o.probe_period <= 10.0)
        {
            return Err(input(
                "diagnosis.probe_period",
                format!(
                    "must be at least four control periods ({} s) and at most 10 s, got {}",
                    4.0 * dt,
                    o.probe_period
                ),
            ));
        }
        if !(o.noise.is_finite() && o.noise >= 0.0) {
            return Err(input(
                "diagnosis.noise",
                format!("must be >= 0, got {}", o.noise),
            ));
        }
        if !(5..=200).contains(&o.window) {
            return Err(input(
                "diagnosis.window",
                format!("must be 5 to 200 samples, got {}", o.window),
            ));
        }
        if let Some(k) = o.step_onset {
            if !(5..=200).contains(&o.step_window) {
                return Err(input(
                    "diagnosis.step_window",
                    format!("must be 5 to 200 samples, got {}", o.step_window),
                ));
            }
            if !(2..o.step_window - 2).contains(&k) {
                return Err(input(
                    "diagnosis.step_onset",
                    format!(
                        "must be 2 to step_window - 3 ({}) samples, got {k}",
                        o.step_window - 3
                    ),
                ));
            }
        }
        let span = match o.step_onset {
            Some(_) => o.window.max(o.step_window),
            None => o.window,
        };
        if o.persistence == 0 || o.classify_after == 0 {
            return Err(input(
                "diagnosis.persistence",
                "persistence and classify_after must be at least 1 tick",
            ));
        }
        if o.classify_min == 0 || o.classify_min > o.classify_after {
            return Err(input(
                "diagnosis.classify_min",
                format!(
                    "must be 1 to classify_after ({}) ticks, got {}",
                    o.classify_after, o.classify_min
                ),
            ));
        }
        if o.type_margin.is_nan() || o.type_margin < 0.0 {
            return Err(input(
                "diagnosis.type_margin",
                format!("must be >= 0, got {}", o.type_margin),
            ));
        }
        // Added in u128 so that no value (2^64 - 1 included) can wrap the sum.
        let needed = o.window.max(o.step_window) as u128
            + o.persistence as u128
            + o.classify_after as u128
            + 8;
        if needed > (HISTORY / 2) as u128 {
            let largest = [
                ("window", o.window.max(o.step_window)),
                ("persistence", o.persistence),
                ("classify_after", o.classify_after),
            ]
            .into_iter()
            .max_by_key(|(_, v)| *v)
            .map_or("window", |(name, _)| name);
            return Err(input(
                &format!("diagnosis.{largest}"),
                format!(
                    "window + persistence + classify_after must stay under {} ticks, got {} + {} + {}",
                    HISTORY / 2 - 8,
                    o.window.max(o.step_window),
                    o.persistence,
                    o.classify_after
                ),
            ));
        }
        if o.identify_span < 8 || o.identify_span > HISTORY / 2 {
            return Err(input(
                "diagnosis.identify_span",
                format!(
                    "must be 8 to {} samples, got {}",
                    HISTORY / 2,
                    o.identify_span
                ),
            ));
        }
        // One value stands for every joint; either way each is checked.
        let floor = match o.threshold_floor.as_slice() {
            [one] => vec![*one; dof],
            many => many.to_vec(),
        };
        let mut floor = crate::controllers::pid::gains("diagnosis.threshold_floor", &floor, dof)?;
        if o.floor_by_effort {
            let largest = (0..dof)
                .filter_map(|j| effort_limit(&model, j))
                .fold(0.0, f64::max);
            for (j, f) in floor.iter_mut().enumerate() {
                if let Some(e) = effort_limit(&model, j) {
                    *f *= e / largest;
                }
            }
        }
        let history = (0..dof).map(|_| History::default()).collect();
        Monitor {
            data: ftarm_model::Data::new(&model),
            kalman: JointKalman::new(dof, dt, o.noise, o.disturbance_rate),
            detector: match o.step_onset {
                None => Kernel::new(o.window, dt),
                Some(k) => Kernel::step(o.step_window, k, dt),
            },
            span,
            windows: (0..dof).map(|_| Window::new(span)).collect(),
            qdd_ref: vec![0.0; dof],
            reference_baseline: vec![0.0; dof],
            floor,
            m: DMatrix::zeros(dof, dof),
            a: vec![0.0; dof],
            a_filter: vec![0.0; dof],
            bias: vec![0.0; dof],
            w: vec![0.0; dof],
            learner: None,
            prediction: vec![0.0; dof],
            features: vec![0.0; 2 * dof],
            c2: vec![0.0; dof],
            pending_jump: vec![None; dof],
            held: vec![false; dof],
            innovation: vec![0.0; dof],
            effective: vec![1.0; dof],
            q: vec![0.0; dof],
            qd: vec![0.0; dof],
            disturbance: vec![0.0; dof],
            baseline: vec![0.0; dof],
            measured: vec![0.0; dof],
            baseline_count: vec![0; dof],
            residual: vec![0.0; dof],
            reference_change: vec![0.0; dof],
            payload_change: vec![0.0; dof],
            statistic: vec![0.0; dof],
            threshold: vec![0.0; dof],
            statistic_noise: vec![0.0; dof],
            nuisance: vec![Nuisance::None; dof],
            torque_test: TorqueTest::new(dof),
            over: vec![0; dof],
            actuator_done: vec![false; dof],
            history,
            tick: 0,
            alarm: None,
            evidence: vec![0.0; dof],
            diagnoses: Vec::new(),
            sensor_event: vec![None; dof],
            tool: model.default_frame(),
            jac: vec![0.0; 6 * dof],
            unit_payload: vec![0.0; dof],
            unit_payload_baseline: vec![0.0; dof],
            payload: PayloadEstimate::default(),
            payload_mass: 0.0,
            payload_applied: false,
            payload_unknown: o.payload_max,
            detector_start: 0,
            payload_v: vec![0.0; dof],
            payload_y: vec![0.0; dof],
            payload_s: vec![0.0; dof],
            o: o.clone(),
            dt,
            model,
        }
        .with_learner_options()
    }

    fn with_learner_options(self) -> Result<Monitor> {
        match self.o.learner.clone() {
            None => Ok(self),
            Some(l) => {
                let n = self.w.len();
                let learner = l.build(2 * n, n)?;
                self.with_learner(learner)
            }
        }
    }

    /// Learn the fault torque online with an OS-ELM of 2 dof inputs (q, qd) and dof outputs.
    pub fn with_learner(mut self, learner: OsElm) -> Result<Monitor> {
        let dof = self.w.len();
        learner.check_joint_space(dof)?;
        self.learner = Some(learner);
        Ok(self)
    }

    pub fn reset(&mut self) {
        self.kalman.reset();
        self.prediction.iter_mut().for_each(|v| *v = 0.0);
        self.windows.iter_mut().for_each(Window::clear);
        self.reference_baseline.iter_mut().for_each(|v| *v = 0.0);
        for v in [
            &mut self.w,
            &mut self.disturbance,
            &mut self.baseline,
            &mut self.residual,
            &mut self.unit_payload,
            &mut self.unit_payload_baseline,
        ] {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
        self.baseline_count.iter_mut().for_each(|c| *c = 0);
        self.over.iter_mut().for_each(|c| *c = 0);
        self.actuator_done.iter_mut().for_each(|d| *d = false);
        for h in &mut self.history {
            h.measured.clear();
            h.nominal.clear();
            h.tau.clear();
            h.y.clear();
            h.q_ref.clear();
        }
        self.pending_jump.iter_mut().for_each(|p| *p = None);
        self.held.iter_mut().for_each(|h| *h = false);
        self.innovation.iter_mut().for_each(|v| *v = 0.0);
        self.effective.iter_mut().for_each(|v| *v = 1.0);
        self.tick = 0;
        self.alarm = None;
        self.diagnoses.clear();
        self.sensor_event.iter_mut().for_each(|e| *e = None);
        self.payload.reset();
        self.payload_mass = 0.0;
        self.payload_applied = false;
        self.payload_unknown = self.o.payload_max;
        self.detector_start = 0;
    }

    /// The estimated positions (sensor faults corrected), speeds, and fault torques.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    pub fn qd(&self) -> &[f64] {
        &self.qd
    }
    pub fn disturbance(&self) -> &[f64] {
        &self.disturbance
    }
    /// The residual torque of the detector (N m per joint).
    pub fn residual(&self) -> &[f64] {
        &self.residual
    }
    pub fn diagnoses(&self) -> &[Diagnosis] {
        &self.diagnoses
    }

    /// One tick at time t: the measurement `y`, the torque `sent` over the last period
    /// (ignored at the first tick), and the reference position (for telling locked joints).
    /// `qdd_ref`: the reference's acceleration (for the thresholds' model-error term).
    pub fn update(&mut self, t: f64, y: &[f64], sent: &[f64], q_ref: &[f64], qdd_ref: &[f64]) {
        self.qdd_ref.copy_from_slice(qdd_ref);
        let n = y.len();
        if !self.kalman.is_started() {
            for (j, yj) in y.iter().enumerate() {
                self.kalman.update(j, 0.0, *yj);
                self.windows[j].push(*yj, 0.0);
            }
            self.kalman.mark_started();
            self.q.copy_from_slice(y);
            self.qd.iter_mut().for_each(|v| *v = 0.0);
            self.model_at_estimate();
            self.tick = 1;
            return;
        }
        // The nominal acceleration over the last period, from the last estimate:
        // M^-1 (tau - C qd - G), M factored at that estimate at the end of the last tick.
        // A joint named as losing effectiveness (or swinging free) applies only its share of
        // what is sent: the model takes it, so that its torque, which no longer follows the
        // command, does not leave the model wrong on every joint the arm's motion couples.
        for (((a, t), hi), e) in self
            .a
            .iter_mut()
            .zip(sent)
            .zip(&self.bias)
            .zip(&self.effective)
        {
            *a = e * t - hi;
        }
        // With a learner, its torque is known too: the filter's input is M^-1 (tau + p - C qd - G).
        for ((f, a), p) in self.a_filter.iter_mut().zip(&self.a).zip(&self.prediction) {
            *f = a + p;
        }
        ltdl_solve(&self.model, &self.data, &mut self.a);
        if self.learner.is_some() {
            ltdl_solve(&self.model, &self.data, &mut self.a_filter);
        } else {
            self.a_filter.copy_from_slice(&self.a);
        }
        let innovation_std = self.kalman.innovation_var().sqrt();
        for (j, &yj) in y.iter().enumerate() {
            self.held[j] = false;
            if self.kalman.sensor[j].is_some() {
                self.kalman.update(j, self.a_filter[j], yj);
                continue;
            }
            let (q_pred, v_pred) = self.kalman.predict(j, self.a_filter[j]);
            let jump = yj - q_pred;
            let previous = std::mem::replace(&mut self.innovation[j], jump);
            match self.pending_jump[j].take() {
                // A jump last tick: a sensor's stays as it was (the second period's deviation
                // once the first's), while an impulse's grows as t (twice the first: a hard
                // stop's knock, felt by every joint) and an unexplained torque's as t^2 (at
                // least four times). The line between one and two.
                Some(first)
                    if (jump - first.size).abs() < SENSOR_JUMP_GROWTH * first.size.abs() =>
                {
                    self.enter_sensor_mode(t, first.t, j, q_pred, jump);
                }
                Some(_) => {
                    self.kalman.update(j, self.a_filter[j], yj);
                }
                None => {
                    let bound = self.o.jump_sigma * innovation_std + 1.5 * v_pred.abs() * self.dt;
                    // A torque's deviation grows over ticks (as t^2 from its onset), a sensor's
                    // comes at once: a jump after a tick that was already off is a torque's.
                    if jump.abs() > bound && previous.abs() < 0.25 * jump.abs() {
                        // No motion makes it within a period: hold this measurement back
                        // and tell a sensor from a torque by the next one.
                        self.pending_jump[j] = Some(PendingJump { t, size: jump });
                        self.kalman.coast(j, self.a_filter[j]);
                        self.held[j] = true;
                    } else {
                        self.kalman.update(j, self.a_filter[j], yj);
                    }
                }
            }
        }
        // Estimates, corrected measurements and the window residuals.
        for (j, &yj) in y.iter().enumerate() {
            let (q, qd) = self.kalman.state(j);
            self.q[j] = q;
            self.qd[j] = qd;
            // A held-back measurement leaves the window the filter's prediction.
            let yc = if self.held[j] {
                q
            } else {
                self.kalman.corrected(j, yj)
            };
            if let (Some([alpha, beta, sa, sb]), Some(e)) =
                (self.kalman.sensor_estimate(j), self.sensor_event[j])
            {
                self.diagnoses[e].fault = Diagnosed::Sensor {
                    alpha,
                    beta,
                    alpha_std: sa,
                    beta_std: sb,
                };
            }
            let w = self.kalman.unexplained(j);
            self.w[j] = w;
            self.windows[j].push(yc, self.a[j]);
            // A window refilling after a sensor fault keeps its last estimate.
            self.c2[j] = self.windows[j]
                .estimate(&self.detector)
                .unwrap_or(self.c2[j]);
            self.measured[j] = yc;
        }
        // The model at the new estimate: the next tick needs it, and so may the controller.
        self.model_at_estimate();
        // The fault torque: what the model misses, and the share of the command a named loss
        // of effectiveness takes (which the model already allows for).
        for (i, (d, s)) in self.disturbance.iter_mut().zip(sent).enumerate() {
            *d = self.prediction[i] + (0..n).map(|k| self.m[(i, k)] * self.w[k]).sum::<f64>()
                - (1.0 - self.effective[i]) * s;
        }
        if let Some(l) = &mut self.learner {
            self.features[..n].copy_from_slice(&self.q);
            self.features[n..].copy_from_slice(&self.qd);
            // Learn, and predict what the coming period brings.
            l.update_predict(&self.features, &self.disturbance, &mut self.prediction);
        }
        for (k, e) in self.effective.iter().enumerate() {
            if *e < 1.0 {
                self.qdd_ref[k] = self.a[k] + self.w[k];
            }
        }
        self.detect(t, sent, q_ref);
        self.learn_payload();
        self.tick += 1;
    }

    /// Joint j's sensor is faulty: its filter switches (after the jump `jump` measured at the
    /// predicted position `q_pred`), and the diagnosis is recorded (the jump first seen at
    /// `detected`).
    fn enter_sensor_mode(&mut self, t: f64, detected: f64, j: usize, q_pred: f64, jump: f64) {
        self.kalman.enter_sensor_mode(
            j,
            q_pred,
            jump,
            self.o.sensor_alpha_std,
            self.o.sensor_alpha_max,
        );
        self.windows[j].clear();
        self.sensor_event[j] = Some(self.diagnoses.len());
        self.diagnoses.push(Diagnosis {
            detected,
            isolated: t,
            joint: j,
            fault: Diagnosed::Sensor {
                alpha: 0.0,
                beta: jump,
                alpha_std: self.o.sensor_alpha_std,
                beta_std: 0.0,
            },
        });
        // The jump is not an acceleration: the residuals' alarm starts over.
        self.over.iter_mut().for_each(|c| *c = 0);
        if self.alarm.as_ref().is_some_and(|a| a.joint == j) {
            self.alarm = None;
        }
        let (a, y) = (self.a_filter[j], q_pred + jump);
        self.kalman.update(j, a, y);
    }

    /// The model at the estimate (q, qd), with the payload estimated so far at the tool: C qd + G
    /// into `bias`, the torque of 1 kg at the tool (at qdd = 0) into `unit_payload`, M into `m`
    /// and its factor (in the workspace) for the next tick's solves. A payload m_hat adds
    /// m_hat J^T J to M and m_hat J^T (Jdot qd - g) to the bias.
    fn model_at_estimate(&mut self) {
        self.bias.copy_from_slice(nonlinear_effects(
            &self.model,
            &mut self.data,
            &self.q,
            &self.qd,
        ));
        if self.o.payload_max > 0.0 {
            ftarm_model::frame_jacobian(
                &self.model,
                &mut self.data,
                &self.q,
                self.tool,
                ftarm_model::ReferenceFrame::LocalWorldAligned,
                &mut self.jac,
            );
            // The tool point's acceleration with qdd = 0 less gravity, from the nonlinear
            // effects at this estimate (the bodies' velocities and accelerations are still in
            // the workspace): a point mass there needs m times it, its weight and the
            // centripetal and Coriolis force of the arm's own motion (on a vertical base axis,
            // all of it).
            let acc = ftarm_model::frame_classical_acceleration(&self.model, &self.data, self.tool);
            for (i, u) in self.unit_payload.iter_mut().enumerate() {
                let col = &self.jac[6 * i..6 * i + 3];
                *u = col[0] * acc.x + col[1] * acc.y + col[2] * acc.z;
            }
        }
        crba(&self.model, &mut self.data, &self.q);
        let m = self.payload_mass;
        if m > 0.0 {
            let n = self.bias.len();
            for i in 0..n {
                self.bias[i] += m * self.unit_payload[i];
                let ci = &self.jac[6 * i..6 * i + 3];
                for k in 0..n {
                    let ck = &self.jac[6 * k..6 * k + 3];
                    self.data.m[(i, k)] += m * (ci[0] * ck[0] + ci[1] * ck[1] + ci[2] * ck[2]);
                }
            }
        }
        self.m.copy_from(&self.data.m);
        ltdl(&self.model, &mut self.data);
    }

    /// Learn the payload from this tick, while nothing is suspected: no alarm, no diagnosis
    /// (a fault's torque would be taken for the payload's), from the tick the windows are
    /// full. Its acceleration is the reference's, which the arm follows closely and which,
    /// unlike the estimate's, carries no noise. Once, when the detector would first be ready,
    /// the model takes the estimate and the detector starts over (its windows and baselines
    /// hold the old model's accelerations, whose change the step detector would take for a
    /// fault). The payload is thus weighed over ticks `span` to `3 span` (the longer kernel's
    /// window: 0.06-0.18 s at the defaults), as an arm weighs its load before a task, and the
    /// residuals raise no alarm before `6 span` (0.36 s; without weighing, `3 span`).
    fn learn_payload(&mut self) {
        let n = self.w.len();
        let learns = self.o.payload_max > 0.0 && self.o.identify_payload;
        if !learns || self.payload_applied || self.tick < self.span {
            return;
        }
        if self.alarm.is_none() && self.diagnoses.is_empty() {
            for i in 0..n {
                let ci = &self.jac[6 * i..6 * i + 3];
                let inertial: f64 = (0..n)
                    .map(|k| {
                        let ck = &self.jac[6 * k..6 * k + 3];
                        (ci[0] * ck[0] + ci[1] * ck[1] + ci[2] * ck[2]) * self.qdd_ref[k]
                    })
                    .sum();
                let v = self.unit_payload[i] + inertial;
                self.payload_v[i] = v;
                self.payload_y[i] = self.payload_mass * v - self.disturbance[i];
                self.payload_s[i] = (0..n).map(|k| self.m[(i, k)].powi(2)).sum();
            }
            self.payload
                .add(&self.payload_v, &self.payload_y, &self.payload_s);
        }
        if self.baseline_count.iter().all(|c| *c > 2 * self.span) {
            self.payload_applied = true;
            self.payload_mass = self.payload.mass(self.o.payload_max);
            // What the model may still miss: the estimate's scatter at the thresholds' sigma,
            // never more than the payload could be.
            self.payload_unknown = (self.o.threshold_sigma * self.payload.std())
                .min(self.o.payload_max)
                .max(0.0);
            self.windows.iter_mut().for_each(Window::clear);
            self.baseline_count.iter_mut().for_each(|c| *c = 0);
            self.detector_start = self.tick + 1;
        }
    }

    /// The payload at the tool the model carries (kg): learnt while nothing is suspected (see
    /// [`payload`]), 0 without `payload_max`.
    pub fn payload_mass(&self) -> f64 {
        self.payload_mass
    }

    /// Whether the monitor learns a payload at all (told of one, `payload_max` > 0, and
    /// `identify_payload`).
    pub fn payload_learnt(&self) -> bool {
        self.o.payload_max > 0.0 && self.o.identify_payload
    }

    /// C(q, qd) qd + G(q) of the nominal model at the estimate.
    pub fn bias(&self) -> &[f64] {
        &self.bias
    }

    /// The mass matrix at the position estimate.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.m
    }

    /// Adds the probe to the command `tau` (see [`MonitorOptions::probe_excursion`]): on the
    /// alarm's joint while its type is unnamed, nothing otherwise.
    pub fn add_probe(&self, tau: &mut [f64]) {
        if self.o.probe_excursion <= 0.0 {
            return;
        }
        if let Some(a) = self.alarm.as_ref().filter(|a| !a.named) {
            let quarter = ((0.25 * self.o.probe_period / self.dt).round() as usize).max(1);
            let tau_q = quarter as f64 * self.dt;
            let sign = [1.0, -1.0, -1.0, 1.0][(a.age / quarter) % 4];
            let acceleration = self.o.probe_excursion / (tau_q * tau_q);
            tau[a.joint] += sign * acceleration * self.m[(a.joint, a.joint)];
        }
    }

    /// The share of each joint's command its actuator applies, as diagnosed: 1 until a loss
    /// of effectiveness is named (then 1 - rho), 0 for a joint named free-swinging.
    pub fn effective(&self) -> &[f64] {
        &self.effective
    }

    fn detect(&mut self, t: f64, sent: &[f64], q_ref: &[f64]) {
        let n = self.c2.len();

        let sigma_c2 = self.detector.noise_gain * self.o.noise.max(ENCODER_RESOLUTION);
        for i in 0..n {
            let torque: f64 = (0..n).map(|k| self.m[(i, k)] * self.c2[k]).sum();
            // While the joint is not yet told, no baseline follows (with `joint_test`).
            let frozen = self
                .alarm
                .as_ref()
                .is_some_and(|a| a.joint == i || (self.o.joint_test && !a.named));
            // The baseline starts once every window holds real samples.
            let filled = self.tick >= self.detector_start + self.span;
            if filled {
                self.baseline_count[i] += 1;
                let wb = (1.0 / self.baseline_count[i] as f64).max(self.dt / self.o.baseline_time);
                // Warm-up: the baseline follows closely until the residual is meaningful. The
                // reference's acceleration gets a baseline of the same memory.
                self.reference_baseline[i] += wb * (self.qdd_ref[i] - self.reference_baseline[i]);
                if !frozen {
                    self.baseline[i] += wb * (torque - self.baseline[i]);
                    self.unit_payload_baseline[i] +=
                        wb * (self.unit_payload[i] - self.unit_payload_baseline[i]);
                }
            }
            self.residual[i] = torque - self.baseline[i];
            let h = &mut self.history[i];
            for (v, x) in [
                (&mut h.measured, self.measured[i]),
                (&mut h.nominal, self.a[i]),
                (&mut h.tau, sent[i]),
                (&mut h.y, self.q[i]),
                (&mut h.q_ref, q_ref[i]),
            ] {
                if v.len() == HISTORY {
                    v.pop_front();
                }
                v.push_back(x);
            }
            self.reference_change[i] = self.qdd_ref[i] - self.reference_baseline[i];
            self.payload_change[i] = self.unit_payload[i] - self.unit_payload_baseline[i];
        }
        self.joint_statistics(sigma_c2);
        let weighing = self.o.payload_max > 0.0 && self.o.identify_payload && !self.payload_applied;
        let mut worst: Option<(usize, f64)> = None;
        let mut likeliest: Option<(usize, f64)> = None;
        let mut most_evidence: Option<(usize, f64)> = None;
        for i in 0..n {
            let (statistic, threshold) = (self.statistic[i], self.threshold[i]);
            let testable = !self.actuator_done[i] && self.kalman.sensor[i].is_none();
            // The likelihood ratio's ranking: the estimate over its noise.
            let z = statistic.abs() / self.statistic_noise[i];
            if testable && likeliest.is_none_or(|(_, s)| z > s) {
                likeliest = Some((i, z));
            }
            if testable && self.alarm.as_ref().is_some_and(|a| !a.named) {
                self.evidence[i] += z * z;
            }
            if testable && most_evidence.is_none_or(|(_, e)| self.evidence[i] >= e) {
                most_evidence = Some((i, self.evidence[i]));
            }
            // No alarms until the baseline has seen a window's worth of residuals, and none
            // on the tick a payload still to be weighed would be (the detector then starts
            // over on the new model).
            let ready = self.baseline_count[i] > 2 * self.span && !weighing;
            if ready && testable {
                if statistic.abs() > threshold {
                    self.over[i] += 1;
                } else {
                    self.over[i] = 0;
                }
                let score = statistic.abs() / threshold;
                if self.over[i] >= self.o.persistence && worst.is_none_or(|(_, s)| score > s) {
                    worst = Some((i, score));
                }
            }
        }
        // Until the type is named, the alarm's joint is the likeliest by the evidence since the
        // alarm (with `joint_test`, whose tests see a torque on one joint in the others' too).
        if let (true, Some(a), Some((joint, _))) =
            (self.o.joint_test, &mut self.alarm, most_evidence)
        {
            if !a.named {
                a.joint = joint;
            }
        }
        match &mut self.alarm {
            None => {
                if let Some((joint, _)) = worst {
                    self.evidence.iter_mut().for_each(|e| *e = 0.0);
                    let over_since = self.tick + 1 - self.over[joint].max(1);
                    let joint = match (self.o.joint_test, likeliest) {
                        (true, Some((j, _))) => j,
                        _ => joint,
                    };
                    self.alarm = Some(Alarm {
                        joint,
                        detected: t,
                        tick: self.tick,
                        age: 0,
                        over_since,
                        named: false,
                    });
                }
            }
            Some(a) => {
                a.age += 1;
                let (joint, detected, alarm_tick, age) = (a.joint, a.detected, a.tick, a.age);
                let over_since = a.over_since;
                let last = age >= self.o.classify_after;
                if a.named {
                    if last {
                        self.alarm = None;
                    }
                } else if last || age >= self.o.classify_min {
                    let need = (!last).then_some(self.o.type_margin);
                    let fault = self.identify(joint, alarm_tick, over_since, need);
                    if last || fault.is_some() {
                        self.over[joint] = 0;
                        self.actuator_done[joint] = true;
                        if last {
                            self.alarm = None;
                        } else if let Some(a) = &mut self.alarm {
                            a.named = true;
                        }
                        if let Some(fault) = fault {
                            self.effective[joint] = match fault {
                                Diagnosed::Effectiveness { rho } => 1.0 - rho,
                                Diagnosed::FreeSwinging => 0.0,
                                _ => 1.0,
                            };
                            self.diagnoses.push(Diagnosis {
                                detected,
                                isolated: t,
                                joint,
                                fault,
                            });
                        }
                    }
                }
            }
        }
    }

    /// Each joint's test statistic (the torque on its row) and threshold: with `joint_test`,
    /// the likelihood-ratio test along the accelerations the torque causes (see
    /// [`torque_test`]), the joints diagnosed with an actuator fault or a faulty sensor being
    /// nuisances; otherwise (and where the test cannot tell the joint from the nuisances) the
    /// row of M c2.
    fn joint_statistics(&mut self, sigma_c2: f64) {
        self.prepare_tests();
        for i in 0..self.residual.len() {
            let (statistic, noise, threshold) = self.test_joint(i, sigma_c2);
            self.statistic[i] = statistic;
            self.statistic_noise[i] = noise;
            self.threshold[i] = threshold;
        }
    }

    /// The nuisances of the tests (the joints diagnosed with an actuator fault; those with a
    /// faulty sensor), and the tests' factors at this tick.
    fn prepare_tests(&mut self) {
        if !self.o.joint_test {
            return;
        }
        for (k, v) in self.nuisance.iter_mut().enumerate() {
            *v = if self.actuator_done[k] {
                Nuisance::Torque
            } else if self.kalman.sensor[k].is_some() {
                Nuisance::Acceleration
            } else {
                Nuisance::None
            };
        }
        let (model, data) = (&self.model, &self.data);
        self.torque_test.prepare(
            |k, row| {
                row.iter_mut().for_each(|x| *x = 0.0);
                row[k] = 1.0;
                ltdl_solve(model, data, row);
            },
            &self.nuisance,
        );
    }

    /// Joint i's statistic, its noise and its threshold, against the prepared nuisances.
    fn test_joint(&mut self, i: usize, sigma_c2: f64) -> (f64, f64, f64) {
        let n = self.residual.len();
        let test = if self.o.joint_test {
            self.torque_test.test(i)
        } else {
            None
        };
        // An inertia error of inertia_uncertainty M moves the accelerations by at most
        // inertia_uncertainty times the reference's change; a payload error of
        // payload_unknown adds that times the unit payload's torque change.
        let (statistic, noise, inertia, payload) = match test {
            Some(t) => (
                dot(t.torques, &self.residual),
                sigma_c2 * t.noise_gain,
                dot_abs(t.accelerations, &self.reference_change),
                dot(t.torques, &self.payload_change).abs(),
            ),
            None => (
                self.residual[i],
                (0..n)
                    .map(|k| (self.m[(i, k)] * sigma_c2).powi(2))
                    .sum::<f64>()
                    .sqrt(),
                (0..n)
                    .map(|k| (self.m[(i, k)] * self.reference_change[k]).abs())
                    .sum::<f64>(),
                self.payload_change[i].abs(),
            ),
        };
        let model_error = self.detector.step_gain
            * (self.o.inertia_uncertainty * inertia + self.payload_unknown * payload);
        let threshold = self.o.threshold_sigma * noise + self.floor[i] + model_error;
        (statistic, noise, threshold)
    }

    /// The type and size of the actuator fault on `joint`, alarmed at tick `alarm_tick` (its
    /// test over the threshold since `over_since`); with `need`, only a fit that wins by that F
    /// statistic on a joint that moved since the alarm (None otherwise: not yet decisive).
    fn identify(
        &self,
        joint: usize,
        alarm_tick: usize,
        over_since: usize,
        need: Option<f64>,
    ) -> Option<Diagnosed> {
        let h = &self.history[joint];
        let len = h.tau.len();
        // History index of the alarm's tick, and of the tick its test first stood over.
        let alarm = len.checked_sub(self.tick - alarm_tick + 1)?;
        let since = len.checked_sub(self.tick - over_since + 1)?;
        let span = self.o.window + self.o.persistence;
        let earliest = since.saturating_sub(span);
        // Locked: over the later half of the samples since the alarm, the joint's measured
        // position held still while its reference moved (the measurement, not the filter's
        // estimate, which the lock's large unexplained acceleration keeps moving for a while:
        // on tuning seeds 0-199, 2 more of 44 locks named right). (Not from before the alarm: an alarm soon after the lock
        // has the joint still moving before it, and the filter's estimate settles after it.
        // Both over the same samples: a joint that tracks a slow reference moves as little as
        // it: with "moved since the alarm", 11 of the 90 faults of the fault-tolerance
        // benchmark's seeds 0-29 were given the wrong type.)
        let band = 6.0 * self.o.noise.max(ENCODER_RESOLUTION) + 1e-5;
        let settled = alarm + (len - alarm) / 2;
        let still = h
            .measured
            .range(settled..)
            .all(|y| (y - h.measured[len - 1]).abs() <= band);
        // Moved: the reference travelled more than 3 bands; or, at `classify_after`, further
        // than the joint's measured line did by LOCK_SIGMA of that line's standard error (a
        // slow reference moves far less than the band of single samples, yet a line through
        // tens of them resolves it). Not sooner: over the few samples of an early call, a
        // joint that swings free looks as still at the top of its swing.
        let moved = (h.q_ref[len - 1] - h.q_ref[settled]).abs() > 3.0 * band
            || (need.is_none() && {
                let travel = |v: &VecDeque<f64>| fitted_travel(v.range(settled..));
                let sigma = self.o.noise.max(ENCODER_RESOLUTION);
                let samples = (len - settled) as f64;
                let travel_std =
                    sigma * (12.0 * (samples - 1.0) / (samples * (samples + 1.0))).sqrt();
                samples >= 3.0
                    && (travel(&h.q_ref) - travel(&h.measured)).abs() > LOCK_SIGMA * travel_std
            });
        // A lock holds the joint where its reference was, and the reference moves away from
        // it; a joint at the top of its swing back towards a reference coming at it is still
        // too, for a few samples.
        let away = (h.q_ref[len - 1] - h.measured[len - 1]).abs()
            > (h.q_ref[settled] - h.measured[settled]).abs();
        if still && moved && away {
            return Some(Diagnosed::Locked);
        }
        if need.is_some() && h.y.range(alarm..).all(|y| (y - h.y[len - 1]).abs() <= band) {
            return None;
        }
        // The fit's span: `identify_span` samples before the earliest onset, then to now.
        let from = earliest.saturating_sub(self.o.identify_span);
        if from + 1 >= earliest {
            return None;
        }
        let series = |f: fn(&History) -> &VecDeque<f64>| -> Vec<Vec<f64>> {
            self.history
                .iter()
                .map(|h| f(h).iter().copied().collect())
                .collect()
        };
        let (measured, nominal, commands) = (
            series(|h| &h.measured),
            series(|h| &h.nominal),
            series(|h| &h.tau),
        );
        // A torque on the joint accelerates every joint by M^-1 e_joint; the positions are
        // combined along it, leaving out joints whose sensor is faulty.
        let n = self.history.len();
        let mut w: Vec<f64> = (0..n).map(|k| f64::from(u8::from(k == joint))).collect();
        ltdl_solve(&self.model, &self.data, &mut w);
        for (k, wk) in w.iter_mut().enumerate() {
            if self.kalman.sensor[k].is_some() {
                *wk = 0.0;
            }
        }
        let norm = w.iter().map(|v| v * v).sum::<f64>();
        if norm <= 0.0 {
            return None;
        }
        w.iter_mut().for_each(|v| *v /= norm);
        let z =
            classify::projected_motion(&slices(&measured), &slices(&nominal), &w, from, self.dt);
        let nuisance = classify::nuisance(z.len());
        let fit = classify(
            &z,
            &commands[joint],
            &nuisance,
            earliest..alarm + 1,
            from,
            self.dt,
            // No bound where the model gives no effort limit.
            effort_limit(&self.model, joint).unwrap_or(f64::INFINITY),
        )?;
        if need.is_some_and(|m| fit.margin.is_nan() || fit.margin < m) {
            return None;
        }
        // A loss of effectiveness is named early only when its rho is as sure to be on its side
        // of FREE_RHO as the class is sure (sqrt of the F margin, in standard errors): a free
        // joint's rho, fitted over a few samples, is often well below 1.
        if fit.hypothesis == Hypothesis::Effectiveness
            && need.is_some_and(|m| {
                fit.value_std.is_nan() || (fit.value - FREE_RHO).abs() < m.sqrt() * fit.value_std
            })
        {
            return None;
        }
        Some(match fit.hypothesis {
            Hypothesis::Additive => Diagnosed::Additive {
                magnitude: fit.value,
            },
            // Its size now: the rate times the time since the onset.
            Hypothesis::AdditiveRamp => Diagnosed::Additive {
                magnitude: fit.value * (from + z.len() - fit.onset) as f64 * self.dt,
            },
            Hypothesis::Effectiveness if fit.value > FREE_RHO => Diagnosed::FreeSwinging,
            Hypothesis::Effectiveness => Diagnosed::Effectiveness { rho: fit.value },
        })
    }
}
