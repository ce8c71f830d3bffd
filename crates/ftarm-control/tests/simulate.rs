//! The closed loop on the built-in UR5: plant physics, faults, controllers, errors.

use ftarm_control::{
    ComputedTorque, ControlError, Fault, FaultKind, Integrator, Payload, Pid, Plant, PlantOptions,
    Profile, Reference, SimOptions, simulate,
};
use ftarm_model::{Data, kinetic_energy, potential_energy};
use nalgebra::Vector3;
use std::sync::Arc;

const Q0: [f64; 6] = [0.3, -1.2, 1.4, -1.6, -1.57, 0.2];

fn ur5() -> Arc<ftarm_model::Model> {
    Arc::new(ftarm_model::builtin("ur5").unwrap())
}

/// q(t) = Q0 + A (1 - cos(w t)) per joint (at rest at t = 0), sampled every dt for `duration` s,
/// with exact qd and qdd.
fn sine(duration: f64, dt: f64) -> Reference {
    let (amp, w) = ([0.3, 0.2, 0.25, 0.3, 0.3, 0.4], 2.0);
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
    let (q, qd, qdd) = (f(0), f(1), f(2));
    Reference::new(t, q, qd, qdd, 6).unwrap()
}

fn frictionless(integrator: Integrator) -> PlantOptions {
    PlantOptions {
        viscous: vec![0.0; 6],
        coulomb: vec![0.0; 6],
        payload: None,
        integrator,
    }
}

fn ct(model: &Arc<ftarm_model::Model>) -> ComputedTorque {
    ComputedTorque::new(model.clone(), &[400.0; 6], &[40.0; 6]).unwrap()
}

#[test]
fn free_motion_conserves_energy_with_rk4() {
    let model = ur5();
    let tool = model.default_frame();
    let mut plant = Plant::new(&model, tool, &frictionless(Integrator::Rk4)).unwrap();
    let (mut q, mut qd) = (Q0.to_vec(), vec![0.5, -0.3, 0.2, 0.4, -0.6, 0.8]);
    let mut data = Data::new(&model);
    let energy = |d: &mut Data, q: &[f64], qd: &[f64]| {
        kinetic_energy(&model, d, q, qd) + potential_energy(&model, d, q)
    };
    let e0 = energy(&mut data, &q, &qd);
    for _ in 0..1000 {
        plant.step(&mut q, &mut qd, &[0.0; 6], 1e-3);
    }
    let e1 = energy(&mut data, &q, &qd);
    assert!(((e1 - e0) / e0).abs() < 1e-6, "{e0} -> {e1}");
    // Semi-implicit Euler drifts, but stays bounded over the same second.
    let mut euler = Plant::new(&model, tool, &frictionless(Integrator::SemiImplicitEuler)).unwrap();
    let (mut q, mut qd) = (Q0.to_vec(), vec![0.5, -0.3, 0.2, 0.4, -0.6, 0.8]);
    for _ in 0..1000 {
        euler.step(&mut q, &mut qd, &[0.0; 6], 1e-3);
    }
    let e2 = energy(&mut data, &q, &qd);
    assert!(((e2 - e0) / e0).abs() < 1e-2, "{e0} -> {e2}");
}

#[test]
fn computed_torque_on_the_exact_model_tracks_exactly() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    let mut plant = Plant::new(&model, tool, &frictionless(Integrator::Rk4)).unwrap();
    let o = SimOptions {
        velocity_cutoff: f64::INFINITY,
        ..SimOptions::default()
    };
    let r = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &[],
        tool,
        &o,
    )
    .unwrap();
    assert_eq!(r.t.len(), 2001);
    let worst = r.max_error(0.0).into_iter().fold(0.0, f64::max);
    // Only the backward-difference speed estimate separates it from the reference.
    assert!(worst < 1e-3, "{worst}");
    // An unknown 1 kg payload makes the same controller err more.
    let mut heavy = Plant::new(
        &model,
        tool,
        &PlantOptions {
            payload: Some(Payload {
                mass: 1.0,
                offset: Vector3::zeros(),
            }),
            ..frictionless(Integrator::Rk4)
        },
    )
    .unwrap();
    let h = simulate(
        &model,
        &mut heavy,
        &mut ct(&model),
        &reference,
        &[],
        tool,
        &o,
    )
    .unwrap();
    let worst_heavy = h.max_error(0.0).into_iter().fold(0.0, f64::max);
    assert!(worst_heavy > 2.0 * worst, "{worst_heavy} vs {worst}");
}

