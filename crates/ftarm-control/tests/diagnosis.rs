//! The fault monitor and the MPC baseline on the built-in UR5 tracking a slow sine.

use ftarm_control::{
    Compensation, ControlError, Diagnosed, Fault, FaultKind, Gains, MonitorOptions, Mpc,
    MpcOptions, Ntsm, NtsmOptions, OsElmOptions, Plant, PlantOptions, Profile, Reference,
    SimOptions, SimResult, simulate,
};
use std::sync::Arc;

const Q0: [f64; 6] = [0.3, -1.2, 1.4, -1.6, -1.57, 0.2];

fn ur5() -> Arc<ftarm_model::Model> {
    Arc::new(ftarm_model::builtin("ur5").unwrap())
}

fn sine(duration: f64) -> Reference {
    let (amp, w, dt) = ([0.3, 0.1, 0.15, 0.2, 0.2, 0.3], 1.0, 1e-3);
    let n = (duration / dt).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
    let f = |d: usize| -> Vec<Vec<f64>> {
        t.iter()
            .map(|&s| {
                (0..6)
                    .map(|j| match d {
                        0 => Q0[j] + amp[j] * (1.0 - (w * s).cos()),
                        1 => amp[j] * w * (w * s).sin(),
                        _ => amp[j] * w * w * (w * s).cos(),
                    })
                    .collect()
            })
            .collect()
    };
    Reference::new(t.clone(), f(0), f(1), f(2), 6).unwrap()
}

fn run(faults: &[Fault], seed: u64) -> SimResult {
    run_with(faults, seed, MonitorOptions::default())
}

fn run_with(faults: &[Fault], seed: u64, monitor: MonitorOptions) -> SimResult {
    run_on(faults, seed, monitor, None)
}

/// The sine under the NTSM and the monitor, the arm carrying `payload` kg at the tool (which
/// the controller does not know).
fn run_on(faults: &[Fault], seed: u64, monitor: MonitorOptions, payload: Option<f64>) -> SimResult {
    run_arm(ur5(), &sine(2.0), faults, seed, monitor, payload)
}

/// [`run_on`] with another arm and reference.
fn run_arm(
    model: Arc<ftarm_model::Model>,
    reference: &Reference,
    faults: &[Fault],
    seed: u64,
    monitor: MonitorOptions,
    payload: Option<f64>,
) -> SimResult {
    let tool = model.default_frame();
    let plant_options = PlantOptions {
        payload: payload.map(|mass| ftarm_control::Payload {
            mass,
            offset: nalgebra::Vector3::zeros(),
        }),
        ..PlantOptions::default()
    };
    let mut plant = Plant::new(&model, tool, &plant_options).unwrap();
    let gains = NtsmOptions {
        eta1: Gains::All(60.0),
        eta2: Gains::All(60.0),
        k: Gains::All(20.0),
        ..NtsmOptions::default()
    };
    let compensation = Some(Compensation::from_monitor(&model));
    let mut ctl = Ntsm::from_options(model.clone(), &gains, compensation).unwrap();
    let o = SimOptions {
        encoder_noise: 1e-4,
        seed,
        monitor: Some(monitor),
        ..SimOptions::default()
    };
    simulate(&model, &mut plant, &mut ctl, reference, faults, tool, &o).unwrap()
}

fn step(kind: FaultKind, joint: usize, onset: f64) -> Fault {
    Fault {
        kind,
        joint,
        onset,
        profile: Profile::Step,
    }
}

#[test]
fn a_fault_free_run_raises_no_alarm() {
    for seed in 0..3 {
        let r = run(&[], seed);
        assert!(r.diagnoses.is_empty(), "seed {seed}: {:?}", r.diagnoses);
    }
}

