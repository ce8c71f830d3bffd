//! Eq. 1's dose term does its job: on the paper's scene with a source where the dose-blind
//! path passes, a stronger dose weight gives no more dose, and a dose weight gives clearly less
//! than none; the dose counted at the joints' actuators steers the arm differently from the
//! dose at the tool.

mod common;
use common::*;
use ftarm_plan::dose_points::{ArmPoints, DosePoint};
use ftarm_plan::planners::astar::plan;
use ftarm_plan::planners::metrics::trajectory_dose_per_point;
use ftarm_plan::{AStarOptions, CollisionWorld, Scene, Source, Variant};
use nalgebra::Vector3;

/// The dose (Sv) summed over `points` along `path`.
fn dose(w: &CollisionWorld, scene: &Scene, path: &[Vec<f64>], points: &ArmPoints) -> f64 {
    let (t, q) = timed(path);
    trajectory_dose_per_point(w, scene, &t, &q, 0.0, points)
        .unwrap()
        .iter()
        .sum()
}

/// The length-only plan (l1 = 1) from START to GOAL.
fn dose_blind_plan(w: &CollisionWorld, scene: &Scene) -> ftarm_plan::PlanResult {
    plan(
        w,
        scene,
        &START,
        &GOAL,
        Variant::Improved,
        &weights([1.0, 0.0, 0.0]),
    )
    .unwrap()
}

/// seed3boxes with a 5 Sv/h-at-1-m source at `offset` (m) from the point halfway along the
/// dose-blind plan's tool path.
fn scene_with_source_by_the_blind_path(w: &CollisionWorld, offset: [f64; 3]) -> Scene {
    let mut scene = Scene::builtin("seed3boxes").unwrap();
    let blind = dose_blind_plan(w, &scene);
    let (_, q) = timed(&blind.path);
    let mid = &q[q.len() / 2];
    let mut data = ftarm_model::Data::new(&w.model);
    let x =
        ftarm_model::frame_forward_kinematics(&w.model, &mut data, mid, w.model.default_frame())
            .translation;
    scene.sources.push(Source {
        name: "hot".into(),
        position: x + Vector3::from(offset),
        dose_rate_at_1m: 5.0,
    });
    scene
}

/// Eq. 1's terms at weights `l` in `scene` (its sources unattenuated by default, the default
/// dose points), for a query from `start` to `goal`.
fn eq1_costs<'a>(
    w: &'a CollisionWorld,
    scene: &Scene,
    l: [f64; 3],
    start: &[f64],
    goal: &[f64],
) -> ftarm_plan::planners::cost::CostModel<'a> {
    use ftarm_plan::dose::DoseField;
    use ftarm_plan::planners::cost::{CostModel, Weights};
    let dose = DoseField::of_scene(scene, 0.0).unwrap();
    let points = ArmPoints::resolve(&w.model, None).unwrap();
    CostModel::new(
        w,
        Weights(l),
        dose,
        w.model.default_frame(),
        points,
        start,
        goal,
    )
}

/// `path` refined under `costs`' Eq. 1 with the default options and certified edges, sampled
/// at the lattice step, as IASA refines.
fn refined(
    w: &CollisionWorld,
    cd: &mut ftarm_plan::CollisionData,
    costs: &mut ftarm_plan::planners::cost::CostModel<'_>,
    path: &[Vec<f64>],
) -> (Vec<Vec<f64>>, f64) {
    use ftarm_plan::planners::refine::{RefineOptions, refine};
    let mode = ftarm_plan::EdgeMode::Certified;
    refine(w, cd, costs, path, mode, 0.1, &RefineOptions::default())
}

fn weights(l: [f64; 3]) -> AStarOptions {
    // A weighted search (within 3x of the lattice optimum), as the hot cell uses.
    AStarOptions {
        weights: l,
        inflation: 3.0,
        ..AStarOptions::default()
    }
}