#[test]
fn actuator_faults_act_from_their_onset() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    let o = SimOptions::default();
    let faults = [
        Fault {
            kind: FaultKind::Additive { magnitude: 20.0 },
            joint: 1,
            onset: 1.0,
            profile: Profile::Step,
        },
        Fault {
            kind: FaultKind::LossOfEffectiveness { rho: 0.4 },
            joint: 2,
            onset: 1.5,
            profile: Profile::Step,
        },
        Fault {
            kind: FaultKind::FreeSwinging,
            joint: 5,
            onset: 0.5,
            profile: Profile::Intermittent {
                period: 0.2,
                duty: 0.5,
            },
        },
    ];
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let r = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &faults,
        tool,
        &o,
    )
    .unwrap();
    let effort = 150.0;
    for (k, t) in r.t.iter().enumerate() {
        let (cmd, act) = (&r.tau_command[k], &r.tau_actual[k]);
        let sat = |j: usize, e: f64| cmd[j].clamp(-e, e);
        let add = if *t >= 1.0 { 20.0 } else { 0.0 };
        assert!((act[1] - (sat(1, effort) + add)).abs() < 1e-9, "t = {t}");
        let keep = if *t >= 1.5 { 0.6 } else { 1.0 };
        assert!((act[2] - keep * sat(2, effort)).abs() < 1e-9, "t = {t}");
        let off = *t >= 0.5 && ((t - 0.5) / 0.2).fract() < 0.5;
        if off {
            assert_eq!(act[5], 0.0, "t = {t}");
        } else {
            assert!((act[5] - sat(5, 28.0)).abs() < 1e-9, "t = {t}");
        }
    }
    // The additive fault pushes joint 2 (index 1) off the reference after 1 s.
    let before = r.max_error(0.0)[1];
    let clean = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &[],
        tool,
        &o,
    )
    .unwrap();
    assert!(
        r.max_error(1.0)[1] > 2.0 * clean.max_error(1.0)[1],
        "{before}"
    );
}

#[test]
fn gear_and_friction_faults_add_a_torque_of_the_joints_state() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    let (amplitude, pitch, phase) = (8.0, 0.3, 0.7);
    let (viscous, coulomb) = (12.0, 3.0);
    let faults = [
        Fault {
            kind: FaultKind::Gear {
                amplitude,
                pitch,
                phase,
            },
            joint: 0,
            onset: 0.5,
            profile: Profile::Step,
        },
        Fault {
            kind: FaultKind::Friction { viscous, coulomb },
            joint: 2,
            onset: 0.2,
            profile: Profile::Ramp { duration: 0.5 },
        },
    ];
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let r = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &faults,
        tool,
        &SimOptions::default(),
    )
    .unwrap();
    let mut against_motion = 0;
    for (k, &t) in r.t.iter().enumerate() {
        let (cmd, act, q, qd) = (&r.tau_command[k], &r.tau_actual[k], &r.q[k], &r.qd[k]);
        let sat = |j: usize| cmd[j].clamp(-150.0, 150.0);
        let gear = if t >= 0.5 {
            amplitude * (std::f64::consts::TAU * q[0] / pitch + phase).sin()
        } else {
            0.0
        };
        assert!((act[0] - sat(0) - gear).abs() < 1e-9, "t = {t}");
        let level = ((t - 0.2) / 0.5).clamp(0.0, 1.0);
        let friction = level * (viscous * qd[2] + coulomb * (qd[2] / 1e-3).tanh());
        assert!((act[2] - sat(2) + friction).abs() < 1e-9, "t = {t}");
        // Friction takes torque from the motion, never gives it.
        if level > 0.0 && qd[2].abs() > 0.01 {
            assert!((act[2] - sat(2)) * qd[2] < 0.0, "t = {t}");
            against_motion += 1;
        }
    }
    assert!(against_motion > 500, "{against_motion}");
    // A bad pitch or a negative friction is an error naming the value.
    for (kind, name) in [
        (
            FaultKind::Gear {
                amplitude: 1.0,
                pitch: 0.0,
                phase: 0.0,
            },
            "faults[0].pitch",
        ),
        (
            FaultKind::Friction {
                viscous: -1.0,
                coulomb: 0.0,
            },
            "faults[0].viscous",
        ),
        (
            FaultKind::Friction {
                viscous: 0.0,
                coulomb: f64::NAN,
            },
            "faults[0].coulomb",
        ),
    ] {
        let f = Fault {
            kind,
            joint: 1,
            onset: 0.0,
            profile: Profile::Step,
        };
        let e = f.validate(6, "faults[0]").unwrap_err();
        assert!(
            matches!(&e, ControlError::Input { arg, .. } if arg == name),
            "{e:?}"
        );
    }
}