#[test]
fn actuator_faults_are_detected_on_their_joint_and_sized() {
    // Against the command's sign: no loss of effectiveness could do this.
    let faults = [step(FaultKind::Additive { magnitude: -25.0 }, 1, 0.8)];
    let r = run(&faults, 0);
    let rep = r.diagnosis_report();
    assert!(rep.false_alarms.is_empty(), "{:?}", r.diagnoses);
    let delay = rep.faults[0].detection_delay.expect("detected");
    assert!(delay < 0.03, "{delay}");
    let Diagnosed::Additive { magnitude } = r.diagnoses[0].fault else {
        panic!("{:?}", r.diagnoses[0]);
    };
    assert!((magnitude + 25.0).abs() < 5.0, "{magnitude}");
    // With the monitor's compensation the arm holds its trajectory after the fault.
    assert!(
        r.max_error(0.85).iter().all(|e| *e < 4e-3),
        "{:?}",
        r.max_error(0.85)
    );
}

#[test]
fn a_loss_of_effectiveness_is_told_from_an_additive_fault_and_sized() {
    // The same joint, either fault: the type follows the fault, over several noise seeds.
    for seed in 0..3 {
        let r = run(
            &[step(FaultKind::LossOfEffectiveness { rho: 0.4 }, 2, 0.8)],
            seed,
        );
        assert_eq!(r.diagnoses.len(), 1, "seed {seed}: {:?}", r.diagnoses);
        let Diagnosed::Effectiveness { rho } = r.diagnoses[0].fault else {
            panic!("seed {seed}: {:?}", r.diagnoses[0]);
        };
        assert!((rho - 0.4).abs() < 0.02, "seed {seed}: {rho}");
        let r = run(
            &[step(FaultKind::Additive { magnitude: 15.0 }, 2, 0.8)],
            seed,
        );
        let Diagnosed::Additive { magnitude } = r.diagnoses[0].fault else {
            panic!("seed {seed}: {:?}", r.diagnoses[0]);
        };
        assert!((magnitude - 15.0).abs() < 1.0, "seed {seed}: {magnitude}");
    }
}

#[test]
fn a_sensor_fault_is_isolated_at_once_and_corrected() {
    let faults = [step(
        FaultKind::Sensor {
            alpha: 0.05,
            beta: 0.01,
        },
        3,
        1.0,
    )];
    // The gain estimated (sensor_alpha_std > 0) or not (the default).
    for alpha_std in [0.0, 0.02] {
        let r = run_with(
            &faults,
            1,
            MonitorOptions {
                sensor_alpha_std: alpha_std,
                ..MonitorOptions::default()
            },
        );
        assert_eq!(r.diagnoses.len(), 1, "{:?}", r.diagnoses);
        let d = r.diagnoses[0];
        assert_eq!((d.joint, d.fault.name()), (3, "sensor"));
        assert!((d.detected - 1.0).abs() < 1.5e-3);
        // The true joint keeps near its reference although its sensor lies by ~0.09 rad; what
        // is left is alpha's error times how far the joint moved from where the fault began.
        let q0 = r.q[1000][3];
        let travel =
            r.q.iter()
                .skip(1000)
                .map(|q| (q[3] - q0).abs())
                .fold(0.0, f64::max);
        let Diagnosed::Sensor { alpha, beta, .. } = d.fault else {
            unreachable!()
        };
        let e = r.max_error(1.0);
        let left = (0.05 - alpha).abs() * travel / (1.0 - 0.05);
        assert!(e[3] < left + 2e-3, "alpha_std {alpha_std}: {e:?}, {left}");
        assert!(e[3] < 1.1e-2, "alpha_std {alpha_std}: {e:?}");
        if alpha_std == 0.0 {
            assert_eq!(alpha, 0.0);
        }
        // beta - alpha q0 (the jump) is what the fault did at the onset.
        assert!(((beta - alpha * q0) - (0.01 - 0.05 * q0)).abs() < 1e-3);
    }
}