#[test]
fn a_stronger_dose_weight_gives_less_dose_and_none_gives_more() {
    let scene0 = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene0.obstacles);
    let scene = scene_with_source_by_the_blind_path(&w, [0.0; 3]);
    let arm = ArmPoints::resolve(&w.model, None).unwrap();
    let mut doses = Vec::new();
    // Beyond l3 = 0.3 the lattice search gives up on this task and the length-only path,
    // refined under Eq. 1, stands in.
    for l3 in [0.0, 0.15, 0.3, 0.6, 0.9] {
        let r = plan(
            &w,
            &scene,
            &START,
            &GOAL,
            Variant::Improved,
            &weights([1.0 - l3, 0.0, l3]),
        )
        .unwrap();
        assert!(r.success(), "l3 = {l3}: {}", r.reason);
        let d = dose(&w, &scene, &r.path, &arm);
        eprintln!(
            "l3 = {l3}: {:.2} mSv summed over the joints and the tool, {:.3} rad, {:.1} ms",
            d * 1e3,
            ftarm_plan::planners::joint_length(&r.path),
            r.planning_time * 1e3
        );
        doses.push(d);
    }
    // Ignoring the dose term would leave the three alike; it cuts the dose by a third or more.
    assert!(doses[1] < 0.67 * doses[0], "{doses:?}");
    // More weight, no more dose (within 5%).
    for k in 2..doses.len() {
        assert!(doses[k] <= 1.05 * doses[k - 1], "{doses:?}");
    }
}

#[test]
fn the_default_dose_term_counts_the_actuators_and_the_tool() {
    use ftarm_plan::dose::DoseField;
    use ftarm_plan::planners::cost::{CostModel, Weights};
    let scene0 = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene0.obstacles);
    // 0.25 m above the tool's way: the tool passes under it, the wrists nearer.
    let scene = scene_with_source_by_the_blind_path(&w, [0.0, 0.0, 0.25]);
    let field = DoseField::of_scene(&scene, 0.0).unwrap();
    let model = &w.model;
    let mut data = ftarm_model::Data::new(model);
    let mut cd = ftarm_plan::CollisionData::new(&w);
    let cost = |points: ArmPoints| {
        CostModel::new(
            &w,
            Weights([0.5, 0.0, 0.5]),
            field.clone(),
            model.default_frame(),
            points,
            &START,
            &GOAL,
        )
    };
    let mut arm = cost(ArmPoints::resolve(model, None).unwrap());
    let mut tool = cost(ArmPoints::tool(model));
    let mut wrist = cost(
        ArmPoints::resolve(
            model,
            Some(&[DosePoint {
                frame: "wrist_2_joint".into(),
                weight: 1.0,
            }]),
        )
        .unwrap(),
    );
    for q in random_configs(20, 5) {
        ftarm_model::forward_kinematics(model, &mut data, &q);
        // Independently: the rate at each joint's origin and at the tool, averaged.
        let mut rates: Vec<f64> = (1..=6)
            .map(|j| field.rate(&data.o_m_i[j].translation))
            .collect();
        let x_tool = ftarm_model::frame_placement(model, &data, model.default_frame()).translation;
        rates.push(field.rate(&x_tool));
        let mean = rates.iter().sum::<f64>() / 7.0;
        let at = |c: &mut CostModel<'_>, cd: &mut ftarm_plan::CollisionData| c.at(cd, &q).dose_rate;
        assert!((at(&mut arm, &mut cd) - mean).abs() <= 1e-12 * mean);
        assert!((at(&mut tool, &mut cd) - rates[6]).abs() <= 1e-12 * rates[6]);
        assert!((at(&mut wrist, &mut cd) - rates[4]).abs() <= 1e-12 * rates[4]);
    }
}

