//! The fault-tolerant supervisor of Fig. 5: plan, smooth and retime; execute in the closed
//! loop with the fault monitor; act on every diagnosis.
//!
//! - An additive or loss-of-effectiveness fault is compensated by the sliding-mode
//!   controllers (the monitor's fault-torque estimate, Eq. 20) and recorded.
//! - A sensor fault: the controller already sees the monitor's corrected measurement of the
//!   joint; recorded.
//! - A locked joint: the arm is brought to rest along the path it was on (a time scaling of
//!   its reference, within the acceleration limits), the arm that remains is built (the
//!   locked joint held at its estimated position, its links still in the collision world),
//!   and a new motion to the goal's tool pose is planned, smoothed and retimed for it at once,
//!   from where the stop ends; once at rest the arm follows it.
//! - A free-swinging joint: the other joints stop and hold; the free joint is left to come
//!   to rest (under gravity and friction, or at its hard stop); then its brake is applied
//!   there and it is treated as locked.
//! - When the goal is out of reach of the joints left (no collision-free IK solution within
//!   the limits, or no path), the arm holds where it stopped and the run ends `infeasible`
//!   with the reason.

use super::control::{Friction, compensates, controller, plant, sim_options};
use super::events::{Event, EventKind, EventLog};
use super::motion::{Motion, make_motion, retime_options};
use super::setup::{IkFree, Setup, solve_goal};
use crate::error::{Result, field, in_section};
use crate::scenario::{ReplanGoal, Scenario};
use ftarm_control::{ClosedLoop, Diagnosed, Reference, SimResult};
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, frame_forward_kinematics};
use ftarm_plan::{CollisionData, CollisionWorld, WorldOptions};
use nalgebra::Vector3;
use serde::Serialize;
use std::sync::Arc;
use std::time::Instant;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The tool is at the goal, within the tolerances.
    GoalReached,
    /// The last motion ended with the tool off the goal (tracking error).
    GoalMissed,
    /// The goal is out of reach of the joints left; the arm holds where it stopped.
    Infeasible,
    /// The run reached the supervisor's longest duration.
    TimeLimit,
    /// The plant left its valid range (a non-finite state, a joint at ten times its velocity
    /// limit); the record ends there.
    Diverged,
}

/// One planned motion of a run: the first, and one per replan.
#[derive(Clone, Debug)]
pub struct MotionRecord {
    /// Simulated time it was planned at (s).
    pub planned_at: f64,
    /// Joints held, with their positions (index into the full arm's joints, rad or m).
    pub held: Vec<(usize, f64)>,
    /// The planner's waypoints, as full-arm configurations.
    pub waypoints: Vec<Vec<f64>>,
    /// The timed motion, as full-arm configurations (held joints at their positions).
    pub reference: Reference,
    /// Wall-clock time (s) to build the arm that remains and its world, solve the goal, plan,
    /// smooth and retime.
    pub compute_time: f64,
    /// The planner's own time (s) and expansions.
    pub planning_time: f64,
    /// Nodes expanded or samples drawn.
    pub nodes_expanded: usize,
}

/// Everything a run did.
pub struct RunResult {
    /// How it ended.
    pub status: RunStatus,
    /// Why, for `infeasible` and `time_limit` (else empty).
    pub reason: String,
    /// The events in time order.
    pub events: Vec<Event>,
    /// The closed loop's record, tick by tick.
    pub sim: SimResult,
    /// The motions planned.
    pub motions: Vec<MotionRecord>,
    /// The tool pose the task ends at (the goal's, or the start's after round trips).
    pub goal_pose: Se3,
    /// Tool position error to the goal at the end (m).
    pub position_error: f64,
    /// Tool orientation error at the end (rad): the whole rotation's angle, or the z axis'
    /// when the goal became `position_axis` after a joint was lost.
    pub rotation_error: f64,
    /// Joints lost, with the positions they are held at.
    pub held: Vec<(usize, f64)>,
    /// Wall-clock time (s) of each decision after a joint was lost: from the decision to
    /// replan to a new trajectory, or to `infeasible`.
    pub decision_times: Vec<f64>,
}

/// What the arm is doing.
enum Phase {
    /// Following a motion that began at `t0`.
    Track { reference: Reference, t0: f64 },
    /// Coming to rest along `reference` from its time `tau0`, over `duration` from `begun`.
    Stop {
        reference: Reference,
        tau0: f64,
        begun: f64,
        duration: f64,
    },
    /// Holding a configuration.
    Hold { q: Vec<f64> },
}

