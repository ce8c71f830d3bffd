//! The lattice A* planners on the paper's three-box scene.

mod common;
use common::*;
use ftarm_plan::planners::astar::plan;
use ftarm_plan::{AStarOptions, CollisionData, EdgeMode, PlanStatus, Planner, Scene, Variant};

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

fn assert_collision_free(w: &ftarm_plan::CollisionWorld, path: &[Vec<f64>]) {
    let mut cd = CollisionData::new(w);
    for e in path.windows(2) {
        // Independent re-check: dense samples at 0.005 rad.
        let span = e[0]
            .iter()
            .zip(&e[1])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let n = (span / 0.005).ceil() as usize + 1;
        for k in 0..=n {
            assert!(!cd.in_collision(w, &lerp(&e[0], &e[1], k as f64 / n as f64)));
        }
    }
}

#[test]
fn improved_and_plain_astar_solve_the_papers_scene() {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    for variant in [Variant::Improved, Variant::Plain] {
        let r = plan(&w, &scene, &START, &GOAL, variant, &AStarOptions::default()).unwrap();
        assert!(r.success(), "{variant:?}: {}", r.reason);
        assert_eq!(r.path.first().unwrap(), &START.to_vec());
        assert_eq!(r.path.last().unwrap(), &GOAL.to_vec());
        assert_collision_free(&w, &r.path);
        eprintln!(
            "{variant:?}: {} waypoints, {:.3} rad, {} expansions, {:.1} ms",
            r.path.len(),
            ftarm_plan::planners::joint_length(&r.path),
            r.nodes_expanded,
            r.planning_time * 1e3
        );
    }
}

#[test]
fn shortcuts_shorten_the_lattice_path() {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    // Plain shortcuts alone (partial shortcuts split the path again).
    let mut opts = AStarOptions {
        weights: [1.0, 0.0, 0.0],
        partial_shortcuts: 0,
        ..AStarOptions::default()
    };
    let with = plan(&w, &scene, &START, &GOAL, Variant::Improved, &opts).unwrap();
    opts.shortcut = false;
    let without = plan(&w, &scene, &START, &GOAL, Variant::Improved, &opts).unwrap();
    let (a, b) = (
        ftarm_plan::planners::joint_length(&with.path),
        ftarm_plan::planners::joint_length(&without.path),
    );
    assert!(a < b, "{a} vs {b}");
    assert!(with.path.len() < without.path.len());
    assert_collision_free(&w, &with.path);
}

#[test]
fn bad_requests_are_errors_naming_the_problem() {
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let o = AStarOptions::default();
    let bad_weights = AStarOptions {
        weights: [0.5, 0.5, 0.5],
        ..o.clone()
    };
    let e = plan(&w, &scene, &START, &GOAL, Variant::Improved, &bad_weights)
        .unwrap_err()
        .to_string();
    assert!(e.contains("weights") && e.contains("Eq. 1"), "{e}");
    // A start in collision or a goal beyond the limits: a status naming the pair or the
    // joint, not an error.
    let mut inside = START;
    inside[0] = 0.0; // the forearm lies in the large box
    let r = plan(&w, &scene, &inside, &GOAL, Variant::Improved, &o).unwrap();
    assert_eq!(r.status, PlanStatus::InvalidStart);
    assert!(
        r.reason.contains("start") && r.reason.contains("box_"),
        "{}",
        r.reason
    );
    let mut beyond = GOAL;
    beyond[2] = 7.0;
    let r = plan(&w, &scene, &START, &beyond, Variant::Improved, &o).unwrap();
    assert_eq!(r.status, PlanStatus::InvalidGoal);
    assert!(
        r.reason.contains("goal") && r.reason.contains("elbow_joint"),
        "{}",
        r.reason
    );
    // A wrong length stays an error.
    assert!(plan(&w, &scene, &START[..5], &GOAL, Variant::Improved, &o).is_err());
    // No path within the budget: a result saying so, not an error or a hang.
    let tiny = AStarOptions {
        max_expansions: 5,
        ..o.clone()
    };
    let r = plan(&w, &scene, &START, &GOAL, Variant::Plain, &tiny).unwrap();
    assert_eq!(r.status, PlanStatus::ExpansionLimit);
    assert!(!r.success() && r.reason.contains("max_expansions"));
    let _ = EdgeMode::Certified;
}

