//! The fault-tolerant supervisor (Fig. 5): what it does on each fault, checked on the
//! built-in hot cell.

use ftarm_system::run::{EventKind, RunStatus};
use ftarm_system::scenario::{FaultKindName, FaultSpec, JointRef};
use ftarm_system::{Scenario, run};

fn hotcell_with(faults: Vec<FaultSpec>) -> Scenario {
    let mut s = Scenario::builtin("hotcell").unwrap();
    s.faults = faults;
    s
}

fn fault(kind: FaultKindName, joint: &str, onset: f64) -> FaultSpec {
    FaultSpec::new(kind, JointRef::Name(joint.into()), onset)
}

fn kinds(r: &ftarm_system::RunResult) -> Vec<EventKind> {
    r.events.iter().map(|e| e.kind).collect()
}

/// The default run: the additive fault is compensated, the wrist-3 lock is named, the arm
/// stops, replans on five joints (wrist 3 held where it locked) and reaches the goal.
#[test]
fn a_locked_joint_is_replanned_around_and_the_goal_reached() {
    let s = Scenario::builtin("hotcell").unwrap();
    let r = run(&s, "hotcell").unwrap();
    assert_eq!(r.status, RunStatus::GoalReached, "{}", r.reason);
    let k = kinds(&r);
    for want in [
        EventKind::Planned,
        EventKind::FaultOnset,
        EventKind::Accommodated,
        EventKind::Stopping,
        EventKind::Replanned,
        EventKind::AtRest,
        EventKind::Resumed,
        EventKind::GoalReached,
    ] {
        assert!(k.contains(&want), "no {want:?} in {k:?}");
    }
    let pos = |kind| k.iter().position(|x| *x == kind).unwrap();
    assert!(pos(EventKind::Replanned) < pos(EventKind::Resumed));
    assert!(pos(EventKind::Resumed) < pos(EventKind::GoalReached));
    assert!(r.position_error < 1e-3 && r.rotation_error < 1e-2);
    // Wrist 3 is held where it locked (its true position, to the encoder's noise).
    assert_eq!(r.held.len(), 1);
    let (j, at) = r.held[0];
    assert_eq!(j, 5);
    let onset = (1.0 / s.simulation.dt) as usize;
    assert!((at - r.sim.q[onset + 1][5]).abs() < 1e-4, "held at {at}");
    // The replanned motion keeps wrist 3 at the held value and is collision-free.
    let replanned = &r.motions[1];
    assert!(replanned.reference.q.iter().all(|q| q[5] == at));
    let world = &ftarm_system::run::Setup::new(&s, "hotcell").unwrap().world;
    let mut cd = ftarm_plan::CollisionData::new(world);
    assert!(
        replanned
            .reference
            .q
            .iter()
            .all(|q| cd.first_collision(world, q).is_none())
    );
    // No applied torque above its limit at any tick.
    let model = r.sim.model.as_ref().unwrap();
    for row in r.sim.tau_actual.iter() {
        for (j, tau) in row.iter().enumerate() {
            assert!(tau.abs() <= model.limits[j + 1].effort + 1e-9);
        }
    }
}

/// The shoulder pan locks early: the flask is out of reach of the five joints left. The run
/// ends `infeasible` with the reason, the arm at rest where it stopped, collision-free.
#[test]
fn an_unreachable_goal_ends_infeasible_at_rest() {
    let s = hotcell_with(vec![fault(
        FaultKindName::Locked,
        "shoulder_pan_joint",
        0.5,
    )]);
    let r = run(&s, "hotcell").unwrap();
    assert_eq!(r.status, RunStatus::Infeasible);
    assert!(r.reason.contains("out of reach"), "{}", r.reason);
    assert!(kinds(&r).contains(&EventKind::Infeasible));
    // At rest as the supervisor means it: the mean speed over its rest time (50 ms) below its
    // rest speed (0.01 rad/s). A single tick's speed jitters about as much with the
    // controller's response to encoder noise.
    let last = r.sim.q.len() - 1;
    let mean_speed: Vec<f64> = (0..6)
        .map(|j| ((r.sim.q[last][j] - r.sim.q[last - 50][j]) / 0.05).abs())
        .collect();
    assert!(mean_speed.iter().all(|v| *v < 0.01), "{mean_speed:?}");
    let world = &ftarm_system::run::Setup::new(&s, "hotcell").unwrap().world;
    let mut cd = ftarm_plan::CollisionData::new(world);
    assert!(cd.first_collision(world, &r.sim.q[last]).is_none());
}

