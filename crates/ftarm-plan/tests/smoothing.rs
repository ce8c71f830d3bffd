//! Bezier smoothing and time parameterisation of planned paths on the paper's scene.

mod common;
use common::*;
use ftarm_plan::planners::astar::plan;
use ftarm_plan::{
    AStarOptions, CollisionData, RetimeOptions, Scene, SmoothOptions, Variant, retime, smooth,
};

fn planned(variant: Variant) -> (ftarm_plan::CollisionWorld, Vec<Vec<f64>>) {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let r = plan(&w, &scene, &START, &GOAL, variant, &AStarOptions::default()).unwrap();
    assert!(r.success());
    (w, r.path)
}

#[test]
fn smoothed_paths_stay_collision_free_and_get_shorter() {
    for variant in [Variant::Improved, Variant::Plain] {
        let (w, path) = planned(variant);
        let mut cd = CollisionData::new(&w);
        let smoothed = smooth(&w, &mut cd, &path, &SmoothOptions::default());
        let corners = path.len() - 2;
        let blends = smoothed
            .pieces
            .iter()
            .filter(|p| matches!(p, ftarm_plan::smoothing::Piece::Blend(_)))
            .count();
        assert!(blends > 0, "{variant:?}: no corner was blended");
        assert!(blends + smoothed.corners_kept <= corners);
        let samples = smoothed.sample(0.005, "step").unwrap();
        for p in &samples {
            assert!(
                !cd.in_collision(&w, &p.q),
                "{variant:?}: smoothed path collides at s = {}",
                p.s
            );
        }
        assert_eq!(samples.first().unwrap().q, START.to_vec());
        let last = &samples.last().unwrap().q;
        assert!(last.iter().zip(&GOAL).all(|(a, b)| (a - b).abs() < 1e-12));
        let original = ftarm_plan::planners::joint_length(&path);
        assert!(
            samples.last().unwrap().s < original,
            "{} vs {original}",
            samples.last().unwrap().s
        );
        // Tangents are continuous through every blend: consecutive samples turn gradually.
        if smoothed.corners_kept == 0 {
            let k = smoothed.max_curvature();
            assert!(k.is_finite() && k > 0.0);
            for w2 in samples.windows(2) {
                let turn: f64 = w2[0]
                    .dq
                    .iter()
                    .zip(&w2[1].dq)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    turn <= k * (w2[1].s - w2[0].s) * 1.5 + 1e-9,
                    "tangent jumps by {turn}"
                );
            }
        }
    }
}

#[test]
fn retimed_trajectories_respect_the_limits_and_follow_the_path() {
    let (w, path) = planned(Variant::Plain);
    let mut cd = CollisionData::new(&w);
    let smoothed = smooth(&w, &mut cd, &path, &SmoothOptions::default());
    let v = vec![3.15, 3.15, 3.15, 3.2, 3.2, 3.2];
    let a = vec![5.0; 6];
    let o = RetimeOptions {
        velocity_limits: v.clone(),
        acceleration_limits: a.clone(),
        dt: 1e-3,
        ds: 0.002,
    };
    let traj = retime(&smoothed, &o).unwrap();
    let n = traj.t.len();
    assert!(n > 100);
    assert!(
        traj.q[0]
            .iter()
            .zip(&START)
            .all(|(x, y)| (x - y).abs() < 1e-12)
    );
    assert_eq!(traj.q[n - 1], GOAL.to_vec());
    assert!(
        traj.qd[0]
            .iter()
            .chain(&traj.qd[n - 1])
            .all(|x| x.abs() < 1e-9),
        "not at rest at the ends"
    );
    for k in 0..n {
        for j in 0..6 {
            assert!(
                traj.qd[k][j].abs() <= v[j] * (1.0 + 1e-9),
                "qd[{k}][{j}] = {}",
                traj.qd[k][j]
            );
            assert!(
                traj.qdd[k][j].abs() <= a[j] * (1.0 + 1e-6),
                "qdd[{k}][{j}] = {}",
                traj.qdd[k][j]
            );
        }
    }
    // The velocities integrate to the positions (trapezoid rule), and some joint reaches a
    // limit somewhere (the profile is not needlessly slow).
    for k in 1..n {
        let dt = traj.t[k] - traj.t[k - 1];
        for j in 0..6 {
            let predicted = traj.q[k - 1][j] + 0.5 * dt * (traj.qd[k - 1][j] + traj.qd[k][j]);
            assert!((predicted - traj.q[k][j]).abs() < 2e-4, "k {k} joint {j}");
        }
    }
    let peak_v = (0..n)
        .flat_map(|k| (0..6).map(move |j| (k, j)))
        .map(|(k, j)| traj.qd[k][j].abs() / v[j])
        .fold(0.0, f64::max);
    let peak_a = (0..n)
        .flat_map(|k| (0..6).map(move |j| (k, j)))
        .map(|(k, j)| traj.qdd[k][j].abs() / a[j])
        .fold(0.0, f64::max);
    // Time-optimal: a joint's whole acceleration limit is used somewhere, not half of it.
    assert!(
        peak_a > 0.95,
        "peak velocity share {peak_v}, acceleration share {peak_a}"
    );
    // Every sample of the trajectory is collision-free.
    for q in traj.q.iter().step_by(5) {
        assert!(!cd.in_collision(&w, q));
    }
    // Bad limits are errors naming the field.
    let bad = RetimeOptions {
        acceleration_limits: vec![5.0, 5.0, -1.0, 5.0, 5.0, 5.0],
        ..o.clone()
    };
    let e = retime(&smoothed, &bad).unwrap_err().to_string();
    assert!(e.contains("acceleration_limits[2]"), "{e}");
}

