//! Randomised fault scenarios: the fault-tolerance benchmark drawn from a seed, instead of one
//! fixed profile.
//!
//! From a base scenario (its robot, planner, smoothing, retiming limits, controller, monitor,
//! supervisor and sensing), each seed draws a whole run: a scene, a start and a goal (free,
//! at least `min_travel` apart, the motion planned), a speed, a payload the controller does not
//! know, the noise seed, and one to three faults on distinct joints, each of a kind drawn from
//! `kinds` with its size drawn within the ranges below, its onset while the arm
//! moves (the kinds of `kinds`: by default every time profile of every fault type; the
//! state-dependent gear and friction faults, and round trips of the task, when asked for).
//! Fault-free runs are drawn the same way with `faults = [0, 0]`. The same seed and
//! options give the same scenario on every machine (a ChaCha8 stream; the planners are
//! deterministic), and the scenario is a plain one: it can be saved as TOML and rerun alone.
//! The base scenario's monitor is told the largest payload a run may carry (`payload_max`)
//! and scales its detection floors by the joints' ratings (`floor_by_effort`) and tests each
//! joint along the accelerations its torque causes (`joint_test`); an NTSM controller's
//! reaching term is scaled by the joints' authorities (`reach_by_authority`).

use super::{FaultKindName, FaultSpec, JointRef, ProfileName, Scenario, SceneSpec, TaskSpec};
use crate::error::{Result, field};
use crate::run::motion::make_motion;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A fault kind the generator draws, each as likely as the others.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DrawnKind {
    /// An additive torque from its onset (Eq. 21).
    AdditiveStep,
    /// An additive torque rising linearly over `ramp_duration` (incipient).
    AdditiveRamp,
    /// An additive torque on for a `duty` share of every `period`.
    AdditiveIntermittent,
    /// A share `rho` of the command lost.
    Effectiveness,
    /// An encoder offset beta (Eq. 22, alpha = 0).
    SensorOffset,
    /// An encoder gain error alpha (Eq. 22, beta = 0).
    SensorGain,
    /// The joint stops and stays where it is.
    Locked,
    /// The actuator gives no torque.
    Free,
    /// A torque periodic in the joint's position (a damaged gear tooth): a state-dependent
    /// fault, drawn only when asked for.
    Gear,
    /// Extra viscous and Coulomb friction (degraded lubricant): state-dependent, drawn only
    /// when asked for.
    Friction,
}

impl DrawnKind {
    /// The kinds drawn by default: every time profile of every fault type.
    pub const DEFAULT: [DrawnKind; 8] = [
        DrawnKind::AdditiveStep,
        DrawnKind::AdditiveRamp,
        DrawnKind::AdditiveIntermittent,
        DrawnKind::Effectiveness,
        DrawnKind::SensorOffset,
        DrawnKind::SensorGain,
        DrawnKind::Locked,
        DrawnKind::Free,
    ];
    /// The faults whose torque depends on the joint's state, which a learner of (q, qd) can
    /// predict (see the ELM benchmark).
    pub const STATE_DEPENDENT: [DrawnKind; 2] = [DrawnKind::Gear, DrawnKind::Friction];
}

