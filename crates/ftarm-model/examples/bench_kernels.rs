//! Per-call timing of the model kernels with the protocol of Pinocchio's C++ benchmark
//! (256 pre-drawn random states cycled, each repetition calibrated to about 50 ms, median of
//! the repetitions), printed as JSON for benches/compare_pinocchio.py.
//!
//!     cargo run --release -p ftarm-model --example bench_kernels -- [URDF PACKAGE_DIR] [n_rep]

use ftarm_model::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Instant;

fn bench(mut f: impl FnMut(usize), n_rep: usize) -> (f64, f64, f64) {
    let mut n = 64usize;
    loop {
        let t0 = Instant::now();
        for i in 0..n {
            f(i & 255);
        }
        let dt = t0.elapsed().as_secs_f64();
        if dt > 0.0125 {
            n = ((n as f64) * 0.05 / dt).max(64.0) as usize;
            break;
        }
        n *= 4;
    }
    let mut s: Vec<f64> = (0..n_rep)
        .map(|_| {
            let t0 = Instant::now();
            for i in 0..n {
                f(i & 255);
            }
            t0.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .collect();
    s.sort_by(f64::total_cmp);
    (s[0], s[s.len() / 2], s[s.len() - 1])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (model, source) = if args.len() >= 3 {
        let m = model_from_urdf_file(std::path::Path::new(&args[1]), &[args[2].clone().into()])
            .expect("URDF");
        (m, args[1].clone())
    } else {
        (builtin("ur5").unwrap(), "builtin:ur5".to_string())
    };
    let n_rep: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(21);
    let dof = model.dof();
    let frame = model.default_frame();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut draw = |s: f64| -> Vec<Vec<f64>> {
        (0..256)
            .map(|_| (0..dof).map(|_| rng.random_range(-s..s)).collect())
            .collect()
    };
    let (qs, vs, as_, ts) = (draw(3.0), draw(1.0), draw(1.0), draw(10.0));
    let mut data = Data::new(&model);
    let mut jac = vec![0.0; 6 * dof];
    let mut results: Vec<(&str, (f64, f64, f64))> = Vec::new();
    results.push((
        "forward_kinematics",
        bench(
            |k| {
                forward_kinematics(&model, &mut data, &qs[k]);
                black_box(&data.o_m_i);
            },
            n_rep,
        ),
    ));
    results.push((
        "frame_forward_kinematics",
        bench(
            |k| {
                black_box(frame_forward_kinematics(&model, &mut data, &qs[k], frame));
            },
            n_rep,
        ),
    ));
    results.push((
        "rnea",
        bench(
            |k| {
                black_box(rnea(&model, &mut data, &qs[k], &vs[k], &as_[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "nonlinear_effects",
        bench(
            |k| {
                black_box(nonlinear_effects(&model, &mut data, &qs[k], &vs[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "gravity",
        bench(
            |k| {
                black_box(gravity(&model, &mut data, &qs[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "crba",
        bench(
            |k| {
                black_box(crba(&model, &mut data, &qs[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "coriolis_matrix",
        bench(
            |k| {
                black_box(coriolis_matrix(&model, &mut data, &qs[k], &vs[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "aba",
        bench(
            |k| {
                black_box(aba(&model, &mut data, &qs[k], &vs[k], &ts[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "minverse",
        bench(
            |k| {
                black_box(minverse(&model, &mut data, &qs[k]));
            },
            n_rep,
        ),
    ));
    results.push((
        "frame_jacobian_lwa",
        bench(
            |k| {
                frame_jacobian(
                    &model,
                    &mut data,
                    &qs[k],
                    frame,
                    ReferenceFrame::LocalWorldAligned,
                    &mut jac,
                );
                black_box(&jac);
            },
            n_rep,
        ),
    ));
    println!(
        "{{\"source\": {:?}, \"dof\": {dof}, \"n_rep\": {n_rep}, \"timings_us\": {{",
        source
    );
    for (i, (name, (mn, med, mx))) in results.iter().enumerate() {
        let sep = if i + 1 < results.len() { "," } else { "" };
        println!("  \"{name}\": {{\"min\": {mn:.4}, \"median\": {med:.4}, \"max\": {mx:.4}}}{sep}");
    }
    println!("}}}}");
}
