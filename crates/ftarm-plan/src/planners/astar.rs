//! A* on a joint-space lattice: the paper's improved A* (IASA, cost of Eq. 1) and plain A*.
//!
//! The lattice is anchored at the start with a step of `resolution` rad in every joint; each
//! node has 2 dof neighbours (one step up or down in one joint) and, within one step of the
//! goal, the goal itself. Evaluation is lazy twice over. A node within the limits is queued at a
//! lower bound of its cost, and only when it comes out of the queue is it checked for collision
//! and are Eq. 1's terms measured (it then goes back at its true cost). Edges are checked
//! (certified by default) only once a search has found a path, and only the edges the returned
//! path keeps (LazySP): an edge that fails is removed from the lattice and the search runs
//! again, reusing every node already measured. The heuristic l1 |q - q_goal| is admissible (every edge costs at least l1 times its
//! length); `inflation` > 1 trades optimality for speed.
//!
//! IASA: a path found at length (Eq. 1's a, which the heuristic bounds exactly), then made
//! cheap under the whole of Eq. 1. First the straight edge: when free, it is returned at once if
//! Eq. 1 is the length alone (nothing is shorter). Else the lattice search at l1 = 1, its path
//! shortcut; it gives up after `search_expansions`, as it does in a narrow passage (the length
//! heuristic leads into a wall, and the search fills the 6-D region in front of it before it
//! backs out), and RRT-Connect (seeded by `seed`) stands in, its path shortcut. With b or c in
//! the cost, that path is then refined under Eq. 1 ([`refine`](super::refine)) and shortcut
//! again, each shortcut kept only where it lowers the Eq. 1 cost. With the dose in the cost,
//! every tree of RRT-Connect's is refined so, and the cheapest under Eq. 1 is kept: the
//! refinement stays on the route it starts from, and the shortest route may pass the source.
//!
//! The lattice search at Eq. 1's full cost, which the paper's improved A* runs, is an option
//! (`search_ratio`, off by default): its heuristic knows only the length term, so at strong b
//! or c weights it grows towards an exhaustive search of the 6-D lattice, and where it did
//! finish its path never cost less than the refined length-only one. When on, its edge costs
//! are Eq. 1's (see [`cost`](super::cost)), the straight edge (when free) is the path to beat
//! (only nodes whose cost so far plus l1 times their distance to the goal is below the edge's
//! are queued), and the path it finds stands in for the refined one. Plain A* (Table 1's
//! baseline): uniform cost (a only), the same lattice and heuristic, no shortcuts, no fallback.

use super::cost::{CostModel, PointCost, Weights};
use super::partial_shortcut::partial_shortcut;
use super::refine::{RefineOptions, refine, split};
use super::rrt::{RrtOptions, Sampler};
use super::search::{Graph, NO_PARENT, Popped, Search, astar};
use super::shortcut::{segment_cost, shortcut};
use super::{Halt, PlanResult, PlanStatus, StopCondition, distance, sole_moved_joint};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::dose::DoseField;
use crate::dose_points::{ArmPoints, DosePoint};
use crate::error::{Result, input};
use hashbrown::HashTable;
use rayon::prelude::*;
use rustc_hash::{FxHashSet, FxHasher};
use std::hash::{Hash, Hasher};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Options of the lattice A* planners.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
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
    /// Linear attenuation coefficient (1/m) for the dose term of the obstacles that have no
    /// `attenuation` or `material` of their own (0: they do not shield).
    pub attenuation: f64,
    /// Where the dose term takes the dose rate: frames of the arm with weights; left out,
    /// each joint's actuator (its frame) and the tool frame, weighted equally.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dose_points: Option<Vec<DosePoint>>,
    /// IASA: the expansions each of its lattice searches may take before it gives up: the
    /// length-only search (l1 = 1) then gives way to RRT-Connect (narrow passages, where the
    /// lattice's length heuristic leads into a wall), the search at Eq. 1's full cost (when
    /// `search_ratio` turns it on) to the refined length-only path.
    pub search_expansions: usize,
    /// IASA with b or c in the cost: how far the lattice search at Eq. 1's full cost may go
    /// after the length-only path (the straight edge when free, else the lattice search at
    /// l1 = 1, else RRT-Connect) has been found: at most this many times the nodes the
    /// length-only search expanded (where the straight edge is free: the lattice steps along
    /// it), never after RRT-Connect, never past `search_expansions`; infinity leaves only
    /// `search_expansions`. Its path, when it finds one, stands in for the length-only path
    /// refined under Eq. 1. The default, 0, leaves it out: on 326 of the weight benchmark's
    /// queries and 40 random ones, that search's path (shortcut) never cost less than the
    /// refined length-only path, and cost up to 32% more (BENCHMARKS.md).
    pub search_ratio: f64,
    /// IASA: the local refinement under Eq. 1 of a path that came from a fallback
    /// (`max_sweeps = 0` turns it off).
    pub refine: RefineOptions,
    /// IASA: partial shortcuts on the length-only path ([`partial_shortcut`](super::partial_shortcut):
    /// one joint at a time straightened between two waypoints, kept where the path gets
    /// shorter by at least [`PARTIAL_SHORTCUT_MIN_GAIN`](super::partial_shortcut::PARTIAL_SHORTCUT_MIN_GAIN)
    /// of its length and the changed edges pass `edge_mode`'s check), seeded by `seed`; in a
    /// narrow passage, where RRT-Connect's paths start far from taut, three times as many:
    /// each tree's path gets half of those before the shortest is chosen (so that the route
    /// is chosen on tightened paths), and the shortest all of them. With b or c in the cost, a
    /// lattice path tightened competes under Eq. 1 with the refinement of the path as found
    /// (the cheaper is returned); RRT-Connect's path is refined tightened. 0 leaves them out.
    /// The default, 300, takes the built-in UR5's paths at l1 = 1 from 2.500 to 2.433 rad on
    /// seed3boxes (+0.9 ms) and from 2.254 to 1.992 rad on the shelf (BENCHMARKS.md).
    pub partial_shortcuts: usize,
    /// IASA: the seed of the RRT-Connect fallback and of the partial shortcuts (the same seed, the same path, unless
    /// `time_limit` cuts the fallback short). Plain A* ignores it.
    pub seed: u64,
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
            dose_points: None,
            search_expansions: 5_000,
            search_ratio: 0.0,
            refine: RefineOptions::default(),
            partial_shortcuts: 300,
            seed: 0,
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

