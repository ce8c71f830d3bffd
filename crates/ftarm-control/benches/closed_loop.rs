//! The closed loop's parts on the built-in UR5: one plant step (RK4, semi-implicit Euler), one
//! controller step (computed torque, SMC with its observer, NTSM on the monitor), one monitor
//! update with its online ELM, and 10 s of closed loop at 1 kHz (computed torque; the full FT
//! loop with monitor, ELM, noise, payload and faults).

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_control::controllers::Tick;
use ftarm_control::{
    Compensation, ComputedTorque, Controller, Fault, FaultKind, Integrator, MomentumObserver,
    Monitor, MonitorOptions, Ntsm, OsElmOptions, Payload, Plant, PlantOptions, Profile, Reference,
    SimOptions, Smc, simulate,
};
use std::hint::black_box;
use std::sync::Arc;

const Q0: [f64; 6] = [0.3, -1.2, 1.4, -1.6, -1.57, 0.2];

fn reference(duration: f64) -> Reference {
    let n = (duration / 1e-3) as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 1e-3).collect();
    let row = |d: usize, s: f64| -> Vec<f64> {
        (0..6)
            .map(|j| {
                let a = 0.2 + 0.02 * j as f64;
                match d {
                    0 => Q0[j] + a * (1.0 - s.cos()),
                    1 => a * s.sin(),
                    _ => a * s.cos(),
                }
            })
            .collect()
    };
    let rows = |d| t.iter().map(|&s| row(d, s)).collect();
    Reference::new(t.clone(), rows(0), rows(1), rows(2), 6).unwrap()
}

fn ntsm_on_monitor(model: &Arc<ftarm_model::Model>) -> Ntsm {
    Ntsm::new(
        model.clone(),
        &[60.0; 6],
        &[60.0; 6],
        &[20.0; 6],
        2.0,
        1.0,
        0.05,
        Some(Compensation::from_monitor(model)),
    )
    .unwrap()
}