#[test]
fn metrics_of_the_planned_paths() {
    use ftarm_plan::planners::metrics::{densify, path_metrics};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let r = plan(
        &w,
        &scene,
        &START,
        &GOAL,
        Variant::Improved,
        &AStarOptions::default(),
    )
    .unwrap();
    let dense = densify(&r.path, 0.01, "step").unwrap();
    assert_eq!(dense.first().unwrap(), &START.to_vec());
    assert_eq!(dense.last().unwrap(), &GOAL.to_vec());
    let m = path_metrics(&w, &scene, &dense, 0.0).unwrap();
    assert_eq!(m.samples, dense.len());
    assert!(
        m.min_clearance > 0.0 && m.min_clearance < 0.5,
        "{}",
        m.min_clearance
    );
    assert!((0.0..=1.0).contains(&m.motion_performance));
    assert!(m.tool_length > 0.5 && m.max_dose_rate == 0.0);
    // A path hugging the boxes scores lower MP than one that does not: the straight line
    // between two free configurations far from the boxes meets every condition.
    let far = densify(
        &[
            vec![-2.5, -1.2, 1.5, -1.87, -1.57, 0.0],
            vec![-2.0, -1.2, 1.5, -1.87, -1.57, 0.0],
        ],
        0.01,
        "step",
    )
    .unwrap();
    let mf = path_metrics(&w, &scene, &far, 0.0).unwrap();
    assert!(
        mf.min_clearance >= 0.05 && mf.motion_performance == 1.0,
        "{mf:?}"
    );
}

#[test]
fn rrt_and_rrt_connect_find_collision_free_paths_deterministically() {
    use ftarm_plan::planners::rrt::{RrtOptions, Sampler, plan as rrt};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    for sampler in [Sampler::RrtConnect, Sampler::Rrt] {
        let mut lengths = Vec::new();
        for seed in 0..3 {
            let o = RrtOptions {
                seed,
                ..RrtOptions::default()
            };
            let r = rrt(&w, &START, &GOAL, sampler, &o).unwrap();
            assert!(r.success(), "{sampler:?} seed {seed}: {}", r.reason);
            assert_eq!(r.path.first().unwrap(), &START.to_vec());
            assert_eq!(r.path.last().unwrap(), &GOAL.to_vec());
            assert_collision_free(&w, &r.path);
            for e in r.path.windows(2) {
                assert!(ftarm_plan::planners::joint_length(e) <= o.range + 1e-9);
            }
            // The same seed, the same path.
            let again = rrt(&w, &START, &GOAL, sampler, &o).unwrap();
            assert_eq!(again.path, r.path);
            lengths.push(ftarm_plan::planners::joint_length(&r.path));
        }
        assert!(
            lengths.windows(2).any(|l| l[0] != l[1]),
            "{sampler:?}: seeds gave identical paths"
        );
    }
}

#[test]
fn simulated_annealing_finds_a_certified_path_deterministically() {
    use ftarm_plan::planners::annealing::{AnnealingOptions, plan as anneal};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let mut solved = 0;
    for seed in 0..4 {
        // No time limit in effect: a run cut by the clock is not reproducible (debug builds
        // are slow).
        let o = AnnealingOptions {
            seed,
            iterations: 2500,
            time_limit: 1e6,
            ..AnnealingOptions::default()
        };
        let r = anneal(&w, &START, &GOAL, &o).unwrap();
        let again = anneal(&w, &START, &GOAL, &o).unwrap();
        assert_eq!(r.path, again.path, "seed {seed} is not reproducible");
        if r.success() {
            solved += 1;
            assert_eq!(r.path.len(), o.waypoints + 2);
            assert_eq!(r.path.first().unwrap(), &START.to_vec());
            assert_eq!(r.path.last().unwrap(), &GOAL.to_vec());
            assert_collision_free(&w, &r.path);
        } else {
            assert!(!r.reason.is_empty());
            eprintln!("seed {seed}: {}", r.reason);
        }
    }
    assert!(solved >= 3, "SA solved {solved} of 4 seeds");
}

