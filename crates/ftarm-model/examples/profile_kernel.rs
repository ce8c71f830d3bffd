//! Runs one kernel in a loop for profiling (perf record / valgrind; under valgrind 3.19 set
//! FTARM_PORTABLE=1, which it needs for the AVX2 kernels):
//!     cargo run --release -p ftarm-model --example profile_kernel -- crba 2000000

use ftarm_model::*;
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("crba");
    let n: usize = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let model = builtin("ur5").unwrap();
    let mut data = Data::new(&model);
    let q: Vec<Vec<f64>> = (0..256)
        .map(|k| {
            (0..6)
                .map(|j| ((k * 7 + j * 3) as f64 * 0.37).sin() * 2.0)
                .collect()
        })
        .collect();
    for i in 0..n {
        let qi = &q[i & 255];
        match which {
            "crba" => black_box(crba(&model, &mut data, qi)[(0, 0)]),
            "fk" => black_box(frame_forward_kinematics(&model, &mut data, qi, 20).translation[0]),
            "aba" => black_box(aba(&model, &mut data, qi, qi, qi)[0]),
            "minverse" => black_box(minverse(&model, &mut data, qi)[(0, 0)]),
            "coriolis" => black_box(coriolis_matrix(&model, &mut data, qi, qi)[(0, 0)]),
            other => panic!("unknown kernel {other}"),
        };
    }
}
