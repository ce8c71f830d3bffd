//! Sampling planners of Table 1's baselines: RRT (one tree grown from the start with a goal
//! bias) and RRT-Connect (two trees, each grown towards the other). Samples are uniform within
//! the joint limits, drawn from a ChaCha8 stream seeded by `seed`, so a seed gives the same
//! path on any machine and thread count (unless `time_limit` cuts the run short). Every edge is checked (certified by default); paths
//! are returned as found, without shortcuts (`smooth()` them as needed).

use super::{Halt, PlanResult, PlanStatus, StopCondition, distance};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::error::{Result, input};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Options of the sampling planners.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtOptions {
    pub seed: u64,
    /// Longest edge added in one step (joint-space distance, rad).
    pub range: f64,
    /// RRT: share of samples drawn at the goal.
    pub goal_bias: f64,
    pub time_limit: f64,
    pub max_samples: usize,
    pub edge_mode: EdgeMode,
}

impl Default for RrtOptions {
    fn default() -> Self {
        RrtOptions {
            seed: 0,
            range: 0.5,
            goal_bias: 0.05,
            time_limit: 5.0,
            max_samples: 100_000,
            edge_mode: EdgeMode::Certified,
        }
    }
}

/// Which sampling planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampler {
    Rrt,
    RrtConnect,
}

struct Tree {
    q: Vec<Vec<f64>>,
    parent: Vec<usize>,
}

impl Tree {
    fn new(root: &[f64]) -> Tree {
        Tree {
            q: vec![root.to_vec()],
            parent: vec![usize::MAX],
        }
    }

