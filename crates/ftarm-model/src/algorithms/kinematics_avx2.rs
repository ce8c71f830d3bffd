//! Forward kinematics of [`kinematics`](super::kinematics) on 4-wide AVX2/FMA vectors, for CPUs
//! that have them (chosen at run time): oMi = oM_parent(i) * (placement_i X_J(q_i)), the
//! rotation's columns and the translation in 4-wide registers (the fourth lane zero).

use std::arch::x86_64::*;

use crate::{Data, Model};

/// `r v` for r given by its columns, v read from memory.
#[inline(always)]
unsafe fn times(r: &[__m256d; 3], v: &[f64]) -> __m256d {
    unsafe {
        _mm256_fmadd_pd(
            r[2],
            _mm256_broadcast_sd(&v[2]),
            _mm256_fmadd_pd(
                r[1],
                _mm256_broadcast_sd(&v[1]),
                _mm256_mul_pd(r[0], _mm256_broadcast_sd(&v[0])),
            ),
        )
    }
}

/// oMi for the joints 1..=last (only those that support `last` when `supporting_only`), into
/// `data.o_m_i` and its padded copy `data.padded_o`. The caller checks that the CPU has AVX2
/// and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn forward_kinematics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    last: usize,
    supporting_only: bool,
) {
    unsafe {
        let mask = _mm256_setr_epi64x(-1, -1, -1, 0);
        for i in 1..=last {
            if supporting_only && !model.supports(i, last) {
                continue;
            }
            let li = model.kinds[i].placement(&model.placements[i], q[i - 1]);
            let (rl, tl) = (li.rotation.as_slice(), li.translation.as_slice());
            let parent = &data.padded_o[model.parents[i]];
            let rp = [
                _mm256_load_pd(parent.r[0].as_ptr()),
                _mm256_load_pd(parent.r[1].as_ptr()),
                _mm256_load_pd(parent.r[2].as_ptr()),
            ];
            // Column k of Rp Rl is Rp (column k of Rl); t = Rp tl + tp.
            let cols = [
                times(&rp, &rl[0..3]),
                times(&rp, &rl[3..6]),
                times(&rp, &rl[6..9]),
            ];
            let t = _mm256_add_pd(times(&rp, tl), _mm256_load_pd(parent.t.as_ptr()));
            let out = &mut data.padded_o[i];
            for (k, c) in cols.iter().enumerate() {
                _mm256_store_pd(out.r[k].as_mut_ptr(), *c);
            }
            _mm256_store_pd(out.t.as_mut_ptr(), t);
            let o = &mut data.o_m_i[i];
            let r = o.rotation.as_mut_slice();
            for (k, c) in cols.iter().enumerate() {
                _mm256_maskstore_pd(r[3 * k..].as_mut_ptr(), mask, *c);
            }
            _mm256_maskstore_pd(o.translation.as_mut_slice().as_mut_ptr(), mask, t);
        }
    }
}
