//! Motion planners, as OMPL has them: one [`Planner`] trait, one [`StopCondition`] (time and
//! expansions), and a [`PlanStatus`] in every [`PlanResult`]. Each planner takes a collision
//! world, a start and a goal (joint space) and its options; a start or goal outside the limits
//! or in collision is the status `InvalidStart` or `InvalidGoal` with the joint or the
//! colliding pair named in `reason`. A new planner is a new file with its options and an
//! `impl Planner`, plus its entry in the system layer's `PlannerSpec`.

pub mod annealing;
pub mod astar;
pub mod cost;
pub mod metrics;
pub mod partial_shortcut;
pub mod refine;
pub mod rrt;
mod search;
pub mod shortcut;
pub mod teb;
pub mod workspace;

use crate::collision::{CollisionData, CollisionWorld};
use crate::error::{PlanError, Result};

/// How a planning query ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// A path was found.
    Solved,
    /// The start is outside the joint limits or in collision.
    InvalidStart,
    /// The goal is outside the joint limits or in collision.
    InvalidGoal,
    /// The stop condition's time ran out.
    TimeLimit,
    /// The stop condition's expansions (nodes, samples, iterations) ran out.
    ExpansionLimit,
    /// The search ended without a path (every reachable node expanded, or no attempt
    /// succeeded).
    #[default]
    NoPath,
}

impl PlanStatus {
    /// The status's name, as in a scenario or in Python (`"time_limit"`).
    pub fn name(&self) -> &'static str {
        match self {
            PlanStatus::Solved => "solved",
            PlanStatus::InvalidStart => "invalid_start",
            PlanStatus::InvalidGoal => "invalid_goal",
            PlanStatus::TimeLimit => "time_limit",
            PlanStatus::ExpansionLimit => "expansion_limit",
            PlanStatus::NoPath => "no_path",
        }
    }
}

/// When a search gives up: after `time_limit` seconds from its start, or after
/// `max_expansions` nodes expanded (samples drawn, iterations run).
#[derive(Clone, Copy, Debug)]
pub struct StopCondition {
    /// Seconds of wall-clock time, from `started`.
    pub time_limit: f64,
    /// Expansions allowed.
    pub max_expansions: usize,
    /// When the search started.
    pub started: std::time::Instant,
}

impl StopCondition {
    /// A stop condition from now; `time_limit` must be positive and finite.
    pub fn new(time_limit: f64, max_expansions: usize) -> Result<StopCondition> {
        if !(time_limit.is_finite() && time_limit > 0.0) {
            return Err(crate::error::input(
                "time_limit",
                format!("must be positive, got {time_limit}"),
            ));
        }
        Ok(StopCondition {
            time_limit,
            max_expansions,
            started: std::time::Instant::now(),
        })
    }

    /// Whether to stop after `expansions`, with the status and the reason. The clock is read
    /// every 64 expansions only.
    pub fn reached(&self, expansions: usize, what: &str) -> Option<(PlanStatus, String)> {
        if expansions > self.max_expansions {
            return Some((
                PlanStatus::ExpansionLimit,
                format!("{what} ({}) reached", self.max_expansions),
            ));
        }
        if expansions % 64 == 0 && self.started.elapsed().as_secs_f64() > self.time_limit {
            return Some((
                PlanStatus::TimeLimit,
                format!(
                    "time limit of {} s reached after {expansions} expansions",
                    self.time_limit
                ),
            ));
        }
        None
    }
}

/// When a planner's later stages (tree growth, shortcuts) stop early, besides their own
/// limits: at a deadline, or once another search raises `cancel` because it no longer needs
/// their result (IASA's RRT-Connect fallback runs beside the lattice search it stands in for,
/// and stops as soon as that search ends otherwise than by spending its expansions).
#[derive(Clone, Copy, Debug, Default)]
pub struct Halt<'a> {
    /// Stop once this instant has passed.
    pub deadline: Option<std::time::Instant>,
    /// Stop once this flag is raised.
    pub cancel: Option<&'a std::sync::atomic::AtomicBool>,
}

impl Halt<'_> {
    /// Whether `cancel` has been raised.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
    }

    /// Whether to stop: `cancel` raised or the deadline passed.
    pub fn reached(&self) -> bool {
        self.cancelled() || self.deadline.is_some_and(|d| std::time::Instant::now() > d)
    }
}

/// A motion planner: its options, and a query from `start` to `goal` in `world` (the scene
/// for the planners whose cost weighs dose).
pub trait Planner {
    /// The planner's name, as in `ftarm.plan(planner=...)`.
    fn name(&self) -> &'static str;
    /// Plan; bad options or inputs are errors, every other ending is a [`PlanStatus`].
    fn plan(
        &self,
        world: &CollisionWorld,
        scene: &crate::scene::Scene,
        start: &[f64],
        goal: &[f64],
    ) -> Result<PlanResult>;
}

/// What a planner returns. `path` holds the waypoints (first the start, last the goal) when
/// the status is `Solved`; otherwise `reason` says why not.
#[derive(Clone, Debug, Default)]
pub struct PlanResult {
    /// How the query ended.
    pub status: PlanStatus,
    pub path: Vec<Vec<f64>>,
    /// Why there is no path (the pair in collision, the limit reached); empty when solved.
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

impl PlanResult {
    /// Whether a path was found.
    pub fn success(&self) -> bool {
        self.status == PlanStatus::Solved
    }

    /// A result without a path.
    pub fn failed(status: PlanStatus, reason: String, t0: std::time::Instant) -> PlanResult {
        PlanResult {
            status,
            reason,
            planning_time: t0.elapsed().as_secs_f64(),
            ..PlanResult::default()
        }
    }
}

/// The start's and the goal's checks as statuses: `Some` with `InvalidStart` or `InvalidGoal`
/// when one is outside the limits or in collision (a wrong length or a NaN stays an error).
pub(crate) fn screen_endpoints(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    start: &[f64],
    goal: &[f64],
    t0: std::time::Instant,
) -> Result<Option<PlanResult>> {
    for (q, what, status) in [
        (start, "start", PlanStatus::InvalidStart),
        (goal, "goal", PlanStatus::InvalidGoal),
    ] {
        match check_endpoint(world, cd, q, what) {
            Ok(()) => {}
            Err(PlanError::Planning { what, message }) => {
                return Ok(Some(PlanResult::failed(
                    status,
                    format!("{what}: {message}"),
                    t0,
                )));
            }
            Err(e) => return Err(e),
        }
    }
    Ok(None)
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
        status: PlanStatus::Solved,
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

/// The one joint (0-based) in which a and b differ, or `usize::MAX` when they differ in none
/// or several: the `moved` of the collision checks that need only the pairs one joint moves.
pub(crate) fn sole_moved_joint(a: &[f64], b: &[f64]) -> usize {
    let mut moved = usize::MAX;
    for (j, (x, y)) in a.iter().zip(b).enumerate() {
        if x != y {
            if moved != usize::MAX {
                return usize::MAX;
            }
            moved = j;
        }
    }
    moved
}

/// The spacing of the plain checks that screen an edge before (or instead of) its certificate
/// where the shapes are meshes (rad, in every joint): half the lattice's default step. Set
/// before measuring; in the refinement, finer screens (0.025 and 0.0125 rad) left the same
/// hot-cell edges unproven.
pub(crate) const SCREEN: f64 = 0.05;

pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
