//! Reduced models: lock some joints at given positions, turning them into fixed joints whose
//! bodies merge into the nearest moving ancestor (Pinocchio's `buildReducedModel`). Used when a
//! joint seizes and the planner must work with the arm that remains.

use crate::error::{ModelError, Result};
use crate::model::{Frame, FrameKind, Model};
use crate::spatial::Se3;

impl Model {
    /// A copy with the joints `locked` (indices, 1-based, each once) fixed at their values in
    /// `q_ref`, which must lie within those joints' limits. At least one joint stays moving.
    pub fn reduced(&self, locked: &[usize], q_ref: &[f64]) -> Result<Model> {
        self.check_vector("q_ref", q_ref)?;
        let n = self.njoints();
        let invalid = |arg: &str, message: String| ModelError::InvalidArgument {
            arg: arg.into(),
            message,
        };
        let mut is_locked = vec![false; n];
        for (k, &j) in locked.iter().enumerate() {
            if j == 0 || j >= n {
                return Err(invalid(
                    &format!("locked[{k}]"),
                    format!("joint index {j} out of range 1..{}", n - 1),
                ));
            }
            if is_locked[j] {
                return Err(invalid(
                    &format!("locked[{k}]"),
                    format!("joint '{}' is named twice", self.joint_names[j]),
                ));
            }
            let (x, l) = (q_ref[j - 1], &self.limits[j]);
            if x < l.lower || x > l.upper {
                return Err(invalid(
                    &format!("q_ref[{}]", j - 1),
                    format!(
                        "joint '{}' would be locked at {x}, outside its limits [{}, {}]",
                        self.joint_names[j], l.lower, l.upper
                    ),
                ));
            }
            is_locked[j] = true;
        }
        if n > 1 && is_locked[1..].iter().all(|&l| l) {
            return Err(invalid(
                "locked",
                "every joint would be locked: a reduced robot keeps at least one moving joint"
                    .into(),
            ));
        }
        // anchor[i]: index in the reduced model of the moving joint joint i is rigid with;
        // pose[i]: pose of joint i's frame in that anchor's frame.
        let mut anchor = vec![0usize; n];
        let mut pose = vec![Se3::identity(); n];
        let mut out = Model {
            name: self.name.clone(),
            joint_names: vec![self.joint_names[0].clone()],
            parents: vec![0],
            kinds: vec![self.kinds[0]],
            placements: vec![Se3::identity()],
            inertias: vec![self.inertias[0]],
            limits: vec![self.limits[0]],
            joint_dynamics: vec![self.joint_dynamics[0]],
            frames: Vec::new(),
            visuals: Vec::new(),
            collisions: Vec::new(),
            gravity: self.gravity,
            subtree_end: Vec::new(),
            warnings: self.warnings.clone(),
        };
        for i in 1..n {
            let p = self.parents[i];
            let placement = pose[p].compose(&self.placements[i]);
            if is_locked[i] {
                anchor[i] = anchor[p];
                pose[i] = self.kinds[i].placement(&placement, q_ref[i - 1]);
                let a = anchor[i];
                out.inertias[a] = out.inertias[a].add(&pose[i].act_inertia(&self.inertias[i]));
            } else {
                anchor[i] = out.parents.len();
                out.joint_names.push(self.joint_names[i].clone());
                out.parents.push(anchor[p]);
                out.kinds.push(self.kinds[i]);
                out.placements.push(placement);
                out.inertias.push(self.inertias[i]);
                out.limits.push(self.limits[i]);
                out.joint_dynamics.push(self.joint_dynamics[i]);
            }
        }
        for f in &self.frames {
            let j = f.parent_joint;
            let kind = if f.kind == FrameKind::Joint && is_locked[j] {
                FrameKind::FixedJoint
            } else {
                f.kind
            };
            out.frames.push(Frame {
                name: f.name.clone(),
                parent_joint: anchor[j],
                placement: pose[j].compose(&f.placement),
                kind,
            });
        }
        let move_geometry = |g: &crate::geometry::GeometryObject| {
            let mut g = g.clone();
            g.placement = pose[g.parent_joint].compose(&g.placement);
            g.parent_joint = anchor[g.parent_joint];
            g
        };
        out.visuals = self.visuals.iter().map(move_geometry).collect();
        out.collisions = self.collisions.iter().map(move_geometry).collect();
        out.subtree_end = Model::compute_subtrees(&out.parents);
        Ok(out)
    }

    /// [`Model::reduced`] with joints given by name.
    pub fn reduced_by_name(&self, locked: &[&str], q_ref: &[f64]) -> Result<Model> {
        let ids = locked
            .iter()
            .map(|n| self.joint_id(n))
            .collect::<Result<Vec<_>>>()?;
        self.reduced(&ids, q_ref)
    }
}
