//! A* on the tool point's 3-D workspace grid: the paper maps its path into 3-D.
//!
//! The grid is anchored at the tool point of the start, with a step of `resolution` m; each
//! cell has 26 neighbours. A cell's node carries a configuration: the position-only inverse
//! kinematics (damped least squares, no restarts) from its parent's configuration to the cell's
//! point, kept only if it converges, moves no joint by more than `max_joint_step` from the parent
//! (continuity: no jump to another IK branch), and is collision-free (the whole arm). A later
//! parent reaches the cell's configuration only within `max_joint_step` too. The edge into a
//! node (joint-space, straight) is checked, certified by default, when the node is popped;
//! a node whose edge fails can be reached again from another parent. Within one step of the
//! goal's tool point, the goal configuration itself is a neighbour.
//!
//! Edge costs follow Eq. 1 with a the tool point's (straight-line) travel in m, and b, c as on
//! the joint lattice (see [`cost`](super::cost)), at the edge's end. The heuristic
//! l1 |x - x_goal| is admissible; `inflation` > 1 trades optimality for speed. IASA then
//! shortcuts the path in joint space (Eq. 1 with a in rad), as on the lattice; plain A* does not.

use super::cost::{CostModel, PointCost, Weights};
use super::open::Open;
use super::shortcut::shortcut;
use super::{PlanResult, PlanStatus, StopCondition};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::dose::DoseField;
use crate::error::{Result, input};
use crate::planners::astar::Variant;
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, IkOptions, frame_forward_kinematics, ik};
use nalgebra::{Matrix3, Vector3};
use std::collections::{BinaryHeap, HashMap};
use std::time::Instant;

/// Options of the workspace-grid A*.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorkspaceOptions {
    /// (l1, l2, l3) of Eq. 1. Plain A* ignores them (uniform cost).
    pub weights: [f64; 3],
    /// Grid step (m).
    pub resolution: f64,
    /// Heuristic inflation (>= 1).
    pub inflation: f64,
    /// Largest joint motion between a node and its parent (rad or m).
    pub max_joint_step: f64,
    pub time_limit: f64,
    pub max_expansions: usize,
    pub edge_mode: EdgeMode,
    /// Shortcut the grid path (IASA); plain A* never does.
    pub shortcut: bool,
    /// Linear attenuation coefficient of the obstacles for the dose term (1/m).
    pub attenuation: f64,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            weights: [0.6, 0.3, 0.1],
            resolution: 0.05,
            inflation: 1.5,
            max_joint_step: 0.5,
            time_limit: 5.0,
            max_expansions: 100_000,
            edge_mode: EdgeMode::Certified,
            shortcut: true,
            attenuation: 0.0,
        }
    }
}

