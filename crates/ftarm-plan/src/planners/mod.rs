//! Motion planners. Each takes a collision world, a start and a goal (joint space) and an
//! options object, and returns a [`PlanResult`]; a start or goal that cannot be planned from is
//! a [`PlanError::Planning`](crate::PlanError) naming the joint or the colliding pair.

pub mod annealing;
pub mod astar;
pub mod cost;
pub mod metrics;
mod open;
pub mod rrt;
pub mod shortcut;
pub mod teb;
pub mod workspace;

use crate::collision::{CollisionData, CollisionWorld};
use crate::error::{PlanError, Result};

/// What a planner returns. `path` holds the waypoints (first the start, last the goal) when
/// `success`; otherwise `reason` says why not.
#[derive(Clone, Debug, Default)]
pub struct PlanResult {
    pub success: bool,
    pub path: Vec<Vec<f64>>,
    pub reason: String,
    /// Nodes expanded (A*) or samples drawn (sampling planners).
    pub nodes_expanded: usize,
    /// Planning time (s).
    pub planning_time: f64,
    /// Eq. 1 cost of the path as returned (the lattice planners; the others: its joint-space
    /// length).
    pub cost: f64,
    /// Time stamps of the waypoints (s) when the planner times them (TEB); else empty.
    pub times: Vec<f64>,
}

/// Checks that q is within the joint limits and collision-free; `what` is "start" or "goal".
pub fn check_endpoint(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    q: &[f64],
    what: &str,
) -> Result<()> {
    let model = &world.model;
    model.check_vector(what, q)?;
    for (j, x) in q.iter().enumerate() {
        let l = &model.limits[j + 1];
        if *x < l.lower || *x > l.upper {
            return Err(PlanError::Planning {
                what: what.to_string(),
                message: format!(
                    "joint '{}' is at {x}, outside its limits [{}, {}]",
                    model.joint_names[j + 1],
                    l.lower,
                    l.upper
                ),
            });
        }
    }
    if let Some(pair) = cd.first_collision(world, q) {
        let (a, b) = world.pair_names(pair);
        return Err(PlanError::Planning {
            what: what.to_string(),
            message: format!("in collision: '{a}' touches '{b}'"),
        });
    }
    Ok(())
}

/// The one-configuration path when the start is the goal (after both were checked): there is
/// nothing to search for, and a sampling planner would return a detour.
pub(crate) fn already_there(
    start: &[f64],
    goal: &[f64],
    t0: std::time::Instant,
) -> Option<PlanResult> {
    (start == goal).then(|| PlanResult {
        success: true,
        path: vec![start.to_vec()],
        planning_time: t0.elapsed().as_secs_f64(),
        ..PlanResult::default()
    })
}

/// Joint-space (Euclidean) length of a path.
pub fn joint_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| distance(&w[0], &w[1]))
        .fold(0.0, |a, b| a + b)
}

pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