/// What comes once the arm is at rest.
enum Pending {
    Nothing,
    Follow(Reference),
    /// Wait for this free-swinging joint to come to rest, since this time.
    FreeJoint(usize, f64),
    Infeasible(String),
}

/// Run a scenario under the supervisor; `source` names it in errors.
pub fn run(s: &Scenario, source: &str) -> Result<RunResult> {
    run_with_progress(s, source, &mut |_| {})
}

/// How far a run has come, told every 50 ms of simulated time.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// When the run is now expected to end (s): the motion being followed, then the settling
    /// time; it moves when a fault stops the arm or a replan adds motion.
    pub expected_end: f64,
}

/// [`run`], telling `progress` how far it has come (for a progress bar).
pub fn run_with_progress(
    s: &Scenario,
    source: &str,
    progress: &mut dyn FnMut(Progress),
) -> Result<RunResult> {
    let setup = Setup::new(s, source)?;
    let model = setup.model.clone();
    let dof = model.dof();
    let all: Vec<usize> = (0..dof).collect();
    let o = &s.supervisor;
    let accel = retime_options(source, &setup.world, &all, dof, &s.retiming)?.acceleration_limits;
    let mut events = EventLog::new(&model.joint_names);
    for f in &setup.faults {
        events.push(
            f.onset,
            EventKind::FaultOnset,
            Some(f.joint),
            injected(&f.kind),
        );
    }
    let mut replans = Replans::default();
    let clock = Instant::now();
    let mut first = make_motion(
        source,
        &setup.world,
        &setup.scene,
        &setup.start,
        &setup.goal,
        &all,
        dof,
        &s.planner,
        &s.smoothing,
        &s.retiming,
    )?;
    if let (Ok(m), Some(cycles)) = (&mut first, s.task.cycles) {
        m.trajectory = m
            .trajectory
            .round_trips(cycles)
            .map_err(|e| field(source, "task.cycles", e.to_string()))?;
    }
    let mut plant = plant(&model, setup.tool, &s.simulation, Friction::default())
        .map_err(|e| in_section(e, source, "simulation"))?;
    let mut ctl = controller(&model, &s.controller, o.enabled)
        .map_err(|e| in_section(e, source, &s.controller.section()))?;
    let sim = sim_options(&s.simulation, o.enabled.then(|| s.monitor.clone()));
    let (mut phase, mut pending) = match first {
        Ok(m) => {
            let record = record_of(&m, 0.0, &[], &all, dof, clock.elapsed().as_secs_f64())?;
            events.push(
                0.0,
                EventKind::Planned,
                None,
                format!(
                    "{}: {} waypoints, {:.2} s of motion",
                    s.planner.name(),
                    m.plan.path.len(),
                    m.trajectory.duration(),
                ),
            );
            let phase = Phase::Track {
                reference: record.reference.clone(),
                t0: 0.0,
            };
            replans.motions.push(record);
            (phase, Pending::Nothing)
        }
        Err(why) => {
            let reason = why.reason;
            events.push(0.0, EventKind::Infeasible, None, reason.clone());
            (
                Phase::Hold {
                    q: setup.start.clone(),
                },
                Pending::Infeasible(reason),
            )
        }
    };
    let expected = match &phase {
        Phase::Track { reference, .. } => reference.duration() + o.settle,
        _ => o.settle,
    };
    // The longest run is kept whole (its time and nine joint series per tick): bounded
    // before it starts.
    ftarm_model::limits::check_samples(o.max_duration / sim.dt + 2.0, 8 + 8 * 9 * dof).map_err(
        |e| {
            crate::error::field(
                source,
                "supervisor.max_duration",
                format!(
                    "{} s at simulation.dt = {} s {e}; give a shorter max_duration or a longer dt",
                    o.max_duration, sim.dt
                ),
            )
        },
    )?;
    let ticks = ((expected / sim.dt) as usize + 2).min((o.max_duration / sim.dt) as usize + 2);
    let mut run = ClosedLoop::new(
        model.clone(),
        &mut plant,
        ctl.as_mut(),
        &setup.start,
        &setup.faults,
        setup.tool,
        &sim,
        ticks,
    )
    .map_err(|e| in_section(e.into(), source, "simulation"))?;
    let mut held: Vec<Option<f64>> = vec![None; dof];
    let mut handled = vec![[false; 3]; dof]; // actuator, sensor, joint lost
    // Since when each joint has been beyond the following error.
    let mut off_since: Vec<Option<f64>> = vec![None; dof];
    // Joints the monitor named free-swinging while they still followed their reference.
    let mut suspect_free = vec![false; dof];
    let mut seen = 0;
    let mut rest_since: Option<f64> = None;
    let mut at_rest_told = false;
    let mut end_at: Option<f64> = None;
    let mut status = RunStatus::GoalReached;
    let mut reason = String::new();
    let (mut q_ref, mut qd_ref, mut qdd_ref) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    // The last speed estimate of a free joint being waited for (to brake at a turning point).
    let mut free_speed: Option<f64> = None;
    let tell_every = ((0.05 / sim.dt).round() as usize).max(1);
    let mut tick = 0usize;
    loop {
        let t = run.time();
        if tick % tell_every == 0 {
            let expected_end = match (&phase, end_at) {
                (_, Some(e)) => e,
                (Phase::Track { reference, t0 }, None) => t0 + reference.duration() + o.settle,
                (
                    Phase::Stop {
                        begun, duration, ..
                    },
                    None,
                ) => begun + duration + o.settle,
                (Phase::Hold { .. }, None) => t + o.settle,
            };
            progress(Progress {
                time: t,
                expected_end: expected_end.max(t),
            });
        }
        tick += 1;
        if t > o.max_duration {
            status = RunStatus::TimeLimit;
            reason = format!(
                "the run reached supervisor.max_duration ({} s)",
                o.max_duration
            );
            events.push(t, EventKind::TimeLimit, None, reason.clone());
            break;
        }
        sample(&phase, t, &mut q_ref, &mut qd_ref, &mut qdd_ref);
        for (j, h) in held.iter().enumerate() {
            if let Some(v) = h {
                (q_ref[j], qd_ref[j], qdd_ref[j]) = (*v, 0.0, 0.0);
            }
        }
        match run.step(&q_ref, &qd_ref, &qdd_ref) {
            Ok(()) => {}
            // The plant left its valid range (a runaway joint): the run ends there, its record
            // kept, rather than as an error.
            Err(ftarm_control::ControlError::Diverged { t, message }) => {
                status = RunStatus::Diverged;
                reason = format!("the simulation diverged: {message}");
                events.push(t, EventKind::Diverged, None, reason.clone());
                break;
            }
            Err(e) => return Err(e.into()),
        }
        let t = run.time();
        // The joints seen lost this tick: (joint, free-swinging).
        // Each lost joint, whether it swings free, and how long it has been still (s): the
        // span its held position is averaged over.
        let mut lost: Vec<(usize, bool, f64)> = Vec::new();
        // The monitor's new diagnoses.
        let fresh: Vec<_> = run.diagnoses()[seen..].to_vec();
        seen += fresh.len();
        for d in fresh {
            let j = d.joint;
            let class = match d.fault {
                Diagnosed::Additive { .. } | Diagnosed::Effectiveness { .. } => 0,
                Diagnosed::Sensor { .. } => 1,
                Diagnosed::Locked | Diagnosed::FreeSwinging => 2,
            };
            if handled[j][class] {
                continue;
            }
            handled[j][class] = true;
            events.push(
                d.detected,
                EventKind::Detected,
                Some(j),
                "residual above its threshold".into(),
            );
            events.push(d.isolated, EventKind::Isolated, Some(j), describe(&d.fault));
            match d.fault {
                Diagnosed::Additive { .. } | Diagnosed::Effectiveness { .. } => {
                    let how = if compensates(&s.controller) {
                        "compensated: the controller adds the monitor's fault-torque estimate"
                            .to_string()
                    } else {
                        format!(
                            "left to the '{}' controller's feedback, which has no fault compensation (smc and ntsm have)",
                            s.controller.name()
                        )
                    };
                    events.push(t, EventKind::Accommodated, Some(j), how);
                }
                Diagnosed::Sensor { .. } => events.push(
                    t,
                    EventKind::Accommodated,
                    Some(j),
                    "the controller uses the monitor's corrected measurement of this joint".into(),
                ),
                // The monitor names a lock once the joint held still over the later half of
                // the ticks since its alarm, which may be shorter than rest_time.
                Diagnosed::Locked => {
                    lost.push((j, false, (0.5 * (d.isolated - d.detected)).min(o.rest_time)))
                }
                Diagnosed::FreeSwinging => {
                    // An actuator that gives no torque cannot keep its joint on the
                    // reference: while the joint follows, the diagnosis is taken as a loss
                    // of effectiveness (compensated), and the following-error check stays on.
                    let off = (q_ref[j] - run.q_estimate()[j]).abs();
                    if off < o.following_error {
                        handled[j][2] = false;
                        suspect_free[j] = true;
                        events.push(
                            t,
                            EventKind::Accommodated,
                            Some(j),
                            format!(
                                "named free-swinging, but the joint follows its reference ({off:.4} away): treated as a loss of effectiveness, compensated, until it leaves its reference"
                            ),
                        );
                    } else {
                        lost.push((j, true, o.rest_time));
                    }
                }
            }
        }
        // The following-error check, whatever the monitor says: a joint more than
        // `following_error` from its reference (a servo drive's following-error fault) for
        // `rest_time`, and still over that time (from the measurements: the filter's estimate
        // lags a sudden stop), has stopped following its command: it is taken as locked.
        // Only while a motion is followed: a stop or a hold moves slowly, and after an
        // infeasible end nothing more is decided.
        let watching = o.enabled
            && matches!(phase, Phase::Track { .. })
            && matches!(pending, Pending::Nothing);
        let (m, e) = (&run.record().q_measured, &run.record().q_estimate);
        let n = ((o.rest_time / run.dt()).round() as usize).max(1);
        if watching && m.len() > n && e.len() == m.len() {
            let (now, then) = (&m[m.len() - 1], &m[m.len() - 1 - n]);
            // The distance from the estimate: a faulty sensor's reading, corrected.
            let estimate = &e[e.len() - 1];
            let span = n as f64 * run.dt();
            for j in 0..dof {
                let off = (q_ref[j] - estimate[j]).abs();
                if handled[j][2] || held[j].is_some() || off <= o.following_error {
                    off_since[j] = None;
                    continue;
                }
                let since = *off_since[j].get_or_insert(t);
                if t - since < o.rest_time {
                    continue;
                }
                let still = (now[j] - then[j]).abs() < o.rest_speed * span;
                if !still && suspect_free[j] {
                    // Named free-swinging before, and now off its reference: it is.
                    handled[j][2] = true;
                    events.push(
                        t,
                        EventKind::Isolated,
                        Some(j),
                        format!(
                            "free-swinging joint: {off:.4} from its reference, as the monitor named it (the following-error check)"
                        ),
                    );
                    lost.push((j, true, o.rest_time));
                    continue;
                }
                // Still while its reference moved on, ten times as far as "still" allows
                // (not a lagging joint at its reference's turning point).
                let reference = &run.record().q_ref;
                let (r_now, r_then) = (
                    &reference[reference.len() - 1],
                    &reference[reference.len() - 1 - n],
                );
                let left_behind = (r_now[j] - r_then[j]).abs() > 10.0 * o.rest_speed * span;
                if !(still && left_behind) {
                    // A joint that moves but lags is a controller's tracking (a PID lags a
                    // fast wrist by more than that), not a lost joint: free-swinging ones are
                    // the monitor's to name.
                    continue;
                }
                handled[j][2] = true;
                events.push(
                    t,
                    EventKind::Isolated,
                    Some(j),
                    format!(
                        "locked joint: still while its reference is {off:.4} away (the following-error check)"
                    ),
                );
                lost.push((j, false, o.rest_time));
            }
        } else {
            off_since.iter_mut().for_each(|x| *x = None);
        }
        for (j, free, still_for) in lost {
            if held[j].is_some() {
                continue;
            }
            let stop_end = begin_stop(
                &mut phase,
                t,
                &accel,
                &held,
                o.stop_acceleration_scale,
                run.dt(),
            );
            if let Phase::Stop { duration, .. } = &phase {
                events.push(
                    t,
                    EventKind::Stopping,
                    None,
                    format!("to rest along the path in {duration:.3} s"),
                );
            }
            rest_since = None;
            at_rest_told = false;
            if free {
                pending = Pending::FreeJoint(j, t);
                continue;
            }
            // Held by its brake from now on, whatever the fault (a stalled actuator too).
            let at = clamp_to_limits(&model, j, held_position(&run, j, still_for));
            run.apply_brake(j);
            held[j] = Some(at);
            // A free joint still being waited for replans, with this one held, once braked.
            if matches!(pending, Pending::FreeJoint(..)) {
                continue;
            }
            pending = replans.replan(&setup, s, &stop_end, &held, t, &mut events)?;
        }
        // Phase changes.
        // At rest: every joint's measured position moved less than rest_speed x rest_time
        // over the last rest_time (a difference over the window, not the noisy speed
        // estimate of one tick).
        let window = ((o.rest_time / run.dt()).round() as usize).max(1);
        let measured = &run.record().q_measured;
        let resting = measured.len() > window && {
            let (now, then) = (
                &measured[measured.len() - 1],
                &measured[measured.len() - 1 - window],
            );
            let span = window as f64 * run.dt();
            (0..dof).all(|j| (now[j] - then[j]).abs() < o.rest_speed * span)
        };
        match &phase {
            Phase::Track { reference, t0 } => {
                if t - t0 >= reference.duration() && end_at.is_none() {
                    end_at = Some(t + o.settle);
                }
            }
            Phase::Stop {
                reference,
                tau0,
                begun,
                duration,
            } => {
                if t - begun >= *duration {
                    let mut q = vec![0.0; dof];
                    let (mut v, mut a) = (vec![0.0; dof], vec![0.0; dof]);
                    reference.at(tau0 + duration / 2.0, &mut q, &mut v, &mut a);
                    phase = Phase::Hold { q };
                }
            }
            Phase::Hold { q } => {
                rest_since = if resting {
                    rest_since.or(Some(t))
                } else {
                    None
                };
                let rested = rest_since.is_some();
                match &pending {
                    Pending::Nothing => {}
                    Pending::Follow(_) if rested => {
                        if !at_rest_told {
                            at_rest_told = true;
                            events.push(t, EventKind::AtRest, None, String::new());
                        }
                        let Pending::Follow(reference) =
                            std::mem::replace(&mut pending, Pending::Nothing)
                        else {
                            unreachable!()
                        };
                        events.push(
                            t,
                            EventKind::Resumed,
                            None,
                            format!("{:.2} s of motion to the goal", reference.duration()),
                        );
                        phase = Phase::Track { reference, t0: t };
                        end_at = None;
                    }
                    Pending::FreeJoint(j, since) => {
                        let j = *j;
                        let waited = t - since;
                        // A swinging joint is braked at a turning point of its swing (its
                        // speed changes sign), a coasting one once at rest, any after the
                        // timeout.
                        let v = run.qd_estimate()[j];
                        let turned = free_speed.is_some_and(|p| p * v < 0.0);
                        free_speed = Some(v);
                        if rested || turned || waited >= o.free_rest_timeout {
                            free_speed = None;
                            let speed = run.qd_estimate()[j];
                            run.apply_brake(j);
                            let at =
                                clamp_to_limits(&model, j, held_position(&run, j, o.rest_time));
                            held[j] = Some(at);
                            let detail = if rested {
                                format!("at rest at {at:.4} after {waited:.2} s")
                            } else if turned {
                                format!(
                                    "at a turning point of its swing, {at:.4}, after {waited:.2} s"
                                )
                            } else {
                                format!(
                                    "still moving at {speed:.3} rad/s after {waited:.2} s (supervisor.free_rest_timeout); held at {at:.4}"
                                )
                            };
                            events.push(t, EventKind::BrakeApplied, Some(j), detail);
                            let from = with_held(q, &held);
                            phase = Phase::Hold { q: from.clone() };
                            rest_since = None;
                            at_rest_told = true;
                            pending = replans.replan(&setup, s, &from, &held, t, &mut events)?;
                        }
                    }
                    Pending::Infeasible(why) if end_at.is_none() && rested => {
                        // Told when it was decided; the arm holds where it stopped, at rest.
                        status = RunStatus::Infeasible;
                        reason = why.clone();
                        end_at = Some(t + o.settle);
                    }
                    _ => {}
                }
                if rested && !at_rest_told {
                    at_rest_told = true;
                    events.push(t, EventKind::AtRest, None, String::new());
                }
            }
        }
        if end_at.is_some_and(|e| t >= e)
            && matches!(pending, Pending::Nothing | Pending::Infeasible(_))
        {
            break;
        }
    }
    let lost = held.iter().any(Option::is_some);
    let (q_end, _) = run.true_state();
    let mut data = Data::new(&model);
    let x = frame_forward_kinematics(&model, &mut data, q_end, setup.tool);
    let position_error = (x.translation - setup.end_pose.translation).norm();
    let rotation_error = match (lost, o.replan_goal) {
        (true, ReplanGoal::PositionAxis) | (true, ReplanGoal::Position) => {
            let (a, b) = (
                x.rotation * Vector3::z(),
                setup.end_pose.rotation * Vector3::z(),
            );
            a.cross(&b).norm().atan2(a.dot(&b))
        }
        _ => rotation_angle(&x, &setup.end_pose),
    };
    let rotation_checked = !(lost && o.replan_goal == ReplanGoal::Position);
    let t_end = run.time();
    if status == RunStatus::GoalReached {
        let ok = position_error <= o.position_tolerance
            && (!rotation_checked || rotation_error <= o.rotation_tolerance);
        let detail = format!(
            "tool {:.3} mm and {:.4} rad from the goal{}",
            1e3 * position_error,
            rotation_error,
            if lost {
                " (the goal of the arm that remains)"
            } else {
                ""
            }
        );
        if ok {
            events.push(t_end, EventKind::GoalReached, None, detail);
        } else {
            status = RunStatus::GoalMissed;
            reason = detail.clone();
            events.push(t_end, EventKind::GoalMissed, None, detail);
        }
    }
    Ok(RunResult {
        status,
        reason,
        events: events.into_sorted(),
        sim: run.finish(),
        motions: replans.motions,
        goal_pose: setup.end_pose,
        position_error,
        rotation_error,
        decision_times: replans.decision_times,
        held: held
            .iter()
            .enumerate()
            .filter_map(|(j, h)| h.map(|v| (j, v)))
            .collect(),
    })
}

