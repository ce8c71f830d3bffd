//! `[planner.NAME]` and `[smoothing.KIND]`: which planner and smoother, each with its own
//! options (the planning crate's option structs, defaults and all).

use ftarm_plan::planners::annealing::AnnealingOptions;
use ftarm_plan::planners::rrt::RrtOptions;
use ftarm_plan::planners::teb::TebOptions;
use ftarm_plan::planners::workspace::WorkspaceOptions;
use ftarm_plan::{AStarOptions, Planner, SmoothOptions, ToolSmoothOptions, Variant};
use serde::{Deserialize, Serialize};

/// The planner, named by its table: `[planner.iastar]`, `[planner.rrtconnect]`, ...
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PlannerSpec {
    /// The paper's improved A* on the joint lattice (Eq. 1's cost, shortcuts).
    Iastar(AStarOptions),
    /// Plain A* on the joint lattice (length cost; `weights` are not used).
    Astar(AStarOptions),
    /// The improved A* on the tool point's 3-D grid.
    IastarWorkspace(WorkspaceOptions),
    /// Plain A* on the tool point's 3-D grid.
    AstarWorkspace(WorkspaceOptions),
    /// RRT (seeded).
    Rrt(RrtOptions),
    /// RRT-Connect (seeded; `goal_bias` is not used).
    Rrtconnect(RrtOptions),
    /// Simulated annealing over a few waypoints (seeded).
    Sa(AnnealingOptions),
    /// A timed elastic band (seeded).
    Teb(TebOptions),
}

impl Default for PlannerSpec {
    fn default() -> Self {
        PlannerSpec::Iastar(AStarOptions::default())
    }
}

impl PlannerSpec {
    /// The planner it names, with its options (the one registration a new planner needs).
    pub fn planner(&self) -> Box<dyn Planner + Send + Sync + '_> {
        use ftarm_plan::planners::{annealing, astar, rrt, teb, workspace};
        let lattice = |variant, o: &AStarOptions| astar::LatticeAStar {
            variant,
            options: o.clone(),
        };
        let grid = |variant, o: &WorkspaceOptions| workspace::WorkspaceAStar {
            variant,
            options: o.clone(),
        };
        let sampling = |sampler, o: &RrtOptions| rrt::SamplingPlanner {
            sampler,
            options: o.clone(),
        };
        match self {
            PlannerSpec::Iastar(o) => Box::new(lattice(Variant::Improved, o)),
            PlannerSpec::Astar(o) => Box::new(lattice(Variant::Plain, o)),
            PlannerSpec::IastarWorkspace(o) => Box::new(grid(Variant::Improved, o)),
            PlannerSpec::AstarWorkspace(o) => Box::new(grid(Variant::Plain, o)),
            PlannerSpec::Rrt(o) => Box::new(sampling(rrt::Sampler::Rrt, o)),
            PlannerSpec::Rrtconnect(o) => Box::new(sampling(rrt::Sampler::RrtConnect, o)),
            PlannerSpec::Sa(o) => Box::new(annealing::Annealing(o.clone())),
            PlannerSpec::Teb(o) => Box::new(teb::Teb(o.clone())),
        }
    }

    /// Its table in a scenario (`planner.iastar_workspace`).
    pub fn section(&self) -> &'static str {
        match self {
            PlannerSpec::Iastar(_) => "planner.iastar",
            PlannerSpec::Astar(_) => "planner.astar",
            PlannerSpec::IastarWorkspace(_) => "planner.iastar_workspace",
            PlannerSpec::AstarWorkspace(_) => "planner.astar_workspace",
            PlannerSpec::Rrt(_) => "planner.rrt",
            PlannerSpec::Rrtconnect(_) => "planner.rrtconnect",
            PlannerSpec::Sa(_) => "planner.sa",
            PlannerSpec::Teb(_) => "planner.teb",
        }
    }

    /// The planner's name, as in `ftarm.plan(planner=...)`.
    pub fn name(&self) -> &'static str {
        match self {
            PlannerSpec::Iastar(_) | PlannerSpec::IastarWorkspace(_) => "iastar",
            PlannerSpec::Astar(_) | PlannerSpec::AstarWorkspace(_) => "astar",
            PlannerSpec::Rrt(_) => "rrt",
            PlannerSpec::Rrtconnect(_) => "rrtconnect",
            PlannerSpec::Sa(_) => "sa",
            PlannerSpec::Teb(_) => "teb",
        }
    }
}

/// How the planned path is smoothed: `[smoothing.joint]` (Bezier corner blends in joint
/// space, the default), `[smoothing.tool]` (blends of the tool point's path), or
/// `smoothing = "none"` (the waypoints, stopping at each).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SmoothingSpec {
    /// Joint-space blends (Eqs. 2-4).
    Joint(SmoothOptions),
    /// Tool-path blends, followed by IK.
    Tool(ToolSmoothOptions),
    /// No smoothing.
    None,
}

impl SmoothingSpec {
    /// Its table in a scenario.
    pub fn section(&self) -> &'static str {
        match self {
            SmoothingSpec::Joint(_) => "smoothing.joint",
            SmoothingSpec::Tool(_) => "smoothing.tool",
            SmoothingSpec::None => "smoothing",
        }
    }
}

impl Default for SmoothingSpec {
    fn default() -> Self {
        SmoothingSpec::Joint(SmoothOptions::default())
    }
}