fn closed_loop(c: &mut Criterion) {
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let tool = model.default_frame();
    let mut g = c.benchmark_group("ur5_control");
    for (name, integrator) in [
        ("plant_step_rk4", Integrator::Rk4),
        ("plant_step_euler", Integrator::SemiImplicitEuler),
    ] {
        let o = PlantOptions {
            integrator,
            ..PlantOptions::default()
        };
        let mut plant = Plant::new(&model, tool, &o).unwrap();
        let (mut q, mut qd) = (Q0.to_vec(), vec![0.1; 6]);
        g.bench_function(name, |b| {
            b.iter(|| {
                plant.step(
                    &mut q,
                    &mut qd,
                    black_box(&[1.0, 20.0, 5.0, 1.0, 0.5, 0.1]),
                    1e-3,
                );
                if q.iter().any(|v| v.abs() > 3.0) {
                    q.copy_from_slice(&Q0);
                    qd.iter_mut().for_each(|v| *v = 0.1);
                }
            })
        });
    }
    let mut ct = ComputedTorque::new(model.clone(), &[400.0; 6], &[40.0; 6]).unwrap();
    let mut tau = vec![0.0; 6];
    let (q, qd, zero) = (Q0.to_vec(), vec![0.1; 6], vec![0.0; 6]);
    g.bench_function("computed_torque_step", |b| {
        b.iter(|| {
            let tick = Tick {
                t: 0.0,
                dt: 1e-3,
                q: &q,
                qd: &qd,
                q_ref: &Q0,
                qd_ref: &zero,
                qdd_ref: &zero,
                disturbance: None,
                mass: None,
                bias: None,
                effective: None,
            };
            ct.torque(black_box(&tick), &mut tau);
            black_box(&tau);
        })
    });
    let obs = Compensation::new(
        MomentumObserver::new(model.clone(), &[50.0; 6]).unwrap(),
        &model,
    );
    let mut smc = Smc::new(model.clone(), &[20.0; 6], &[5.0; 6], 0.05, Some(obs)).unwrap();
    g.bench_function("smc_with_momentum_observer_step", |b| {
        b.iter(|| {
            let tick = Tick {
                t: 0.0,
                dt: 1e-3,
                q: &q,
                qd: &qd,
                q_ref: &Q0,
                qd_ref: &zero,
                qdd_ref: &zero,
                disturbance: None,
                mass: None,
                bias: None,
                effective: None,
            };
            smc.torque(black_box(&tick), &mut tau);
            black_box(&tau);
        })
    });
    // One tick of the fault monitor with its online ELM, then of the FT controller on it.
    let monitor_options = MonitorOptions {
        learner: Some(OsElmOptions {
            hidden: 32,
            ridge: 1.0,
            forgetting: 0.999,
            seed: 0,
        }),
        ..MonitorOptions::default()
    };
    let mut plain = Monitor::new(model.clone(), 1e-3, &MonitorOptions::default()).unwrap();
    let sent = [1.0, -40.0, -15.0, 1.0, 0.5, 0.1];
    plain.update(0.0, &Q0, &sent, &Q0, &[0.0; 6]);
    let mut k = 0usize;
    g.bench_function("monitor_update", |b| {
        b.iter(|| {
            k += 1;
            let y: Vec<f64> = Q0.iter().map(|v| v + 1e-5 * ((k % 7) as f64)).collect();
            plain.update(k as f64 * 1e-3, black_box(&y), &sent, &Q0, &[0.0; 6]);
            black_box(plain.disturbance());
        })
    });
    let mut monitor = Monitor::new(model.clone(), 1e-3, &monitor_options).unwrap();
    monitor.update(0.0, &Q0, &sent, &Q0, &[0.0; 6]);
    g.bench_function("monitor_with_elm_update", |b| {
        b.iter(|| {
            k += 1;
            // A small ripple keeps the filters and the window moving.
            let y: Vec<f64> = Q0.iter().map(|v| v + 1e-5 * ((k % 7) as f64)).collect();
            monitor.update(k as f64 * 1e-3, black_box(&y), &sent, &Q0, &[0.0; 6]);
            black_box(monitor.disturbance());
        })
    });
    let mut ntsm = ntsm_on_monitor(&model);
    g.bench_function("ntsm_on_monitor_step", |b| {
        b.iter(|| {
            let tick = Tick {
                t: 0.0,
                dt: 1e-3,
                q: &q,
                qd: &qd,
                q_ref: &Q0,
                qd_ref: &zero,
                qdd_ref: &zero,
                disturbance: Some(&sent),
                mass: None,
                bias: None,
                effective: None,
            };
            ntsm.torque(black_box(&tick), &mut tau);
            black_box(&tau);
        })
    });
    let r = reference(10.0);
    g.sample_size(10);
    // The full loop: SM FT controller, monitor (Kalman observer, detection), online ELM,
    // encoder noise, an unknown payload and three faults.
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
            kind: FaultKind::Sensor {
                alpha: 0.05,
                beta: 0.01,
            },
            joint: 3,
            onset: 2.0,
            profile: Profile::Step,
        },
    ];
    let sim = SimOptions {
        encoder_noise: 1e-4,
        monitor: Some(monitor_options.clone()),
        ..SimOptions::default()
    };
    for (name, integrator) in [
        ("ft_loop_10s_rk4", Integrator::Rk4),
        ("ft_loop_10s_euler", Integrator::SemiImplicitEuler),
    ] {
        let o = PlantOptions {
            integrator,
            payload: Some(Payload {
                mass: 1.0,
                offset: nalgebra::Vector3::zeros(),
            }),
            ..PlantOptions::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut plant = Plant::new(&model, tool, &o).unwrap();
                let mut ctl = ntsm_on_monitor(&model);
                black_box(simulate(&model, &mut plant, &mut ctl, &r, &faults, tool, &sim).unwrap())
            })
        });
    }
    for (name, integrator) in [
        ("closed_loop_10s_rk4", Integrator::Rk4),
        ("closed_loop_10s_euler", Integrator::SemiImplicitEuler),
    ] {
        let o = PlantOptions {
            integrator,
            ..PlantOptions::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut plant = Plant::new(&model, tool, &o).unwrap();
                let mut ct = ComputedTorque::new(model.clone(), &[400.0; 6], &[40.0; 6]).unwrap();
                black_box(
                    simulate(
                        &model,
                        &mut plant,
                        &mut ct,
                        &r,
                        &[],
                        tool,
                        &SimOptions::default(),
                    )
                    .unwrap(),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