struct Node {
    q: Vec<f64>,
    /// The tool point at q.
    x: Vector3<f64>,
    g: f64,
    parent: usize,
    closed: bool,
    /// Edge from `parent` already proven free.
    edge_ok: bool,
    is_goal: bool,
    cost: PointCost,
    /// The grid cell (the goal node: its parent's; it is never expanded).
    key: [i32; 3],
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Plan from `start` to `goal` (configurations) over the tool point's workspace grid.
pub fn plan(
    world: &CollisionWorld,
    scene: &crate::scene::Scene,
    start: &[f64],
    goal: &[f64],
    variant: Variant,
    options: &WorkspaceOptions,
) -> Result<PlanResult> {
    let t0 = Instant::now();
    for (name, v, min) in [
        ("resolution", options.resolution, 0.0),
        ("max_joint_step", options.max_joint_step, 0.0),
    ] {
        if !(v.is_finite() && v > min) {
            return Err(input(name, format!("must be positive, got {v}")));
        }
    }
    if !(options.inflation.is_finite() && options.inflation >= 1.0) {
        return Err(input(
            "inflation",
            format!("must be >= 1, got {}", options.inflation),
        ));
    }
    let stop = StopCondition {
        started: t0,
        ..StopCondition::new(options.time_limit, options.max_expansions)?
    };
    let weights = match variant {
        Variant::Improved => Weights::new(options.weights)?,
        Variant::Plain => Weights([1.0, 0.0, 0.0]),
    };
    options.edge_mode.validate("edge_mode")?;
    let mut cd = CollisionData::new(world);
    if let Some(r) = super::screen_endpoints(world, &mut cd, start, goal, t0)? {
        return Ok(r);
    }
    if let Some(r) = super::already_there(start, goal, t0) {
        return Ok(r);
    }
    let model = &*world.model;
    let tool = model.default_frame();
    let dose = DoseField::new(
        &scene.sources,
        scene.background_dose_rate,
        &scene.obstacles,
        options.attenuation,
    )?;
    let mut costs = CostModel::new(world, weights, dose, tool, start, goal);
    let uses_terms = weights.0[1] > 0.0 || weights.0[2] > 0.0;
    let mut data = Data::new(model);
    let mut tool_at = |q: &[f64]| frame_forward_kinematics(model, &mut data, q, tool).translation;
    let (x0, xg) = (tool_at(start), tool_at(goal));
    let res = options.resolution;
    let l1 = weights.0[0];
    let h = |x: &Vector3<f64>| options.inflation * l1 * (x - xg).norm();
    let ik_options = IkOptions {
        position_only: true,
        max_iterations: 50,
        position_tolerance: 1e-4 * res,
        max_step: options.max_joint_step,
        restarts: 0,
        ..IkOptions::default()
    };
    let mut ik_data = Data::new(model);

    let mut nodes = vec![Node {
        q: start.to_vec(),
        x: x0,
        g: 0.0,
        parent: usize::MAX,
        closed: false,
        edge_ok: true,
        is_goal: false,
        cost: PointCost::default(),
        key: [0; 3],
    }];
    let mut index: HashMap<[i32; 3], usize> = HashMap::from([([0; 3], 0)]);
    let mut open = BinaryHeap::from([Open {
        f: h(&x0),
        g: 0.0,
        node: 0,
    }]);
    let goal_cost = if uses_terms {
        costs.at(&mut cd, goal)
    } else {
        PointCost::default()
    };
    let mut expansions = 0;
    let mut result = PlanResult::default();
    let mut found = None;
    while let Some(Open { g, node, .. }) = open.pop() {
        if nodes[node].closed || g > nodes[node].g {
            continue;
        }
        if !nodes[node].edge_ok {
            let p = nodes[node].parent;
            if !cd
                .check_edge(world, &nodes[p].q, &nodes[node].q, options.edge_mode)
                .free
            {
                nodes[node].g = f64::INFINITY;
                continue;
            }
            nodes[node].edge_ok = true;
        }
        if nodes[node].is_goal {
            found = Some(node);
            break;
        }
        nodes[node].closed = true;
        expansions += 1;
        if let Some((status, reason)) = stop.reached(expansions, "max_expansions") {
            result.status = status;
            result.reason = reason;
            break;
        }
        let (q, x) = (nodes[node].q.clone(), nodes[node].x);
        if (x - xg).iter().all(|d| d.abs() <= res + 1e-12) {
            let g2 = g + (x - xg).norm() * costs.edge(1.0, &goal_cost);
            nodes.push(Node {
                q: goal.to_vec(),
                x: xg,
                g: g2,
                parent: node,
                closed: false,
                edge_ok: false,
                is_goal: true,
                cost: goal_cost,
                key: nodes[node].key,
            });
            open.push(Open {
                f: g2,
                g: g2,
                node: nodes.len() - 1,
            });
        }
        let key = nodes[node].key;
        for d in 0..27 {
            let off = [d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1];
            if off == [0, 0, 0] {
                continue;
            }
            let k2 = [key[0] + off[0], key[1] + off[1], key[2] + off[2]];
            let target = x0 + Vector3::new(k2[0] as f64, k2[1] as f64, k2[2] as f64) * res;
            let len = (target - x).norm();
            if let Some(&id) = index.get(&k2) {
                if nodes[id].closed || max_abs_diff(&nodes[id].q, &q) > options.max_joint_step {
                    continue;
                }
                let g2 = g + costs.edge(len, &nodes[id].cost);
                if g2 < nodes[id].g {
                    nodes[id].g = g2;
                    nodes[id].parent = node;
                    nodes[id].edge_ok = false;
                    open.push(Open {
                        f: g2 + h(&nodes[id].x),
                        g: g2,
                        node: id,
                    });
                }
                continue;
            }
            let pose = Se3::new(Matrix3::identity(), target);
            let sol = ik(model, &mut ik_data, &pose, tool, &q, &ik_options);
            if !sol.success
                || max_abs_diff(&sol.q, &q) > options.max_joint_step
                || cd.in_collision(world, &sol.q)
            {
                // Not recorded: another parent's solution may still fit the cell.
                continue;
            }
            let pc = if uses_terms {
                costs.at(&mut cd, &sol.q)
            } else {
                PointCost::default()
            };
            let g2 = g + costs.edge(len, &pc);
            nodes.push(Node {
                q: sol.q,
                x: target,
                g: g2,
                parent: node,
                closed: false,
                edge_ok: false,
                is_goal: false,
                cost: pc,
                key: k2,
            });
            let id = nodes.len() - 1;
            index.insert(k2, id);
            open.push(Open {
                f: g2 + h(&target),
                g: g2,
                node: id,
            });
        }
    }
    result.nodes_expanded = expansions;
    if let Some(goal_id) = found {
        let mut path = Vec::new();
        let mut k = goal_id;
        while k != usize::MAX {
            path.push(nodes[k].q.clone());
            k = nodes[k].parent;
        }
        path.reverse();
        result.cost = nodes[goal_id].g;
        if variant == Variant::Improved && options.shortcut {
            // Every edge of the grid path is already certified.
            let step = options.max_joint_step.min(0.1);
            if let Some((p, c)) = shortcut(
                world,
                &mut cd,
                &mut costs,
                &path,
                options.edge_mode,
                step,
                &mut |_, _| true,
            ) {
                path = p;
                result.cost = c;
            }
        }
        result.path = path;
        result.status = PlanStatus::Solved;
        result.reason.clear();
    } else if result.reason.is_empty() {
        result.reason = "no path on the workspace grid: every reachable cell was expanded".into();
    }
    result.planning_time = t0.elapsed().as_secs_f64();
    Ok(result)
}

/// The A* on the tool point's 3-D grid as a [`Planner`](super::Planner).
#[derive(Clone, Debug)]
pub struct WorkspaceAStar {
    /// Improved (Eq. 1) or plain.
    pub variant: Variant,
    /// Its options.
    pub options: WorkspaceOptions,
}

impl super::Planner for WorkspaceAStar {
    fn name(&self) -> &'static str {
        match self.variant {
            Variant::Improved => "iastar",
            Variant::Plain => "astar",
        }
    }

    fn plan(
        &self,
        world: &CollisionWorld,
        scene: &crate::scene::Scene,
        start: &[f64],
        goal: &[f64],
    ) -> Result<PlanResult> {
        plan(world, scene, start, goal, self.variant, &self.options)
    }
}
