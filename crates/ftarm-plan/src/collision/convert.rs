//! Conversions between the model's poses (nalgebra) and parry's (glam).

use ftarm_model::spatial::Se3;
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::{Mat3, Pose, Rot3, Vector};

#[inline(always)]
pub fn vec_to_parry(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

#[inline(always)]
pub fn vec_from_parry(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// The unit quaternion of a rotation matrix.
#[inline]
pub fn rot_to_parry(r: &Matrix3<f64>) -> Rot3 {
    // glam's Mat3 is column-major like nalgebra's storage.
    let m = Mat3::from_cols_array(&[
        r[(0, 0)],
        r[(1, 0)],
        r[(2, 0)],
        r[(0, 1)],
        r[(1, 1)],
        r[(2, 1)],
        r[(0, 2)],
        r[(1, 2)],
        r[(2, 2)],
    ]);
    Rot3::from_mat3(&m).normalize()
}

#[inline]
pub fn se3_to_pose(x: &Se3) -> Pose {
    Pose::from_parts(vec_to_parry(&x.translation), rot_to_parry(&x.rotation))
}

/// Rotation matrix of a unit quaternion given as (w, x, y, z).
pub fn quat_wxyz_to_matrix(q: [f64; 4]) -> Matrix3<f64> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (w, x, y, z) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trip_acts_like_se3() {
        let x = Se3::from_rpy_xyz([0.3, -1.1, 2.5], [0.1, -0.2, 0.7]);
        let p = se3_to_pose(&x);
        let v = Vector3::new(0.4, -0.9, 1.3);
        let a = x.act_point(&v);
        let b = vec_from_parry(p.transform_point(vec_to_parry(&v)));
        assert!((a - b).norm() < 1e-12, "{a} vs {b}");
    }

    #[test]
    fn quaternion_matrix_matches_parry() {
        let q = [0.9914448613738104, 0.0, 0.0, 0.13052619222005157];
        let r = quat_wxyz_to_matrix(q);
        // 15 degrees about z.
        let a = 15f64.to_radians();
        assert!((r[(0, 0)] - a.cos()).abs() < 1e-12);
        assert!((r[(1, 0)] - a.sin()).abs() < 1e-12);
        let back = rot_to_parry(&r);
        assert!((back.w - q[0]).abs() < 1e-12 && (back.z - q[3]).abs() < 1e-12);
    }
}
