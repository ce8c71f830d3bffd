//! Composite-rigid-body algorithm (RBDA Table 6.2) in joint frames: the joint-space mass matrix
//! `M(q)_{ji} = S_j^T (jX*_i I^c_i S_i)` for j an ancestor of i, with `I^c_i` the composite
//! inertia of the subtree rooted at joint i.

use crate::{Data, Model};
use nalgebra::DMatrix;

/// `M(q)` (full, symmetric) into `data.m` (returned). On a CPU with AVX2 and FMA the same
/// recursion runs on 4-wide vectors (`crba_avx2`, see [`vector_kernels`](super::vector_kernels)),
/// and `data.li_m_i` and `data.ycrb` are left as they were; otherwise [`crba_scalar`].
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    #[cfg(target_arch = "x86_64")]
    if super::vector_kernels() {
        // SAFETY: the CPU has the features the function is compiled for.
        unsafe { super::crba_avx2::crba(model, data, q) };
        return &data.m;
    }
    crba_scalar(model, data, q)
}

/// The portable CRBA, in joint frames; also fills `data.li_m_i` and `data.ycrb`.
pub fn crba_scalar<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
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