/// What is known of a lattice node, kept across searches.
struct Node {
    q: Vec<f64>,
    /// Checked for collision and `cost` measured (lazily, when first popped).
    evaluated: bool,
    collides: bool,
    /// Eq. 1's terms at q (per unit length).
    cost: PointCost,
}

/// The lattice around the start: nodes by key, the goal as node 1, and the edges found blocked.
struct Lattice<'a> {
    nodes: Vec<Node>,
    /// Each node's lattice coordinates, `dof` per node in node order (the goal's unused).
    keys: Vec<i32>,
    /// The lattice nodes by their coordinates (ids, hashed and compared through `keys`: no
    /// key is allocated).
    index: HashTable<usize>,
    blocked: FxHashSet<(usize, usize)>,
    start: &'a [f64],
    goal: &'a [f64],
    res: f64,
    lo: Vec<f64>,
    hi: Vec<f64>,
    uses_terms: bool,
}

const START: usize = 0;
const GOAL: usize = 1;

/// The hash of a node's lattice coordinates.
fn key_hash(key: &[i32]) -> u64 {
    let mut h = FxHasher::default();
    key.hash(&mut h);
    h.finish()
}

impl Lattice<'_> {
    /// The node at `key`, created (not yet evaluated) when new.
    fn node(&mut self, key: &[i32], q: &[f64]) -> usize {
        let dof = key.len();
        let hash = key_hash(key);
        let keys = &mut self.keys;
        let at = |id: usize| id * dof..(id + 1) * dof;
        if let Some(&id) = self.index.find(hash, |&id| keys[at(id)] == *key) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(Node {
            q: q.to_vec(),
            evaluated: false,
            collides: false,
            cost: PointCost::default(),
        });
        keys.extend_from_slice(key);
        self.index
            .insert_unique(hash, id, |&id| key_hash(&keys[at(id)]));
        id
    }

    /// Node `id`'s lattice coordinates.
    fn key(&self, id: usize) -> &[i32] {
        let dof = self.start.len();
        &self.keys[id * dof..(id + 1) * dof]
    }

    fn is_blocked(&self, a: usize, b: usize) -> bool {
        self.blocked.contains(&(a.min(b), a.max(b)))
    }

    /// Length of the edge into `id` from a neighbour (the goal's edges vary).
    fn edge_len(&self, from: usize, id: usize) -> f64 {
        if id == GOAL {
            distance(&self.nodes[from].q, self.goal)
        } else {
            self.res
        }
    }

    fn evaluate(
        &mut self,
        world: &CollisionWorld,
        cd: &mut CollisionData,
        costs: &mut CostModel<'_>,
        id: usize,
        free_neighbour: Option<usize>,
    ) {
        // A lattice neighbour of a free node differs from it in one joint: only the pairs that
        // joint moves need checking.
        let dof = self.start.len();
        let moved = free_neighbour
            .filter(|&f| f != GOAL && id != GOAL)
            .and_then(|f| {
                let (a, b) = (self.key(f), self.key(id));
                let mut differ = (0..dof).filter(|&j| a[j] != b[j]);
                match (differ.next(), differ.next()) {
                    (Some(j), None) => Some(j),
                    _ => None,
                }
            });
        let n = &mut self.nodes[id];
        n.evaluated = true;
        n.collides = match moved {
            Some(j) => cd.in_collision_after_move(world, &n.q, j),
            None => cd.in_collision(world, &n.q),
        };
        if !n.collides && self.uses_terms {
            n.cost = costs.weighed_at(cd, &n.q);
        }
    }
}

/// The lattice as the search's graph, with what evaluating a node needs. Edges are not
/// checked here (only those of a path found, after the search).
/// A call made once, when the lattice searches of one plan have expanded `at` nodes in all
/// (or when `pass` is called first): the start of the RRT-Connect fallback beside them.
struct Milestone<'m> {
    at: usize,
    expanded: usize,
    reached: Option<Box<dyn FnOnce() + Send + 'm>>,
}

impl Milestone<'_> {
    /// One more expansion.
    fn count(&mut self) {
        self.expanded += 1;
        if self.expanded >= self.at {
            self.pass();
        }
    }

    /// The call, unless it was made already.
    fn pass(&mut self) {
        if let Some(f) = self.reached.take() {
            f();
        }
    }
}