#[test]
fn locked_joints_stay_put_and_sensor_faults_bias_the_measurement() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(1.0, 1e-3);
    let o = SimOptions::default();
    let faults = [
        Fault {
            kind: FaultKind::Locked,
            joint: 0,
            onset: 0.4,
            profile: Profile::Step,
        },
        Fault {
            kind: FaultKind::Sensor {
                alpha: 0.05,
                beta: 0.01,
            },
            joint: 3,
            onset: 0.6,
            profile: Profile::Ramp { duration: 0.2 },
        },
    ];
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let r = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &faults,
        tool,
        &o,
    )
    .unwrap();
    let k_lock = r.t.iter().position(|t| *t >= 0.4).unwrap();
    let held = r.q[k_lock][0];
    for k in k_lock..r.t.len() {
        assert_eq!(r.q[k][0], held);
        if k > k_lock {
            assert_eq!(r.qd[k][0], 0.0);
        }
    }
    assert!(
        r.q[k_lock - 10][0] != held,
        "the joint moved before it locked"
    );
    for (k, t) in r.t.iter().enumerate() {
        let level = ((t - 0.6) / 0.2).clamp(0.0, 1.0);
        let expected = (1.0 - 0.05 * level) * r.q[k][3] + 0.01 * level;
        assert!((r.q_measured[k][3] - expected).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn encoder_noise_is_seeded() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(0.3, 1e-3);
    let run = |seed: u64| {
        let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
        let o = SimOptions {
            encoder_noise: 1e-4,
            seed,
            ..SimOptions::default()
        };
        simulate(
            &model,
            &mut plant,
            &mut ct(&model),
            &reference,
            &[],
            tool,
            &o,
        )
        .unwrap()
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(a.q, b.q);
    assert_eq!(a.q_measured, b.q_measured);
    assert_ne!(a.q_measured, c.q_measured);
    let noise: Vec<f64> =
        a.q.iter()
            .zip(a.q_measured.iter())
            .map(|(q, y)| y[0] - q[0])
            .collect();
    let std = (noise.iter().map(|x| x * x).sum::<f64>() / noise.len() as f64).sqrt();
    assert!((std - 1e-4).abs() < 2e-5, "{std}");
}

#[test]
fn pid_tracks_worse_than_computed_torque_and_bad_gains_diverge() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(1.0, 1e-3);
    let o = SimOptions::default();
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let mut pid = Pid::new(model.clone(), &[400.0; 6], &[50.0; 6], &[30.0; 6], true).unwrap();
    let p = simulate(&model, &mut plant, &mut pid, &reference, &[], tool, &o).unwrap();
    let c = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &[],
        tool,
        &o,
    )
    .unwrap();
    let (ep, ec) = (p.rms_error(0.0), c.rms_error(0.0));
    assert!(
        ep.iter().sum::<f64>() > 3.0 * ec.iter().sum::<f64>(),
        "{ep:?} vs {ec:?}"
    );
    let mut wild = Pid::new(model.clone(), &[0.0; 6], &[0.0; 6], &[-0.0; 6], false).unwrap();
    // No torque at all: the arm falls; it must not be reported as a divergence.
    assert!(simulate(&model, &mut plant, &mut wild, &reference, &[], tool, &o).is_ok());
    // A huge additive fault (after saturation) on the light wrist: a runaway speed, reported
    // with the time it happened.
    let runaway = [Fault {
        kind: FaultKind::Additive { magnitude: 1e5 },
        joint: 5,
        onset: 0.1,
        profile: Profile::Step,
    }];
    match simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &runaway,
        tool,
        &o,
    ) {
        Err(ControlError::Diverged { t, message }) => {
            assert!((0.1..0.11).contains(&t), "{t}: {message}");
            assert!(
                message.contains("ten times its velocity limit"),
                "{message}"
            );
        }
        other => panic!("expected a divergence, got {:?}", other.map(|r| r.t.len())),
    }
}

