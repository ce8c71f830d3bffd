//! Articulated-body algorithm (RBDA Table 7.1): forward dynamics
//! `qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))` in O(n), in local joint frames.

use crate::{
    Data, Model,
    spatial::{ArticulatedInertia, Motion},
};

/// Joint accelerations for (q, qd, tau), into `data.ddq` (returned).
pub fn aba<'d>(model: &Model, data: &'d mut Data, q: &[f64], qd: &[f64], tau: &[f64]) -> &'d [f64] {
    let n = model.njoints();
    data.v[0] = Motion::zero();
    for i in 1..n {
        let kind = &model.kinds[i];
        let li = kind.placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let vj = kind.motion(qd[i - 1]);
        let v = li.act_inv_motion(&data.v[model.parents[i]]) + vj;
        data.v[i] = v;
        // c_i = v_i x S qd_i, kept in data.a until the last pass.
        data.a[i] = v.cross(&vj);
        let y = &model.inertias[i];
        data.yaba[i] = ArticulatedInertia::from_inertia(y);
        data.pa[i] = v.cross_force(&y.mul_motion(&v));
    }
    for i in (1..n).rev() {
        let kind = &model.kinds[i];
        let u = data.yaba[i].mul_motion(&kind.motion_subspace());
        let d_inv = 1.0 / kind.project_force(&u);
        let ui = tau[i - 1] - kind.project_force(&data.pa[i]);
        data.u[i] = u;
        data.d_inv[i] = d_inv;
        data.u_tau[i] = ui;
        let p = model.parents[i];
        if p > 0 {
            let ia = data.yaba[i].rank_one_downdate(&u, d_inv);
            let pa = data.pa[i] + ia.mul_motion(&data.a[i]) + u * (ui * d_inv);
            let li = data.li_m_i[i];
            data.yaba[p].add_assign(&ia.transformed(&li));
            data.pa[p] += li.act_force(&pa);
        }
    }
    data.a[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for i in 1..n {
        let kind = &model.kinds[i];
        let a = data.li_m_i[i].act_inv_motion(&data.a[model.parents[i]]) + data.a[i];
        let qdd = data.d_inv[i] * (data.u_tau[i] - data.u[i].dot(&a));
        data.ddq[i - 1] = qdd;
        data.a[i] = a + kind.motion(qdd);
    }
    &data.ddq
}