struct LatticeGraph<'s, 'a, 'w, 'm> {
    lattice: &'s mut Lattice<'a>,
    /// Counts the expansions, across the searches of one plan.
    milestone: &'s mut Milestone<'m>,
    world: &'w CollisionWorld,
    cd: &'s mut CollisionData,
    costs: &'s mut CostModel<'w>,
    /// Inflation times l1: the heuristic's factor on the distance to the goal.
    h_scale: f64,
    /// l1: every edge costs at least l1 times its length.
    l1: f64,
    scratch_q: Vec<f64>,
    /// The expanded node's key and configuration, and a neighbour's key.
    base_q: Vec<f64>,
    scratch_key: Vec<i32>,
}

impl Graph for LatticeGraph<'_, '_, '_, '_> {
    fn len(&self) -> usize {
        self.lattice.nodes.len()
    }

    fn heuristic(&self, node: usize) -> f64 {
        self.h_scale * distance(&self.lattice.nodes[node].q, self.lattice.goal)
    }

    fn lower_bound(&self, node: usize) -> f64 {
        self.l1 * distance(&self.lattice.nodes[node].q, self.lattice.goal)
    }

    fn is_goal(&self, node: usize) -> bool {
        node == GOAL
    }

    // A node is queued at a lower bound of its cost (a only: b, c >= 0), measured when
    // popped, then queued again at its true cost. Every lattice edge into a node costs the
    // same (its length and the terms at the node), so the best parent under the bound is the
    // best parent under the true cost.
    fn on_pop(&mut self, node: usize, parent: usize) -> Popped {
        let l = &mut *self.lattice;
        if l.nodes[node].evaluated {
            return Popped::Accept;
        }
        let free_parent = (parent != NO_PARENT).then_some(parent);
        l.evaluate(self.world, self.cd, self.costs, node, free_parent);
        if l.nodes[node].collides {
            return Popped::Reject;
        }
        Popped::Measured(
            self.costs
                .edge(l.edge_len(parent, node), &l.nodes[node].cost),
        )
    }

    fn expand(&mut self, node: usize, out: &mut Vec<(usize, f64)>) {
        self.milestone.count();
        let l = &mut *self.lattice;
        let dof = l.start.len();
        self.base_q.clear();
        self.base_q.extend_from_slice(&l.nodes[node].q);
        self.scratch_key.clear();
        self.scratch_key.extend_from_slice(l.key(node));
        // The goal, when within one step in every joint.
        if self
            .base_q
            .iter()
            .zip(l.goal)
            .all(|(a, b)| (a - b).abs() <= l.res + 1e-12)
        {
            out.push((GOAL, 0.0));
        }
        for j in 0..dof {
            for step in [-1i32, 1] {
                self.scratch_key[j] += step;
                self.scratch_q.copy_from_slice(&self.base_q);
                self.scratch_q[j] = l.start[j] + self.scratch_key[j] as f64 * l.res;
                if (l.lo[j]..=l.hi[j]).contains(&self.scratch_q[j]) {
                    out.push((l.node(&self.scratch_key, &self.scratch_q), 0.0));
                }
                self.scratch_key[j] -= step;
            }
        }
        out.retain(|&(id, _)| {
            !(l.is_blocked(node, id) || l.nodes[id].evaluated && l.nodes[id].collides)
        });
        for (id, cost) in out.iter_mut() {
            *cost = self.costs.edge(l.edge_len(node, *id), &l.nodes[*id].cost);
        }
    }
}

/// Where a path came from: what IASA's Eq. 1 search may spend after the length-only path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Route {
    /// The straight edge.
    Direct,
    /// A lattice search.
    Lattice,
    /// The RRT-Connect fallback.
    Sampled,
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
    plan_routed(world, scene, start, goal, variant, options, true).map(|(r, ..)| r)
}

/// Paths of other routes than the one a plan took: the RRT-Connect fallback's other trees.
type OtherRoutes = Vec<Vec<Vec<f64>>>;