#[test]
fn an_edge_blocked_between_free_lattice_nodes_is_found_and_planned_around() {
    // Lattice step 0.4 rad: nodes at pan -0.4, 0 and 0.4 are free, but a 2 mm plate stands
    // across the forearm's way at pan 0.2, between two of them. The search finds the straight
    // pan-only path first; its edge check fails and the search runs again without that edge.
    use ftarm_model::spatial::Se3;
    use ftarm_plan::{CollisionWorld, Obstacle, ShapeSpec, WorldOptions};
    use nalgebra::Vector3;
    use std::sync::Arc;
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let arm = [0.0, -1.0, 1.0, -1.5, -1.57, 0.0];
    let bare = CollisionWorld::new(model.clone(), &[], &WorldOptions::default()).unwrap();
    let k = bare
        .objects
        .iter()
        .position(|o| o.owner == "forearm_link")
        .unwrap();
    let mut data = ftarm_model::Data::new(&bare.model);
    ftarm_model::forward_kinematics(&bare.model, &mut data, &arm);
    let centre = data.o_m_i[bare.objects[k].joint]
        .compose(&bare.objects[k].local)
        .translation;
    let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.2).into_inner();
    let plate = Obstacle {
        name: "plate".into(),
        shape: ShapeSpec::Box {
            half_extents: [0.05, 0.001, 0.05],
        },
        pose: Se3::new(rz, rz * centre),
        attenuation: None,
    };
    let scene = Scene {
        obstacles: vec![plate],
        ..Scene::default()
    };
    let w = CollisionWorld::new(model, &scene.obstacles, &WorldOptions::default()).unwrap();
    let (mut qa, mut qb) = (arm, arm);
    qa[0] = -0.4;
    qb[0] = 0.4;
    let mut cd = CollisionData::new(&w);
    let mut mid = arm;
    mid[0] = 0.0;
    assert!(
        !cd.in_collision(&w, &mid),
        "the lattice node at pan 0 is free"
    );
    assert!(!cd.check_edge(&w, &mid, &qb, EdgeMode::Certified).free);
    for variant in [Variant::Improved, Variant::Plain] {
        let opts = AStarOptions {
            resolution: 0.4,
            ..AStarOptions::default()
        };
        let r = plan(&w, &scene, &qa, &qb, variant, &opts).unwrap();
        assert!(r.success(), "{variant:?}: {}", r.reason);
        for e in r.path.windows(2) {
            assert!(cd.check_edge(&w, &e[0], &e[1], EdgeMode::Certified).free);
        }
        assert_collision_free(&w, &r.path);
        // Around the plate: some joint other than the pan moves.
        assert!(
            r.path
                .iter()
                .any(|q| (1..6).any(|j| (q[j] - arm[j]).abs() > 1e-9)),
            "{variant:?}: {:?}",
            r.path
        );
    }
}

