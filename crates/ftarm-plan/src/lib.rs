//! # ftarm-plan
//!
//! The collision world and motion planners of ftarm: whole-arm collision checks on parry with
//! certified edges, scenes with radiation sources, the improved A* of the paper (Eq. 1), its
//! baselines, Bezier smoothing (Eqs. 2-4) and time parameterisation.

pub mod collision;
pub mod dose;
pub mod dose_points;
pub mod error;
pub mod planners;
pub mod retime;
pub mod round_trips;
pub mod scene;
pub mod smoothing;
pub mod survey;

pub use collision::{
    Clearance, CollisionData, CollisionWorld, EdgeCheck, EdgeMode, Obstacle, PathCheck, ShapeSpec,
    WorldOptions,
};
pub use error::{PlanError, Result};
pub use planners::astar::{AStarOptions, Variant};
pub use planners::{PlanResult, PlanStatus, Planner, StopCondition};
pub use retime::{RetimeOptions, Trajectory, retime};
pub use scene::{Scene, Source};
pub use smoothing::{
    SmoothOptions, SmoothPath, ToolPath, ToolSmoothOptions, smooth, smooth_tool_path,
};
