//! Forward kinematics: `oMi = oM_parent * parent_M_i * X_J(q_i)` for every joint, and frame
//! poses `oMf = oMi * iMf`.

use crate::{Data, Model, spatial::Se3};

/// Poses of every joint frame in the world (`data.o_m_i`).
#[inline]
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    if super::vector_kernels() {
        // SAFETY: the CPU has the features the function is compiled for.
        unsafe {
            super::kinematics_avx2::forward_kinematics(model, data, q, model.njoints() - 1, false)
        };
        return;
    }
    forward_kinematics_scalar(model, data, q);
}

/// The portable [`forward_kinematics`].
pub fn forward_kinematics_scalar(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.njoints() {
        let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
        data.o_m_i[i] = data.o_m_i[model.parents[i]].compose(&li);
    }
}

/// Pose of frame `frame` in the world, from the joint poses of the last
/// [`forward_kinematics`] call.
#[inline]
pub fn frame_placement(model: &Model, data: &Data, frame: usize) -> Se3 {
    let f = &model.frames[frame];
    data.o_m_i[f.parent_joint].compose(&f.placement)
}

/// Pose of a geometry object (a visual or collision shape) in the world, after
/// [`forward_kinematics`]: its parent joint's pose times its placement.
pub fn geometry_placement(data: &Data, g: &crate::geometry::GeometryObject) -> Se3 {
    data.o_m_i[g.parent_joint].compose(&g.placement)
}

/// The pose of one frame: forward kinematics along the joints that support it only (on a tree,
/// the other branches are skipped), then `oMf = oMi iMf`. Only those joints' `data.o_m_i` are
/// updated.
pub fn frame_forward_kinematics(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Se3 {
    let last = model.frames[frame].parent_joint;
    #[cfg(target_arch = "x86_64")]
    if super::vector_kernels() {
        // SAFETY: as in `forward_kinematics`.
        unsafe { super::kinematics_avx2::forward_kinematics(model, data, q, last, true) };
        return frame_placement(model, data, frame);
    }
    for i in 1..=last {
        if model.supports(i, last) {
            let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
            data.o_m_i[i] = data.o_m_i[model.parents[i]].compose(&li);
        }
    }
    frame_placement(model, data, frame)
}
