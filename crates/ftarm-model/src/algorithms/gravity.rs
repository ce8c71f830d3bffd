//! Generalised gravity `G(q)`: RNEA with qd = qdd = 0, so only the gravity acceleration
//! propagates and no velocity products are formed.

use super::rnea::backward_torques;
use crate::{Data, Model, spatial::Motion};

/// `G(q)` into `data.tau` (returned).
pub fn gravity<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d [f64] {
    data.a[0] = Motion::new(-model.gravity, nalgebra::Vector3::zeros());
    for i in 1..model.njoints() {
        let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let a = li.act_inv_motion(&data.a[model.parents[i]]);
        data.f[i] = model.inertias[i].mul_motion(&a);
        data.a[i] = a;
    }
    backward_torques(model, data);
    &data.tau
}