#[test]
fn the_refined_cost_is_the_paths_own_eq1_cost() {
    // The refinement keeps the costs it has measured (edges and points, by their coordinates)
    // and gives a trial up once its pieces are sure to cost too much: the cost it reports must
    // still be the returned path's, measured afresh, and below the path it started from.
    use ftarm_plan::planners::cost::CostModel;
    use ftarm_plan::planners::shortcut::segment_cost;
    let scene0 = Scene::builtin("seed3boxes").unwrap();
    let w = ur5_world(&scene0.obstacles);
    let scene = scene_with_source_by_the_blind_path(&w, [0.0, 0.0, 0.0]);
    let blind = dose_blind_plan(&w, &scene);
    let mut cd = ftarm_plan::CollisionData::new(&w);
    for l in [
        [0.6, 0.3, 0.1],
        [0.2, 0.2, 0.6],
        [0.1, 0.9, 0.0],
        [0.3, 0.0, 0.7],
    ] {
        let mut costs = eq1_costs(&w, &scene, l, &START, &GOAL);
        let mut path_cost = |costs: &mut CostModel<'_>, p: &[Vec<f64>]| -> f64 {
            p.windows(2)
                .map(|e| segment_cost(costs, &mut cd, &e[0], &e[1], 0.1))
                .sum()
        };
        let before = path_cost(&mut costs, &blind.path);
        let mut cd2 = ftarm_plan::CollisionData::new(&w);
        let (p, c) = refined(&w, &mut cd2, &mut costs, &blind.path);
        let fresh = path_cost(&mut costs, &p);
        assert!(
            (c - fresh).abs() < 1e-9 * fresh,
            "{l:?}: reported {c}, measured {fresh}"
        );
        assert!(fresh < 0.98 * before, "{l:?}: {fresh} from {before}");
    }
}

#[test]
fn with_the_dose_in_the_cost_each_fallback_route_is_refined_and_the_cheapest_kept() {
    // A far query on indoor_table (random query 4 of the tuning stream 20261222 of
    // benches/random_queries.py, IASA seed 0): the length-only search falls back to
    // RRT-Connect, whose shortest tree passes by the source. Refined on that route alone, the
    // plan at (0.1, 0, 0.9) cost 18.4 (1.55 Sv along the path at 0.5 rad/s), and the l1 = 1
    // plan refined here costs 7.0; another tree's route refines to 4.9 (0.35 Sv).
    use ftarm_plan::planners::shortcut::segment_cost;
    let mut scene = Scene::builtin("indoor_table").unwrap();
    scene.sources.push(Source {
        name: "hot".into(),
        position: Vector3::new(0.2633663298439849, 0.44099229603388, -0.07853856723018016),
        dose_rate_at_1m: 5.0,
    });
    let w = ur5_world(&scene.obstacles);
    let start = [
        2.3216534263759083,
        0.3720622395702473,
        -1.2289286178532173,
        -2.800802643065684,
        -1.2072715799208165,
        -0.7725558420695884,
    ];
    let goal = [
        -0.8889823376329851,
        1.9750394721293008,
        -2.690634521080012,
        -0.44053909388336754,
        -0.9696222452970416,
        3.0925603384442093,
    ];
    let l = [0.1, 0.0, 0.9];
    let options = |l: [f64; 3]| AStarOptions {
        weights: l,
        ..AStarOptions::default()
    };
    let blind = plan(
        &w,
        &scene,
        &start,
        &goal,
        Variant::Improved,
        &options([1.0, 0.0, 0.0]),
    )
    .unwrap();
    let planned = plan(&w, &scene, &start, &goal, Variant::Improved, &options(l)).unwrap();
    assert!(blind.success() && planned.success());
    // The length-only route refined under the same Eq. 1, as the plan did before it compared
    // routes (and still does where the dose is not in the cost).
    let mut costs = eq1_costs(&w, &scene, l, &start, &goal);
    let mut cd = ftarm_plan::CollisionData::new(&w);
    let (_, one_route) = refined(&w, &mut cd, &mut costs, &blind.path);
    let cost: f64 = planned
        .path
        .windows(2)
        .map(|e| segment_cost(&mut costs, &mut cd, &e[0], &e[1], 0.1))
        .sum();
    assert!(
        cost < 0.8 * one_route,
        "the plan costs {cost}, the length-only route refined {one_route}"
    );
    // And every edge is still certified free.
    for e in planned.path.windows(2) {
        assert!(
            cd.check_edge(&w, &e[0], &e[1], ftarm_plan::EdgeMode::Certified)
                .free
        );
    }
}
