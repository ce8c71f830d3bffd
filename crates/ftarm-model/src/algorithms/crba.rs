//! Composite-rigid-body algorithm (RBDA Table 6.2), in world-frame form: the joint-space mass
//! matrix `M(q)_{jk} = S_j^T I^c_k S_k` (j an ancestor of k, world-frame columns S and composite
//! inertias I^c, whose sums need no transforms in the (m, h, Ibar) form).

use crate::{Data, Model, spatial::InertiaSum};
use nalgebra::DMatrix;

/// `M(q)` (full, symmetric) into `data.m` (returned).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    let n = model.njoints();
    for i in 1..n {
        let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let o = data.o_m_i[model.parents[i]].compose(&li);
        data.o_m_i[i] = o;
        data.oycrb[i] = InertiaSum::from_transformed(&o, &model.inertias[i]);
        data.j[i] = o.act_motion(&model.kinds[i].motion_subspace());
    }
    data.m.fill(0.0);
    for i in (1..n).rev() {
        let f = data.oycrb[i].mul_motion(&data.j[i]);
        let mut k = i;
        while k > 0 {
            let mik = f.dot(&data.j[k]);
            data.m[(k - 1, i - 1)] = mik;
            data.m[(i - 1, k - 1)] = mik;
            k = model.parents[k];
        }
        let p = model.parents[i];
        if p > 0 {
            let yi = data.oycrb[i];
            data.oycrb[p] += yi;
        }
    }
    &data.m
}
