//! Visual and collision geometry attached to the model's joints, as read from the URDF.
//! Mesh files are located here (so a missing mesh is an error at load time); reading them is the
//! collision crate's job.

use crate::spatial::Se3;
use std::path::PathBuf;

/// A geometric primitive or mesh, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full side lengths along x, y, z.
    Box {
        size: [f64; 3],
    },
    /// Axis along z, centred on the origin.
    Cylinder {
        radius: f64,
        length: f64,
    },
    /// Axis along z, centred on the origin; `length` excludes the hemispherical caps.
    Capsule {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    /// A resolved, existing mesh file, with its scale.
    Mesh {
        path: PathBuf,
        scale: [f64; 3],
    },
}

/// One shape placed on the kinematic tree.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometryObject {
    /// `<link>_<kind>_<index>`, unique in the model.
    pub name: String,
    /// The URDF link the shape belongs to.
    pub link: String,
    /// The moving joint whose frame carries the shape (0: the fixed base).
    pub parent_joint: usize,
    /// Pose of the shape in the parent joint's frame.
    pub placement: Se3,
    pub shape: Shape,
    /// The URDF material's colour (red, green, blue, alpha in [0, 1]) of a visual, its own or
    /// the robot-level material it names; None for collision shapes and uncoloured visuals.
    pub color: Option<[f64; 4]>,
}
