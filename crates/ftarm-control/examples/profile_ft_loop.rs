//! One run of the full fault-tolerant loop (NTSM on the fault monitor with its online ELM,
//! encoder noise, a payload, three faults; semi-implicit Euler), for instruction-count profiles:
//! `FTARM_PORTABLE=1 valgrind --tool=callgrind target/release/examples/profile_ft_loop` (valgrind
//! 3.19 does not decode every AVX2 instruction of the vector kernels).

use ftarm_control::{
    Compensation, Fault, FaultKind, Integrator, MonitorOptions, Ntsm, OsElmOptions, Payload, Plant,
    PlantOptions, Profile, Reference, SimOptions, simulate,
};
use std::sync::Arc;

fn main() {
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let tool = model.default_frame();
    let q0 = [0.3, -1.2, 1.4, -1.6, -1.57, 0.2];
    let n = 3000;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 1e-3).collect();
    let rows = |d: usize| -> Vec<Vec<f64>> {
        t.iter()
            .map(|&s| {
                (0..6)
                    .map(|j| match d {
                        0 => q0[j] + 0.2 * (1.0 - s.cos()),
                        1 => 0.2 * s.sin(),
                        _ => 0.2 * s.cos(),
                    })
                    .collect()
            })
            .collect()
    };
    let reference = Reference::new(t.clone(), rows(0), rows(1), rows(2), 6).unwrap();
    let faults = [
        Fault {
            kind: FaultKind::Additive { magnitude: 20.0 },
            joint: 1,
            onset: 1.0,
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
    let o = PlantOptions {
        integrator: Integrator::SemiImplicitEuler,
        payload: Some(Payload {
            mass: 1.0,
            offset: nalgebra::Vector3::zeros(),
        }),
        ..PlantOptions::default()
    };
    let mut plant = Plant::new(&model, tool, &o).unwrap();
    let mut ctl = Ntsm::new(
        model.clone(),
        &[60.0; 6],
        &[60.0; 6],
        &[20.0; 6],
        2.0,
        1.0,
        0.05,
        Some(Compensation::from_monitor(&model)),
    )
    .unwrap();
    let sim = SimOptions {
        encoder_noise: 1e-4,
        monitor: Some(MonitorOptions {
            learner: Some(OsElmOptions {
                hidden: 32,
                ridge: 1.0,
                forgetting: 0.999,
                seed: 0,
            }),
            ..MonitorOptions::default()
        }),
        ..SimOptions::default()
    };
    let r = simulate(
        &model, &mut plant, &mut ctl, &reference, &faults, tool, &sim,
    )
    .unwrap();
    println!("{} ticks, {} diagnoses", r.t.len(), r.diagnoses.len());
}
