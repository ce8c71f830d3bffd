//! Obstacles of a scene: a named shape at a fixed pose in the robot's base frame, and how
//! strongly it shields gamma rays.

use super::shape::ShapeSpec;
use ftarm_model::spatial::Se3;

#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: ShapeSpec,
    /// Pose of the shape's frame in the base frame.
    pub pose: Se3,
    /// Linear attenuation coefficient for gamma rays (1/m), from the scene's `attenuation`
    /// or `material` (see [`MATERIALS`](crate::dose::MATERIALS)); `None`: it does not shield
    /// (unless the planner's `attenuation` option gives one to every obstacle without its own).
    pub attenuation: Option<f64>,
}