/// The reference sample at time t.
fn sample(phase: &Phase, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
    match phase {
        Phase::Track { reference, t0 } => reference.at(t - t0, q, qd, qdd),
        Phase::Stop {
            reference,
            tau0,
            begun,
            duration,
        } => {
            // sigma(s) = tau0 + s - s^2 / 2T: the path's own timing, slowed to rest over T.
            let s = (t - begun).clamp(0.0, *duration);
            let sigma = tau0 + s - s * s / (2.0 * duration);
            let rate = 1.0 - s / duration;
            reference.at(sigma, q, qd, qdd);
            for j in 0..q.len() {
                qdd[j] = qdd[j] * rate * rate - qd[j] / duration;
                qd[j] *= rate;
            }
        }
        Phase::Hold { q: hold } => {
            q.copy_from_slice(hold);
            qd.iter_mut().for_each(|v| *v = 0.0);
            qdd.iter_mut().for_each(|v| *v = 0.0);
        }
    }
}

/// Turn the phase into a stop (a track slows to rest along its path; a stop or a hold stays)
/// and return where the arm comes to rest.
fn begin_stop(
    phase: &mut Phase,
    t: f64,
    accel: &[f64],
    held: &[Option<f64>],
    scale: f64,
    dt: f64,
) -> Vec<f64> {
    let dof = accel.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    if let Phase::Track { reference, t0 } = phase {
        let tau0 = t - *t0;
        reference.at(tau0, &mut q, &mut qd, &mut qdd);
        // The slowest joint to stop at its share of the acceleration limit sets the time.
        let duration = (0..dof)
            .filter(|&j| held[j].is_none())
            .map(|j| qd[j].abs() / (scale * accel[j]))
            .fold(2.0 * dt, f64::max);
        *phase = Phase::Stop {
            reference: reference.clone(),
            tau0,
            begun: t,
            duration,
        };
    }
    match phase {
        Phase::Stop {
            reference,
            tau0,
            duration,
            ..
        } => {
            reference.at(*tau0 + *duration / 2.0, &mut q, &mut qd, &mut qdd);
            q
        }
        Phase::Hold { q } => q.clone(),
        Phase::Track { .. } => unreachable!("a track was turned into a stop above"),
    }
}

