//! Kinematics and dynamics algorithms, one per file, named as in the literature. Every function
//! takes the immutable [`Model`](crate::Model), a reusable [`Data`](crate::Data) and slices of
//! length `dof` (checked by the caller; see [`Model::check_vector`](crate::Model::check_vector)).

pub mod aba;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod gravity;
pub mod ik;
pub mod jacobian;
pub mod kinematics;
pub mod ltdl;
pub mod manipulability;
pub mod minverse;
pub mod rnea;
