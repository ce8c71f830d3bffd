//! `[robot]`: a built-in arm, or a URDF with the folders its `package://` paths resolve in.

use crate::error::{Result, field};
use ftarm_model::Model;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The arm: `builtin = "ur5"` (the default), or `urdf = "arm.urdf"` with `package_dirs`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotSpec {
    /// A robot shipped with ftarm (`ur5`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub builtin: Option<String>,
    /// A URDF file (relative to the scenario's folder).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub urdf: Option<PathBuf>,
    /// Folders holding ROS packages, for `package://NAME/...` mesh paths.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub package_dirs: Vec<PathBuf>,
}

impl RobotSpec {
    pub(crate) fn validate(&self, source_name: &str) -> Result<()> {
        if self.builtin.is_some() && self.urdf.is_some() {
            return Err(field(
                source_name,
                "robot.urdf",
                "give builtin or urdf, not both",
            ));
        }
        if self.urdf.is_none() && !self.package_dirs.is_empty() {
            return Err(field(
                source_name,
                "robot.package_dirs",
                "package_dirs resolve a URDF's meshes: give urdf too",
            ));
        }
        Ok(())
    }

    /// The model it names; relative paths resolve against `base_dir`.
    pub fn load(&self, base_dir: &Path) -> Result<Model> {
        match &self.urdf {
            Some(path) => {
                let dirs: Vec<PathBuf> =
                    self.package_dirs.iter().map(|d| base_dir.join(d)).collect();
                Ok(ftarm_model::model_from_urdf_file(
                    &base_dir.join(path),
                    &dirs,
                )?)
            }
            None => Ok(ftarm_model::builtin(
                self.builtin.as_deref().unwrap_or("ur5"),
            )?),
        }
    }
}
