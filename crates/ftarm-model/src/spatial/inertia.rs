use super::{Force, Motion, Se3, skew};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Spatial inertia of a rigid body: mass, centre of mass and rotational inertia about the centre
/// of mass, all in the body frame (RBDA Eq. 2.63).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub rot_inertia: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    pub fn new(mass: f64, com: Vector3<f64>, rot_inertia: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            rot_inertia,
        }
    }

    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            rot_inertia: Matrix3::zeros(),
        }
    }

    /// Momentum `I v`: f = m (v - c x w), n = Ic w + c x f.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let f = (v.linear - self.com.cross(&v.angular)) * self.mass;
        Force {
            linear: f,
            angular: self.rot_inertia * v.angular + self.com.cross(&f),
        }
    }

    /// Sum of two inertias in the same frame (parallel-axis theorem).
    pub fn add(&self, o: &Inertia) -> Inertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertia {
                rot_inertia: self.rot_inertia + o.rot_inertia,
                ..Inertia::zero()
            };
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let d1 = skew(&(self.com - c));
        let d2 = skew(&(o.com - c));
        let rot = self.rot_inertia + o.rot_inertia - d1 * d1 * self.mass - d2 * d2 * o.mass;
        Inertia {
            mass: m,
            com: c,
            rot_inertia: rot,
        }
    }

    /// The inertia expressed in b re-expressed in a through `a_m_b`: c' = R c + p,
    /// I' = R I R^T, computed on the 6 distinct entries of the symmetric result.
    #[inline(always)]
    pub fn transformed(&self, a_m_b: &Se3) -> Inertia {
        let r = &a_m_b.rotation;
        let a = r * self.rot_inertia;
        let e = |i: usize, j: usize| {
            a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)]
        };
        let (xx, xy, xz, yy, yz, zz) = (e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2));
        Inertia {
            mass: self.mass,
            com: r * self.com + a_m_b.translation,
            rot_inertia: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
        }
    }

    /// `self += o` (same frame): the combined centre of mass and the parallel-axis term
    /// `m1 m2 / (m1 + m2) (|d|^2 E - d d^T)` with d the offset between the two centres.
    #[inline(always)]
    pub fn add_assign(&mut self, o: &Inertia) {
        let m = self.mass + o.mass;
        if m > 0.0 {
            let d = self.com - o.com;
            let k = self.mass * o.mass / m;
            self.com = (self.com * self.mass + o.com * o.mass) / m;
            self.rot_inertia +=
                o.rot_inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * k;
        } else {
            self.rot_inertia += o.rot_inertia;
        }
        self.mass = m;
    }

    /// The 6x6 matrix acting on `[linear; angular]` motion vectors.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let mc = skew(&self.com) * self.mass;
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mc));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&mc);
        let sc = skew(&self.com);
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(self.rot_inertia - sc * sc * self.mass));
        out
    }

    /// Kinetic energy `0.5 v . I v`.
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * self.mul_motion(v).dot(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector6};

    fn sample() -> Inertia {
        let i = Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.1);
        Inertia::new(2.5, Vector3::new(0.1, -0.2, 0.3), i)
    }

    #[test]
    fn matrix_form_agrees_with_the_structured_product() {
        let y = sample();
        let v = Motion::new(Vector3::new(0.3, -1.0, 2.0), Vector3::new(-0.7, 0.4, 1.1));
        let f = y.mul_motion(&v);
        let m = y.to_matrix() * Vector6::new(0.3, -1.0, 2.0, -0.7, 0.4, 1.1);
        let want = [
            f.linear.x,
            f.linear.y,
            f.linear.z,
            f.angular.x,
            f.angular.y,
            f.angular.z,
        ];
        for k in 0..6 {
            assert!((m[k] - want[k]).abs() < 1e-14);
        }
        assert!((y.to_matrix() - y.to_matrix().transpose()).amax() < 1e-15);
    }

    #[test]
    fn transform_then_add_matches_the_matrix_forms() {
        let (a, b) = (
            sample(),
            Inertia::new(
                1.0,
                Vector3::new(-0.3, 0.0, 0.2),
                Matrix3::identity() * 0.05,
            ),
        );
        let x = Se3::from_rpy_xyz([0.3, -0.5, 1.2], [0.2, 0.1, -0.4]);
        let moved = a.transformed(&x);
        // X*^T-free check: I_moved v = X* (I (X^-1 v))
        let v = Motion::new(Vector3::new(1.0, 2.0, -0.5), Vector3::new(0.2, -0.3, 0.9));
        let direct = moved.mul_motion(&v);
        let via = x.act_force(&a.mul_motion(&x.act_inv_motion(&v)));
        assert!(
            (direct.linear - via.linear).amax() < 1e-12
                && (direct.angular - via.angular).amax() < 1e-12
        );
        let mut sum = a;
        sum.add_assign(&b);
        let s = sum.to_matrix() - a.to_matrix() - b.to_matrix();
        assert!(s.amax() < 1e-12);
        assert!((sum.to_matrix() - a.add(&b).to_matrix()).amax() < 1e-12);
    }
}