/// Rest to rest along a straight line, the slowest joint moving `dist` at limits v and a:
/// a trapezoid (dist / v + v / a) where it reaches v, else a triangle (2 sqrt(dist / a)).
fn bang_bang(dist: f64, v: f64, a: f64) -> f64 {
    if dist >= v * v / a {
        dist / v + v / a
    } else {
        2.0 * (dist / a).sqrt()
    }
}

#[test]
fn a_straight_line_is_retimed_in_the_bang_bang_time() {
    let o = RetimeOptions {
        velocity_limits: vec![1.0, 2.0, 3.0],
        acceleration_limits: vec![2.0, 1.0, 4.0],
        dt: 1e-3,
        ds: 0.002,
    };
    // Each joint in turn is the one that limits: time = max_j bang_bang(|dq_j|, v_j, a_j) as
    // the joints move in proportion (trapezoids reaching the limit and triangles that do not).
    for (a, b) in [
        (vec![0.0, 0.0, 0.0], vec![1.5, 0.3, -0.2]),
        (vec![0.0, 0.0, 0.0], vec![0.1, 2.5, 0.4]),
        (vec![0.2, -0.1, 0.0], vec![0.3, 0.0, 0.3]),
        (vec![0.0, 0.0, 0.0], vec![0.2, 0.1, 6.0]),
    ] {
        let line = ftarm_plan::SmoothPath::polyline(&[a.clone(), b.clone()]);
        let traj = retime(&line, &o).unwrap();
        let l: f64 = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        // Along the path, s-limits are v_j / |u_j| and a_j / |u_j|.
        let expected = (0..3)
            .filter(|&j| b[j] != a[j])
            .map(|j| {
                let u = (b[j] - a[j]).abs() / l;
                bang_bang(l, o.velocity_limits[j] / u, o.acceleration_limits[j] / u)
            })
            .fold(0.0, f64::max);
        assert!(
            (traj.duration() - expected).abs() <= o.dt + 1e-3 * expected,
            "{a:?} -> {b:?}: {} s, bang-bang {expected} s",
            traj.duration()
        );
    }
}

#[test]
fn a_path_that_does_not_move_samples_and_retimes_without_nan() {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let mut cd = CollisionData::new(&w);
    let still = vec![START.to_vec(), START.to_vec()];
    let smoothed = smooth(&w, &mut cd, &still, &SmoothOptions::default());
    let samples = smoothed.sample(0.01, "step").unwrap();
    assert_eq!(samples.len(), 1);
    assert_eq!(samples[0].q, START.to_vec());
    let o = RetimeOptions {
        velocity_limits: vec![3.0; 6],
        acceleration_limits: vec![5.0; 6],
        dt: 1e-3,
        ds: 0.002,
    };
    let traj = retime(&smoothed, &o).unwrap();
    assert_eq!(traj.q, vec![START.to_vec()]);
    assert!(traj.qd.iter().chain(&traj.qdd).flatten().all(|x| *x == 0.0));
}

