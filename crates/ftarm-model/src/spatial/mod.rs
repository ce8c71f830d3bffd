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

/// `R v`, written out: scalar code beats nalgebra's packed shuffles for 3-vectors here.
#[inline(always)]
pub fn rot_mul(r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let m = r.as_slice(); // column-major
    let (x, y, z) = (v.x, v.y, v.z);
    Vector3::new(
        m[0] * x + m[3] * y + m[6] * z,
        m[1] * x + m[4] * y + m[7] * z,
        m[2] * x + m[5] * y + m[8] * z,
    )
}

/// `R^T v`, written out.
#[inline(always)]
pub fn rot_tr_mul(r: &Matrix3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let m = r.as_slice();
    let (x, y, z) = (v.x, v.y, v.z);
    Vector3::new(
        m[0] * x + m[1] * y + m[2] * z,
        m[3] * x + m[4] * y + m[5] * z,
        m[6] * x + m[7] * y + m[8] * z,
    )
}

/// `a x b`, written out.
#[inline(always)]
pub fn cross(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// `A B` for 3x3 matrices, written out.
#[inline(always)]
pub fn mat3_mul(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
    let bs = b.as_slice();
    let c0 = rot_mul(a, &Vector3::new(bs[0], bs[1], bs[2]));
    let c1 = rot_mul(a, &Vector3::new(bs[3], bs[4], bs[5]));
    let c2 = rot_mul(a, &Vector3::new(bs[6], bs[7], bs[8]));
    Matrix3::from_columns(&[c0, c1, c2])
}

/// The skew-symmetric matrix `[v]x` such that `[v]x u = v x u`.
#[inline(always)]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

mod articulated;
mod inertia_sum;
mod padded;
pub use articulated::ArticulatedInertia;
pub use inertia_sum::InertiaSum;
pub use padded::{PaddedInertia, PaddedSe3};