/// [`plan`], where its path came from, and (from the RRT-Connect fallback) the other trees'
/// paths. `tighten_lattice`: whether a lattice path at length only gets the partial shortcuts
/// (a path from the RRT-Connect fallback always does).
fn plan_routed(
    world: &CollisionWorld,
    scene: &crate::scene::Scene,
    start: &[f64],
    goal: &[f64],
    variant: Variant,
    options: &AStarOptions,
    tighten_lattice: bool,
) -> Result<(PlanResult, Route, OtherRoutes)> {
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
    if options.search_ratio.is_nan() || options.search_ratio < 0.0 {
        return Err(input(
            "search_ratio",
            format!(
                "must be >= 0 (infinity allowed), got {}",
                options.search_ratio
            ),
        ));
    }
    let weights = match variant {
        Variant::Improved => Weights::new(options.weights)?,
        Variant::Plain => Weights([1.0, 0.0, 0.0]),
    };
    options.refine.validate()?;
    let uses_terms = weights.0[1] > 0.0 || weights.0[2] > 0.0;
    // IASA's lattice search may give up early: a fallback's path, refined under Eq. 1,
    // stands in.
    let falls_back = variant == Variant::Improved;
    StopCondition::new(options.time_limit, options.max_expansions)?;
    options.edge_mode.validate("edge_mode")?;
    let mut cd = CollisionData::new(world);
    if let Some(r) = super::screen_endpoints(world, &mut cd, start, goal, t0)? {
        return Ok((r, Route::Direct, Vec::new()));
    }
    if let Some(r) = super::already_there(start, goal, t0) {
        return Ok((r, Route::Direct, Vec::new()));
    }
    let model = &*world.model;
    let dose = DoseField::of_scene(scene, options.attenuation)?;
    let tool = model.default_frame();
    let points = ArmPoints::resolve(model, options.dose_points.as_deref())?;
    let mut costs = CostModel::new(world, weights, dose, tool, points, start, goal);
    let dof = model.dof();
    let mut lattice = Lattice {
        nodes: Vec::new(),
        keys: Vec::new(),
        index: HashTable::new(),
        blocked: FxHashSet::default(),
        start,
        goal,
        res: options.resolution,
        lo: model.lower_limits().to_vec(),
        hi: model.upper_limits().to_vec(),
        uses_terms,
    };
    lattice.node(&vec![0; dof], start);
    // The goal is not on the lattice: its coordinates are never looked up.
    lattice.keys.extend(std::iter::repeat_n(i32::MIN, dof));
    lattice.nodes.push(Node {
        q: goal.to_vec(),
        evaluated: false,
        collides: false,
        cost: PointCost::default(),
    });
    // The endpoints are known free; their terms are measured now.
    for id in [START, GOAL] {
        lattice.evaluate(world, &mut cd, &mut costs, id, None);
    }
    // The straight edge, when free, is the path to beat (IASA): the shortest outright when
    // Eq. 1 is the length alone, else the search queues only what could cost less.
    let mut direct = None;
    if variant == Variant::Improved && cd.check_edge(world, start, goal, options.edge_mode).free {
        let path = vec![start.to_vec(), goal.to_vec()];
        let cost = segment_cost(&mut costs, &mut cd, start, goal, options.resolution);
        if !uses_terms {
            let r = PlanResult {
                status: PlanStatus::Solved,
                path,
                cost,
                planning_time: t0.elapsed().as_secs_f64(),
                ..PlanResult::default()
            };
            return Ok((r, Route::Direct, Vec::new()));
        }
        direct = Some((path, cost));
    }
    let mut expansions = 0;
    let mut route = Route::Lattice;
    // IASA with b or c in the cost: the length-only path first (the straight edge when free).
    // What it took bounds what the Eq. 1 search may spend; after RRT-Connect the lattice
    // has shown it leads into a wall, and the Eq. 1 search (with a weaker heuristic) is not
    // run at all.
    let mut length_only: Option<(PlanResult, Route, OtherRoutes)> = None;
    let budget = if !falls_back {
        options.max_expansions
    } else if !uses_terms {
        options.search_expansions
    } else {
        let spent = if direct.is_some() {
            lattice_steps(start, goal, options.resolution)
        } else {
            let lo = AStarOptions {
                weights: [1.0, 0.0, 0.0],
                time_limit: (options.time_limit - t0.elapsed().as_secs_f64()).max(1e-3),
                // Refined here, under the full Eq. 1, not there.
                refine: RefineOptions {
                    max_sweeps: 0,
                    ..options.refine
                },
                ..options.clone()
            };
            // Untightened on the lattice: the refinement starts from it, the tightened path
            // competes with the refined one below.
            let (mut r, r_route, others) =
                plan_routed(world, scene, start, goal, variant, &lo, false)?;
            expansions += r.nodes_expanded;
            if !r.success() {
                r.nodes_expanded = expansions;
                r.planning_time = t0.elapsed().as_secs_f64();
                return Ok((r, r_route, others));
            }
            let spent = if r_route == Route::Sampled {
                0
            } else {
                r.nodes_expanded
            };
            length_only = Some((r, r_route, others));
            spent
        };
        let allowed = options.search_ratio * spent as f64;
        if allowed >= options.search_expansions as f64 {
            options.search_expansions
        } else if allowed > 0.0 {
            allowed.ceil() as usize
        } else {
            0
        }
    };
    let stop = StopCondition {
        started: t0,
        ..StopCondition::new(
            options.time_limit,
            expansions
                .saturating_add(budget)
                .min(options.max_expansions),
        )?
    };
    let mut result = PlanResult::default();
    // Whether a search gave up (its expansions spent): the fallback's path is then refined
    // under Eq. 1.
    let mut gave_up = false;
    // With b or c in the cost: the length-only lattice path as found, before the refinement.
    let mut untightened: Option<Vec<Vec<f64>>> = None;
    // Edges proven free, so a search that finds them again does not check them twice.
    let mut proven: FxHashSet<(usize, usize)> = FxHashSet::default();
    // At length only, the RRT-Connect fallback starts beside the lattice search once that has
    // spent `FALLBACK_START` of its expansions, on a second thread where the pool has one: in
    // a narrow passage or on a long motion the search spends them in vain (on the shelf, about
    // a third of the planning time). It is stopped as soon as the search ends otherwise, and used
    // only where the sequential order would have run it: the same path on one thread or two.
    let speculate = falls_back && !uses_terms && budget > 0;
    let cancel = AtomicBool::new(false);
    let fallback_limit = (options.time_limit - t0.elapsed().as_secs_f64()).max(1e-3);
    let speculative: OnceLock<Result<(PlanResult, OtherRoutes)>> = OnceLock::new();
    rayon::scope(|scope| {
        let mut milestone = Milestone {
            at: if speculate {
                ((budget as f64 * FALLBACK_START).ceil() as usize).max(1)
            } else {
                usize::MAX
            },
            expanded: 0,
            reached: speculate.then(|| {
                let mut fc = costs.clone();
                let (cancel, speculative) = (&cancel, &speculative);
                Box::new(move || {
                    scope.spawn(move |_| {
                        let mut fd = CollisionData::new(world);
                        let r = sampled_path(
                            world,
                            &mut fd,
                            &mut fc,
                            start,
                            goal,
                            fallback_limit,
                            options,
                            Some(cancel),
                        );
                        let _ = speculative.set(r);
                    })
                }) as Box<dyn FnOnce() + Send + '_>
            }),
        };
        loop {
            if budget == 0 {
                // No Eq. 1 search: the straight edge or the length-only path, refined.
                match direct.take() {
                    Some((p, c)) => {
                        (result.path, result.cost, result.status) = (p, c, PlanStatus::Solved);
                        route = Route::Direct;
                        gave_up = true;
                    }
                    None => result.status = PlanStatus::ExpansionLimit,
                }
                break;
            }
            let mut graph = LatticeGraph {
                lattice: &mut lattice,
                milestone: &mut milestone,
                world,
                cd: &mut cd,
                costs: &mut costs,
                h_scale: options.inflation * weights.0[0],
                l1: weights.0[0],
                scratch_q: vec![0.0; dof],
                base_q: Vec::with_capacity(dof),
                scratch_key: Vec::with_capacity(dof),
            };
            let found = astar(
                &mut graph,
                START,
                &stop,
                &mut expansions,
                "no path on the lattice: every reachable node was expanded",
                direct.as_ref().map_or(f64::INFINITY, |(_, c)| *c),
            );
            let (ids, cost) = match found {
                Search::Found(ids, cost) => (ids, cost),
                // Nothing beats the straight edge, or nothing better was found in time.
                Search::Failed(status, _) if direct.is_some() => {
                    gave_up = status == PlanStatus::ExpansionLimit;
                    let (p, c) = direct.take().unwrap();
                    route = Route::Direct;
                    result.path = p;
                    result.cost = c;
                    result.status = PlanStatus::Solved;
                    break;
                }
                Search::Failed(status, reason) => {
                    result.status = status;
                    result.reason = reason;
                    break;
                }
            };
            let path: Vec<Vec<f64>> = ids.iter().map(|&k| lattice.nodes[k].q.clone()).collect();
            let mut edge_free = |cd: &mut CollisionData, k: usize| -> bool {
                let (a, b) = (ids[k], ids[k + 1]);
                let e = (a.min(b), a.max(b));
                if proven.contains(&e) {
                    return true;
                }
                // A lattice edge moves one joint from a free node: path[k] held still is the
                // free edge it differs from in that joint alone.
                let moved = sole_moved_joint(&path[k], &path[k + 1]);
                if cd
                    .check_edge_after_move(world, &path[k], &path[k + 1], options.edge_mode, moved)
                    .free
                {
                    proven.insert(e);
                    true
                } else {
                    lattice.blocked.insert(e);
                    false
                }
            };
            let outcome = if variant == Variant::Improved && options.shortcut {
                shortcut(
                    world,
                    &mut cd,
                    &mut costs,
                    &path,
                    options.edge_mode,
                    options.resolution,
                    &mut edge_free,
                )
            } else {
                match (0..path.len() - 1).find(|&k| !edge_free(&mut cd, k)) {
                    Some(_) => None,
                    None => Some((path.clone(), cost)),
                }
            };
            // A blocked lattice edge: search again without it.
            let Some((p, c)) = outcome else { continue };
            (result.path, result.cost) = match direct.take() {
                Some((dp, dc)) if dc <= c => {
                    route = Route::Direct;
                    (dp, dc)
                }
                _ => (p, c),
            };
            result.status = PlanStatus::Solved;
            break;
        }
        if result.status == PlanStatus::ExpansionLimit && expansions < options.max_expansions {
            // Spent: the fallback is needed, started now if the milestone was not passed.
            milestone.pass();
        } else {
            cancel.store(true, Ordering::Relaxed);
        }
    });
    let speculative = speculative.into_inner();
    let mut other_routes = OtherRoutes::new();
    // A search that spent its expansions gives way: with b or c in the cost to the length-only
    // path, at length only to RRT-Connect.
    if falls_back
        && result.status == PlanStatus::ExpansionLimit
        && expansions < options.max_expansions
    {
        gave_up = true;
        let fallback = match length_only.take() {
            Some((r, r_route, others)) => {
                route = r_route;
                other_routes = others;
                if r_route == Route::Lattice && tighten_lattice && options.partial_shortcuts > 0 {
                    untightened = Some(r.path.clone());
                }
                r
            }
            None => {
                route = Route::Sampled;
                let (r, others) = match speculative {
                    Some(r) => r?,
                    None => {
                        let remaining = (options.time_limit - t0.elapsed().as_secs_f64()).max(1e-3);
                        sampled_path(
                            world, &mut cd, &mut costs, start, goal, remaining, options, None,
                        )?
                    }
                };
                other_routes = others;
                expansions += r.nodes_expanded;
                r
            }
        };
        if fallback.success() {
            result.cost = fallback
                .path
                .windows(2)
                .map(|e| segment_cost(&mut costs, &mut cd, &e[0], &e[1], options.resolution))
                .sum();
            result.path = fallback.path;
            result.status = PlanStatus::Solved;
            result.reason.clear();
        } else {
            result.status = fallback.status;
            result.reason = fallback.reason;
        }
    }
    // The length-only path tightened: at l1 = 1 the result itself (a lattice path only where
    // `tighten_lattice` asks); with b or c, RRT-Connect's came tightened from the recursive
    // call above, and a lattice path, tightened, competes with its refinement under Eq. 1
    // (which starts from the path as found: from the tightened one, it settles in local
    // optima of more dose on the weight benchmark, BENCHMARKS.md).
    let tighten = falls_back
        && options.partial_shortcuts > 0
        && (route == Route::Sampled || tighten_lattice)
        && result.success();
    let deadline = deadline_of(t0, options.time_limit);
    let tries = match route {
        Route::Sampled => sampled_route_tries(options),
        _ => options.partial_shortcuts,
    };
    let tighten_path = |p: &[Vec<f64>], cd: &mut CollisionData, length: &mut CostModel<'_>| {
        partial_shortcut(
            world,
            cd,
            length,
            p,
            options.edge_mode,
            options.resolution,
            tries,
            options.seed,
            Halt {
                deadline,
                cancel: None,
            },
        )
    };
    let candidate = untightened
        .filter(|p| tighten && uses_terms && p.len() > 2)
        .map(|p| {
            let mut length = costs.clone();
            length.weights = Weights([1.0, 0.0, 0.0]);
            (p, length)
        });
    let refining = falls_back && gave_up && result.success() && options.refine.max_sweeps > 0;
    // With the dose in the cost, each of RRT-Connect's routes is refined and the cheapest
    // under Eq. 1 is kept: the route chosen by length alone may pass far nearer the source
    // than another tree's, and the refinement stays on its route. (Not for b alone: its
    // clearance and manipulability terms are local, each route refines to much the same.)
    let starts: Vec<&[Vec<f64>]> =
        if uses_terms && weights.0[2] > 0.0 && !costs.dose.is_zero() && !other_routes.is_empty() {
            std::iter::once(result.path.as_slice())
                .chain(other_routes.iter().map(|p| p.as_slice()))
                .collect()
        } else {
            Vec::new()
        };
    // The refinement and the candidate's tightening share nothing (each its own workspaces):
    // on two threads where the pool has them, and the same paths on one.
    let (refined, tightened) = rayon::join(
        || {
            refining.then(|| {
                let (p, c) = if starts.is_empty() {
                    refined_route(world, &mut cd, &mut costs, &result.path, options)
                } else {
                    // Each route with its own workspaces; the choice in route order (the
                    // length-only choice first), so the thread count changes nothing.
                    let shared: &CostModel<'_> = &costs;
                    let outcomes: Vec<(Vec<Vec<f64>>, f64)> = starts
                        .par_iter()
                        .map(|p| {
                            let mut cd = CollisionData::new(world);
                            let mut costs = shared.clone();
                            refined_route(world, &mut cd, &mut costs, p, options)
                        })
                        .collect();
                    outcomes
                        .into_iter()
                        .reduce(|best, o| if o.1 < best.1 { o } else { best })
                        .expect("at least the length-only route")
                };
                (c < result.cost).then_some((p, c))
            })
        },
        || {
            candidate.map(|(p, mut length)| {
                let mut cd = CollisionData::new(world);
                tighten_path(&p, &mut cd, &mut length).0
            })
        },
    );
    if let Some(Some((p, c))) = refined {
        (result.path, result.cost) = (p, c);
    }
    if tighten && !uses_terms && result.path.len() > 2 {
        let (q, c) = tighten_path(&result.path, &mut cd, &mut costs);
        if c < result.cost {
            (result.path, result.cost) = (q, c);
        }
    }
    if let Some(q) = tightened {
        // result.cost is segment_cost's measure of its path (the refinement's test checks
        // it); the tightened path is measured the same way, until it costs as much.
        let mut c = 0.0;
        for e in q.windows(2) {
            c += segment_cost(&mut costs, &mut cd, &e[0], &e[1], options.resolution);
            if c >= result.cost {
                break;
            }
        }
        if c < result.cost {
            (result.path, result.cost) = (q, c);
        }
    }
    result.nodes_expanded = expansions;
    result.planning_time = t0.elapsed().as_secs_f64();
    Ok((result, route, other_routes))
}