#[test]
fn bad_inputs_name_the_field() {
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(0.1, 1e-3);
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let bad_fault = [Fault {
        kind: FaultKind::LossOfEffectiveness { rho: 1.5 },
        joint: 2,
        onset: 0.0,
        profile: Profile::Step,
    }];
    let e = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &bad_fault,
        tool,
        &SimOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("faults[0].rho"), "{e}");
    let wrong_joint = [Fault {
        joint: 6,
        ..bad_fault[0]
    }];
    let e = simulate(
        &model,
        &mut plant,
        &mut ct(&model),
        &reference,
        &wrong_joint,
        tool,
        &SimOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("faults[0].joint"), "{e}");
    let e = Pid::new(model.clone(), &[1.0; 5], &[0.0; 6], &[0.0; 6], false)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("kp"), "{e}");
    let e = ComputedTorque::new(model.clone(), &[1.0; 6], &[1.0, 1.0, -1.0, 1.0, 1.0, 1.0])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("kd[2]"), "{e}");
    let e = Reference::new(
        vec![0.0, 0.0],
        vec![vec![0.0; 6]; 2],
        vec![vec![0.0; 6]; 2],
        vec![vec![0.0; 6]; 2],
        6,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("trajectory.t[1]"), "{e}");
    let e = Plant::new(
        &model,
        tool,
        &PlantOptions {
            payload: Some(Payload {
                mass: -1.0,
                offset: Vector3::zeros(),
            }),
            ..PlantOptions::default()
        },
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("payload.mass"), "{e}");
}

#[test]
fn the_momentum_observer_estimates_an_additive_fault_and_smc_compensates_it() {
    use ftarm_control::{Compensation, MomentumObserver, Smc};
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    let o = SimOptions {
        velocity_cutoff: f64::INFINITY,
        ..SimOptions::default()
    };
    let fault = [Fault {
        kind: FaultKind::Additive { magnitude: 20.0 },
        joint: 1,
        onset: 1.0,
        profile: Profile::Step,
    }];
    let smc = |observer: bool| {
        let obs = observer.then(|| {
            Compensation::new(
                MomentumObserver::new(model.clone(), &[50.0; 6]).unwrap(),
                &model,
            )
        });
        Smc::new(model.clone(), &[20.0; 6], &[5.0; 6], 0.05, obs).unwrap()
    };
    let mut plant = Plant::new(&model, tool, &frictionless(Integrator::Rk4)).unwrap();
    let with = simulate(
        &model,
        &mut plant,
        &mut smc(true),
        &reference,
        &fault,
        tool,
        &o,
    )
    .unwrap();
    // Before the fault the estimate is near zero; 0.2 s after (10 time constants), near 20 N m.
    let at = |t: f64| with.t.iter().position(|x| *x >= t).unwrap();
    assert_eq!(with.fault_estimate.len(), with.t.len());
    assert!(
        with.fault_estimate[at(0.9)][1].abs() < 1.0,
        "{:?}",
        &with.fault_estimate[at(0.9)]
    );
    let late = with.fault_estimate[at(1.2)][1];
    assert!((late - 20.0).abs() < 1.0, "{late}");
    let without = simulate(
        &model,
        &mut plant,
        &mut smc(false),
        &reference,
        &fault,
        tool,
        &o,
    )
    .unwrap();
    assert!(without.fault_estimate.is_empty());
    let (a, b) = (with.max_error(1.1)[1], without.max_error(1.1)[1]);
    assert!(a < 0.2 * b, "with the observer {a}, without {b}");
    // Bad gains are named.
    let e = MomentumObserver::new(model.clone(), &[0.0; 6])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("observer_gain[0]"), "{e}");
    let e = Smc::new(model.clone(), &[1.0; 6], &[1.0; 6], -1.0, None)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("phi"), "{e}");
}