/// What the generator draws from; every range is `[low, high]`, drawn uniformly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultDrawOptions {
    /// The built-in scenario whose robot, planner, smoothing, retiming limits, controller,
    /// monitor, supervisor and sensing every run takes.
    pub base: String,
    /// Built-in scenes, one drawn per run.
    pub scenes: Vec<String>,
    /// Faults per run, on distinct joints (`[0, 0]`: fault-free runs).
    pub faults: [usize; 2],
    /// The kinds drawn, each as likely.
    pub kinds: Vec<DrawnKind>,
    /// Additive torque (N m) on the joint with the largest effort limit; other joints' scale
    /// with their effort limits (a wrist's gravity load can be near 0, its rating is not).
    /// The sign is drawn too.
    pub additive: [f64; 2],
    /// A ramp's rise time (s).
    pub ramp_duration: [f64; 2],
    /// An intermittent fault's period (s).
    pub intermittent_period: [f64; 2],
    /// An intermittent fault's duty (share of each period it is on).
    pub intermittent_duty: [f64; 2],
    /// Loss of effectiveness: the share of the command lost.
    pub rho: [f64; 2],
    /// Encoder offset (rad or m); the sign is drawn too.
    pub sensor_offset: [f64; 2],
    /// Encoder gain error alpha.
    pub sensor_gain: [f64; 2],
    /// A gear fault's amplitude (N m), scaled by the effort limit as `additive` is; its phase
    /// is drawn in [0, 2 pi).
    pub gear_amplitude: [f64; 2],
    /// The joint travel over which a gear fault's torque repeats (rad).
    pub gear_pitch: [f64; 2],
    /// Extra viscous friction (N m s/rad), scaled by the effort limit as `additive` is.
    pub friction_viscous: [f64; 2],
    /// Extra Coulomb friction (N m), scaled the same way.
    pub friction_coulomb: [f64; 2],
    /// Round trips of the task (`task.cycles`; 0: out to the goal once). Onsets are shares of
    /// the whole repeated motion.
    pub cycles: usize,
    /// The retiming's share of the velocity limits.
    pub velocity_scale: [f64; 2],
    /// Payload at the tool, unknown to the controller (kg).
    pub payload: [f64; 2],
    /// Onsets, as shares of the motion's duration.
    pub onset: [f64; 2],
    /// Least time between two onsets (s).
    pub separation: f64,
    /// Least joint-space distance between start and goal (rad).
    pub min_travel: f64,
    /// Start and goal pairs drawn before giving up (a pair is redrawn when an end collides,
    /// they lie too close, or the planner finds no motion).
    pub attempts: usize,
}

impl Default for FaultDrawOptions {
    fn default() -> Self {
        FaultDrawOptions {
            base: "fault_tolerance".into(),
            scenes: vec![
                "seed3boxes".into(),
                "indoor_table".into(),
                "outdoor_yard".into(),
            ],
            faults: [1, 3],
            kinds: DrawnKind::DEFAULT.to_vec(),
            additive: [5.0, 40.0],
            ramp_duration: [0.1, 0.5],
            intermittent_period: [0.05, 0.3],
            intermittent_duty: [0.3, 0.7],
            rho: [0.2, 0.8],
            sensor_offset: [0.005, 0.05],
            sensor_gain: [0.02, 0.2],
            gear_amplitude: [5.0, 20.0],
            gear_pitch: [0.2, 1.0],
            friction_viscous: [5.0, 30.0],
            friction_coulomb: [2.0, 10.0],
            cycles: 0,
            velocity_scale: [0.15, 0.4],
            payload: [0.0, 2.0],
            onset: [0.15, 0.75],
            separation: 0.3,
            min_travel: 1.0,
            attempts: 200,
        }
    }
}

const SOURCE: &str = "random faults";

/// The most start and goal draws one run may take (each may plan): a bound on its time.
pub const MAX_ATTEMPTS: usize = 10_000;

/// The most round trips a drawn run may repeat its task (a bound on its length).
pub const MAX_CYCLES: usize = 100;

impl FaultDrawOptions {
    /// Checks the values; errors name the field.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, message: String| Err(field(SOURCE, name, message));
        let ranges = [
            ("additive", self.additive, 0.0, f64::INFINITY),
            ("ramp_duration", self.ramp_duration, 1e-9, f64::INFINITY),
            (
                "intermittent_period",
                self.intermittent_period,
                1e-9,
                f64::INFINITY,
            ),
            ("intermittent_duty", self.intermittent_duty, 1e-9, 1.0),
            ("rho", self.rho, 0.0, 1.0),
            ("sensor_offset", self.sensor_offset, 0.0, f64::INFINITY),
            ("sensor_gain", self.sensor_gain, 0.0, 0.999),
            ("gear_amplitude", self.gear_amplitude, 0.0, f64::INFINITY),
            ("gear_pitch", self.gear_pitch, 1e-6, f64::INFINITY),
            (
                "friction_viscous",
                self.friction_viscous,
                0.0,
                f64::INFINITY,
            ),
            (
                "friction_coulomb",
                self.friction_coulomb,
                0.0,
                f64::INFINITY,
            ),
            ("velocity_scale", self.velocity_scale, 1e-6, 1.0),
            ("payload", self.payload, 0.0, f64::INFINITY),
            ("onset", self.onset, 0.0, 1.0),
        ];
        for (name, [lo, hi], min, max) in ranges {
            if !(lo.is_finite() && hi.is_finite() && min <= lo && lo <= hi && hi <= max) {
                return bad(
                    name,
                    format!("expected low <= high within [{min}, {max}], got [{lo}, {hi}]"),
                );
            }
        }
        if self.faults[0] > self.faults[1] {
            return bad(
                "faults",
                format!("expected low <= high, got {:?}", self.faults),
            );
        }
        if self.faults[1] > 0 && self.kinds.is_empty() {
            return bad("kinds", "no kind to draw faults from".into());
        }
        if self.scenes.is_empty() {
            return bad("scenes", "no scene to draw from".into());
        }
        let known = ftarm_plan::Scene::builtin_names();
        if let Some(k) = self
            .scenes
            .iter()
            .position(|n| !known.contains(&n.as_str()))
        {
            return bad(
                &format!("scenes[{k}]"),
                format!(
                    "unknown built-in scene '{}' (available: {})",
                    self.scenes[k],
                    known.join(", ")
                ),
            );
        }
        if !(self.separation.is_finite() && self.separation >= 0.0) {
            return bad(
                "separation",
                format!("must be >= 0 (s), got {}", self.separation),
            );
        }
        if !(self.min_travel.is_finite() && self.min_travel >= 0.0) {
            return bad(
                "min_travel",
                format!("must be >= 0 (rad), got {}", self.min_travel),
            );
        }
        if self.cycles > MAX_CYCLES {
            return bad(
                "cycles",
                format!("at most {MAX_CYCLES} round trips, got {}", self.cycles),
            );
        }
        if !(1..=MAX_ATTEMPTS).contains(&self.attempts) {
            return bad(
                "attempts",
                format!("must be 1 to {MAX_ATTEMPTS}, got {}", self.attempts),
            );
        }
        Ok(())
    }
}