/// `base` with the held joints at their positions.
fn with_held(base: &[f64], held: &[Option<f64>]) -> Vec<f64> {
    base.iter()
        .zip(held)
        .map(|(b, h)| h.unwrap_or(*b))
        .collect()
}

/// The motions a run planned and the wall-clock time of each decision after a lost joint.
#[derive(Default)]
struct Replans {
    motions: Vec<MotionRecord>,
    decision_times: Vec<f64>,
}

impl Replans {
    /// Decide from `base` (the held joints at their positions): a new motion, or infeasible;
    /// its compute time is recorded.
    fn replan(
        &mut self,
        setup: &Setup,
        s: &Scenario,
        base: &[f64],
        held: &[Option<f64>],
        t: f64,
        events: &mut EventLog,
    ) -> Result<Pending> {
        let clock = Instant::now();
        let count = self.decision_times.len() as u64 + 1;
        let pending = replan(
            setup,
            s,
            &with_held(base, held),
            held,
            t,
            count,
            &mut self.motions,
            events,
        );
        self.decision_times.push(clock.elapsed().as_secs_f64());
        pending
    }
}

/// Plan the arm that remains from `from` (held joints at their positions) to the goal's
/// tool pose; records the motion and its events, and says what comes at rest.
#[allow(clippy::too_many_arguments)]
fn replan(
    setup: &Setup,
    s: &Scenario,
    from: &[f64],
    held: &[Option<f64>],
    t: f64,
    count: u64,
    motions: &mut Vec<MotionRecord>,
    events: &mut EventLog,
) -> Result<Pending> {
    let clock = Instant::now();
    let dof = from.len();
    let locked: Vec<usize> = (0..dof)
        .filter(|&j| held[j].is_some())
        .map(|j| j + 1)
        .collect();
    let kept: Vec<usize> = (0..dof).filter(|&j| held[j].is_none()).collect();
    let mut infeasible = |why: String| {
        events.push(t, EventKind::Infeasible, None, why.clone());
        Ok(Pending::Infeasible(why))
    };
    if kept.is_empty() {
        return infeasible("every joint is lost".into());
    }
    let arm = match setup.model.reduced(&locked, from) {
        Ok(m) => Arc::new(m),
        Err(e) => return infeasible(format!("the arm that remains cannot be built: {e}")),
    };
    // Pairs the full arm can never bring together, the arm that remains cannot either: they
    // are left out rather than proven again (and the full world was searched for pairs that
    // always collide).
    let options = WorldOptions {
        disabled_pairs: never_colliding_links(&setup.world, &s.collision.disabled_pairs),
        never_collide_budget: 0,
        always_colliding_samples: 0,
        ..s.collision.clone()
    };
    let world = match CollisionWorld::new(arm.clone(), &setup.scene.obstacles, &options) {
        Ok(w) => w,
        Err(e) => {
            return infeasible(format!(
                "the arm that remains has no usable collision world: {e}"
            ));
        }
    };
    let start: Vec<f64> = kept.iter().map(|&j| from[j]).collect();
    let mut cd = CollisionData::new(&world);
    if let Some(pair) = cd.first_collision(&world, &start) {
        let (a, b) = world.pair_names(pair);
        return infeasible(format!(
            "the arm comes to rest in collision ('{a}' touches '{b}')"
        ));
    }
    let tool_name = &setup.model.frames[setup.tool].name;
    let tool = arm
        .frames
        .iter()
        .position(|f| &f.name == tool_name)
        .expect("a reduced model keeps every frame");
    let free = match s.supervisor.replan_goal {
        ReplanGoal::PositionAxis => Some(IkFree::Axis([0.0, 0.0, 1.0])),
        ReplanGoal::Pose => None,
        ReplanGoal::Position => Some(IkFree::Rotation),
    };
    let mut data = Data::new(&arm);
    let seed = s
        .simulation
        .seed
        .wrapping_mul(1_000_003)
        .wrapping_add(count);
    let Some(goal) = solve_goal(
        &world,
        &mut cd,
        &mut data,
        &setup.end_pose,
        tool,
        &start,
        free,
        // Half the goal's tolerances: the rest is left to tracking.
        (
            0.5 * s.supervisor.position_tolerance,
            0.5 * s.supervisor.rotation_tolerance,
        ),
        s.supervisor.ik_restarts,
        seed,
    ) else {
        return infeasible(format!(
            "the goal ({}) is out of reach of the joints left: no collision-free IK solution within the limits in {} attempts",
            s.supervisor.replan_goal.describe(),
            s.supervisor.ik_restarts
        ));
    };
    let motion = make_motion(
        &s.name,
        &world,
        &setup.scene,
        &start,
        &goal,
        &kept,
        dof,
        &s.planner,
        &s.smoothing,
        &s.retiming,
    )?;
    let motion = match motion {
        Ok(m) => m,
        Err(why) => return infeasible(format!("no path for the arm that remains: {why}")),
    };
    let held_list: Vec<(usize, f64)> = (0..dof).filter_map(|j| held[j].map(|v| (j, v))).collect();
    let record = record_of(
        &motion,
        t,
        &held_list,
        &kept,
        dof,
        clock.elapsed().as_secs_f64(),
    )?;
    events.push(
        t,
        EventKind::Replanned,
        None,
        format!(
            "{} joints left: {} waypoints, {:.2} s of motion",
            kept.len(),
            motion.plan.path.len(),
            motion.trajectory.duration(),
        ),
    );
    let reference = record.reference.clone();
    motions.push(record);
    Ok(Pending::Follow(reference))
}