#[test]
fn mpc_keeps_the_torque_limits_and_tracks() {
    let model = ur5();
    let tool = model.default_frame();
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let mut mpc = Mpc::new(model.clone(), &MpcOptions::default()).unwrap();
    let reference = sine(1.0);
    let o = SimOptions::default();
    let r = simulate(&model, &mut plant, &mut mpc, &reference, &[], tool, &o).unwrap();
    assert!(
        r.max_error(0.0).iter().all(|e| *e < 5e-3),
        "{:?}",
        r.max_error(0.0)
    );
    // A limit on the elbow below what the free run asks makes the constraint bind.
    let free_peak = r.tau_command.iter().map(|t| t[2].abs()).fold(0.0, f64::max);
    let limit = 0.8 * free_peak;
    let mut tight = (*model).clone();
    tight.limits[3].effort = limit;
    let mut limited = Mpc::new(Arc::new(tight), &MpcOptions::default()).unwrap();
    let r2 = simulate(&model, &mut plant, &mut limited, &reference, &[], tool, &o).unwrap();
    let peak = r2
        .tau_command
        .iter()
        .map(|t| t[2].abs())
        .fold(0.0, f64::max);
    assert!(peak <= limit + 1e-3, "{peak} > {limit}");
    assert!(
        peak > 0.95 * limit,
        "the limit should bind: {peak} vs {limit}"
    );
    assert!(matches!(
        Mpc::new(
            model.clone(),
            &MpcOptions {
                horizon: 0,
                ..MpcOptions::default()
            }
        ),
        Err(ControlError::Input { .. })
    ));
}

#[test]
fn an_online_elm_in_the_monitor_keeps_detection_and_tracking() {
    let faults = [step(FaultKind::Additive { magnitude: -25.0 }, 1, 0.8)];
    let o = MonitorOptions {
        learner: Some(OsElmOptions {
            hidden: 32,
            ridge: 1e-2,
            forgetting: 0.98,
            seed: 4,
        }),
        ..MonitorOptions::default()
    };
    let r = run_with(&faults, 0, o);
    let rep = r.diagnosis_report();
    assert!(
        rep.faults[0].detection_delay.is_some_and(|d| d < 0.03),
        "{:?}",
        r.diagnoses
    );
    assert!(
        r.max_error(0.85).iter().all(|e| *e < 4e-3),
        "{:?}",
        r.max_error(0.85)
    );
    // The compensated estimate, averaged over the last half second, is the fault, on its joint.
    let last: Vec<&[f64]> = r.fault_estimate.iter().skip(r.t.len() - 500).collect();
    let mean = |j: usize| last.iter().map(|e| e[j]).sum::<f64>() / last.len() as f64;
    assert!((mean(1) + 25.0).abs() < 3.0, "{}", mean(1));
    assert!(mean(2).abs() < 3.0, "{}", mean(2));
}

/// A torque step on the lightest joint moves it within a period by more than any healthy
/// joint could, as a sensor's jump does; the next period tells them apart (the torque's
/// deviation grows), so it is named an actuator fault, not a sensor's.
#[test]
fn a_torque_step_on_a_light_joint_is_not_taken_for_a_sensor_fault() {
    for (seed, onset) in [(0u64, 0.8), (1, 1.0004), (2, 1.2007)] {
        let r = run(
            &[step(FaultKind::Additive { magnitude: -7.0 }, 5, onset)],
            seed,
        );
        let first = r.diagnoses.first().expect("diagnosed");
        assert_eq!(
            (first.joint, first.fault.name()),
            (5, "additive"),
            "seed {seed}: {:?}",
            r.diagnoses
        );
        assert!(first.detected - onset < 0.02, "seed {seed}: {first:?}");
    }
}

