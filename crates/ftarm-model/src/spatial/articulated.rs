use super::{Force, Inertia, Motion, Se3, skew};
use nalgebra::{Matrix3, Vector3};

/// A symmetric 6x6 articulated-body inertia `[[A, B], [B^T, C]]` acting on `[linear; angular]`
/// motion (RBDA section 7.2), kept as its 3x3 blocks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia {
    pub a: Matrix3<f64>,
    pub b: Matrix3<f64>,
    pub c: Matrix3<f64>,
}

impl ArticulatedInertia {
    pub fn zero() -> Self {
        Self {
            a: Matrix3::zeros(),
            b: Matrix3::zeros(),
            c: Matrix3::zeros(),
        }
    }

    /// The rigid-body inertia as a 6x6 block matrix.
    #[inline(always)]
    pub fn from_inertia(y: &Inertia) -> Self {
        let sc = skew(&y.com);
        Self {
            a: Matrix3::identity() * y.mass,
            b: -sc * y.mass,
            c: y.rot_inertia - sc * sc * y.mass,
        }
    }

    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            linear: self.a * v.linear + self.b * v.angular,
            angular: self.b.tr_mul(&v.linear) + self.c * v.angular,
        }
    }

    /// `self - u u^T / d` for the force column `u = I S` (RBDA Eq. 7.41).
    #[inline(always)]
    pub fn rank_one_downdate(&self, u: &Force, d_inv: f64) -> Self {
        let (ul, ua) = (u.linear * d_inv, u.angular);
        Self {
            a: self.a - ul * u.linear.transpose(),
            b: self.b - ul * ua.transpose(),
            c: self.c - ua * (u.angular * d_inv).transpose(),
        }
    }

    /// `aX*b I bXa`: the inertia expressed in b re-expressed in a, given `a_m_b`.
    #[inline(always)]
    pub fn transformed(&self, a_m_b: &Se3) -> Self {
        let r = &a_m_b.rotation;
        let p: &Vector3<f64> = &a_m_b.translation;
        let a = r * self.a * r.transpose();
        let b = r * self.b * r.transpose();
        let c = r * self.c * r.transpose();
        let px = skew(p);
        let b2 = b - a * px;
        let c2 = c + px * b2 - b.transpose() * px;
        Self { a, b: b2, c: c2 }
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &Self) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}
