//! Mechanical energy: kinetic `T = 1/2 sum_i v_i . I_i v_i = 1/2 qd^T M qd` and potential
//! `V = -sum_i m_i g . c_i` (centres of mass in the world).

use crate::{Data, Model};

pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let mut t = 0.0;
    for i in 1..model.njoints() {
        let kind = &model.kinds[i];
        let li = kind.placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let v = li.act_inv_motion(&data.v[model.parents[i]]) + kind.motion(qd[i - 1]);
        data.v[i] = v;
        t += model.inertias[i].kinetic_energy(&v);
    }
    t
}

pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    super::kinematics::forward_kinematics(model, data, q);
    let mut v = 0.0;
    for i in 1..model.njoints() {
        let y = &model.inertias[i];
        v -= y.mass * model.gravity.dot(&data.o_m_i[i].act_point(&y.com));
    }
    v
}
