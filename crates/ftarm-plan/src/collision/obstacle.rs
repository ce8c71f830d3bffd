//! Obstacles of a scene: a named shape at a fixed pose in the robot's base frame.

use super::shape::ShapeSpec;
use ftarm_model::spatial::Se3;

#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub shape: ShapeSpec,
    /// Pose of the shape's frame in the base frame.
    pub pose: Se3,
}