/// `path` refined under Eq. 1 and shortcut again (the shortcuts kept where they lower the
/// cost), and its Eq. 1 cost.
fn refined_route(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    options: &AStarOptions,
) -> (Vec<Vec<f64>>, f64) {
    let (p, c) = refine(
        world,
        cd,
        costs,
        path,
        options.edge_mode,
        options.resolution,
        &options.refine,
    );
    // The refinement leaves a waypoint every 0.3 rad or so: the shortcuts keep those that
    // Eq. 1 needs (each kept edge was certified by the refinement).
    let mut free = |_: &mut CollisionData, _: usize| true;
    match shortcut(
        world,
        cd,
        costs,
        &p,
        options.edge_mode,
        options.resolution,
        &mut free,
    ) {
        Some((q, cq)) if cq <= c => (q, cq),
        _ => (p, c),
    }
}

/// The lattice steps along the straight edge from `a` to `b` (the sum over joints of
/// |b_j - a_j| / step): the expansions a length-only search takes where nothing is in the
/// way.
fn lattice_steps(a: &[f64], b: &[f64], step: f64) -> usize {
    let steps: f64 = a.iter().zip(b).map(|(x, y)| (y - x).abs() / step).sum();
    steps.ceil() as usize
}

/// The share of its expansions the length-only lattice search spends before the RRT-Connect
/// fallback starts beside it (a second thread's work, wasted where the search then succeeds,
/// and slowing it where the two threads share a core). Set from the tuning queries (random
/// blocked pairs in seed3boxes, indoor_table and the shelf, both UR5s, stream 20261222, and
/// the three scenes' own queries): of 126 length-only searches, the 7 that succeeded took 35
/// to 1,331 of the 5,000 expansions, 5 of them under 300. It changes when the path is found,
/// never which path.
const FALLBACK_START: f64 = 0.2;
/// The longest edge the RRT-Connect fallback grows by (rad): a tenth of a UR5 joint's range
/// of 4 pi. Its path is shortcut and refined, so fewer, longer edges cost nothing in the end.
const FALLBACK_RANGE: f64 = 1.0;
/// How far beyond the endpoints' box the RRT-Connect fallback samples first (rad).
const FALLBACK_MARGIN: f64 = std::f64::consts::FRAC_PI_2;
/// The samples it draws in that box before it samples the whole range.
const FALLBACK_BOX_SAMPLES: usize = 20_000;
/// The trees it grows (each seeded from `seed`), keeping the cheapest path.
const FALLBACK_TREES: usize = 4;
/// Each tree's path gets `partial_shortcuts * FALLBACK_TRIES_FACTOR / FALLBACK_TREE_SHARE`
/// partial shortcuts before the cheapest is chosen, which then gets all of them: enough to
/// tell the routes apart, the rest spent on one (built-in UR5 on the shelf at 300 tries, seeds
/// 0-19: half per tree gave a median 0.5% shorter than a third, and a full share per tree no
/// shorter at 1.2 times the time).
const FALLBACK_TREE_SHARE: usize = 2;
/// How many times `partial_shortcuts` a narrow passage's RRT-Connect paths get: they start
/// far from taut. Chosen on seeds 0-19 of the shelf at l1 = 1 (300 tries times 1, 10/3 and 10:
/// the median path 3.1%, 2.1% and 1.0% above the best known on the built-in UR5, 2.9%, 1.8%
/// and 1.5% on the mesh UR5; planning time +17% and +48% on the built-in one), the least of
/// them within 3% on both robots with room for seeds not tuned on, rounded down: at 3, 2.1%
/// and 1.9% on those seeds.
const FALLBACK_TRIES_FACTOR: usize = 3;

