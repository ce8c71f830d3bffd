//! A* on a joint-space lattice: the paper's improved A* (IASA, cost of Eq. 1) and plain A*.
//!
//! The lattice is anchored at the start with a step of `resolution` rad in every joint; each
//! node has 2 dof neighbours (one step up or down in one joint) and, within one step of the
//! goal, the goal itself. Evaluation is lazy: a node within the limits is queued at a lower
//! bound of its cost, and only when it comes out of the queue is it checked for collision, are
//! Eq. 1's terms measured (it then goes back at its true cost) and, last, is the edge that
//! reaches it checked (certified by default); a node whose edge fails can be reached again from
//! another parent. The heuristic l1 |q - q_goal| is admissible (every edge costs at least l1 times its
//! length); `inflation` > 1 trades optimality for speed.
//!
//! IASA: edge costs of Eq. 1 (see [`cost`](super::cost)), then greedy shortcuts kept only where
//! they lower the Eq. 1 cost. Plain A* (Table 1's baseline): uniform cost (a only), the same
//! lattice and heuristic, no shortcuts.

use super::cost::{CostModel, PointCost, Weights};
use super::shortcut::shortcut;
use super::{PlanResult, check_endpoint, distance};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::dose::DoseField;
use crate::error::{Result, input};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::time::Instant;

/// Options of the lattice A* planners.
#[derive(Clone, Debug)]
pub struct AStarOptions {
    /// (l1, l2, l3) of Eq. 1. Plain A* ignores them (uniform cost).
    pub weights: [f64; 3],
    /// Lattice step (rad, or m for prismatic joints).
    pub resolution: f64,
    /// Heuristic inflation (>= 1; 1 keeps A* optimal on the lattice).
    pub inflation: f64,
    /// Give up after this long (s).
    pub time_limit: f64,
    /// Give up after this many expansions.
    pub max_expansions: usize,
    pub edge_mode: EdgeMode,
    /// Shortcut the lattice path (IASA); plain A* never does.
    pub shortcut: bool,
    /// Linear attenuation coefficient of the obstacles for the dose term (1/m).
    pub attenuation: f64,
}

impl Default for AStarOptions {
    fn default() -> Self {
        AStarOptions {
            weights: [0.6, 0.3, 0.1],
            resolution: 0.1,
            inflation: 1.5,
            time_limit: 5.0,
            max_expansions: 200_000,
            edge_mode: EdgeMode::Certified,
            shortcut: true,
            attenuation: 0.0,
        }
    }
}

/// Which variant to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The paper's improved A*: Eq. 1 costs and shortcuts.
    Improved,
    /// Plain A*: uniform (length) cost, no shortcuts.
    Plain,
}

#[derive(Clone, Copy)]
struct Open {
    f: f64,
    g: f64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    // A max-heap on -f; ties broken towards larger g (deeper nodes), then by node index so the
    // order is fully determined.
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then(self.g.total_cmp(&o.g))
            .then(o.node.cmp(&self.node))
    }
}

struct Node {
    key: Vec<i32>,
    q: Vec<f64>,
    g: f64,
    parent: usize,
    closed: bool,
    /// Edge from `parent` already proven free.
    edge_ok: bool,
    is_goal: bool,
    /// Whether q has been checked for collision and `cost` measured (lazily, when the node is
    /// first popped).
    evaluated: bool,
    /// Eq. 1's terms at q (per unit length).
    cost: PointCost,
}

