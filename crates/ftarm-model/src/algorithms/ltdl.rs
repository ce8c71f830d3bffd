//! Sparse `M = L^T D L` factorisation exploiting the branch-induced sparsity of the mass matrix
//! of a tree (RBDA Table 6.3), and the solves that use it. L is unit lower triangular with
//! non-zeros only where the column's joint is an ancestor of the row's.

use crate::{Data, Model};

/// Factorise `data.m` into `data.ltdl` (L strictly below the diagonal, D on it).
pub fn ltdl(model: &Model, data: &mut Data) {
    data.ltdl.copy_from(&data.m);
    let h = &mut data.ltdl;
    for k in (1..model.njoints()).rev() {
        let mut i = model.parents[k];
        while i > 0 {
            let a = h[(k - 1, i - 1)] / h[(k - 1, k - 1)];
            let mut j = i;
            while j > 0 {
                h[(i - 1, j - 1)] -= a * h[(k - 1, j - 1)];
                j = model.parents[j];
            }
            h[(k - 1, i - 1)] = a;
            i = model.parents[i];
        }
    }
}

/// Solve `M x = b` in place (`x` holds b on entry), with the factor from [`ltdl`].
pub fn ltdl_solve(model: &Model, data: &Data, x: &mut [f64]) {
    let h = &data.ltdl;
    let n = model.njoints();
    // L^T y = b
    for i in (1..n).rev() {
        let xi = x[i - 1];
        let mut j = model.parents[i];
        while j > 0 {
            x[j - 1] -= h[(i - 1, j - 1)] * xi;
            j = model.parents[j];
        }
    }
    for i in 1..n {
        x[i - 1] /= h[(i - 1, i - 1)];
    }
    // L x = z
    for i in 1..n {
        let mut j = model.parents[i];
        let mut s = x[i - 1];
        while j > 0 {
            s -= h[(i - 1, j - 1)] * x[j - 1];
            j = model.parents[j];
        }
        x[i - 1] = s;
    }
}