#[test]
fn super_twisting_rejects_a_constant_fault_that_the_boundary_layer_leaves() {
    use ftarm_control::Smc;
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    let o = SimOptions {
        velocity_cutoff: f64::INFINITY,
        ..SimOptions::default()
    };
    let fault = [Fault {
        kind: FaultKind::Additive { magnitude: 20.0 },
        joint: 1,
        onset: 1.0,
        profile: Profile::Step,
    }];
    let mut plant = Plant::new(&model, tool, &frictionless(Integrator::Rk4)).unwrap();
    let mut run = |smc: Smc| {
        let mut smc = smc;
        simulate(&model, &mut plant, &mut smc, &reference, &fault, tool, &o).unwrap()
    };
    let base = || Smc::new(model.clone(), &[20.0; 6], &[5.0; 6], 0.05, None).unwrap();
    let layer = run(base());
    let twisting = run(base().with_super_twisting(&[20.0; 6], &[400.0; 6]).unwrap());
    // The integral of sign(s) builds the torque the fault takes away; the boundary layer's
    // bounded switching cannot.
    let (a, b) = (twisting.max_error(1.5)[1], layer.max_error(1.5)[1]);
    assert!(a < 0.1 * b, "super-twisting {a}, boundary layer {b}");
    // Continuous: no jump of the switching gain's size between ticks (until the reference
    // ends, where its acceleration drops to zero).
    let commands: Vec<&[f64]> = twisting.tau_command.iter().collect();
    let jump = commands[1500..1990]
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).abs())
        .fold(0.0, f64::max);
    assert!(jump < 5.0, "{jump}");
    let e = base()
        .with_super_twisting(&[0.0; 6], &[1.0; 6])
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("st_k1[0]"), "{e}");
}

#[test]
fn the_papers_ntsm_controller_holds_the_arm_through_actuator_faults() {
    use ftarm_control::{Compensation, MomentumObserver, Ntsm};
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.5, 1e-3);
    let faults = [
        Fault {
            kind: FaultKind::Additive { magnitude: 20.0 },
            joint: 1,
            onset: 1.0,
            profile: Profile::Step,
        },
        Fault {
            kind: FaultKind::LossOfEffectiveness { rho: 0.4 },
            joint: 2,
            onset: 1.5,
            profile: Profile::Step,
        },
    ];
    let o = SimOptions {
        encoder_noise: 1e-4,
        ..SimOptions::default()
    };
    let ntsm = |compensate: bool| {
        let c = compensate.then(|| {
            Compensation::new(
                MomentumObserver::new(model.clone(), &[100.0; 6]).unwrap(),
                &model,
            )
        });
        Ntsm::new(
            model.clone(),
            &[40.0; 6],
            &[40.0; 6],
            &[5.0; 6],
            2.0,
            1.0,
            0.05,
            c,
        )
        .unwrap()
    };
    let plant_options = PlantOptions {
        payload: Some(Payload {
            mass: 1.0,
            offset: Vector3::zeros(),
        }),
        ..PlantOptions::default()
    };
    let mut plant = Plant::new(&model, tool, &plant_options).unwrap();
    let with = simulate(
        &model,
        &mut plant,
        &mut ntsm(true),
        &reference,
        &faults,
        tool,
        &o,
    )
    .unwrap();
    let without = simulate(
        &model,
        &mut plant,
        &mut ntsm(false),
        &reference,
        &faults,
        tool,
        &o,
    )
    .unwrap();
    // From 50 ms after the first fault on: every joint within 0.004 rad with compensation.
    let worst = with.max_error(1.05).into_iter().fold(0.0, f64::max);
    assert!(worst < 4e-3, "{worst}");
    assert!(without.max_error(1.05)[1] > 10.0 * with.max_error(1.05)[1]);
    // The terminal term: p must exceed 1, l be positive.
    let e = Ntsm::new(
        model.clone(),
        &[1.0; 6],
        &[1.0; 6],
        &[1.0; 6],
        1.0,
        1.0,
        0.0,
        None,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.starts_with("p:"), "{e}");
    let e = Ntsm::new(
        model.clone(),
        &[1.0; 6],
        &[1.0; 6],
        &[1.0; 6],
        2.0,
        0.0,
        0.0,
        None,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.starts_with("l:"), "{e}");
}

