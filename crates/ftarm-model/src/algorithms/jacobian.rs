//! Geometric Jacobian of a frame: column j is joint j's motion subspace carried to the world,
//! `oMj S_j`, for the joints supporting the frame (zero elsewhere). Rows: linear then angular.

use super::kinematics::forward_kinematics;
use crate::{Data, Model, spatial::Motion};

/// The frame in which a Jacobian's columns are expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Velocity of the frame origin and angular velocity, in world axes (Pinocchio's
    /// LOCAL_WORLD_ALIGNED): the usual geometric Jacobian of robotics texts.
    LocalWorldAligned,
    /// The same twist in the frame's own axes (LOCAL).
    Local,
    /// The spatial twist at the world origin (WORLD).
    World,
}

/// Fill `out` (column-major 6 x dof) with the frame Jacobian; runs forward kinematics first.
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) {
    forward_kinematics(model, data, q);
    frame_jacobian_from_kinematics(model, data, frame, reference, out);
}

/// As [`frame_jacobian`], from the joint poses already in `data`.
pub fn frame_jacobian_from_kinematics(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
    out: &mut [f64],
) {
    let dof = model.dof();
    debug_assert_eq!(out.len(), 6 * dof);
    out.fill(0.0);
    let fr = &model.frames[frame];
    let o_m_f = data.o_m_i[fr.parent_joint].compose(&fr.placement);
    let mut j = fr.parent_joint;
    while j > 0 {
        let col: Motion = data.o_m_i[j].act_motion(&model.kinds[j].motion_subspace());
        let col = match reference {
            ReferenceFrame::World => col,
            ReferenceFrame::LocalWorldAligned => Motion {
                linear: col.linear + col.angular.cross(&o_m_f.translation),
                angular: col.angular,
            },
            ReferenceFrame::Local => {
                let lin = col.linear + col.angular.cross(&o_m_f.translation);
                Motion {
                    linear: o_m_f.rotation.tr_mul(&lin),
                    angular: o_m_f.rotation.tr_mul(&col.angular),
                }
            }
        };
        out[6 * (j - 1)..6 * j].copy_from_slice(&col.to_array());
        j = model.parents[j];
    }
}
