use super::{Force, Inertia, Motion, cross, mat3_mul, rot_mul, rot_tr_mul};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// A rigid transform `aMb`: the pose of frame b in frame a, `x_a = R x_b + p`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    #[inline(always)]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    #[inline(always)]
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// From URDF's roll-pitch-yaw (fixed axes X, Y, Z: R = Rz(yaw) Ry(pitch) Rx(roll)) and xyz.
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let rotation = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Self {
            rotation,
            translation: Vector3::from(xyz),
        }
    }

    /// Composition `self * other` (aMb * bMc = aMc).
    #[inline(always)]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rotation: mat3_mul(&self.rotation, &other.rotation),
            translation: rot_mul(&self.rotation, &other.translation) + self.translation,
        }
    }

    #[inline(always)]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    #[inline(always)]
    pub fn act_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * x + self.translation
    }

    /// Motion transform from b to a: `aXb m` (RBDA Eq. 2.24).
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&w),
            angular: w,
        }
    }

    /// Inverse motion transform, from a to b.
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: rot_tr_mul(
                &self.rotation,
                &(m.linear - cross(&self.translation, &m.angular)),
            ),
            angular: rot_tr_mul(&self.rotation, &m.angular),
        }
    }

    /// Force transform from b to a: `aX*b f`.
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let l = self.rotation * f.linear;
        Force {
            linear: l,
            angular: self.rotation * f.angular + self.translation.cross(&l),
        }
    }

    /// Inverse force transform, from a to b.
    #[inline(always)]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        Force {
            linear: rot_tr_mul(&self.rotation, &f.linear),
            angular: rot_tr_mul(
                &self.rotation,
                &(f.angular - cross(&self.translation, &f.linear)),
            ),
        }
    }

    /// Rigid-body inertia expressed in b, re-expressed in a.
    #[inline(always)]
    pub fn act_inertia(&self, y: &Inertia) -> Inertia {
        Inertia {
            mass: y.mass,
            com: self.rotation * y.com + self.translation,
            rot_inertia: self.rotation * y.rot_inertia * self.rotation.transpose(),
        }
    }

    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut h = Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        h.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        h
    }

    /// From a 4x4 homogeneous matrix (its rotation block is taken as given).
    pub fn from_homogeneous(h: &Matrix4<f64>) -> Se3 {
        Se3 {
            rotation: h.fixed_view::<3, 3>(0, 0).into_owned(),
            translation: h.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }
}