/// The partial shortcuts of a narrow passage's chosen path: RRT-Connect's paths are far from
/// taut, so they get `FALLBACK_TRIES_FACTOR` times `partial_shortcuts`.
fn sampled_route_tries(options: &AStarOptions) -> usize {
    options
        .partial_shortcuts
        .saturating_mul(FALLBACK_TRIES_FACTOR)
}
/// The spacing of the waypoints its path is split into for the second round of shortcuts
/// (rad): the lattice step.
const FALLBACK_SPACING: f64 = 0.1;

/// The length-only search's fallback: an RRT-Connect path (every edge certified as the
/// options say), shortcut under Eq. 1, and the other trees' paths (in tree order, each as
/// shortcut and tightened as the chosen one was before the choice). `nodes_expanded` counts
/// its samples. `cancel`, once raised, stops it early (its result is then not used).
#[allow(clippy::too_many_arguments)]
fn sampled_path(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    start: &[f64],
    goal: &[f64],
    time_limit: f64,
    options: &AStarOptions,
    cancel: Option<&AtomicBool>,
) -> Result<(PlanResult, Vec<Vec<Vec<f64>>>)> {
    let rrt = RrtOptions {
        seed: options.seed,
        range: FALLBACK_RANGE,
        time_limit,
        edge_mode: options.edge_mode,
        ..RrtOptions::default()
    };
    // First within the box spanned by the endpoints, FALLBACK_MARGIN wider on every side: a
    // path through the whole range (4 pi per joint on a UR5) winds its joints a full turn
    // where no obstacle asks for it, and shortcuts and refinement keep its detour.
    let (lower, upper) = (world.model.lower_limits(), world.model.upper_limits());
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..start.len())
        .map(|j| {
            let (a, b) = (start[j].min(goal[j]), start[j].max(goal[j]));
            (
                (a - FALLBACK_MARGIN).max(lower[j]),
                (b + FALLBACK_MARGIN).min(upper[j]),
            )
        })
        .unzip();
    // Pieces of certified edges are certified, so the shortcuts need check only their own.
    let mut free = |_: &mut CollisionData, _: usize| true;
    let t0 = Instant::now();
    // A few trees, each shortcut over its waypoints as found; the cheapest goes on. Paths of
    // different trees pass the obstacles on different sides, and shortcuts keep the side.
    // They grow in parallel, each with its own workspaces; the choice runs in tree order, so
    // the thread count changes nothing.
    let deadline = deadline_of(t0, time_limit);
    let shared: &CostModel<'_> = costs;
    let trees: Vec<Result<(PlanResult, usize)>> = (0..FALLBACK_TREES)
        .into_par_iter()
        .map(|k| {
            let mut cd = CollisionData::new(world);
            let mut costs = shared.clone();
            let seed = options
                .seed
                .wrapping_mul(FALLBACK_TREES as u64)
                .wrapping_add(k as u64);
            let left = (time_limit - t0.elapsed().as_secs_f64()).max(1e-3);
            let tree = RrtOptions {
                seed,
                time_limit: left,
                ..rrt.clone()
            };
            let boxed = RrtOptions {
                max_samples: FALLBACK_BOX_SAMPLES,
                ..tree.clone()
            };
            let mut samples = 0;
            let halt = Halt {
                deadline: None,
                cancel,
            };
            let mut r = super::rrt::plan_within(
                world,
                start,
                goal,
                Sampler::RrtConnect,
                &boxed,
                &lo,
                &hi,
                halt,
            )?;
            if r.status == PlanStatus::ExpansionLimit {
                let rest = RrtOptions {
                    time_limit: (left - r.planning_time).max(1e-3),
                    ..tree
                };
                samples += r.nodes_expanded;
                r = super::rrt::plan_within(
                    world,
                    start,
                    goal,
                    Sampler::RrtConnect,
                    &rest,
                    &lower,
                    &upper,
                    halt,
                )?;
            }
            samples += r.nodes_expanded;
            if !r.success() {
                return Ok((r, samples));
            }
            let mut free = |_: &mut CollisionData, _: usize| true;
            if let Some((p, c)) = shortcut(
                world,
                &mut cd,
                &mut costs,
                &r.path,
                options.edge_mode,
                options.resolution,
                &mut free,
            ) {
                (r.path, r.cost) = (p, c);
            }
            if options.partial_shortcuts > 0 {
                // Each tree's path tightened before the choice: its route, not how taut the
                // first shortcuts left it, then decides.
                let halt = Halt { deadline, cancel };
                (r.path, r.cost) =
                    tightened(world, &mut cd, &mut costs, &r.path, options, seed, halt);
            }
            Ok((r, samples))
        })
        .collect();
    let mut best: Option<usize> = None;
    let mut samples = 0;
    let mut last = PlanResult::default();
    let mut found: Vec<PlanResult> = Vec::with_capacity(FALLBACK_TREES);
    for tree in trees {
        let (r, n) = tree?;
        samples += n;
        if !r.success() {
            last = r;
        } else {
            if best.is_none_or(|b| r.cost < found[b].cost) {
                best = Some(found.len());
            }
            found.push(r);
        }
    }
    let Some(best) = best else {
        last.nodes_expanded = samples;
        return Ok((last, Vec::new()));
    };
    let mut r = found.remove(best);
    let others: Vec<Vec<Vec<f64>>> = found.into_iter().map(|t| t.path).collect();
    r.nodes_expanded = samples;
    if options.partial_shortcuts == 0 {
        // Again over the path split finely: a taut path where the first pass's few waypoints
        // leave corners.
        let dense = split(&r.path, FALLBACK_SPACING);
        if let Some((p, c)) = shortcut(
            world,
            cd,
            costs,
            &dense,
            options.edge_mode,
            options.resolution,
            &mut free,
        ) {
            (r.path, r.cost) = (p, c);
        }
    }
    Ok((r, others))
}