/// The link pairs of `world` whose every shape pair was proven never to collide, plus `given`.
fn never_colliding_links(
    world: &CollisionWorld,
    given: &[(String, String)],
) -> Vec<(String, String)> {
    let mut out = given.to_vec();
    let owners = |&(i, j): &(usize, usize)| {
        (
            world.objects[i].owner.clone(),
            world.objects[j].owner.clone(),
        )
    };
    let same = |a: &(String, String), b: &(String, String)| a == b || (a.0 == b.1 && a.1 == b.0);
    for p in &world.never_colliding {
        let link_pair = owners(p);
        // Every checked pair between these two links must be proven too.
        let all_proven = !world.pairs.iter().any(|q| same(&owners(q), &link_pair));
        if all_proven && !out.iter().any(|x| same(x, &link_pair)) {
            out.push(link_pair);
        }
    }
    out
}

/// A motion of the joints `kept`, written as full-arm configurations.
fn record_of(
    m: &Motion,
    t: f64,
    held: &[(usize, f64)],
    kept: &[usize],
    dof: usize,
    compute_time: f64,
) -> Result<MotionRecord> {
    let full = |rows: &[Vec<f64>], fill: bool| -> Vec<Vec<f64>> {
        rows.iter()
            .map(|r| {
                let mut q = vec![0.0; dof];
                for (k, &j) in kept.iter().enumerate() {
                    q[j] = r[k];
                }
                if fill {
                    for &(j, v) in held {
                        q[j] = v;
                    }
                }
                q
            })
            .collect()
    };
    let tr = &m.trajectory;
    let reference = Reference::new(
        tr.t.clone(),
        full(&tr.q, true),
        full(&tr.qd, false),
        full(&tr.qdd, false),
        dof,
    )?;
    Ok(MotionRecord {
        planned_at: t,
        held: held.to_vec(),
        waypoints: full(&m.plan.path, true),
        reference,
        compute_time,
        planning_time: m.plan.planning_time,
        nodes_expanded: m.plan.nodes_expanded,
    })
}

