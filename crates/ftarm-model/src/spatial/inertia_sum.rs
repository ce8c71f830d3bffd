use super::{Force, Inertia, Motion, Se3};
use nalgebra::{Matrix3, Vector3};
use std::ops::AddAssign;

/// A spatial inertia stored as (m, h = m c, I about the frame origin) (RBDA Eq. 2.62), in which
/// the inertia of a composite body is the plain sum of its parts' inertias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertiaSum {
    pub mass: f64,
    pub h: Vector3<f64>,
    pub ibar: Matrix3<f64>,
}

impl InertiaSum {
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            h: Vector3::zeros(),
            ibar: Matrix3::zeros(),
        }
    }

    /// Inertia `y` given in frame b, expressed in frame a through `a_m_b`.
    #[inline(always)]
    pub fn from_transformed(a_m_b: &Se3, y: &Inertia) -> Self {
        let c = a_m_b.rotation * y.com + a_m_b.translation;
        let ic = a_m_b.rotation * y.rot_inertia * a_m_b.rotation.transpose();
        // -[c]x^2 = |c|^2 I - c c^T (parallel-axis theorem)
        let ibar = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * y.mass;
        Self {
            mass: y.mass,
            h: c * y.mass,
            ibar,
        }
    }

    /// Momentum `I v`: f = m v - h x w, n = Ibar w + h x v.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            linear: v.linear * self.mass - self.h.cross(&v.angular),
            angular: self.ibar * v.angular + self.h.cross(&v.linear),
        }
    }
}

impl AddAssign for InertiaSum {
    #[inline(always)]
    fn add_assign(&mut self, o: InertiaSum) {
        self.mass += o.mass;
        self.h += o.h;
        self.ibar += o.ibar;
    }
}