/// Once a loss of effectiveness is named, the model applies 1 - rho of the command and the
/// fault-torque estimate carries the share lost, so the controller goes on compensating it:
/// the joint keeps to its reference after the fault as before it.
#[test]
fn a_named_loss_of_effectiveness_stays_compensated() {
    for seed in 0..3 {
        let r = run(
            &[step(FaultKind::LossOfEffectiveness { rho: 0.6 }, 1, 0.8)],
            seed,
        );
        assert_eq!(
            r.diagnoses[0].fault.name(),
            "effectiveness",
            "{:?}",
            r.diagnoses
        );
        let after = r.max_error(r.diagnoses[0].isolated + 0.05);
        assert!(after[1] < 2e-3, "seed {seed}: {after:?}");
    }
}

/// The fault-free sine with an unknown payload at the tool, the monitor told only its largest
/// (2 kg).
fn run_with_payload(mass: f64, seed: u64, identify_payload: bool) -> SimResult {
    let monitor = MonitorOptions {
        payload_max: 2.0,
        identify_payload,
        ..MonitorOptions::default()
    };
    run_on(&[], seed, monitor, Some(mass))
}

/// The monitor weighs an unknown payload while its detector warms up, and its model carries
/// it from then on: the fault-torque estimate (what the model misses) no longer holds the
/// payload's weight, which it did without the estimate.
#[test]
fn the_monitor_weighs_an_unknown_payload_and_its_model_carries_it() {
    for (seed, mass) in [(0u64, 1.5), (1, 0.4), (2, 0.0)] {
        let with = run_with_payload(mass, seed, true);
        let estimate = with.payload_estimate.expect("a payload estimate");
        assert!(
            (estimate - mass).abs() < 0.1,
            "seed {seed}: {estimate} vs {mass}"
        );
        assert!(
            with.diagnoses.is_empty(),
            "seed {seed}: {:?}",
            with.diagnoses
        );
        let without = run_with_payload(mass, seed, false);
        assert_eq!(without.payload_estimate, None);
        // |mean fault-torque estimate| on the shoulder lift after the warm-up (0.4 s): the
        // estimate's noise averages out, a weight left in it does not.
        let missed = |r: &SimResult| {
            let after: Vec<f64> = r
                .fault_estimate
                .iter()
                .zip(&r.t)
                .filter(|(_, t)| **t > 0.4)
                .map(|(row, _)| row[1])
                .collect();
            (after.iter().sum::<f64>() / after.len() as f64).abs()
        };
        let (a, b) = (missed(&with), missed(&without));
        println!(
            "seed {seed}, {mass} kg: estimate {estimate:.3}, |fault torque| {a:.2} vs {b:.2} N m"
        );
        // The weight of 1 kg at the tool is about 5 N m on the shoulder lift in these poses.
        assert!(a < 0.2 + 0.1 * b, "seed {seed}: {a} vs {b}");
        assert!(b > 3.0 * mass, "seed {seed}: {b}");
    }
}

/// The first fault's detection delay under the default monitor and under `monitor`, which
/// must leave the fault-free run quiet and raise no false alarm with the faults.
fn delays_by_default_and_with(
    faults: &[Fault],
    seed: u64,
    monitor: &MonitorOptions,
) -> (Option<f64>, Option<f64>) {
    let quiet = run_with(&[], seed, monitor.clone());
    assert!(
        quiet.diagnoses.is_empty(),
        "seed {seed}: {:?}",
        quiet.diagnoses
    );
    let by_default = run(faults, seed).diagnosis_report();
    let with = run_with(faults, seed, monitor.clone()).diagnosis_report();
    assert!(with.false_alarms.is_empty(), "seed {seed}: {with:?}");
    println!("seed {seed}: default {by_default:?}, with the option {with:?}");
    (
        by_default.faults[0].detection_delay,
        with.faults[0].detection_delay,
    )
}

