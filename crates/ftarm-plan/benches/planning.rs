//! Planners on the paper's three-box scene with the built-in UR5 (the scene's start and goal).

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_plan::planners::astar::plan;
use ftarm_plan::{AStarOptions, CollisionWorld, Scene, Variant, WorldOptions};
use std::hint::black_box;
use std::sync::Arc;

fn planning(c: &mut Criterion) {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let world =
        CollisionWorld::new(model.clone(), &scene.obstacles, &WorldOptions::default()).unwrap();
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    let mut group = c.benchmark_group("seed3boxes");
    group.sample_size(30);
    group.bench_function("world_build", |b| {
        b.iter(|| {
            black_box(
                CollisionWorld::new(model.clone(), &scene.obstacles, &WorldOptions::default())
                    .unwrap(),
            )
        })
    });
    for (name, variant) in [("iastar", Variant::Improved), ("astar", Variant::Plain)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let r = plan(
                    &world,
                    &scene,
                    &start,
                    &goal,
                    variant,
                    &AStarOptions::default(),
                )
                .unwrap();
                assert!(r.success);
                black_box(r)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