/// A free-swinging wrist: the other joints stop and hold, the free joint comes to rest, its
/// brake is applied there (it does not move after), and the run goes on or ends with a reason.
#[test]
fn a_free_swinging_joint_is_braked_at_rest_then_treated_as_locked() {
    let s = hotcell_with(vec![fault(FaultKindName::Free, "wrist_3_joint", 1.0)]);
    let r = run(&s, "hotcell").unwrap();
    let brake = r
        .events
        .iter()
        .find(|e| e.kind == EventKind::BrakeApplied)
        .unwrap_or_else(|| panic!("no brake in {:?}", kinds(&r)));
    assert_eq!(brake.joint.as_deref(), Some("wrist_3_joint"));
    let k = (brake.t / s.simulation.dt).round() as usize + 1;
    let held = r.sim.q[k][5];
    assert!(r.sim.q.iter().skip(k).all(|q| (q[5] - held).abs() < 1e-12));
    assert!(
        matches!(r.status, RunStatus::GoalReached | RunStatus::Infeasible),
        "{:?}: {}",
        r.status,
        r.reason
    );
}

/// A free-swinging elbow or shoulder (the randomised benchmark's tuning seeds 84, 311 and
/// 319, where the arm used to run away): while the free joint swings, the other joints'
/// torques allow for its motion instead of chasing its reference through the arm's coupling,
/// so the run does not diverge and no other joint passes its velocity limit.
#[test]
fn a_free_joints_swing_does_not_drive_the_other_joints() {
    let model = ftarm_model::builtin("ur5").unwrap();
    let limits: Vec<f64> = model.limits.iter().skip(1).map(|l| l.velocity).collect();
    for seed in [84, 311, 319] {
        let s = ftarm_system::scenario::random_fault_scenario(
            seed,
            &ftarm_system::scenario::FaultDrawOptions::default(),
        )
        .unwrap();
        let free: Vec<usize> = s
            .faults
            .iter()
            .filter(|f| f.kind == FaultKindName::Free)
            .map(|f| match &f.joint {
                JointRef::Index(j) => *j,
                JointRef::Name(n) => model.joint_id(n).unwrap() - 1,
            })
            .collect();
        assert!(!free.is_empty(), "seed {seed} draws a free joint");
        let r = run(&s, "drawn").unwrap();
        assert_ne!(r.status, RunStatus::Diverged, "seed {seed}: {}", r.reason);
        for j in (0..6).filter(|j| !free.contains(j)) {
            let fastest = r.sim.qd.iter().map(|v| v[j].abs()).fold(0.0, f64::max);
            assert!(
                fastest < limits[j],
                "seed {seed}: joint {j} at {fastest} rad/s (limit {})",
                limits[j]
            );
        }
    }
}

/// A sensor fault (an offset of 10 mrad): the controller goes on with the monitor's
/// corrected measurement and the goal is reached.
#[test]
fn a_sensor_fault_is_accommodated_with_the_corrected_measurement() {
    let mut f = fault(FaultKindName::Sensor, "elbow_joint", 0.6);
    f.alpha = Some(0.0);
    f.beta = Some(0.01);
    let s = hotcell_with(vec![f]);
    let r = run(&s, "hotcell").unwrap();
    let acc = r
        .events
        .iter()
        .find(|e| e.kind == EventKind::Accommodated)
        .expect("accommodated");
    assert!(
        acc.detail.contains("corrected measurement"),
        "{}",
        acc.detail
    );
    assert_eq!(r.status, RunStatus::GoalReached, "{}", r.reason);
}

/// A task the planner cannot solve within its budget ends `infeasible` at time 0.
#[test]
fn a_first_plan_that_fails_ends_infeasible() {
    let mut s = hotcell_with(Vec::new());
    if let ftarm_system::scenario::PlannerSpec::Iastar(o) = &mut s.planner {
        o.max_expansions = 5;
    }
    let r = run(&s, "hotcell").unwrap();
    assert_eq!(r.status, RunStatus::Infeasible);
    assert!(r.reason.contains("max_expansions"), "{}", r.reason);
    assert_eq!(r.events[0].kind, EventKind::Infeasible);
}

/// Every shipped scenario loads, writes itself as TOML and reads back equal.
#[test]
fn builtin_scenarios_round_trip() {
    for name in Scenario::builtin_names() {
        let s = Scenario::builtin(name).unwrap();
        let back =
            Scenario::from_toml_str(&s.to_toml_string(), name, std::path::Path::new(".")).unwrap();
        assert_eq!(s, back, "{name}");
    }
}

