//! Repeated planning on the paper's scene for profilers:
//! `cargo run --release -p ftarm-plan --example profile_plan -- iastar 50`.

use ftarm_plan::planners::astar::plan;
use ftarm_plan::{AStarOptions, CollisionWorld, Scene, Variant, WorldOptions};
use std::sync::Arc;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let variant = match args.get(1).map(String::as_str) {
        Some("astar") => Variant::Plain,
        _ => Variant::Improved,
    };
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20);
    let scene = Scene::builtin("seed3boxes").unwrap();
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let world = CollisionWorld::new(model, &scene.obstacles, &WorldOptions::default()).unwrap();
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    let mut times = Vec::new();
    for _ in 0..n {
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
        times.push(r.planning_time * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let r = plan(
        &world,
        &scene,
        &start,
        &goal,
        variant,
        &AStarOptions::default(),
    )
    .unwrap();
    let mut cd = ftarm_plan::CollisionData::new(&world);
    let t = std::time::Instant::now();
    let sm = ftarm_plan::smooth(
        &world,
        &mut cd,
        &r.path,
        &ftarm_plan::SmoothOptions::default(),
    );
    let ts = t.elapsed().as_secs_f64() * 1e3;
    let opts = ftarm_plan::RetimeOptions {
        velocity_limits: vec![3.15; 6],
        acceleration_limits: vec![5.0; 6],
        dt: 1e-3,
        ds: 0.002,
    };
    let t = std::time::Instant::now();
    let traj = ftarm_plan::retime(&sm, &opts).unwrap();
    println!(
        "smoothing {ts:.3} ms ({} pieces, {} corners kept, length {:.3}, max curvature {:.2}); retime {:.3} ms -> {:.3} s",
        sm.pieces.len(),
        sm.corners_kept,
        sm.length(),
        sm.max_curvature(),
        t.elapsed().as_secs_f64() * 1e3,
        traj.duration()
    );
    println!(
        "{variant:?}: median {:.3} ms over {n}; {} expansions, {} waypoints, cost {:.4}",
        times[n / 2],
        r.nodes_expanded,
        r.path.len(),
        r.cost
    );
}
