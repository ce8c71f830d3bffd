//! Batch evaluation over many states on rayon: each worker thread reuses one [`Data`], results
//! land in a row-major output whose row k depends only on input row k, so they do not depend on
//! the thread count.

use crate::{Data, Model};
use rayon::prelude::*;

/// Rows per rayon task: large enough to amortise scheduling, small enough to balance 2 cores.
const CHUNK: usize = 256;

/// For each row k in `0..rows`, call `f(data, k, out_row)` where `out_row` is
/// `out[k*stride..(k+1)*stride]`.
pub fn for_each_row<F>(model: &Model, rows: usize, stride: usize, out: &mut [f64], f: F)
where
    F: Fn(&mut Data, usize, &mut [f64]) + Sync,
{
    assert_eq!(out.len(), rows * stride, "output buffer of the wrong size");
    if stride == 0 {
        return;
    }
    out.par_chunks_mut(stride * CHUNK)
        .enumerate()
        .for_each_init(
            || Data::new(model),
            |data, (c, block)| {
                for (r, row) in block.chunks_mut(stride).enumerate() {
                    f(data, c * CHUNK + r, row);
                }
            },
        );
}