#[test]
fn with_floors_by_effort_a_light_joint_alarms_at_its_own_scale() {
    // A 0.2 N m step on wrist 3 (rated 28 N m, the shoulders 150): missed with one 1 N m
    // floor for all, found with the floor scaled to the joint's rating (0.19 N m), while the
    // fault-free run stays quiet with it.
    let faults = [step(FaultKind::Additive { magnitude: 0.2 }, 5, 0.8)];
    let scaled = MonitorOptions {
        floor_by_effort: true,
        ..MonitorOptions::default()
    };
    for seed in 0..3 {
        let (one, by_effort) = delays_by_default_and_with(&faults, seed, &scaled);
        assert!(one.is_none(), "seed {seed}: {one:?}");
        assert!(
            by_effort.is_some_and(|d| d < 0.05),
            "seed {seed}: {by_effort:?}"
        );
    }
}

#[test]
fn the_joint_test_finds_a_small_step_sooner_than_the_row_test_on_the_joint_it_is_on() {
    // A 2 N m step on the elbow (its test's noise is about three times less along the
    // accelerations it causes than on the row of M c2): found on the elbow within 20 ms with
    // the joint test (12-16 ms on seeds 0-2), later with the row test (23-27 ms); fault-free
    // runs stay quiet with it.
    let faults = [step(FaultKind::Additive { magnitude: 2.0 }, 2, 0.8)];
    let tested = MonitorOptions {
        joint_test: true,
        ..MonitorOptions::default()
    };
    for seed in 0..3 {
        let (by_row, by_joint) = delays_by_default_and_with(&faults, seed, &tested);
        assert!(by_row.is_none_or(|d| d > 0.02), "seed {seed}: {by_row:?}");
        assert!(
            by_joint.is_some_and(|d| d <= 0.02),
            "seed {seed}: {by_joint:?}"
        );
    }
}

/// A free-swinging joint meeting its hard stop: the stop's impulse changes every joint's speed
/// at once, and each joint's deviation from the model's motion then grows as t (doubling from
/// the first period to the second), where a faulty sensor's stays. No sensor is named.
#[test]
fn a_hard_stops_knock_is_not_taken_for_sensor_faults() {
    let mut named = Vec::new();
    let mut knocks = 0;
    for (joint, seed) in (0..12u64).map(|s| (1 + (s % 2) as usize, s)) {
        let mut model = ftarm_model::builtin("ur5").unwrap();
        // Stops 0.3 rad either side of the sine's range: the joint falls into one.
        let amp = [0.3, 0.1, 0.15, 0.2, 0.2, 0.3][joint];
        model.limits[joint + 1].lower = Q0[joint] - 0.3;
        model.limits[joint + 1].upper = Q0[joint] + 2.0 * amp + 0.3;
        let model = Arc::new(model);
        let faults = [step(FaultKind::FreeSwinging, joint, 0.5)];
        let r = run_arm(
            model.clone(),
            &sine(2.0),
            &faults,
            seed,
            MonitorOptions::default(),
            None,
        );
        named.extend(
            r.diagnoses
                .iter()
                .filter(|d| d.fault.name() == "sensor")
                .map(|d| (joint, seed, d.joint, d.detected)),
        );
        let (lo, hi) = (model.limits[joint + 1].lower, model.limits[joint + 1].upper);
        knocks += usize::from(
            r.q.iter()
                .any(|q| q[joint] <= lo + 1e-9 || q[joint] >= hi - 1e-9),
        );
    }
    assert!(named.is_empty(), "sensor faults named: {named:?}");
    assert_eq!(knocks, 12, "not every free joint met its stop");
}

/// A joint that locks while its reference moves slowly (the sine near its turn: about 0.03
/// rad/s, 0.8 mrad over the later half of the span, less than three of the band single
/// samples are held to) is still named locked: a line through the samples resolves it.
#[test]
fn a_lock_under_a_slow_reference_is_named_locked() {
    let joint = 3;
    for seed in 0..3 {
        let r = run_arm(
            ur5(),
            &sine(3.3),
            &[step(FaultKind::Locked, joint, 2.95)],
            seed,
            MonitorOptions::default(),
            None,
        );
        let d = r.diagnoses.iter().find(|d| d.joint == joint);
        assert!(
            matches!(d, Some(d) if d.fault == Diagnosed::Locked),
            "seed {seed}: {:?}",
            r.diagnoses
        );
    }
}

