//! `[task]`: where the arm starts and where it goes.

use serde::{Deserialize, Serialize};

/// Start and goal: joint values (rad or m, in the robot's joint order), or a goal pose of the
/// tool, solved by IK; what is left out is the scene's own.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskSpec {
    /// The start configuration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<f64>>,
    /// The goal configuration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<Vec<f64>>,
    /// The goal as a tool pose instead (`goal` and `goal_pose` exclude each other).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_pose: Option<PoseSpec>,
    /// A repeated task (a pick-and-place cycle): this many round trips, out to the goal and back
    /// to the start along the same planned motion, ending at the start; left out, the arm goes
    /// to the goal once. A replan after a locked joint takes the arm to where the task ends.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycles: Option<usize>,
}

/// A pose of the tool frame in the base frame, as a URDF origin writes one.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoseSpec {
    /// Position (m).
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (rad): fixed axes x, then y, then z.
    pub rpy: [f64; 3],
}

impl PoseSpec {
    /// The pose as a rigid transform.
    pub fn to_se3(&self) -> ftarm_model::spatial::Se3 {
        ftarm_model::spatial::Se3::from_rpy_xyz(self.rpy, self.xyz)
    }
}