/// `path` shortcut again split finely, then given `options.partial_shortcuts /
/// FALLBACK_TREE_SHARE` partial shortcuts drawn from `seed`, and its Eq. 1 cost.
fn tightened(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    options: &AStarOptions,
    seed: u64,
    halt: Halt<'_>,
) -> (Vec<Vec<f64>>, f64) {
    let mut free = |_: &mut CollisionData, _: usize| true;
    let dense = split(path, FALLBACK_SPACING);
    let p = match shortcut(
        world,
        cd,
        costs,
        &dense,
        options.edge_mode,
        options.resolution,
        &mut free,
    ) {
        Some((p, _)) => p,
        None => dense,
    };
    partial_shortcut(
        world,
        cd,
        costs,
        &p,
        options.edge_mode,
        options.resolution,
        sampled_route_tries(options) / FALLBACK_TREE_SHARE,
        seed,
        halt,
    )
}

/// `time_limit` s after `t0`; none when the clock cannot hold it.
fn deadline_of(t0: Instant, time_limit: f64) -> Option<Instant> {
    std::time::Duration::try_from_secs_f64(time_limit)
        .ok()
        .and_then(|d| t0.checked_add(d))
}

/// The A* on the joint lattice as a [`Planner`](super::Planner): the improved one (Eq. 1's
/// cost) or the plain one.
#[derive(Clone, Debug)]
pub struct LatticeAStar {
    /// Improved (Eq. 1) or plain.
    pub variant: Variant,
    /// Its options.
    pub options: AStarOptions,
}

impl super::Planner for LatticeAStar {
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
