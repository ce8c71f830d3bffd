//! The closed loop's parts on the built-in UR5: one plant step (RK4, semi-implicit Euler), one
//! computed-torque step, and 10 s of closed loop at 1 kHz.

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_control::controllers::Tick;
use ftarm_control::{
    Compensation, ComputedTorque, Controller, Integrator, MomentumObserver, Plant, PlantOptions,
    Reference, SimOptions, Smc, simulate,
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
            };
            smc.torque(black_box(&tick), &mut tau);
            black_box(&tau);
        })
    });
    let r = reference(10.0);
    g.sample_size(10);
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
