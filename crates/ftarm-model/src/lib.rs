//! # ftarm-model
//!
//! The robot model of ftarm: URDF kinematic trees, kinematics and Featherstone rigid-body
//! dynamics, organised as in Pinocchio: an immutable [`Model`] and a reusable [`Data`] workspace,
//! one algorithm per file in [`algorithms`].
//!
//! Conventions: SI units; spatial vectors `[linear; angular]`; `M(q) qdd + C(q, qd) qd + G(q) = tau`;
//! Jacobian rows linear then angular.

pub mod algorithms;
pub mod batch;
pub mod builtin;
pub mod data;
pub mod error;
pub mod geometry;
pub mod joint;
pub mod limits;
pub mod model;
pub mod reduce;
pub mod spatial;
pub mod urdf;

pub use algorithms::aba::aba;
pub use algorithms::coriolis::coriolis_matrix;
pub use algorithms::crba::crba;
pub use algorithms::energy::{kinetic_energy, potential_energy};
pub use algorithms::frame_acceleration::frame_classical_acceleration;
pub use algorithms::gravity::gravity;
pub use algorithms::ik::{IkOptions, IkResult, ik, sample_in_limits};
pub use algorithms::jacobian::{ReferenceFrame, frame_jacobian};
pub use algorithms::kinematics::{
    forward_kinematics, frame_forward_kinematics, frame_placement, geometry_placement,
};
pub use algorithms::ltdl::{ltdl, ltdl_solve};
pub use algorithms::manipulability::{manipulability, manipulability_from_kinematics};
pub use algorithms::minverse::minverse;
pub use algorithms::rnea::{nonlinear_effects, rnea};
pub use builtin::{builtin, builtin_urdf};
pub use data::Data;
pub use error::{ModelError, Result};
pub use model::{Frame, FrameKind, JointLimits, Model};
pub use urdf::{MeshResolver, model_from_urdf_file, model_from_urdf_str};
