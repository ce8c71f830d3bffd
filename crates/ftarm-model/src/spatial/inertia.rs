use super::{Force, Motion, skew};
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
