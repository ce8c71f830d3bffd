//! The immutable robot model: a kinematic tree of one-DOF joints, Pinocchio style.
//! Index 0 is the fixed base ("universe"); joints 1..=dof follow in depth-first order, so a
//! joint's parent always has a smaller index, and joint i drives velocity coordinate i - 1.

use crate::error::{ModelError, Result, check_vector};
use crate::geometry::GeometryObject;
use crate::joint::JointKind;
use crate::spatial::{Inertia, Se3};
use nalgebra::Vector3;

/// What a frame marks on the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameKind {
    /// The frame of a moving joint.
    Joint,
    /// A URDF fixed joint.
    FixedJoint,
    /// A URDF link.
    Body,
    /// Added by the caller.
    Operational,
}

/// A named frame rigidly attached to a joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub name: String,
    pub parent_joint: usize,
    /// Pose in the parent joint's frame.
    pub placement: Se3,
    pub kind: FrameKind,
}

/// Position, velocity and effort limits of one joint (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
}

/// Viscous damping and Coulomb friction read from URDF `<dynamics>`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointDynamics {
    pub damping: f64,
    pub friction: f64,
}

/// The robot model. Built once (from a URDF or a built-in), then shared read-only.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    /// Joint names; entry 0 is "universe".
    pub joint_names: Vec<String>,
    /// Parent joint of each joint (entry 0 unused).
    pub parents: Vec<usize>,
    /// Kind of each moving joint (entry 0 unused: a revolute Z placeholder).
    pub kinds: Vec<JointKind>,
    /// Pose of each joint frame in its parent joint's frame at q = 0.
    pub placements: Vec<Se3>,
    /// Inertia carried by each joint, in its frame (links merged through fixed joints).
    pub inertias: Vec<Inertia>,
    pub limits: Vec<JointLimits>,
    pub joint_dynamics: Vec<JointDynamics>,
    pub frames: Vec<Frame>,
    pub visuals: Vec<GeometryObject>,
    pub collisions: Vec<GeometryObject>,
    pub gravity: Vector3<f64>,
    /// For each joint, the last joint of its subtree (inclusive).
    pub subtree_end: Vec<usize>,
    /// What the loader accepted but a user should know (for example an inertia that breaks
    /// the triangle inequality), each naming the link.
    pub warnings: Vec<String>,
}

impl Model {
    /// Number of degrees of freedom (= nq = nv).
    #[inline(always)]
    pub fn dof(&self) -> usize {
        self.parents.len() - 1
    }

    /// Number of joints including the universe.
    #[inline(always)]
    pub fn njoints(&self) -> usize {
        self.parents.len()
    }

    /// Index of a moving joint by name (1-based, as in the tree).
    pub fn joint_id(&self, name: &str) -> Result<usize> {
        self.joint_names
            .iter()
            .skip(1)
            .position(|n| n == name)
            .map(|i| i + 1)
            .ok_or_else(|| ModelError::UnknownJoint(name.to_string()))
    }

    /// Index of a frame by name; where a link and a joint share a name, the link's frame.
    pub fn frame_id(&self, name: &str) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name && f.kind == FrameKind::Body)
            .or_else(|| self.frames.iter().position(|f| f.name == name))
            .ok_or_else(|| ModelError::UnknownFrame(name.to_string()))
    }

    /// The default end-effector frame: the last frame on the deepest joint's chain, preferring
    /// `tool0`.
    pub fn default_frame(&self) -> usize {
        if let Ok(id) = self.frame_id("tool0") {
            return id;
        }
        let last = self.dof();
        self.frames
            .iter()
            .rposition(|f| f.parent_joint == last)
            .unwrap_or(0)
    }

    /// Whether joint `j` is `i` or one of its ancestors.
    #[inline(always)]
    pub fn supports(&self, j: usize, i: usize) -> bool {
        j <= i && i <= self.subtree_end[j]
    }

    pub fn lower_limits(&self) -> Vec<f64> {
        self.limits.iter().skip(1).map(|l| l.lower).collect()
    }

    pub fn upper_limits(&self) -> Vec<f64> {
        self.limits.iter().skip(1).map(|l| l.upper).collect()
    }

    /// Check a joint-space vector: length `dof`, all finite.
    pub fn check_vector(&self, arg: &str, x: &[f64]) -> Result<()> {
        check_vector(arg, x, self.dof())
    }

    /// Add an operational frame on a joint.
    pub fn add_frame(&mut self, name: &str, parent_joint: usize, placement: Se3) -> Result<usize> {
        if self.frames.iter().any(|f| f.name == name) {
            return Err(ModelError::InvalidArgument {
                arg: "name".into(),
                message: format!("a frame named '{name}' already exists"),
            });
        }
        if parent_joint >= self.njoints() {
            return Err(ModelError::InvalidArgument {
                arg: "parent_joint".into(),
                message: format!(
                    "joint index {parent_joint} out of range 0..{}",
                    self.njoints()
                ),
            });
        }
        self.frames.push(Frame {
            name: name.to_string(),
            parent_joint,
            placement,
            kind: FrameKind::Operational,
        });
        Ok(self.frames.len() - 1)
    }

    /// Total mass of the moving bodies plus the base.
    pub fn total_mass(&self) -> f64 {
        self.inertias.iter().map(|y| y.mass).sum()
    }

    /// Recompute `subtree_end` from `parents`.
    pub(crate) fn compute_subtrees(parents: &[usize]) -> Vec<usize> {
        let n = parents.len();
        let mut end: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let p = parents[i];
            end[p] = end[p].max(end[i]);
        }
        end
    }
}
