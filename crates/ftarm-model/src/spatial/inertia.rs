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
