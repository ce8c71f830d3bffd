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
use super::search::{Graph, NO_PARENT, Popped, Search, astar};
use super::shortcut::shortcut;
use super::{PlanResult, PlanStatus, StopCondition};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::dose::DoseField;
use crate::error::{Result, input};
use crate::planners::astar::Variant;
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, IkOptions, frame_forward_kinematics, ik};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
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
    /// Linear attenuation coefficient (1/m) for the dose term of the obstacles that have no
    /// `attenuation` or `material` of their own (0: they do not shield).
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

/// A cell's node (or a goal node: one per parent that reached the goal's cell).
struct Node {
    q: Vec<f64>,
    /// The tool point at q.
    x: Vector3<f64>,
    /// The parent from which the edge into this node is proven free (the start: none needed).
    proven_from: Option<usize>,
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

/// The grid as the search's graph: nodes are created with their IK solutions as the search
/// reaches their cells, and an edge is checked when the node it leads to is popped.
struct GridGraph<'w> {
    nodes: Vec<Node>,
    index: HashMap<[i32; 3], usize>,
    world: &'w CollisionWorld,
    cd: CollisionData,
    costs: CostModel<'w>,
    options: &'w WorkspaceOptions,
    goal: &'w [f64],
    x0: Vector3<f64>,
    xg: Vector3<f64>,
    /// Inflation times l1: the heuristic's factor on the distance to the goal's tool point.
    h_scale: f64,
    goal_cost: PointCost,
    uses_terms: bool,
    tool: usize,
    ik_options: IkOptions,
    ik_data: Data,
}

impl Graph for GridGraph<'_> {
    fn len(&self) -> usize {
        self.nodes.len()
    }

    fn heuristic(&self, node: usize) -> f64 {
        self.h_scale * (self.nodes[node].x - self.xg).norm()
    }

    fn is_goal(&self, node: usize) -> bool {
        self.nodes[node].is_goal
    }

    fn on_pop(&mut self, node: usize, parent: usize) -> Popped {
        if parent == NO_PARENT || self.nodes[node].proven_from == Some(parent) {
            return Popped::Accept;
        }
        let (qa, qb) = (&self.nodes[parent].q, &self.nodes[node].q);
        if self
            .cd
            .check_edge(self.world, qa, qb, self.options.edge_mode)
            .free
        {
            self.nodes[node].proven_from = Some(parent);
            Popped::Accept
        } else {
            Popped::Retry
        }
    }

    fn expand(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
        let model = &*self.world.model;
        let res = self.options.resolution;
        let (q, x, key) = (
            self.nodes[node].q.clone(),
            self.nodes[node].x,
            self.nodes[node].key,
        );
        let xg = self.xg;
        if (x - xg).iter().all(|d| d.abs() <= res + 1e-12) {
            self.nodes.push(Node {
                q: self.goal.to_vec(),
                x: xg,
                proven_from: None,
                is_goal: true,
                cost: self.goal_cost,
                key,
            });
            let cost = (x - xg).norm() * self.costs.edge(1.0, &self.goal_cost);
            out.push((self.nodes.len() - 1, cost));
        }
        for d in 0..27 {
            let off = [d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1];
            if off == [0, 0, 0] {
                continue;
            }
            let k2 = [key[0] + off[0], key[1] + off[1], key[2] + off[2]];
            let target = self.x0 + Vector3::new(k2[0] as f64, k2[1] as f64, k2[2] as f64) * res;
            let len = (target - x).norm();
            if let Some(&id) = self.index.get(&k2) {
                if max_abs_diff(&self.nodes[id].q, &q) <= self.options.max_joint_step {
                    out.push((id, self.costs.edge(len, &self.nodes[id].cost)));
                }
                continue;
            }
            let pose = Se3::new(Matrix3::identity(), target);
            let sol = ik(
                model,
                &mut self.ik_data,
                &pose,
                self.tool,
                &q,
                &self.ik_options,
            );
            if !sol.success
                || max_abs_diff(&sol.q, &q) > self.options.max_joint_step
                || self.cd.in_collision(self.world, &sol.q)
            {
                // Not recorded: another parent's solution may still fit the cell.
                continue;
            }
            let pc = if self.uses_terms {
                self.costs.weighed_at(&mut self.cd, &sol.q)
            } else {
                PointCost::default()
            };
            self.nodes.push(Node {
                q: sol.q,
                x: target,
                proven_from: None,
                is_goal: false,
                cost: pc,
                key: k2,
            });
            let id = self.nodes.len() - 1;
            self.index.insert(k2, id);
            out.push((id, self.costs.edge(len, &pc)));
        }
    }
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
    let dose = DoseField::of_scene(scene, options.attenuation)?;
    // The grid moves the tool point: its dose term is the tool's.
    let points = crate::dose_points::ArmPoints::tool(model);
    let mut costs = CostModel::new(world, weights, dose, tool, points, start, goal);
    let uses_terms = weights.0[1] > 0.0 || weights.0[2] > 0.0;
    let mut data = Data::new(model);
    let mut tool_at = |q: &[f64]| frame_forward_kinematics(model, &mut data, q, tool).translation;
    let (x0, xg) = (tool_at(start), tool_at(goal));
    let res = options.resolution;
    let goal_cost = if uses_terms {
        costs.weighed_at(&mut cd, goal)
    } else {
        PointCost::default()
    };
    let mut grid = GridGraph {
        nodes: vec![Node {
            q: start.to_vec(),
            x: x0,
            proven_from: None,
            is_goal: false,
            cost: PointCost::default(),
            key: [0; 3],
        }],
        index: HashMap::from([([0; 3], 0)]),
        world,
        cd,
        costs,
        options,
        goal,
        x0,
        xg,
        h_scale: options.inflation * weights.0[0],
        goal_cost,
        uses_terms,
        tool,
        ik_options: IkOptions {
            position_only: true,
            max_iterations: 50,
            position_tolerance: 1e-4 * res,
            max_step: options.max_joint_step,
            restarts: 0,
            ..IkOptions::default()
        },
        ik_data: Data::new(model),
    };
    let mut expansions = 0;
    let found = astar(
        &mut grid,
        0,
        &stop,
        &mut expansions,
        "no path on the workspace grid: every reachable cell was expanded",
        f64::INFINITY,
    );
    let mut result = PlanResult {
        nodes_expanded: expansions,
        ..PlanResult::default()
    };
    match found {
        Search::Found(ids, cost) => {
            let mut path: Vec<Vec<f64>> = ids.iter().map(|&k| grid.nodes[k].q.clone()).collect();
            result.cost = cost;
            if variant == Variant::Improved && options.shortcut {
                // Every edge of the grid path is already certified.
                let step = options.max_joint_step.min(0.1);
                if let Some((p, c)) = shortcut(
                    world,
                    &mut grid.cd,
                    &mut grid.costs,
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
        }
        Search::Failed(status, reason) => {
            result.status = status;
            result.reason = reason;
        }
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
