//! `[task]`: where the arm starts and where it goes.

use serde::{Deserialize, Serialize};

/// Start and goal configurations (rad or m, in the robot's joint order); either left out is
/// the scene's own.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskSpec {
    /// The start configuration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<Vec<f64>>,
    /// The goal configuration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<Vec<f64>>,
}
