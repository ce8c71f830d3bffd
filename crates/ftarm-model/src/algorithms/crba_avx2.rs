//! The composite-rigid-body algorithm of [`crba`](super::crba) on 4-wide AVX2/FMA vectors, for
//! CPUs that have them (chosen at run time).
//!
//! The same recursion, M_ji = S_j^T (jX*_i I^c_i S_i), with two changes of form:
//! - vectors and the columns of 3x3 matrices sit in 4-wide registers (the fourth lane zero), so a
//!   rotation of a vector is three fused multiply-adds;
//! - composite inertias are kept about each joint's origin, (m, h = m c, Ibar = Ic - m [c]x^2),
//!   so adding a child's composite to its parent's is an addition of entries. Moved by (R, p) into
//!   the parent's frame, h' = R h and
//!   Ibar' = R Ibar R^T - p h'^T - h_p p^T + (2 h'.p + m |p|^2) E, h_p = h' + m p
//!   (from Ibar = Ic - m [c]x^2 and [a]x [b]x = b a^T - (a.b) E).

use std::arch::x86_64::*;

use crate::joint::{Axis, JointKind};
use crate::spatial::PaddedSe3;
use crate::{Data, Model};

/// Lanes (x, y, z, 0) of a 3-vector.
#[inline(always)]
unsafe fn load3(v: &[f64]) -> __m256d {
    unsafe { _mm256_setr_pd(v[0], v[1], v[2], 0.0) }
}

#[inline(always)]
unsafe fn load(v: &[f64; 4]) -> __m256d {
    unsafe { _mm256_load_pd(v.as_ptr()) }
}

#[inline(always)]
unsafe fn store(v: &mut [f64; 4], x: __m256d) {
    unsafe { _mm256_store_pd(v.as_mut_ptr(), x) }
}

/// Lane k of `v` in every lane.
#[inline(always)]
unsafe fn splat_lane<const K: i32>(v: __m256d) -> __m256d {
    unsafe { _mm256_permute4x64_pd::<K>(v) }
}

/// `r v` for r given by its columns.
#[inline(always)]
unsafe fn rotate(r: &[__m256d; 3], v: __m256d) -> __m256d {
    unsafe {
        let x = splat_lane::<0b00_00_00_00>(v);
        let y = splat_lane::<0b01_01_01_01>(v);
        let z = splat_lane::<0b10_10_10_10>(v);
        _mm256_fmadd_pd(r[2], z, _mm256_fmadd_pd(r[1], y, _mm256_mul_pd(r[0], x)))
    }
}

/// `a x b` (the fourth lanes stay zero).
#[inline(always)]
unsafe fn cross(a: __m256d, b: __m256d) -> __m256d {
    unsafe {
        // (y, z, x, w) and (z, x, y, w).
        const YZX: i32 = 0b11_00_10_01;
        const ZXY: i32 = 0b11_01_00_10;
        let (a1, a2) = (
            _mm256_permute4x64_pd::<YZX>(a),
            _mm256_permute4x64_pd::<ZXY>(a),
        );
        let (b1, b2) = (
            _mm256_permute4x64_pd::<YZX>(b),
            _mm256_permute4x64_pd::<ZXY>(b),
        );
        _mm256_fmsub_pd(a1, b2, _mm256_mul_pd(a2, b1))
    }
}

#[inline(always)]
unsafe fn lanes(v: __m256d) -> [f64; 4] {
    let mut out = [0.0; 4];
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
    out
}

#[inline(always)]
unsafe fn dot(a: __m256d, b: __m256d) -> f64 {
    let p = unsafe { lanes(_mm256_mul_pd(a, b)) };
    p[0] + p[1] + p[2]
}

/// S^T f for the joint's motion subspace: the component of the force (linear, angular) along
/// the joint's axis.
#[inline(always)]
unsafe fn project(kind: &JointKind, lin: __m256d, ang: __m256d) -> f64 {
    unsafe {
        let (v, axis) = match kind {
            JointKind::Revolute(a) => (ang, a),
            JointKind::Prismatic(a) => (lin, a),
        };
        match axis {
            Axis::X => _mm256_cvtsd_f64(v),
            Axis::Y => _mm256_cvtsd_f64(splat_lane::<0b01_01_01_01>(v)),
            Axis::Z => _mm256_cvtsd_f64(splat_lane::<0b10_10_10_10>(v)),
            Axis::Unaligned(a) => dot(v, load3(a.as_slice())),
        }
    }
}