#[test]
fn teb_finds_a_certified_timed_band_deterministically() {
    use ftarm_plan::planners::teb::{TebOptions, plan as teb};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let o = TebOptions {
        time_limit: 60.0,
        ..TebOptions::default()
    };
    let r = teb(&w, &START, &GOAL, &o).unwrap();
    eprintln!(
        "teb: {} ({}), {} evaluations, {:.1} ms, {:.3} rad",
        r.success(),
        r.reason,
        r.nodes_expanded,
        r.planning_time * 1e3,
        ftarm_plan::planners::joint_length(&r.path)
    );
    assert!(r.success(), "{}", r.reason);
    assert_eq!(r.path.len(), o.poses + 2);
    assert_eq!(r.times.len(), r.path.len());
    assert!(r.times.windows(2).all(|t| t[1] > t[0]));
    assert_collision_free(&w, &r.path);
    let mut cd = CollisionData::new(&w);
    for e in r.path.windows(2) {
        assert!(cd.check_edge(&w, &e[0], &e[1], EdgeMode::Certified).free);
    }
    // Within the velocity limits between stamps (a little slack: penalties, not constraints).
    let vmax: Vec<f64> = w.model.limits[1..].iter().map(|l| l.velocity).collect();
    for (e, t) in r.path.windows(2).zip(r.times.windows(2)) {
        for j in 0..6 {
            assert!((e[1][j] - e[0][j]).abs() / (t[1] - t[0]) <= vmax[j] * 1.05);
        }
    }
    let again = teb(&w, &START, &GOAL, &o).unwrap();
    assert_eq!(again.path, r.path);
    assert_eq!(again.times, r.times);
    // Later bands pass through seeded random configurations: another seed, another band.
    let other = teb(
        &w,
        &START,
        &GOAL,
        &TebOptions {
            seed: 1,
            ..o.clone()
        },
    )
    .unwrap();
    assert!(other.success(), "{}", other.reason);
    assert_ne!(other.path, r.path);
    // One band, no second try: the straight line settles in the boxes.
    let once = teb(
        &w,
        &START,
        &GOAL,
        &TebOptions {
            attempts: 1,
            ..o.clone()
        },
    )
    .unwrap();
    assert!(
        !once.success() && once.reason.contains("collides"),
        "{}",
        once.reason
    );
    for (bad, field) in [
        (
            TebOptions {
                min_clearance: -0.01,
                ..o.clone()
            },
            "min_clearance",
        ),
        (
            TebOptions {
                velocity_limits: vec![1.0; 5],
                ..o.clone()
            },
            "velocity_limits",
        ),
        (
            TebOptions {
                acceleration_limits: vec![1.0, 1.0, 0.0, 1.0, 1.0, 1.0],
                ..o.clone()
            },
            "acceleration_limits[2]",
        ),
        (
            TebOptions {
                weight_time: f64::NAN,
                ..o.clone()
            },
            "weight_time",
        ),
    ] {
        let e = teb(&w, &START, &GOAL, &bad).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}

#[test]
fn the_workspace_grid_search_reaches_the_goal_continuously() {
    use ftarm_plan::planners::workspace::{WorkspaceOptions, plan as grid};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let o = WorkspaceOptions::default();
    let mut data = ftarm_model::Data::new(&w.model);
    let tool = w.model.default_frame();
    for variant in [Variant::Plain, Variant::Improved] {
        let r = grid(&w, &scene, &START, &GOAL, variant, &o).unwrap();
        eprintln!(
            "workspace {variant:?}: {} ({}), {} expansions, {} waypoints, {:.1} ms",
            r.success(),
            r.reason,
            r.nodes_expanded,
            r.path.len(),
            r.planning_time * 1e3
        );
        assert!(r.success(), "{variant:?}: {}", r.reason);
        assert_eq!(r.path.first().unwrap(), &START.to_vec());
        assert_eq!(r.path.last().unwrap(), &GOAL.to_vec());
        assert_collision_free(&w, &r.path);
        let mut cd = CollisionData::new(&w);
        for e in r.path.windows(2) {
            assert!(cd.check_edge(&w, &e[0], &e[1], EdgeMode::Certified).free);
        }
        if variant == Variant::Plain {
            // Grid nodes: the tool on the grid's points, joints moving little between them.
            let x0 = ftarm_model::frame_forward_kinematics(&w.model, &mut data, &START, tool)
                .translation;
            for (k, q) in r.path[1..r.path.len() - 1].iter().enumerate() {
                let x =
                    ftarm_model::frame_forward_kinematics(&w.model, &mut data, q, tool).translation;
                let cell = (x - x0) / o.resolution;
                assert!(
                    cell.iter().all(|c| (c - c.round()).abs() < 1e-3),
                    "waypoint {k} off the grid: {cell:?}"
                );
            }
            for e in r.path[..r.path.len() - 1].windows(2) {
                let step = e[0]
                    .iter()
                    .zip(&e[1])
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(step <= o.max_joint_step + 1e-12);
            }
        }
    }
    let e = grid(
        &w,
        &scene,
        &START,
        &GOAL,
        Variant::Improved,
        &WorkspaceOptions {
            resolution: 0.0,
            ..o.clone()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("resolution"), "{e}");
}

/// Every planner behind the one trait: each solves the paper's scene or says why with a
/// status, names an invalid start the same way, and answers start == goal with that point.
#[test]
fn every_planner_answers_through_the_planner_trait() {
    use ftarm_plan::planners::{annealing, astar, rrt, teb, workspace};
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let planners: Vec<Box<dyn Planner>> = vec![
        Box::new(astar::LatticeAStar {
            variant: Variant::Improved,
            options: AStarOptions::default(),
        }),
        Box::new(astar::LatticeAStar {
            variant: Variant::Plain,
            options: AStarOptions::default(),
        }),
        Box::new(workspace::WorkspaceAStar {
            variant: Variant::Improved,
            options: workspace::WorkspaceOptions::default(),
        }),
        Box::new(rrt::SamplingPlanner {
            sampler: rrt::Sampler::RrtConnect,
            options: rrt::RrtOptions::default(),
        }),
        Box::new(rrt::SamplingPlanner {
            sampler: rrt::Sampler::Rrt,
            options: rrt::RrtOptions::default(),
        }),
        Box::new(annealing::Annealing(annealing::AnnealingOptions::default())),
        Box::new(teb::Teb(teb::TebOptions::default())),
    ];
    let mut inside = START;
    inside[0] = 0.0;
    for p in &planners {
        let r = p.plan(&w, &scene, &START, &GOAL).unwrap();
        if r.success() {
            assert!(r.reason.is_empty(), "{}: {}", p.name(), r.reason);
            assert_eq!(r.path.first().unwrap().as_slice(), START.as_slice());
            assert_collision_free(&w, &r.path);
        } else {
            assert_ne!(r.status, PlanStatus::Solved);
            assert!(!r.reason.is_empty(), "{}", p.name());
        }
        let bad = p.plan(&w, &scene, &inside, &GOAL).unwrap();
        assert_eq!(bad.status, PlanStatus::InvalidStart, "{}", p.name());
        // Already at the goal: the one-point path, not a detour (the sampling planners once
        // returned a loop of about 1 rad).
        for q in [START, GOAL] {
            let there = p.plan(&w, &scene, &q, &q).unwrap();
            assert!(there.success(), "{}: {}", p.name(), there.reason);
            assert_eq!(there.path, vec![q.to_vec()], "{}", p.name());
        }
    }
}

#[test]
fn a_free_straight_edge_is_taken_or_beaten_without_a_long_search() {
    // Random pairs in the paper's scene whose straight edge the certified check passes: the
    // improved A* returns that edge outright when Eq. 1 is the length alone, and otherwise a
    // path costing no more than it (it is the bound the search must beat).
    let scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let mut cd = CollisionData::new(&w);
    let configs = random_configs(400, 71);
    let pairs: Vec<_> = configs
        .chunks(2)
        .filter(|p| {
            !cd.in_collision(&w, &p[0])
                && !cd.in_collision(&w, &p[1])
                && cd.check_edge(&w, &p[0], &p[1], EdgeMode::Certified).free
        })
        .take(6)
        .collect();
    assert_eq!(pairs.len(), 6);
    for p in pairs {
        let length = ftarm_plan::planners::joint_length(&[p[0].to_vec(), p[1].to_vec()]);
        let only_length = AStarOptions {
            weights: [1.0, 0.0, 0.0],
            ..AStarOptions::default()
        };
        let r = plan(&w, &scene, &p[0], &p[1], Variant::Improved, &only_length).unwrap();
        assert!(r.success(), "{}", r.reason);
        assert_eq!(r.path, vec![p[0].to_vec(), p[1].to_vec()]);
        assert_eq!(r.nodes_expanded, 0);
        assert!((r.cost - length).abs() < 1e-12);
        // With b and c in the cost, the search queues only what beats the edge.
        let opts = AStarOptions {
            weights: [0.6, 0.3, 0.1],
            ..AStarOptions::default()
        };
        let r = plan(&w, &scene, &p[0], &p[1], Variant::Improved, &opts).unwrap();
        assert!(r.success(), "{}", r.reason);
        let mut costs = ftarm_plan::planners::cost::CostModel::new(
            &w,
            ftarm_plan::planners::cost::Weights(opts.weights),
            ftarm_plan::dose::DoseField::new(&scene.sources, scene.background_dose_rate, &[], 0.0)
                .unwrap(),
            w.model.default_frame(),
            ftarm_plan::dose_points::ArmPoints::resolve(&w.model, None).unwrap(),
            &p[0],
            &p[1],
        );
        let edge = ftarm_plan::planners::shortcut::segment_cost(
            &mut costs,
            &mut cd,
            &p[0],
            &p[1],
            opts.resolution,
        );
        assert!(r.cost <= edge + 1e-12, "{} > {edge}", r.cost);
        assert_collision_free(&w, &r.path);
    }
}

#[test]
fn the_improved_astar_gets_through_the_shelfs_narrow_passage() {
    // The lattice search alone needs about 92,000 expansions here (its length heuristic
    // leads into the middle board); IASA gives up after `search_expansions` and RRT-Connect's
    // path, shortcut and refined, stands in: at every weight, and the same on every run.
    let scene = Scene::builtin("shelf").unwrap();
    let w = ur5_world(&scene.obstacles);
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    assert!(
        !CollisionData::new(&w)
            .check_edge(&w, &start, &goal, EdgeMode::Certified)
            .free
    );
    for weights in [[1.0, 0.0, 0.0], [0.6, 0.3, 0.1], [0.2, 0.8, 0.0]] {
        for seed in 0..3 {
            let opts = AStarOptions {
                weights,
                seed,
                ..AStarOptions::default()
            };
            let r = plan(&w, &scene, &start, &goal, Variant::Improved, &opts).unwrap();
            assert!(r.success(), "{weights:?} seed {seed}: {}", r.reason);
            assert_eq!(r.path.first().unwrap(), &start);
            assert_eq!(r.path.last().unwrap(), &goal);
            assert_collision_free(&w, &r.path);
            let len = ftarm_plan::planners::joint_length(&r.path);
            eprintln!(
                "shelf {weights:?} seed {seed}: {len:.3} rad, {} waypoints, {} expansions + samples, {:.1} ms",
                r.path.len(),
                r.nodes_expanded,
                r.planning_time * 1e3
            );
            // The best known is 2.030 rad (benches/best_known.py: OMPL's AORRTC, 20 s); an
            // RRT-Connect path as grown is 10 to 20 rad.
            if weights[0] == 1.0 {
                assert!(len < 2.6, "{len}");
            }
            let again = plan(&w, &scene, &start, &goal, Variant::Improved, &opts).unwrap();
            assert_eq!(again.path, r.path, "{weights:?} seed {seed}");
        }
    }
}

#[test]
fn the_refined_length_only_path_costs_no_more_than_the_eq1_lattice_search() {
    // IASA's default leaves out the lattice search at Eq. 1's full cost (`search_ratio` 0) and
    // refines the length-only path: on the paper's scene with a source of our own, at weights
    // where that search finishes, the refined path costs no more than the search's, and the
    // search is what `search_ratio` turns on (it expands more).
    let mut scene = Scene::builtin("seed3boxes").unwrap();
    scene.sources.push(ftarm_plan::scene::Source {
        name: "hot".into(),
        position: nalgebra::Vector3::new(0.3, -0.2, 0.45),
        dose_rate_at_1m: 5.0,
    });
    let w = ur5_world(&scene.obstacles);
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    for weights in [[0.6, 0.3, 0.1], [0.8, 0.1, 0.1], [0.9, 0.0, 0.1]] {
        let refined = AStarOptions {
            weights,
            ..AStarOptions::default()
        };
        let searched = AStarOptions {
            search_ratio: f64::INFINITY,
            ..refined.clone()
        };
        let a = plan(&w, &scene, &start, &goal, Variant::Improved, &refined).unwrap();
        let b = plan(&w, &scene, &start, &goal, Variant::Improved, &searched).unwrap();
        assert!(
            a.success() && b.success(),
            "{weights:?}: {} / {}",
            a.reason,
            b.reason
        );
        assert!(b.nodes_expanded > a.nodes_expanded, "{weights:?}");
        // The search finished (its path, not the refined one it falls back to).
        assert!(b.nodes_expanded < searched.search_expansions, "{weights:?}");
        assert_ne!(a.path, b.path, "{weights:?}");
        assert!(
            a.cost <= b.cost + 1e-9,
            "{weights:?}: refined {} > searched {}",
            a.cost,
            b.cost
        );
        assert_collision_free(&w, &a.path);
    }
    for bad in [-1.0, f64::NAN] {
        let opts = AStarOptions {
            search_ratio: bad,
            ..AStarOptions::default()
        };
        let e = plan(&w, &scene, &start, &goal, Variant::Improved, &opts).unwrap_err();
        assert!(e.to_string().contains("search_ratio"), "{e}");
    }
}

#[test]
fn through_the_shelfs_narrow_passage_the_median_path_is_within_three_percent_of_the_best_known() {
    // Issue target: at l1 = 1, within 3% of the best known path (built-in UR5: 1.9570 rad,
    // BENCHMARKS.md). Over seeds 100-119, which chose nothing: 2.0194 rad (3.2% over) when the
    // RRT-Connect paths got the lattice path's 300 partial shortcuts, 1.9936 (1.9%) now.
    let scene = Scene::builtin("shelf").unwrap();
    let w = ur5_world(&scene.obstacles);
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    let mut lengths: Vec<f64> = (100..120)
        .map(|seed| {
            let opts = AStarOptions {
                weights: [1.0, 0.0, 0.0],
                seed,
                ..AStarOptions::default()
            };
            let r = plan(&w, &scene, &start, &goal, Variant::Improved, &opts).unwrap();
            assert!(r.success(), "seed {seed}: {}", r.reason);
            ftarm_plan::planners::joint_length(&r.path)
        })
        .collect();
    lengths.sort_by(f64::total_cmp);
    let median = 0.5 * (lengths[9] + lengths[10]);
    assert!(
        median <= 1.03 * 1.9570,
        "median {median:.4} rad: {lengths:?}"
    );
}

#[test]
fn partial_shortcuts_tighten_the_path_and_keep_it_free() {
    // On the paper's scene the lattice path, shortcut, is 2.4999 rad; straightening one joint
    // at a time between two waypoints takes it below 2.45 (OMPL's AORRTC, 20 s: 2.4345). With
    // b and c in the cost (a source of our own) the tightened length-only path competes with
    // the refined one, so they never make it dearer under Eq. 1. The same seed gives the same
    // path.
    let mut scene = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene.obstacles);
    let (start, goal) = (scene.start.clone().unwrap(), scene.goal.clone().unwrap());
    let plain = AStarOptions {
        weights: [1.0, 0.0, 0.0],
        partial_shortcuts: 0,
        ..AStarOptions::default()
    };
    let partial = AStarOptions {
        partial_shortcuts: 300,
        ..plain.clone()
    };
    assert_eq!(AStarOptions::default().partial_shortcuts, 300);
    let a = plan(&w, &scene, &start, &goal, Variant::Improved, &plain).unwrap();
    let b = plan(&w, &scene, &start, &goal, Variant::Improved, &partial).unwrap();
    let (la, lb) = (
        ftarm_plan::planners::joint_length(&a.path),
        ftarm_plan::planners::joint_length(&b.path),
    );
    eprintln!("seed3boxes at length: {la:.4} -> {lb:.4} rad");
    assert!(lb < 2.45 && lb < la - 0.03, "{la} -> {lb}");
    assert!(
        (b.cost - lb).abs() < 1e-9,
        "cost {} is the length {lb}",
        b.cost
    );
    assert_eq!((b.path.first(), b.path.last()), (Some(&start), Some(&goal)));
    assert_collision_free(&w, &b.path);
    let again = plan(&w, &scene, &start, &goal, Variant::Improved, &partial).unwrap();
    assert_eq!(again.path, b.path);

    // Through the shelf's narrow passage each RRT-Connect tree's path is tightened before the
    // cheapest is chosen (seed 0: 2.254 rad without; the best known is 1.965).
    let shelf = Scene::builtin("shelf").unwrap();
    let ws = ur5_world(&shelf.obstacles);
    let (s0, s1) = (shelf.start.clone().unwrap(), shelf.goal.clone().unwrap());
    let a = plan(&ws, &shelf, &s0, &s1, Variant::Improved, &plain).unwrap();
    let b = plan(&ws, &shelf, &s0, &s1, Variant::Improved, &partial).unwrap();
    let (la, lb) = (
        ftarm_plan::planners::joint_length(&a.path),
        ftarm_plan::planners::joint_length(&b.path),
    );
    eprintln!("shelf at length: {la:.4} -> {lb:.4} rad");
    assert!(lb < 2.1 && lb < la - 0.1, "{la} -> {lb}");
    assert_collision_free(&ws, &b.path);

    scene.sources.push(ftarm_plan::scene::Source {
        name: "hot".into(),
        position: nalgebra::Vector3::new(0.3, -0.2, 0.45),
        dose_rate_at_1m: 5.0,
    });
    let w = ur5_world(&scene.obstacles);
    for weights in [[0.6, 0.3, 0.1], [0.3, 0.0, 0.7]] {
        let a = plan(
            &w,
            &scene,
            &start,
            &goal,
            Variant::Improved,
            &AStarOptions {
                weights,
                ..plain.clone()
            },
        )
        .unwrap();
        let b = plan(
            &w,
            &scene,
            &start,
            &goal,
            Variant::Improved,
            &AStarOptions {
                weights,
                ..partial.clone()
            },
        )
        .unwrap();
        eprintln!("{weights:?}: cost {:.4} -> {:.4}", a.cost, b.cost);
        assert!(
            b.success() && b.cost <= a.cost + 1e-9,
            "{weights:?}: {} > {}",
            b.cost,
            a.cost
        );
        assert_collision_free(&w, &b.path);
    }
}
