//! Forward kinematics: `oMi = oM_parent * parent_M_i * X_J(q_i)` for every joint, and frame
//! poses `oMf = oMi * iMf`.

use crate::{Data, Model, spatial::Se3};

/// Poses of every joint frame (`data.li_m_i`, `data.o_m_i`).
#[inline]
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.njoints() {
        let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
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

/// Forward kinematics, then the pose of one frame.
pub fn frame_forward_kinematics(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Se3 {
    forward_kinematics(model, data, q);
    frame_placement(model, data, frame)
}
