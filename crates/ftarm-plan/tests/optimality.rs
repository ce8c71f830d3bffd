//! The improved A* is what it says: with no inflation and no shortcuts, its path's Eq. 1 cost
//! equals the least cost over the same lattice, found by an exhaustive Dijkstra that measures
//! every node's terms up front (no lower bounds, no laziness) and checks every edge.

use ftarm_model::spatial::Se3;
use ftarm_plan::dose::DoseField;
use ftarm_plan::planners::astar::{AStarOptions, Variant, plan};
use ftarm_plan::planners::cost::{CostModel, PointCost, Weights};
use ftarm_plan::{
    CollisionData, CollisionWorld, EdgeMode, Obstacle, Scene, ShapeSpec, Source, WorldOptions,
};
use nalgebra::Vector3;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::sync::Arc;

/// A planar 3R arm (links of 0.3, 0.25 and 0.2 m about z) with a tool frame at its tip; each
/// joint within +-0.5 rad, so that a 0.1 rad lattice has 11^3 nodes.
const PLANAR3_URDF: &str = r#"<robot name="planar3">
  <link name="base"/>
  <link name="l1"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></collision></link>
  <link name="l2"><collision><origin xyz="0.125 0 0"/><geometry><box size="0.25 0.04 0.04"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.04 0.04"/></geometry></collision></link>
  <link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="10" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.25 0 0"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="10" velocity="1"/></joint>
  <joint name="tip" type="fixed"><parent link="l3"/><child link="tool0"/><origin xyz="0.2 0 0"/></joint>
</robot>"#;

fn planar3() -> Arc<ftarm_model::Model> {
    Arc::new(
        ftarm_model::model_from_urdf_str(
            PLANAR3_URDF,
            "planar3.urdf",
            &ftarm_model::MeshResolver::default(),
        )
        .unwrap(),
    )
}

/// A peg on the straight way between start and goal, a post just beyond the arm's reach that
/// the stretched arm comes within 5 cm of (b's clearance term), and a strong source near the
/// straight way (c).
fn scene() -> Scene {
    Scene {
        obstacles: vec![
            Obstacle {
                name: "post".into(),
                shape: ShapeSpec::Box {
                    half_extents: [0.03, 0.03, 0.2],
                },
                pose: Se3::new(nalgebra::Matrix3::identity(), Vector3::new(0.79, 0.06, 0.0)),
                attenuation: None,
            },
            // At the tool tip halfway along the straight edge from the start to the goal,
            // which the planner would otherwise take (or beat) without searching.
            Obstacle {
                name: "peg".into(),
                shape: ShapeSpec::Sphere { radius: 0.01 },
                pose: Se3::new(
                    nalgebra::Matrix3::identity(),
                    Vector3::new(0.745, -0.032, 0.0),
                ),
                attenuation: None,
            },
        ],
        sources: vec![Source {
            name: "hot".into(),
            position: Vector3::new(0.6, -0.03, 0.05),
            dose_rate_at_1m: 0.5,
        }],
        background_dose_rate: 1e-3,
        ..Scene::default()
    }
}