#[test]
fn workspace_smoothing_blends_the_tool_path_and_stays_certified() {
    use ftarm_plan::planners::metrics::menger_curvature;
    use ftarm_plan::planners::workspace::{WorkspaceOptions, plan as grid};
    use ftarm_plan::{EdgeMode, ToolSmoothOptions, Variant, smooth_tool_path};
    let scene = ftarm_plan::Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let r = grid(
        &w,
        &scene,
        &START,
        &GOAL,
        Variant::Plain,
        &WorkspaceOptions::default(),
    )
    .unwrap();
    assert!(r.success());
    let mut cd = CollisionData::new(&w);
    let o = ToolSmoothOptions::default();
    let sm = smooth_tool_path(&w, &mut cd, &r.path, &o).unwrap();
    assert!(sm.success, "{}", sm.reason);
    assert!(sm.blends > 0);
    assert_eq!(sm.q.first().unwrap(), &START.to_vec());
    assert_eq!(sm.q.last().unwrap(), &GOAL.to_vec());
    for (k, e) in sm.q.windows(2).enumerate() {
        assert!(
            cd.check_edge(&w, &e[0], &e[1], EdgeMode::Certified).free,
            "segment {k}"
        );
    }
    // The tool points are the arm's, and follow the blended curve.
    let mut data = ftarm_model::Data::new(&w.model);
    let tool = w.model.default_frame();
    for (q, x) in sm.q.iter().zip(&sm.x) {
        let p = ftarm_model::frame_forward_kinematics(&w.model, &mut data, q, tool).translation;
        assert!((p - x).norm() < 1e-6);
    }
    // Blended corners bend less sharply than the grid's (curvature through 5 mm samples).
    let kappa = |xs: &[nalgebra::Vector3<f64>]| {
        xs.windows(3)
            .map(|t| menger_curvature(&t[0], &t[1], &t[2]))
            .fold(0.0, f64::max)
    };
    let grid_tool: Vec<nalgebra::Vector3<f64>> = {
        let dense = ftarm_plan::planners::metrics::densify(&r.path, 0.002, "step").unwrap();
        dense
            .iter()
            .map(|q| {
                ftarm_model::frame_forward_kinematics(&w.model, &mut data, q, tool).translation
            })
            .collect()
    };
    let interior = &sm.x[..sm.x.len() - 1];
    assert!(
        kappa(interior) < 0.5 * kappa(&grid_tool),
        "{} vs {}",
        kappa(interior),
        kappa(&grid_tool)
    );
    let spacing_ok = interior
        .windows(2)
        .all(|p| (p[1] - p[0]).norm() <= o.spacing + 1e-9);
    assert!(spacing_ok);
}

#[test]
fn steps_too_fine_for_the_limits_are_errors_before_any_allocation() {
    let (w, path) = planned(Variant::Improved);
    let mut cd = CollisionData::new(&w);
    let smoothed = smooth(&w, &mut cd, &path, &SmoothOptions::default());
    let e = smoothed.sample(1e-12, "step").unwrap_err().to_string();
    assert!(
        e.starts_with("step: 1e-12 would need") && e.contains("samples"),
        "{e}"
    );
    assert!(smoothed.sample(0.0, "step").is_err());
    let e = ftarm_plan::planners::metrics::densify(&path, 1e-12, "step")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("step: "), "{e}");
    let options = |dt: f64, scale: f64| RetimeOptions {
        velocity_limits: vec![3.0 * scale; 6],
        acceleration_limits: vec![6.0 * scale; 6],
        dt,
        ds: 0.002,
    };
    for (dt, scale) in [(1e-9, 1.0), (1e-3, 1e-9)] {
        let e = retime(&smoothed, &options(dt, scale))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("dt: the trajectory lasts"), "{e}");
    }
    assert!(retime(&smoothed, &options(1e-3, 1.0)).is_ok());
    // A sampled edge finer than the finest resolution is refused by its planner.
    let o = AStarOptions {
        edge_mode: ftarm_plan::EdgeMode::Sampled { resolution: 1e-9 },
        ..AStarOptions::default()
    };
    let scene = Scene::builtin("seed3boxes").unwrap();
    let e = plan(&w, &scene, &START, &GOAL, Variant::Improved, &o)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("edge_mode: a sampled edge check"), "{e}");
}

#[test]
fn a_path_that_never_moves_keeps_its_configuration() {
    let (w, _) = planned(Variant::Improved);
    let mut cd = CollisionData::new(&w);
    for path in [vec![START.to_vec()], vec![START.to_vec(); 3]] {
        let smoothed = smooth(&w, &mut cd, &path, &SmoothOptions::default());
        let samples = smoothed.sample(0.01, "step").unwrap();
        assert_eq!(samples.len(), 1);
        assert_eq!(samples[0].q, START.to_vec());
    }
}
