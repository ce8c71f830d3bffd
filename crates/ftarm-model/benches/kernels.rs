//! Criterion benchmarks of the model kernels on the built-in UR5, and of batch throughput on
//! one and two threads.

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_model::batch::for_each_row;
use ftarm_model::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn states(dof: usize, n: usize, scale: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (0..dof).map(|_| rng.random_range(-scale..scale)).collect())
        .collect()
}

fn kernels(c: &mut Criterion) {
    let model = builtin("ur5").unwrap();
    let dof = model.dof();
    let frame = model.default_frame();
    let (qs, vs, as_) = (
        states(dof, 256, 3.0, 1),
        states(dof, 256, 1.0, 2),
        states(dof, 256, 1.0, 3),
    );
    let mut data = Data::new(&model);
    let mut jac = vec![0.0; 6 * dof];
    let mut g = c.benchmark_group("ur5");
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) & 255;
        k
    };
    g.bench_function("forward_kinematics", |b| {
        b.iter(|| {
            let i = next();
            forward_kinematics(&model, &mut data, &qs[i]);
            black_box(&data.o_m_i);
        })
    });
    g.bench_function("frame_forward_kinematics", |b| {
        b.iter(|| {
            let i = next();
            black_box(frame_forward_kinematics(&model, &mut data, &qs[i], frame))
        })
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            let i = next();
            black_box(rnea(&model, &mut data, &qs[i], &vs[i], &as_[i])[0])
        })
    });
    g.bench_function("gravity", |b| {
        b.iter(|| {
            let i = next();
            black_box(gravity(&model, &mut data, &qs[i])[0])
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| {
            let i = next();
            black_box(crba(&model, &mut data, &qs[i])[(0, 0)])
        })
    });
    g.bench_function("coriolis_matrix", |b| {
        b.iter(|| {
            let i = next();
            black_box(coriolis_matrix(&model, &mut data, &qs[i], &vs[i])[(0, 0)])
        })
    });
    g.bench_function("aba", |b| {
        b.iter(|| {
            let i = next();
            black_box(aba(&model, &mut data, &qs[i], &vs[i], &as_[i])[0])
        })
    });
    g.bench_function("minverse", |b| {
        b.iter(|| {
            let i = next();
            black_box(minverse(&model, &mut data, &qs[i])[(0, 0)])
        })
    });
    g.bench_function("frame_jacobian_lwa", |b| {
        b.iter(|| {
            let i = next();
            frame_jacobian(
                &model,
                &mut data,
                &qs[i],
                frame,
                ReferenceFrame::LocalWorldAligned,
                &mut jac,
            );
            black_box(jac[0])
        })
    });
    g.bench_function("manipulability", |b| {
        b.iter(|| {
            let i = next();
            black_box(manipulability(
                &model, &mut data, &qs[i], frame, false, &mut jac,
            ))
        })
    });
    g.finish();
}

fn batch(c: &mut Criterion) {
    let model = builtin("ur5").unwrap();
    let dof = model.dof();
    let n = 100_000;
    let flat = |s: Vec<Vec<f64>>| s.into_iter().flatten().collect::<Vec<f64>>();
    let (q, v, a) = (
        flat(states(dof, n, 3.0, 4)),
        flat(states(dof, n, 1.0, 5)),
        flat(states(dof, n, 1.0, 6)),
    );
    let mut out = vec![0.0; n * dof];
    let mut g = c.benchmark_group("batch_rnea_100k");
    g.sample_size(20);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    for_each_row(&model, n, dof, &mut out, |d, k, row| {
                        let s = k * dof..(k + 1) * dof;
                        row.copy_from_slice(rnea(&model, d, &q[s.clone()], &v[s.clone()], &a[s]));
                    })
                });
                black_box(out[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, kernels, batch);
criterion_main!(benches);