/// `M(q)` into `data.m`. The caller checks that the CPU has AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn crba(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.njoints();
    let dof = model.dof();
    unsafe {
        for i in 1..n {
            let x = model.kinds[i].placement(&model.placements[i], q[i - 1]);
            let r = x.rotation.as_slice();
            data.padded_x[i] = PaddedSe3 {
                r: [
                    [r[0], r[1], r[2], 0.0],
                    [r[3], r[4], r[5], 0.0],
                    [r[6], r[7], r[8], 0.0],
                ],
                t: [x.translation.x, x.translation.y, x.translation.z, 0.0],
            };
            // The link's inertia about the joint's origin.
            let y = &model.inertias[i];
            let (m, c) = (y.mass, load3(y.com.as_slice()));
            let ic = y.rot_inertia.as_slice();
            let out = &mut data.padded_y[i];
            store(&mut out.h, _mm256_mul_pd(_mm256_set1_pd(m), c));
            // Ibar = Ic + m (|c|^2 E - c c^T), column by column.
            let cc = m * dot(c, c);
            let cs = lanes(c);
            for k in 0..3 {
                let col =
                    _mm256_fnmadd_pd(_mm256_set1_pd(m * cs[k]), c, load3(&ic[3 * k..3 * k + 3]));
                let mut e = [0.0; 4];
                e[k] = cc;
                store(
                    &mut out.i[k],
                    _mm256_add_pd(col, _mm256_loadu_pd(e.as_ptr())),
                );
            }
            out.m = m;
        }
        let mm = data.m.as_mut_slice();
        mm.fill(0.0);
        for i in (1..n).rev() {
            let y = data.padded_y[i];
            let (h, ib) = (load(&y.h), [load(&y.i[0]), load(&y.i[1]), load(&y.i[2])]);
            // F = I S: revolute about a, (a x h, Ibar a); prismatic along a, (m a, h x a).
            let (mut lin, mut ang) = match &model.kinds[i] {
                JointKind::Revolute(a) => {
                    let a = load3(a.vector().as_slice());
                    (cross(a, h), rotate(&ib, a))
                }
                JointKind::Prismatic(a) => {
                    let a = load3(a.vector().as_slice());
                    (_mm256_mul_pd(_mm256_set1_pd(y.m), a), cross(h, a))
                }
            };
            mm[(i - 1) * (dof + 1)] = project(&model.kinds[i], lin, ang);
            let mut j = i;
            let mut p = model.parents[j];
            while p > 0 {
                let x = &data.padded_x[j];
                let r = [load(&x.r[0]), load(&x.r[1]), load(&x.r[2])];
                lin = rotate(&r, lin);
                ang = _mm256_add_pd(rotate(&r, ang), cross(load(&x.t), lin));
                let mji = project(&model.kinds[p], lin, ang);
                mm[(p - 1) + (i - 1) * dof] = mji;
                mm[(i - 1) + (p - 1) * dof] = mji;
                j = p;
                p = model.parents[j];
            }
            let p = model.parents[i];
            if p > 0 {
                let x = &data.padded_x[i];
                let r = [load(&x.r[0]), load(&x.r[1]), load(&x.r[2])];
                let t = load(&x.t);
                let m = _mm256_set1_pd(y.m);
                let hr = rotate(&r, h);
                let hp = _mm256_fmadd_pd(m, t, hr);
                let s = 2.0 * dot(hr, t) + y.m * dot(t, t);
                let (hrs, ts) = (lanes(hr), lanes(t));
                // A = R Ibar, then (A R^T)_k = sum_l A_l R_kl.
                let a = [rotate(&r, ib[0]), rotate(&r, ib[1]), rotate(&r, ib[2])];
                let parent = &mut data.padded_y[p];
                for k in 0..3 {
                    let rk = [
                        _mm256_broadcast_sd(&x.r[0][k]),
                        _mm256_broadcast_sd(&x.r[1][k]),
                        _mm256_broadcast_sd(&x.r[2][k]),
                    ];
                    let mut col = _mm256_fmadd_pd(
                        a[2],
                        rk[2],
                        _mm256_fmadd_pd(a[1], rk[1], _mm256_mul_pd(a[0], rk[0])),
                    );
                    col = _mm256_fnmadd_pd(t, _mm256_set1_pd(hrs[k]), col);
                    col = _mm256_fnmadd_pd(hp, _mm256_set1_pd(ts[k]), col);
                    let mut e = [0.0; 4];
                    e[k] = s;
                    col = _mm256_add_pd(col, _mm256_loadu_pd(e.as_ptr()));
                    let sum = _mm256_add_pd(load(&parent.i[k]), col);
                    store(&mut parent.i[k], sum);
                }
                let sum = _mm256_add_pd(load(&parent.h), hp);
                store(&mut parent.h, sum);
                parent.m += y.m;
            }
        }
    }
}
