//! Spatial algebra (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2), in Pinocchio's
//! conventions: 6-vectors are stored as `[linear; angular]`, rigid transforms as (R, p).

mod force;
mod inertia;
mod motion;
mod se3;

pub use force::Force;
pub use inertia::Inertia;
pub use motion::Motion;
pub use se3::Se3;

use nalgebra::{Matrix3, Vector3};

/// The skew-symmetric matrix `[v]x` such that `[v]x u = v x u`.
#[inline(always)]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

mod articulated;
mod inertia_sum;
pub use articulated::ArticulatedInertia;
pub use inertia_sum::InertiaSum;
