//! A loop of one collision query for profilers (perf, callgrind):
//! `cargo run --release -p ftarm-plan --example profile_collision -- in_collision 200000`.
//! With FTARM_UR5_URDF (and FTARM_PACKAGE_DIR, its package root) set, that URDF's arm, as in
//! the collision bench.

use ftarm_plan::{CollisionData, CollisionWorld, EdgeMode, WorldOptions};
use rand::{Rng, SeedableRng};
use std::sync::Arc;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("in_collision");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let boxes = ftarm_plan::Scene::builtin("seed3boxes").unwrap().obstacles;
    let model = Arc::new(match std::env::var("FTARM_UR5_URDF") {
        Ok(urdf) => {
            let dirs: Vec<std::path::PathBuf> = std::env::var("FTARM_PACKAGE_DIR")
                .map(|d| vec![d.into()])
                .unwrap_or_default();
            ftarm_model::model_from_urdf_file(std::path::Path::new(&urdf), &dirs).unwrap()
        }
        Err(_) => ftarm_model::builtin("ur5").unwrap(),
    });
    let t = std::time::Instant::now();
    let world = CollisionWorld::new(model, &boxes, &WorldOptions::default()).unwrap();
    println!(
        "world built in {:.1} ms: {} pairs checked, {} proven never to collide",
        t.elapsed().as_secs_f64() * 1e3,
        world.pairs.len(),
        world.never_colliding.len()
    );
    let mut cd = CollisionData::new(&world);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let qs: Vec<[f64; 6]> = (0..1024)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect();
    let start = [-1.2, -1.2, 1.5, -1.87, -1.57, 0.0];
    let near: Vec<f64> = start.iter().map(|x| x + 0.1).collect();
    let mut count = 0usize;
    let t = std::time::Instant::now();
    for k in 0..n {
        let q = &qs[k & 1023];
        count += match what {
            "clearance" => (cd.clearance(&world, q).distance > 0.0) as usize,
            "edge" => {
                cd.check_edge(&world, &start, &near, EdgeMode::Certified)
                    .evaluations
            }
            _ => cd.in_collision(&world, q) as usize,
        };
    }
    println!(
        "{what}: {:.3} us/call ({count})",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}