/// A PID lags the hot cell's fast wrist by more than the following-error limit: with no fault,
/// nothing is taken as lost and the goal is reached.
#[test]
fn a_lagging_controller_is_not_taken_for_a_lost_joint() {
    let mut s = hotcell_with(Vec::new());
    s.controller =
        ftarm_system::scenario::ControllerSpec::Pid(ftarm_control::PidOptions::default());
    let r = run(&s, "hotcell").unwrap();
    let k = kinds(&r);
    assert!(
        !k.contains(&EventKind::Isolated) && !k.contains(&EventKind::Stopping),
        "{k:?}"
    );
    // It lags indeed: some joint is more than 0.02 rad off at some tick.
    let lag = r.sim.q.iter().zip(r.sim.q_ref.iter()).map(|(a, b)| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    });
    assert!(lag.fold(0.0f64, f64::max) > 0.02);
    assert_eq!(r.status, RunStatus::GoalReached, "{}", r.reason);
}

/// A repeated task (`task.cycles`): the reference goes out to the goal and back twice along
/// the one planned motion, the arm ends at the start, and the goal checked is the start's
/// pose; a gear fault on the way is compensated. No cycles, or 0, is an error naming the field.
#[test]
fn round_trips_end_at_the_start_and_a_gear_fault_is_compensated() {
    let mut f = fault(FaultKindName::Gear, "elbow_joint", 0.5);
    f.amplitude = Some(10.0);
    f.pitch = Some(0.4);
    let mut s = hotcell_with(vec![f]);
    s.task.cycles = Some(2);
    let once = run(&hotcell_with(Vec::new()), "hotcell").unwrap();
    let r = run(&s, "hotcell").unwrap();
    assert_eq!(r.status, RunStatus::GoalReached, "{}", r.reason);
    assert_eq!(r.motions.len(), 1);
    let (leg, trips) = (&once.motions[0].reference, &r.motions[0].reference);
    assert!((trips.duration() - 4.0 * leg.duration()).abs() < 1e-9);
    let start = &trips.q[0];
    for (a, b) in trips.q.last().unwrap().iter().zip(start) {
        assert!((a - b).abs() < 1e-12);
    }
    // After the first leg (and the third), the reference is at the goal.
    let mid = trips
        .t
        .iter()
        .position(|&t| t >= 3.0 * leg.duration() - 1e-9)
        .unwrap();
    for (a, b) in trips.q[mid].iter().zip(leg.q.last().unwrap()) {
        assert!((a - b).abs() < 1e-9);
    }
    let x = r.goal_pose.translation;
    let x0 = once.goal_pose.translation;
    assert!((x - x0).norm() > 0.1, "the start's pose, not the goal's");
    let detected = r.events.iter().any(|e| e.kind == EventKind::Detected);
    assert!(detected, "{:?}", kinds(&r));
    s.task.cycles = Some(0);
    let e = err(run(&s, "hotcell"));
    assert!(e.contains("task.cycles"), "{e}");
}

/// A gear fault needs its amplitude and pitch; a friction fault takes no rho.
#[test]
fn state_dependent_faults_name_what_they_miss_or_do_not_take() {
    let mut gear = fault(FaultKindName::Gear, "elbow_joint", 0.5);
    gear.amplitude = Some(1.0);
    let e = err(run(&hotcell_with(vec![gear]), "hotcell"));
    assert!(
        e.contains("faults[0].pitch") && e.contains("missing"),
        "{e}"
    );
    let mut friction = fault(FaultKindName::Friction, "elbow_joint", 0.5);
    friction.viscous = Some(2.0);
    friction.rho = Some(0.5);
    let e = err(run(&hotcell_with(vec![friction]), "hotcell"));
    assert!(e.contains("faults[0].rho"), "{e}");
    let bare = fault(FaultKindName::Friction, "elbow_joint", 0.5);
    let e = err(run(&hotcell_with(vec![bare]), "hotcell"));
    assert!(e.contains("faults[0].viscous"), "{e}");
}

fn err(r: ftarm_system::Result<ftarm_system::RunResult>) -> String {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

/// A joint that locks while a free-swinging one is still being waited for: it is held at
/// once, and the wait goes on; the free joint is braked and the run ends with a decision
/// (it used to drop the wait, leave the free joint swinging and run to the time limit).
#[test]
fn a_lock_during_a_free_joints_wait_does_not_drop_the_wait() {
    let s = hotcell_with(vec![
        fault(FaultKindName::Free, "shoulder_pan_joint", 0.5),
        fault(FaultKindName::Locked, "elbow_joint", 0.9),
    ]);
    let r = run(&s, "hotcell").unwrap();
    assert_ne!(r.status, RunStatus::TimeLimit, "{}", r.reason);
    let k = kinds(&r);
    assert!(k.contains(&EventKind::BrakeApplied), "{k:?}");
    let held: Vec<usize> = r.held.iter().map(|(j, _)| *j).collect();
    assert!(held.contains(&0) && held.contains(&2), "{held:?} {k:?}");
}