/// Plan from `start` to `goal` in `world`. The scene's radiation sources and background feed
/// Eq. 1's c (IASA), its obstacles the attenuation.
pub fn plan(
    world: &CollisionWorld,
    scene: &crate::scene::Scene,
    start: &[f64],
    goal: &[f64],
    variant: Variant,
    options: &AStarOptions,
) -> Result<PlanResult> {
    let t0 = Instant::now();
    if !(options.resolution.is_finite() && options.resolution > 0.0) {
        return Err(input(
            "resolution",
            format!("must be positive, got {}", options.resolution),
        ));
    }
    if !(options.inflation.is_finite() && options.inflation >= 1.0) {
        return Err(input(
            "inflation",
            format!("must be >= 1, got {}", options.inflation),
        ));
    }
    if !(options.time_limit.is_finite() && options.time_limit > 0.0) {
        return Err(input(
            "time_limit",
            format!("must be positive, got {}", options.time_limit),
        ));
    }
    let weights = match variant {
        Variant::Improved => Weights::new(options.weights)?,
        Variant::Plain => Weights([1.0, 0.0, 0.0]),
    };
    let mut cd = CollisionData::new(world);
    check_endpoint(world, &mut cd, start, "start")?;
    check_endpoint(world, &mut cd, goal, "goal")?;
    let model = &*world.model;
    let dose = DoseField::new(
        &scene.sources,
        scene.background_dose_rate,
        &scene.obstacles,
        options.attenuation,
    );
    let tool = model.default_frame();
    let mut costs = CostModel::new(world, weights, dose, tool, start, goal);
    let uses_terms = weights.0[1] > 0.0 || weights.0[2] > 0.0;
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let res = options.resolution;
    let dof = model.dof();
    let l1 = weights.0[0];
    let h = |q: &[f64]| options.inflation * l1 * distance(q, goal);

    let mut nodes: Vec<Node> = Vec::new();
    let mut index: HashMap<Vec<i32>, usize> = HashMap::new();
    let mut open = BinaryHeap::new();
    nodes.push(Node {
        key: vec![0; dof],
        q: start.to_vec(),
        g: 0.0,
        parent: usize::MAX,
        closed: false,
        edge_ok: true,
        is_goal: false,
        evaluated: true,
        cost: PointCost::default(),
    });
    index.insert(vec![0; dof], 0);
    open.push(Open {
        f: h(start),
        g: 0.0,
        node: 0,
    });
    let mut expansions = 0;
    let mut result = PlanResult::default();
    let mut found = None;
    let mut scratch_q = vec![0.0; dof];

    while let Some(Open { g, node, .. }) = open.pop() {
        if nodes[node].closed || g > nodes[node].g {
            continue;
        }
        // A node is pushed with a lower bound of its cost (a only: b, c >= 0); it is checked and
        // its terms measured only when popped, then pushed again at its true cost. Every
        // lattice edge into a node costs the same (its length and the terms at the node), so
        // the best parent under the bound is the best parent under the true cost.
        if !nodes[node].evaluated {
            nodes[node].evaluated = true;
            if cd.in_collision(world, &nodes[node].q) {
                nodes[node].closed = true;
                nodes[node].g = f64::INFINITY;
                continue;
            }
            if uses_terms {
                let q = std::mem::take(&mut nodes[node].q);
                let pc = costs.at(&mut cd, &q);
                nodes[node].q = q;
                nodes[node].cost = pc;
                let g_true = nodes[nodes[node].parent].g + costs.edge(res, &pc);
                if g_true > g {
                    nodes[node].g = g_true;
                    open.push(Open {
                        f: g_true + h(&nodes[node].q),
                        g: g_true,
                        node,
                    });
                    continue;
                }
            }
        }
        // Lazy edge check, now that the node is the best candidate.
        if !nodes[node].edge_ok {
            let p = nodes[node].parent;
            let e = cd.check_edge(world, &nodes[p].q, &nodes[node].q, options.edge_mode);
            if !e.free {
                // Forget this parent: another one may still reach the node.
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
        if expansions % 64 == 0 && t0.elapsed().as_secs_f64() > options.time_limit {
            result.reason = format!(
                "time limit of {} s reached after {expansions} expansions",
                options.time_limit
            );
            break;
        }
        if expansions > options.max_expansions {
            result.reason = format!("max_expansions ({}) reached", options.max_expansions);
            break;
        }
        let q = nodes[node].q.clone();
        // The goal, when within one step in every joint.
        if q.iter()
            .zip(goal)
            .all(|(a, b)| (a - b).abs() <= res + 1e-12)
        {
            let len = distance(&q, goal);
            let pc = if uses_terms {
                costs.at(&mut cd, goal)
            } else {
                Default::default()
            };
            let g2 = g + costs.edge(len, &pc);
            nodes.push(Node {
                key: Vec::new(),
                q: goal.to_vec(),
                g: g2,
                parent: node,
                closed: false,
                edge_ok: false,
                is_goal: true,
                evaluated: true,
                cost: pc,
            });
            let id = nodes.len() - 1;
            open.push(Open {
                f: g2,
                g: g2,
                node: id,
            });
        }
        for j in 0..dof {
            for step in [-1i32, 1] {
                let mut key = nodes[node].key.clone();
                key[j] += step;
                scratch_q.copy_from_slice(&q);
                scratch_q[j] = start[j] + key[j] as f64 * res;
                if scratch_q[j] < lo[j] || scratch_q[j] > hi[j] {
                    continue;
                }
                let existing = index.get(&key).copied();
                if let Some(id) = existing {
                    if nodes[id].closed {
                        continue;
                    }
                }
                let len = res;
                match existing {
                    Some(id) => {
                        let g2 = g + costs.edge(len, &nodes[id].cost);
                        if g2 < nodes[id].g {
                            nodes[id].g = g2;
                            nodes[id].parent = node;
                            nodes[id].edge_ok = false;
                            open.push(Open {
                                f: g2 + h(&scratch_q),
                                g: g2,
                                node: id,
                            });
                        }
                    }
                    None => {
                        let g2 = g + costs.edge(len, &PointCost::default());
                        nodes.push(Node {
                            key: key.clone(),
                            q: scratch_q.clone(),
                            g: g2,
                            parent: node,
                            closed: false,
                            edge_ok: false,
                            is_goal: false,
                            evaluated: false,
                            cost: PointCost::default(),
                        });
                        let id = nodes.len() - 1;
                        index.insert(key, id);
                        open.push(Open {
                            f: g2 + h(&scratch_q),
                            g: g2,
                            node: id,
                        });
                    }
                }
            }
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
            let (p, c) = shortcut(world, &mut cd, &mut costs, path, options.edge_mode, res);
            path = p;
            result.cost = c;
        }
        result.path = path;
        result.success = true;
        result.reason.clear();
    } else if result.reason.is_empty() {
        result.reason = "no path on the lattice: every reachable node was expanded".into();
    }
    result.planning_time = t0.elapsed().as_secs_f64();
    Ok(result)
}