#[test]
fn the_ntsm_reaching_term_by_authority_recovers_a_wrist_from_a_step_and_leaves_the_rest() {
    use ftarm_control::{Compensation, Gains, MomentumObserver, Ntsm, NtsmOptions};
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(2.0, 1e-3);
    // A step of a fifth of wrist 3's rating: some 350 rad/s^2 on its small inertia, far
    // beyond the uniform K of 20 rad/s^2 that the reaching term may then give back.
    let faults = [Fault {
        kind: FaultKind::Additive { magnitude: 5.6 },
        joint: 5,
        onset: 1.0,
        profile: Profile::Step,
    }];
    let o = SimOptions {
        encoder_noise: 1e-4,
        ..SimOptions::default()
    };
    let run = |by_authority: bool, faults: &[Fault]| {
        let c = Compensation::new(
            MomentumObserver::new(model.clone(), &[100.0; 6]).unwrap(),
            &model,
        );
        let options = NtsmOptions {
            eta1: Gains::All(60.0),
            eta2: Gains::All(60.0),
            k: Gains::All(20.0),
            reach_by_authority: by_authority,
            ..NtsmOptions::default()
        };
        let mut ntsm = Ntsm::from_options(model.clone(), &options, Some(c)).unwrap();
        let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
        simulate(&model, &mut plant, &mut ntsm, &reference, faults, tool, &o).unwrap()
    };
    let (uniform, scaled) = (run(false, &faults), run(true, &faults));
    // From 50 ms after the onset, wrist 3's error: the uniform K leaves it for some 100 ms
    // (recovering at K per second on the surface), the scaled one within 4 mrad.
    let (e_uniform, e_scaled) = (uniform.max_error(1.05)[5], scaled.max_error(1.05)[5]);
    assert!(e_scaled < 4e-3, "{e_scaled}");
    assert!(e_uniform > 3.0 * e_scaled, "{e_uniform} against {e_scaled}");
    // Fault-free, K / phi (the control near the surface) is the same: tracking as good on
    // every joint, no chattering from the larger K on the light joints.
    let (a, b) = (run(false, &[]), run(true, &[]));
    for (j, (ea, eb)) in a.max_error(0.0).iter().zip(b.max_error(0.0)).enumerate() {
        assert!(eb < 1.5 * ea + 1e-4, "joint {j}: {eb} against {ea}");
    }
}