/// A fault as injected, in words.
fn injected(k: &ftarm_control::FaultKind) -> String {
    use ftarm_control::FaultKind;
    match k {
        FaultKind::Additive { magnitude } => format!("additive fault of {magnitude} N m"),
        FaultKind::LossOfEffectiveness { rho } => format!("loss of effectiveness, rho = {rho}"),
        FaultKind::Gear {
            amplitude, pitch, ..
        } => format!("gear torque of {amplitude} N m every {pitch} rad"),
        FaultKind::Friction { viscous, coulomb } => {
            format!("extra friction, {viscous} N m s/rad and {coulomb} N m")
        }
        FaultKind::Locked => "the joint locks".into(),
        FaultKind::FreeSwinging => "the joint swings free (no torque)".into(),
        FaultKind::Sensor { alpha, beta } => {
            format!("sensor fault, alpha = {alpha}, beta = {beta}")
        }
    }
}

/// A diagnosis, in words.
fn describe(d: &Diagnosed) -> String {
    match d {
        Diagnosed::Additive { magnitude } => format!("additive fault, {magnitude:.2} N m"),
        Diagnosed::Effectiveness { rho } => format!("loss of effectiveness, rho = {rho:.3}"),
        Diagnosed::FreeSwinging => "free-swinging joint".into(),
        Diagnosed::Locked => "locked joint".into(),
        Diagnosed::Sensor { alpha, beta, .. } => {
            format!("sensor fault, alpha = {alpha:.4}, beta = {beta:.4}")
        }
    }
}

/// Where a held joint is: the mean of its last `span` s of measurements (it has been still
/// that long: the later half of the ticks since the monitor's alarm when it names it locked,
/// `rest_time` when the following-error check does, or when it came to rest).
fn held_position(run: &ClosedLoop<'_>, j: usize, span: f64) -> f64 {
    let m = &run.record().q_measured;
    let n = ((span / run.dt()).round() as usize).clamp(1, m.len().max(1));
    let first = m.len().saturating_sub(n);
    (first..m.len()).map(|k| m[k][j]).sum::<f64>() / (m.len() - first).max(1) as f64
}

fn clamp_to_limits(model: &ftarm_model::Model, j: usize, v: f64) -> f64 {
    let l = &model.limits[j + 1];
    v.clamp(l.lower, l.upper)
}

fn rotation_angle(a: &Se3, b: &Se3) -> f64 {
    let r = a.rotation.transpose() * b.rotation;
    ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}
