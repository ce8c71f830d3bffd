//! Robots shipped inside the library, needing no file on disk.

use crate::error::{ModelError, Result};
use crate::model::Model;
use crate::urdf::{MeshResolver, model_from_urdf_str};

/// Names and URDF texts of the built-in robots.
pub const BUILTINS: &[(&str, &str)] = &[("ur5", include_str!("../assets/ur5.urdf"))];

/// The URDF text of a built-in robot.
pub fn builtin_urdf(name: &str) -> Result<&'static str> {
    BUILTINS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, u)| *u)
        .ok_or_else(|| ModelError::UnknownBuiltin {
            name: name.to_string(),
            available: BUILTINS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Load a built-in robot by name (`"ur5"`).
pub fn builtin(name: &str) -> Result<Model> {
    let urdf = builtin_urdf(name)?;
    model_from_urdf_str(urdf, &format!("builtin:{name}"), &MeshResolver::default())
}
