//! Planners on the paper's three-box scene with the built-in UR5 (the scene's start and goal).

use criterion::{Criterion, criterion_group, criterion_main};
use ftarm_plan::planners::annealing::{AnnealingOptions, plan as annealing};
use ftarm_plan::planners::astar::plan;
use ftarm_plan::planners::rrt::{RrtOptions, Sampler, plan as rrt};
use ftarm_plan::planners::teb::{TebOptions, plan as teb};
use ftarm_plan::planners::workspace::{WorkspaceOptions, plan as grid};
use ftarm_plan::{
    AStarOptions, CollisionData, CollisionWorld, Scene, SmoothOptions, Variant, WorldOptions,
    smooth,
};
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
                assert!(r.success());
                black_box(r)
            })
        });
    }
    // The figure: the improved A* plan and its Bezier smoothing, end to end.
    group.bench_function("iastar_and_smoothing", |b| {
        let mut cd = CollisionData::new(&world);
        b.iter(|| {
            let r = plan(
                &world,
                &scene,
                &start,
                &goal,
                Variant::Improved,
                &AStarOptions::default(),
            )
            .unwrap();
            assert!(r.success());
            black_box(smooth(&world, &mut cd, &r.path, &SmoothOptions::default()))
        })
    });
    for (name, sampler) in [("rrt", Sampler::Rrt), ("rrtconnect", Sampler::RrtConnect)] {
        let mut seed = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                // RRT fails on a few seeds within its time limit (1 s here): timed all the same.
                let o = RrtOptions {
                    seed,
                    time_limit: 1.0,
                    ..RrtOptions::default()
                };
                black_box(rrt(&world, &start, &goal, sampler, &o).unwrap())
            })
        });
    }
    group.bench_function("iastar_workspace_grid", |b| {
        let o = WorkspaceOptions::default();
        b.iter(|| {
            let r = grid(&world, &scene, &start, &goal, Variant::Improved, &o).unwrap();
            assert!(r.success());
            black_box(r)
        })
    });
    let mut sa_seed = 0;
    group.bench_function("sa", |b| {
        b.iter(|| {
            sa_seed += 1;
            let o = AnnealingOptions {
                seed: sa_seed,
                ..AnnealingOptions::default()
            };
            black_box(annealing(&world, &start, &goal, &o).unwrap())
        })
    });
    group.bench_function("teb", |b| {
        let o = TebOptions::default();
        b.iter(|| {
            let r = teb(&world, &start, &goal, &o).unwrap();
            assert!(r.success());
            black_box(r)
        })
    });
    group.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