#[test]
fn the_ntsm_surface_is_what_its_equivalent_control_differentiates() {
    // d sigma / dt = a'' + eta1 a' + (p eta2 / l) |a|^((p-1)/p) a', by finite differences along
    // a(t) = 0.3 sin(3 t) (crossing a = 0 between samples, where the terminal term stays
    // finite; at a = 0 exactly the difference quotient itself is off by h^0.44).
    use ftarm_control::Ntsm;
    let model = ur5();
    let (p, l, eta1, eta2) = (1.8, 1.3, 7.0, 4.0);
    let c = Ntsm::new(
        model.clone(),
        &[eta1; 6],
        &[eta2; 6],
        &[0.0; 6],
        p,
        l,
        0.0,
        None,
    )
    .unwrap();
    let a = |t: f64| 0.3 * (3.0 * t).sin();
    let ad = |t: f64| 0.9 * (3.0 * t).cos();
    let add = |t: f64| -2.7 * (3.0 * t).sin();
    for k in 1..50 {
        let t = k as f64 * 0.05;
        let h = 1e-6;
        let fd = (c.sigma(0, a(t + h), ad(t + h)) - c.sigma(0, a(t - h), ad(t - h))) / (2.0 * h);
        let exact = add(t) + eta1 * ad(t) + p * eta2 / l * a(t).abs().powf((p - 1.0) / p) * ad(t);
        assert!(
            (fd - exact).abs() < 1e-5 * (1.0 + exact.abs()),
            "t = {t}: {fd} vs {exact}"
        );
    }
}

#[test]
fn iterative_learning_lowers_the_error_from_trial_to_trial() {
    use ftarm_control::ilc;
    let model = ur5();
    let tool = model.default_frame();
    let reference = sine(1.5, 1e-3);
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let o = SimOptions::default();
    let r = ilc(
        &model,
        &mut plant,
        &reference,
        &[],
        tool,
        &o,
        8,
        &[300.0; 6],
        &[30.0; 6],
        &[150.0; 6],
        &[10.0; 6],
    )
    .unwrap();
    assert_eq!(r.rms_error.len(), 8);
    let total: Vec<f64> = r.rms_error.iter().map(|e| e.iter().sum()).collect();
    // The first trial is a plain PD without gravity compensation; learning removes most of it.
    assert!(total[7] < 0.2 * total[0], "{total:?}");
    assert!(total.windows(2).all(|w| w[1] < w[0] * 1.05), "{total:?}");
    assert_eq!(r.feed_forward.len(), r.last.t.len());
    assert_eq!(r.last.rms_error(0.0), r.rms_error[7]);
    let e = ilc(
        &model,
        &mut plant,
        &reference,
        &[],
        tool,
        &o,
        0,
        &[1.0; 6],
        &[1.0; 6],
        &[1.0; 6],
        &[1.0; 6],
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("trials"), "{e}");
}

#[test]
fn controllers_from_their_options_are_the_controllers_from_their_gains() {
    use ftarm_control::{Gains, Ntsm, NtsmOptions, PidOptions, Smc, SmcOptions};
    let model = ur5();
    let reference = sine(0.5, 1e-3);
    let run = |c: &mut dyn ftarm_control::Controller| {
        let mut plant =
            Plant::new(&model, model.default_frame(), &PlantOptions::default()).unwrap();
        simulate(
            &model,
            &mut plant,
            c,
            &reference,
            &[],
            model.default_frame(),
            &SimOptions::default(),
        )
        .unwrap()
        .q
    };
    let mut a = Ntsm::from_options(model.clone(), &NtsmOptions::default(), None).unwrap();
    let mut b = Ntsm::new(
        model.clone(),
        &[20.0; 6],
        &[10.0; 6],
        &[5.0; 6],
        2.0,
        1.0,
        0.05,
        None,
    )
    .unwrap();
    assert_eq!(run(&mut a), run(&mut b));
    let o = SmcOptions {
        switching: SmcOptions::super_twisting(),
        ..SmcOptions::default()
    };
    let mut a = Smc::from_options(model.clone(), &o, None).unwrap();
    let mut b = Smc::new(model.clone(), &[20.0; 6], &[5.0; 6], 0.05, None)
        .unwrap()
        .with_super_twisting(&[20.0; 6], &[400.0; 6])
        .unwrap();
    assert_eq!(run(&mut a), run(&mut b));
    let mut a = Pid::from_options(model.clone(), &PidOptions::default()).unwrap();
    let mut b = Pid::new(model.clone(), &[400.0; 6], &[50.0; 6], &[30.0; 6], true).unwrap();
    assert_eq!(run(&mut a), run(&mut b));
    // A per-joint list of the wrong length names the gain.
    let bad = PidOptions {
        kd: Gains::PerJoint(vec![1.0; 5]),
        ..PidOptions::default()
    };
    let e = Pid::from_options(model.clone(), &bad)
        .err()
        .unwrap()
        .to_string();
    assert!(e.starts_with("kd: expected 6 gains"), "{e}");
}