const START: [f64; 3] = [-0.4, -0.3, 0.2];
const GOAL: [f64; 3] = [0.4, 0.2, -0.3];

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The least Eq. 1 cost from START to GOAL over the planner's lattice (anchored at the start,
/// step `res`, one-joint steps within the limits, the goal joined from every node within one
/// step of it in every joint), every node evaluated and every edge checked first.
fn dijkstra(w: &CollisionWorld, scene: &Scene, weights: [f64; 3], res: f64) -> f64 {
    let dose = DoseField::new(
        &scene.sources,
        scene.background_dose_rate,
        &scene.obstacles,
        0.0,
    )
    .unwrap();
    let tool = w.model.default_frame();
    let points = ftarm_plan::dose_points::ArmPoints::resolve(&w.model, None).unwrap();
    let mut costs = CostModel::new(w, Weights(weights), dose, tool, points, &START, &GOAL);
    let mut cd = CollisionData::new(w);
    let (lo, hi) = (
        w.model.lower_limits().to_vec(),
        w.model.upper_limits().to_vec(),
    );
    let range = |j: usize| {
        let kmin = ((lo[j] - START[j]) / res).ceil() as i32;
        let kmax = ((hi[j] - START[j]) / res).floor() as i32;
        kmin..=kmax
    };
    // Nodes: every lattice key within the limits, free of collision, with its terms.
    let mut nodes: Vec<(Vec<f64>, PointCost)> = Vec::new();
    let mut index: HashMap<[i32; 3], usize> = HashMap::new();
    for a in range(0) {
        for b in range(1) {
            for c in range(2) {
                let key = [a, b, c];
                let q: Vec<f64> = (0..3).map(|j| START[j] + key[j] as f64 * res).collect();
                if cd.in_collision(w, &q) {
                    continue;
                }
                index.insert(key, nodes.len());
                let pc = costs.at(&mut cd, &q);
                nodes.push((q, pc));
            }
        }
    }
    let goal = nodes.len();
    let goal_cost = costs.at(&mut cd, &GOAL);
    nodes.push((GOAL.to_vec(), goal_cost));
    let keys: Vec<([i32; 3], usize)> = index.iter().map(|(k, &v)| (*k, v)).collect();
    let mut adjacent: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nodes.len()];
    for (key, id) in keys {
        let q = nodes[id].0.clone();
        for j in 0..3 {
            for step in [-1, 1] {
                let mut k2 = key;
                k2[j] += step;
                if let Some(&n) = index.get(&k2) {
                    if cd.check_edge(w, &q, &nodes[n].0, EdgeMode::Certified).free {
                        adjacent[id].push((n, costs.edge(res, &nodes[n].1)));
                    }
                }
            }
        }
        let near = q
            .iter()
            .zip(&GOAL)
            .all(|(a, b)| (a - b).abs() <= res + 1e-12);
        if near && cd.check_edge(w, &q, &GOAL, EdgeMode::Certified).free {
            adjacent[id].push((goal, costs.edge(dist(&q, &GOAL), &goal_cost)));
        }
    }
    let start = index[&[0, 0, 0]];
    let mut best = vec![f64::INFINITY; nodes.len()];
    best[start] = 0.0;
    let mut open = BinaryHeap::from([Reverse((ordered(0.0), start))]);
    while let Some(Reverse((g, n))) = open.pop() {
        let g = f64::from_bits(g);
        if g > best[n] {
            continue;
        }
        if n == goal {
            return g;
        }
        for &(m, c) in &adjacent[n] {
            if g + c < best[m] {
                best[m] = g + c;
                open.push(Reverse((ordered(g + c), m)));
            }
        }
    }
    panic!("the lattice does not join the start to the goal")
}

/// A non-negative f64 as an integer with the same order.
fn ordered(x: f64) -> u64 {
    x.to_bits()
}

#[test]
fn the_improved_astar_finds_the_least_eq1_cost_on_the_lattice() {
    let model = planar3();
    let scene = scene();
    let w = CollisionWorld::new(model, &scene.obstacles, &WorldOptions::default()).unwrap();
    let res = 0.1;
    let mut cd = CollisionData::new(&w);
    assert!(
        !cd.check_edge(&w, &START, &GOAL, EdgeMode::Certified).free,
        "the peg blocks the straight edge"
    );
    for weights in [
        [1.0, 0.0, 0.0],
        [0.2, 0.0, 0.8],
        [0.2, 0.6, 0.2],
        [0.1, 0.3, 0.6],
    ] {
        let opts = AStarOptions {
            weights,
            resolution: res,
            inflation: 1.0,
            shortcut: false,
            // The search alone: no fallback, no refinement or partial shortcuts after it.
            search_expansions: usize::MAX,
            partial_shortcuts: 0,
            search_ratio: f64::INFINITY,
            refine: ftarm_plan::planners::refine::RefineOptions {
                max_sweeps: 0,
                ..Default::default()
            },
            ..AStarOptions::default()
        };
        let r = plan(&w, &scene, &START, &GOAL, Variant::Improved, &opts).unwrap();
        assert!(r.success(), "{weights:?}: {}", r.reason);
        let best = dijkstra(&w, &scene, weights, res);
        assert!(
            (r.cost - best).abs() <= 1e-9 * best.max(1.0),
            "{weights:?}: the improved A* returned cost {} but the lattice's least is {best}",
            r.cost
        );
    }
}
