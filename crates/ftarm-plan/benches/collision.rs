//! Whole-arm collision checks on the paper's three-box scene: the built-in UR5 (primitives)
//! and, when FTARM_UR5_URDF names example-robot-data's ur5_robot.urdf (with
//! FTARM_PACKAGE_DIR its package root), the UR5's meshes as convex hulls.

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_plan::{CollisionData, CollisionWorld, EdgeMode, WorldOptions};
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::sync::Arc;

const START: [f64; 6] = [-1.2, -1.2, 1.5, -1.87, -1.57, 0.0];
const GOAL: [f64; 6] = [1.2, -1.2, 1.5, -1.87, -1.57, 0.0];

fn configs(n: usize) -> Vec<[f64; 6]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.random_range(-3.0..3.0)))
        .collect()
}

fn bench_world(c: &mut Criterion, label: &str, world: &CollisionWorld) {
    let mut cd = CollisionData::new(world);
    let qs = configs(1024);
    let mut k = 0;
    c.bench_function(&format!("{label}/in_collision"), |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            black_box(cd.in_collision(world, black_box(&qs[k])))
        })
    });
    c.bench_function(&format!("{label}/clearance"), |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            black_box(cd.clearance(world, black_box(&qs[k])))
        })
    });
    // A free edge of 0.1 rad per joint near the start, and the straight start-goal line.
    let near: Vec<f64> = START.iter().map(|x| x + 0.1).collect();
    c.bench_function(&format!("{label}/certified_edge_free_0.1rad"), |b| {
        b.iter(|| black_box(cd.check_edge(world, &START, &near, EdgeMode::Certified)))
    });
    c.bench_function(&format!("{label}/certified_edge_start_goal"), |b| {
        b.iter(|| black_box(cd.check_edge(world, &START, &GOAL, EdgeMode::Certified)))
    });
}

fn collision(c: &mut Criterion) {
    let boxes = ftarm_plan::Scene::builtin("seed3boxes").unwrap().obstacles;
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let world = CollisionWorld::new(model, &boxes, &WorldOptions::default()).unwrap();
    bench_world(c, "ur5_primitives", &world);
    if let Ok(urdf) = std::env::var("FTARM_UR5_URDF") {
        let dirs: Vec<std::path::PathBuf> = std::env::var("FTARM_PACKAGE_DIR")
            .map(|d| vec![d.into()])
            .unwrap_or_default();
        let model = ftarm_model::model_from_urdf_file(std::path::Path::new(&urdf), &dirs).unwrap();
        let world = CollisionWorld::new(Arc::new(model), &boxes, &WorldOptions::default()).unwrap();
        bench_world(c, "ur5_meshes", &world);
    }
}

criterion_group!(benches, collision);
criterion_main!(benches);
