//! Recursive Newton-Euler algorithm (RBDA Table 5.1): inverse dynamics
//! `tau = M(q) qdd + C(q, qd) qd + G(q)`.

use crate::{Data, Model, spatial::Motion};

/// Joint torques for (q, qd, qdd), into `data.tau` (returned).
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'d [f64] {
    data.v[0] = Motion::zero();
    data.a[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for i in 1..model.njoints() {
        let kind = &model.kinds[i];
        let p = model.parents[i];
        let li = kind.placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let vj = kind.motion(qd[i - 1]);
        let v = li.act_inv_motion(&data.v[p]) + vj;
        let a = li.act_inv_motion(&data.a[p]) + kind.motion(qdd[i - 1]) + v.cross(&vj);
        let y = &model.inertias[i];
        data.f[i] = y.mul_motion(&a) + v.cross_force(&y.mul_motion(&v));
        data.v[i] = v;
        data.a[i] = a;
    }
    backward_torques(model, data);
    &data.tau
}

/// Nonlinear effects `C(q, qd) qd + G(q)` (RNEA with qdd = 0), into `data.tau`.
pub fn nonlinear_effects<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'d [f64] {
    data.v[0] = Motion::zero();
    data.a[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for i in 1..model.njoints() {
        let kind = &model.kinds[i];
        let p = model.parents[i];
        let li = kind.placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let vj = kind.motion(qd[i - 1]);
        let v = li.act_inv_motion(&data.v[p]) + vj;
        let a = li.act_inv_motion(&data.a[p]) + v.cross(&vj);
        let y = &model.inertias[i];
        data.f[i] = y.mul_motion(&a) + v.cross_force(&y.mul_motion(&v));
        data.v[i] = v;
        data.a[i] = a;
    }
    backward_torques(model, data);
    &data.tau
}

/// Backward pass shared by the RNEA variants: `tau_i = S_i^T f_i`, `f_parent += X* f_i`.
#[inline(always)]
pub(crate) fn backward_torques(model: &Model, data: &mut Data) {
    for i in (1..model.njoints()).rev() {
        let f = data.f[i];
        data.tau[i - 1] = model.kinds[i].project_force(&f);
        let p = model.parents[i];
        if p > 0 {
            data.f[p] += data.li_m_i[i].act_force(&f);
        }
    }
}