fn draw(rng: &mut ChaCha8Rng, [lo, hi]: [f64; 2]) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

fn sign(rng: &mut ChaCha8Rng) -> f64 {
    if rng.random_bool(0.5) { 1.0 } else { -1.0 }
}

/// The run drawn from `seed`: a plain scenario (named `random faults SEED`).
pub fn random_fault_scenario(seed: u64, options: &FaultDrawOptions) -> Result<Scenario> {
    options.validate()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = Scenario::builtin(&options.base)?;
    s.name = format!("random faults {seed}");
    s.description = format!(
        "Drawn by ftarm's randomised fault benchmark from seed {seed} (base scenario '{}').",
        options.base
    );
    s.faults.clear();
    let scene = options.scenes[rng.random_range(0..options.scenes.len())].clone();
    s.scene = SceneSpec {
        builtin: Some(scene),
        ..SceneSpec::default()
    };
    s.task = TaskSpec::default();
    s.retiming.velocity_scale = draw(&mut rng, options.velocity_scale);
    s.simulation.payload = draw(&mut rng, options.payload);
    // The monitor is told the largest payload a run may carry, not the one it carries.
    s.monitor.payload_max = options.payload[1];
    // It weighs that payload, so its model misses little on the light joints: their floors
    // follow their ratings, and each joint is tested along the accelerations its torque
    // causes on all of them.
    s.monitor.floor_by_effort = true;
    s.monitor.joint_test = true;
    // After an alarm it probes the joint, so that a loss of effectiveness shows in the fit where
    // the command alone holds still: by 5 of its encoder noise's standard deviations.
    s.monitor.probe_excursion = 5.0 * s.monitor.noise;
    // Faults are drawn by the joints' ratings too: an NTSM's reaching term saturates at the
    // same share of each one's (a wrist's correction is no longer capped at what the shoulder
    // can give).
    if let super::ControllerSpec::Ntsm(o) = &mut s.controller {
        o.reach_by_authority = true;
    }
    // Within a scenario's seeds (MAX_SEED = 2^63 - 1).
    s.simulation.seed = rng.random::<u64>() >> 1;
    let model = std::sync::Arc::new(s.robot.load(&s.base_dir)?);
    let scene = s.scene.load(SOURCE, &s.base_dir)?;
    let world = ftarm_plan::CollisionWorld::new(model.clone(), &scene.obstacles, &s.collision)?;
    let dof = model.dof();
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let pi = std::f64::consts::PI;
    let mut cd = ftarm_plan::CollisionData::new(&world);
    let all: Vec<usize> = (0..dof).collect();
    let mut motion = None;
    for _ in 0..options.attempts {
        let mut pick = || -> Vec<f64> {
            (0..dof)
                .map(|j| draw(&mut rng, [lo[j].max(-pi), hi[j].min(pi)]))
                .collect()
        };
        let (start, goal) = (pick(), pick());
        let travel = start
            .iter()
            .zip(&goal)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        if travel < options.min_travel
            || cd.in_collision(&world, &start)
            || cd.in_collision(&world, &goal)
        {
            continue;
        }
        let made = make_motion(
            SOURCE,
            &world,
            &scene,
            &start,
            &goal,
            &all,
            dof,
            &s.planner,
            &s.smoothing,
            &s.retiming,
        )?;
        if let Ok(m) = made {
            let once = *m.trajectory.t.last().unwrap_or(&0.0);
            let legs = if options.cycles > 0 {
                2 * options.cycles
            } else {
                1
            };
            motion = Some((start, goal, once * legs as f64));
            break;
        }
    }
    let Some((start, goal, duration)) = motion else {
        return Err(field(
            SOURCE,
            "attempts",
            format!(
                "no start and goal pair with a planned motion in {} draws (seed {seed})",
                options.attempts
            ),
        ));
    };
    s.task.start = Some(start);
    s.task.goal = Some(goal);
    s.task.cycles = (options.cycles > 0).then_some(options.cycles);
    let count = rng
        .random_range(options.faults[0]..=options.faults[1])
        .min(dof);
    let mut joints: Vec<usize> = (0..dof).collect();
    let mut onsets: Vec<f64> = Vec::new();
    let window = [options.onset[0] * duration, options.onset[1] * duration];
    let strongest = (1..=dof)
        .map(|j| model.limits[j].effort)
        .filter(|e| e.is_finite())
        .fold(0.0, f64::max);
    for _ in 0..count {
        // Onsets at least `separation` apart; where the window has no room left, fewer faults.
        let Some(onset) = (0..100)
            .map(|_| draw(&mut rng, window))
            .find(|t| onsets.iter().all(|o| (o - t).abs() >= options.separation))
        else {
            break;
        };
        onsets.push(onset);
        let joint = joints.swap_remove(rng.random_range(0..joints.len()));
        let kind = options.kinds[rng.random_range(0..options.kinds.len())];
        let effort = model.limits[joint + 1].effort;
        let share = if strongest > 0.0 && effort.is_finite() {
            effort / strongest
        } else {
            1.0
        };
        let mut f = FaultSpec::new(
            FaultKindName::Additive,
            JointRef::Name(model.joint_names[joint + 1].clone()),
            onset,
        );
        match kind {
            DrawnKind::AdditiveStep | DrawnKind::AdditiveRamp | DrawnKind::AdditiveIntermittent => {
                f.magnitude = Some(sign(&mut rng) * share * draw(&mut rng, options.additive));
                if kind == DrawnKind::AdditiveRamp {
                    f.profile = ProfileName::Ramp;
                    f.duration = Some(draw(&mut rng, options.ramp_duration));
                } else if kind == DrawnKind::AdditiveIntermittent {
                    f.profile = ProfileName::Intermittent;
                    f.period = Some(draw(&mut rng, options.intermittent_period));
                    f.duty = Some(draw(&mut rng, options.intermittent_duty));
                }
            }
            DrawnKind::Effectiveness => {
                f.kind = FaultKindName::Effectiveness;
                f.rho = Some(draw(&mut rng, options.rho));
            }
            DrawnKind::SensorOffset => {
                f.kind = FaultKindName::Sensor;
                f.beta = Some(sign(&mut rng) * draw(&mut rng, options.sensor_offset));
            }
            DrawnKind::SensorGain => {
                f.kind = FaultKindName::Sensor;
                f.alpha = Some(draw(&mut rng, options.sensor_gain));
            }
            DrawnKind::Locked => f.kind = FaultKindName::Locked,
            DrawnKind::Free => f.kind = FaultKindName::Free,
            DrawnKind::Gear => {
                f.kind = FaultKindName::Gear;
                f.amplitude = Some(share * draw(&mut rng, options.gear_amplitude));
                f.pitch = Some(draw(&mut rng, options.gear_pitch));
                f.phase = Some(draw(&mut rng, [0.0, std::f64::consts::TAU]));
            }
            DrawnKind::Friction => {
                f.kind = FaultKindName::Friction;
                f.viscous = Some(share * draw(&mut rng, options.friction_viscous));
                f.coulomb = Some(share * draw(&mut rng, options.friction_coulomb));
            }
        }
        s.faults.push(f);
    }
    s.faults.sort_by(|a, b| a.onset.total_cmp(&b.onset));
    Ok(s)
}
