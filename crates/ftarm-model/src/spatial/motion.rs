use super::Force;
use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A spatial motion vector (twist or spatial acceleration): linear part at the frame origin,
/// angular part.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

impl Motion {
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

    /// Motion cross product `self x m` (RBDA Eq. 2.31).
    #[inline(always)]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self x* f` (RBDA Eq. 2.32).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Convert to the `[linear; angular]` 6-vector.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        ]
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline(always)]
    fn add(self, o: Motion) -> Motion {
        Motion {
            linear: self.linear + o.linear,
            angular: self.angular + o.angular,
        }
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline(always)]
    fn sub(self, o: Motion) -> Motion {
        Motion {
            linear: self.linear - o.linear,
            angular: self.angular - o.angular,
        }
    }
}

impl AddAssign for Motion {
    #[inline(always)]
    fn add_assign(&mut self, o: Motion) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline(always)]
    fn neg(self) -> Motion {
        Motion {
            linear: -self.linear,
            angular: -self.angular,
        }
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline(always)]
    fn mul(self, s: f64) -> Motion {
        Motion {
            linear: self.linear * s,
            angular: self.angular * s,
        }
    }
}
