//! One-degree-of-freedom joints: their transform `X_J(q)` and motion subspace `S`
//! (RBDA Table 4.1), specialised for the coordinate axes as Pinocchio's RX/RY/RZ joints are.

use crate::spatial::{Force, Inertia, Motion, Se3};
use nalgebra::{Matrix3, Vector3};

/// Axis of a joint, in the joint frame. Coordinate axes get cheaper transforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis {
    X,
    Y,
    Z,
    /// A unit vector that is not +X, +Y or +Z.
    Unaligned(Vector3<f64>),
}

impl Axis {
    /// Classify a unit axis.
    pub fn from_unit(a: Vector3<f64>) -> Axis {
        if a == Vector3::x() {
            Axis::X
        } else if a == Vector3::y() {
            Axis::Y
        } else if a == Vector3::z() {
            Axis::Z
        } else {
            Axis::Unaligned(a)
        }
    }

    #[inline(always)]
    pub fn vector(&self) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::Unaligned(a) => *a,
        }
    }

    /// `R * Rot(axis, q)` computed without forming `Rot(axis, q)` for coordinate axes.
    #[inline(always)]
    fn rotate_right(&self, r: &Matrix3<f64>, q: f64) -> Matrix3<f64> {
        let (s, c) = q.sin_cos();
        let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
        match self {
            Axis::X => {
                Matrix3::from_columns(&[c0.into_owned(), (c1 * c + c2 * s), (c2 * c - c1 * s)])
            }
            Axis::Y => {
                Matrix3::from_columns(&[(c0 * c - c2 * s), c1.into_owned(), (c2 * c + c0 * s)])
            }
            Axis::Z => {
                Matrix3::from_columns(&[(c0 * c + c1 * s), (c1 * c - c0 * s), c2.into_owned()])
            }
            Axis::Unaligned(a) => r * rodrigues(a, s, c),
        }
    }
}

/// Rotation of angle q (given by sin, cos) about the unit axis a.
#[inline(always)]
pub fn rodrigues(a: &Vector3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let t = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Matrix3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Kind of a moving joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    Revolute(Axis),
    Prismatic(Axis),
}

impl JointKind {
    /// `parent_M_joint * X_J(q)`: the joint frame's pose in its parent joint's frame.
    #[inline(always)]
    pub fn placement(&self, placement: &Se3, q: f64) -> Se3 {
        match self {
            JointKind::Revolute(axis) => Se3 {
                rotation: axis.rotate_right(&placement.rotation, q),
                translation: placement.translation,
            },
            JointKind::Prismatic(axis) => Se3 {
                rotation: placement.rotation,
                translation: placement.translation + placement.rotation * (axis.vector() * q),
            },
        }
    }

    /// Motion subspace `S` (one column) in the joint frame.
    #[inline(always)]
    pub fn motion_subspace(&self) -> Motion {
        match self {
            JointKind::Revolute(axis) => Motion::new(Vector3::zeros(), axis.vector()),
            JointKind::Prismatic(axis) => Motion::new(axis.vector(), Vector3::zeros()),
        }
    }

    /// `S * qd`, the joint's contribution to its body's twist.
    #[inline(always)]
    pub fn motion(&self, qd: f64) -> Motion {
        self.motion_subspace() * qd
    }

    /// `S^T f`, the joint's share of a spatial force.
    #[inline(always)]
    pub fn project_force(&self, f: &Force) -> f64 {
        match self {
            JointKind::Revolute(Axis::X) => f.angular.x,
            JointKind::Revolute(Axis::Y) => f.angular.y,
            JointKind::Revolute(Axis::Z) => f.angular.z,
            JointKind::Revolute(Axis::Unaligned(a)) => a.dot(&f.angular),
            JointKind::Prismatic(Axis::X) => f.linear.x,
            JointKind::Prismatic(Axis::Y) => f.linear.y,
            JointKind::Prismatic(Axis::Z) => f.linear.z,
            JointKind::Prismatic(Axis::Unaligned(a)) => a.dot(&f.linear),
        }
    }

    /// `I S`: the spatial force of unit joint motion through the rigid inertia `y`
    /// (revolute: f = m (a x c), n = Ic a + c x f; prismatic: f = m a, n = c x f).
    #[inline(always)]
    pub fn inertia_times_subspace(&self, y: &Inertia) -> Force {
        let m = y.mass;
        let c = &y.com;
        match self {
            JointKind::Revolute(axis) => {
                let (f, ia) = match axis {
                    Axis::X => (
                        Vector3::new(0.0, -m * c.z, m * c.y),
                        y.rot_inertia.column(0).into_owned(),
                    ),
                    Axis::Y => (
                        Vector3::new(m * c.z, 0.0, -m * c.x),
                        y.rot_inertia.column(1).into_owned(),
                    ),
                    Axis::Z => (
                        Vector3::new(-m * c.y, m * c.x, 0.0),
                        y.rot_inertia.column(2).into_owned(),
                    ),
                    Axis::Unaligned(a) => (a.cross(c) * m, y.rot_inertia * a),
                };
                Force {
                    linear: f,
                    angular: ia + c.cross(&f),
                }
            }
            JointKind::Prismatic(axis) => {
                let f = axis.vector() * m;
                Force {
                    linear: f,
                    angular: c.cross(&f),
                }
            }
        }
    }

    pub fn is_revolute(&self) -> bool {
        matches!(self, JointKind::Revolute(_))
    }
}