/// A 20 N m elbow step at 1 s and a `magnitude` N m step on `joint` 20 ms later, whose alarm
/// the elbow's holds back until `classify_after`: asserts, over seeds 0-2, that it is named an
/// additive fault within 1 N m of its size.
fn assert_held_back_step_named_additive(joint: usize, magnitude: f64) {
    for seed in 0..3 {
        let faults = [
            Fault {
                kind: FaultKind::Additive { magnitude: 20.0 },
                ..step(FaultKind::Locked, 2, 1.0)
            },
            Fault {
                kind: FaultKind::Additive { magnitude },
                ..step(FaultKind::Locked, joint, 1.02)
            },
        ];
        let r = run(&faults, seed);
        let named = r.diagnoses.iter().find(|d| d.joint == joint);
        assert!(
            matches!(named, Some(d) if matches!(d.fault, Diagnosed::Additive { magnitude: m } if (m - magnitude).abs() < 1.0)),
            "seed {seed}: {:?}",
            r.diagnoses
        );
    }
}

/// A fault whose alarm an earlier one held back (that alarm stays until `classify_after`) is
/// fitted from when its own test first stood over its threshold, not from its late alarm: a
/// 5 N m wrist 1 step is sized 4-6 N m (14.7 from the late alarm's span alone).
#[test]
fn a_fault_held_back_by_an_earlier_alarm_is_fitted_from_its_own_onset() {
    assert_held_back_step_named_additive(3, 5.0);
}

/// A joint that a torque step pushed ahead of its reference is still for a few samples at the
/// top of its way back, while the reference comes towards it: not a lock, whose reference moves
/// away from it (a 3 N m wrist 3 step, held back as above).
#[test]
fn a_joint_still_at_the_top_of_its_way_back_is_not_named_locked() {
    assert_held_back_step_named_additive(5, 3.0);
}

#[test]
fn the_probe_names_a_fault_sooner_where_the_command_alone_holds_still() {
    // A free wrist 1 and additive steps on the shoulder pan and wrist 2, each at two onsets
    // over three noise seeds: the same names, and sooner in all (a probe of 5 noise standard
    // deviations, as the randomised benchmark's).
    let probe = MonitorOptions {
        probe_excursion: 5e-4,
        ..MonitorOptions::default()
    };
    let (mut without, mut with) = (0.0, 0.0);
    for (kind, joint) in [
        (FaultKind::FreeSwinging, 3),
        (FaultKind::Additive { magnitude: -10.0 }, 0),
        (FaultKind::Additive { magnitude: 3.0 }, 4),
    ] {
        for onset in [0.8, 1.4] {
            for seed in 0..3 {
                let named = |o: MonitorOptions| {
                    let r = run_with(&[step(kind, joint, onset)], seed, o);
                    let rep = r.diagnosis_report();
                    let name = r
                        .diagnoses
                        .iter()
                        .find(|d| d.joint == joint)
                        .map(|d| d.fault.name());
                    (name, rep.faults[0].isolation_delay)
                };
                let (a, b) = (named(MonitorOptions::default()), named(probe.clone()));
                assert_eq!(a.0, b.0, "{kind:?} at {onset} s, seed {seed}");
                if let (Some(da), Some(db)) = (a.1, b.1) {
                    without += da;
                    with += db;
                }
            }
        }
    }
    assert!(with < 0.8 * without, "{with} s against {without} s");
}

#[test]
fn without_an_alarm_the_probe_changes_nothing() {
    let probe = MonitorOptions {
        probe_excursion: 5e-4,
        ..MonitorOptions::default()
    };
    let (a, b) = (run(&[], 0), run_with(&[], 0, probe));
    assert!(b.diagnoses.is_empty());
    assert_eq!(a.tau_command, b.tau_command);
    assert_eq!(a.q, b.q);
}