    fn nearest(&self, x: &[f64]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, q) in self.q.iter().enumerate() {
            let d: f64 = q.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum();
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    fn branch(&self, mut k: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        while k != usize::MAX {
            out.push(self.q[k].clone());
            k = self.parent[k];
        }
        out
    }
}

fn steer(from: &[f64], to: &[f64], range: f64) -> (Vec<f64>, bool) {
    let d = distance(from, to);
    if d <= range {
        return (to.to_vec(), true);
    }
    let s = range / d;
    (
        from.iter().zip(to).map(|(a, b)| a + s * (b - a)).collect(),
        false,
    )
}

/// Outcome of growing a tree towards a configuration.
enum Grow {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn extend(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    tree: &mut Tree,
    x: &[f64],
    o: &RrtOptions,
) -> Grow {
    let near = tree.nearest(x);
    let (q, reached) = steer(&tree.q[near], x, o.range);
    if cd.in_collision(world, &q) || !cd.check_edge(world, &tree.q[near], &q, o.edge_mode).free {
        return Grow::Trapped;
    }
    tree.q.push(q);
    tree.parent.push(near);
    let id = tree.q.len() - 1;
    if reached {
        Grow::Reached(id)
    } else {
        Grow::Advanced(id)
    }
}

/// The shortest edge a tree grows by (rad or m).
pub const MIN_RANGE: f64 = 1e-4;

/// Plan from `start` to `goal`, sampling uniformly within the joint limits.
pub fn plan(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    sampler: Sampler,
    o: &RrtOptions,
) -> Result<PlanResult> {
    let model = &*world.model;
    plan_within(
        world,
        start,
        goal,
        sampler,
        o,
        &model.lower_limits(),
        &model.upper_limits(),
        Halt::default(),
    )
}

/// Plan from `start` to `goal`, sampling uniformly within [`lo`, `hi`] (which the caller keeps
/// within the joint limits). `halt` reached stops it as the time limit does (status
/// `TimeLimit`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_within(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    sampler: Sampler,
    o: &RrtOptions,
    lo: &[f64],
    hi: &[f64],
    halt: Halt<'_>,
) -> Result<PlanResult> {
    let t0 = Instant::now();
    if !(o.range.is_finite() && o.range >= MIN_RANGE) {
        return Err(input(
            "range",
            format!(
                "must be finite and at least {MIN_RANGE} rad (shorter steps add nodes, not \
                 precision: edges are checked whole), got {}",
                o.range
            ),
        ));
    }
    if !(0.0..=1.0).contains(&o.goal_bias) {
        return Err(input(
            "goal_bias",
            format!("must lie in [0, 1], got {}", o.goal_bias),
        ));
    }
    let stop = StopCondition {
        started: t0,
        ..StopCondition::new(o.time_limit, o.max_samples)?
    };
    o.edge_mode.validate("edge_mode")?;
    let mut cd = CollisionData::new(world);
    if let Some(r) = super::screen_endpoints(world, &mut cd, start, goal, t0)? {
        return Ok(r);
    }
    if let Some(r) = super::already_there(start, goal, t0) {
        return Ok(r);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let sample = |rng: &mut ChaCha8Rng| -> Vec<f64> {
        lo.iter()
            .zip(hi)
            .map(|(a, b)| {
                let (a, b) = (a.max(-1e3), b.min(1e3));
                if b > a { rng.random_range(a..b) } else { a }
            })
            .collect()
    };
    let mut result = PlanResult::default();
    let mut a = Tree::new(start);
    let mut b = Tree::new(goal);
    let mut a_is_start = true;
    let mut samples = 0;
    let mut path = None;
    while path.is_none() {
        samples += 1;
        if let Some((status, reason)) = stop.reached(samples, "max_samples") {
            result.status = status;
            result.reason = reason;
            break;
        }
        if halt.reached() {
            result.status = PlanStatus::TimeLimit;
            result.reason = "stopped early by its caller".into();
            break;
        }
        match sampler {
            Sampler::Rrt => {
                let x = if rng.random::<f64>() < o.goal_bias {
                    goal.to_vec()
                } else {
                    sample(&mut rng)
                };
                if let Grow::Reached(id) | Grow::Advanced(id) =
                    extend(world, &mut cd, &mut a, &x, o)
                {
                    let q = a.q[id].clone();
                    if distance(&q, goal) <= o.range
                        && cd.check_edge(world, &q, goal, o.edge_mode).free
                    {
                        let mut p = a.branch(id);
                        p.reverse();
                        if p.last().map(|l| l.as_slice()) != Some(goal) {
                            p.push(goal.to_vec());
                        }
                        path = Some(p);
                    }
                }
            }
            Sampler::RrtConnect => {
                let x = sample(&mut rng);
                let new = match extend(world, &mut cd, &mut a, &x, o) {
                    Grow::Reached(id) | Grow::Advanced(id) => Some(id),
                    Grow::Trapped => None,
                };
                if let Some(id) = new {
                    let target = a.q[id].clone();
                    // Connect: grow the other tree towards the new node until it gets there
                    // (or the time runs out: a long way in short steps takes many).
                    let mut steps = 0usize;
                    loop {
                        steps += 1;
                        if steps % 256 == 0 && t0.elapsed().as_secs_f64() > o.time_limit
                            || halt.reached()
                        {
                            break;
                        }
                        match extend(world, &mut cd, &mut b, &target, o) {
                            Grow::Advanced(_) => continue,
                            Grow::Trapped => break,
                            Grow::Reached(jd) => {
                                let (mut pa, pb) = (a.branch(id), b.branch(jd));
                                pa.reverse();
                                // pb starts at the joint node, which equals pa's last.
                                pa.extend(pb.into_iter().skip(1));
                                if !a_is_start {
                                    pa.reverse();
                                }
                                path = Some(pa);
                                break;
                            }
                        }
                    }
                }
                std::mem::swap(&mut a, &mut b);
                a_is_start = !a_is_start;
            }
        }
    }
    result.nodes_expanded = samples;
    if let Some(p) = path {
        result.cost = super::joint_length(&p);
        result.path = p;
        result.status = PlanStatus::Solved;
        result.reason.clear();
    }
    result.planning_time = t0.elapsed().as_secs_f64();
    Ok(result)
}

/// RRT or RRT-Connect as a [`Planner`](super::Planner).
#[derive(Clone, Debug)]
pub struct SamplingPlanner {
    /// RRT or RRT-Connect.
    pub sampler: Sampler,
    /// Its options.
    pub options: RrtOptions,
}

impl super::Planner for SamplingPlanner {
    fn name(&self) -> &'static str {
        match self.sampler {
            Sampler::Rrt => "rrt",
            Sampler::RrtConnect => "rrtconnect",
        }
    }

    fn plan(
        &self,
        world: &CollisionWorld,
        _scene: &crate::scene::Scene,
        start: &[f64],
        goal: &[f64],
    ) -> Result<PlanResult> {
        plan(world, start, goal, self.sampler, &self.options)
    }
}
