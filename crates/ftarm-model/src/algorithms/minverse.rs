//! `M(q)^-1`: CRBA, the sparse L^T D L factorisation, then one solve per column.

use super::{crba::crba, ltdl};
use crate::{Data, Model};
use nalgebra::DMatrix;

/// `M(q)^-1` (full, symmetric) into `data.minv` (returned).
pub fn minverse<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> &'d DMatrix<f64> {
    crba(model, data, q);
    ltdl::ltdl(model, data);
    let dof = model.dof();
    let mut col = std::mem::take(&mut data.tmp);
    for c in 0..dof {
        col.fill(0.0);
        col[c] = 1.0;
        ltdl::ltdl_solve(model, data, &mut col);
        data.minv.column_mut(c).copy_from_slice(&col);
    }
    data.tmp = col;
    &data.minv
}
