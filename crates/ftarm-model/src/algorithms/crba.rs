//! Composite-rigid-body algorithm (RBDA Table 6.2) in joint frames: the joint-space mass matrix
//! `M(q)_{ji} = S_j^T (jX*_i I^c_i S_i)` for j an ancestor of i, with `I^c_i` the composite
//! inertia of the subtree rooted at joint i.

use crate::{Data, Model};
use nalgebra::DMatrix;

/// `M(q)` (full, symmetric) into `data.m` (returned).
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    let n = model.njoints();
    for i in 1..n {
        data.li_m_i[i] = model.kinds[i].placement(&model.placements[i], q[i - 1]);
        data.ycrb[i] = model.inertias[i];
    }
    data.m.as_mut_slice().fill(0.0);
    for i in (1..n).rev() {
        let y = data.ycrb[i];
        let kind = &model.kinds[i];
        let mut f = kind.inertia_times_subspace(&y);
        data.m[(i - 1, i - 1)] = kind.project_force(&f);
        let mut j = i;
        let mut p = model.parents[j];
        while p > 0 {
            f = data.li_m_i[j].act_force(&f);
            let mji = model.kinds[p].project_force(&f);
            data.m[(p - 1, i - 1)] = mji;
            data.m[(i - 1, p - 1)] = mji;
            j = p;
            p = model.parents[j];
        }
        let p = model.parents[i];
        if p > 0 {
            let yt = y.transformed(&data.li_m_i[i]);
            data.ycrb[p].add_assign(&yt);
        }
    }
    &data.m
}
