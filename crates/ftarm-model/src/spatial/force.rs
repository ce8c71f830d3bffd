use super::Motion;
use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector (wrench or momentum): linear part (force), angular part (moment about
/// the frame origin).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

impl Force {
    #[inline(always)]
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// Power pairing `f . m`.
    #[inline(always)]
    pub fn dot(&self, m: &Motion) -> f64 {
        self.linear.dot(&m.linear) + self.angular.dot(&m.angular)
    }
}

impl Add for Force {
    type Output = Force;
    #[inline(always)]
    fn add(self, o: Force) -> Force {
        Force {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline(always)]
    fn sub(self, o: Force) -> Force {
        Force {
            linear: self.linear - o.linear,
            angular: self.angular - o.angular,
        }
    }
}

impl AddAssign for Force {
    #[inline(always)]
    fn add_assign(&mut self, o: Force) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl SubAssign for Force {
    #[inline(always)]
    fn sub_assign(&mut self, o: Force) {
        self.linear -= o.linear;
        self.angular -= o.angular;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline(always)]
    fn neg(self) -> Force {
        Force {
            linear: -self.linear,
            angular: -self.angular,
        }
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline(always)]
    fn mul(self, s: f64) -> Force {
        Force {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}