/// A hard stop is an impulse on its own joint: every other row of the generalised momentum
/// M qd is the same just after it as just before (the old stop set the joint's speed to zero
/// and left the others as they were, an impulse on every row).
#[test]
fn a_hard_stop_pushes_on_its_own_joint_only() {
    let model = ur5();
    let tool = model.default_frame();
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let upper = model.upper_limits();
    let j = 3;
    // Just below wrist 1's upper limit, fast towards it, the other joints moving too.
    let mut q = Q0.to_vec();
    q[j] = upper[j] - 1e-4;
    let mut qd = vec![0.4, -0.3, 0.5, 3.0, 0.2, -0.6];
    let mut data = Data::new(&plant.model);
    let before = ftarm_model::crba(&plant.model, &mut data, &q).clone()
        * nalgebra::DVector::from_column_slice(&qd);
    // The torque that holds the arm against gravity, so that one period changes little else.
    let tau = ftarm_model::rnea(&plant.model, &mut data, &q, &[0.0; 6], &[0.0; 6]).to_vec();
    plant.step(&mut q, &mut qd, &tau, 1e-4);
    assert_eq!(q[j], upper[j]);
    assert_eq!(qd[j], 0.0);
    let after = ftarm_model::crba(&plant.model, &mut data, &q).clone()
        * nalgebra::DVector::from_column_slice(&qd);
    for i in (0..6).filter(|&i| i != j) {
        // What one period of 0.1 ms of Coriolis force moves, far below the stop's impulse
        // (about M_3i * 3 rad/s).
        assert!(
            (after[i] - before[i]).abs() < 2e-3,
            "row {i}: {} -> {}",
            before[i],
            after[i]
        );
    }
    assert!(
        (after[j] - before[j]).abs() > 0.05,
        "{} -> {}",
        before[j],
        after[j]
    );
}

/// A joint that locks while it moves is stopped by an impulse on its own joint, as at a hard
/// stop: every other row of M qd is unchanged, and the locked joint's speed is zero (zeroing
/// its speed alone would move every row by M_ij qd_j).
#[test]
fn a_lock_stops_its_joint_through_its_own_row_only() {
    let model = ur5();
    let tool = model.default_frame();
    let mut plant = Plant::new(&model, tool, &PlantOptions::default()).unwrap();
    let j = 1;
    let q = Q0.to_vec();
    let mut qd = vec![0.4, -1.0, 0.5, 0.3, 0.2, -0.6];
    let mut data = Data::new(&plant.model);
    let m = ftarm_model::crba(&plant.model, &mut data, &q).clone();
    let before = &m * nalgebra::DVector::from_column_slice(&qd);
    plant.lock(j, &q, &mut qd);
    assert!(plant.is_locked(j));
    assert_eq!(qd[j], 0.0);
    let after = &m * nalgebra::DVector::from_column_slice(&qd);
    for i in (0..6).filter(|&i| i != j) {
        assert!(
            (after[i] - before[i]).abs() < 1e-12,
            "row {i}: {} -> {}",
            before[i],
            after[i]
        );
    }
    // The others' speeds did change (M is not diagonal), and locking again changes nothing.
    assert!((qd[2] - 0.5).abs() > 1e-3, "{qd:?}");
    let held = qd.clone();
    plant.lock(j, &q, &mut qd);
    assert_eq!(qd, held);
    // Held where it locked, through a step under gravity.
    let tau = [0.0; 6];
    let mut q2 = q.clone();
    plant.step(&mut q2, &mut qd, &tau, 1e-3);
    assert_eq!(q2[j], q[j]);
    assert_eq!(qd[j], 0.0);
}
