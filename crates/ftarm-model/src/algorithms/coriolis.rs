//! The Coriolis matrix `C(q, qd)` with `C qd` the Coriolis and centrifugal torques and
//! `dM/dt - 2C` skew-symmetric: the Christoffel-consistent factorisation
//! `C = sum_b J_b^T (I_b dJ_b + B_b J_b)` with
//! `B(I, v) = 1/2 (v x* I - I v x + (I v) xbar*)` (Echeandia and Wensing, 2021), accumulated
//! over subtrees as in Pinocchio's `computeCoriolisMatrix`, so the two agree entry by entry.

use crate::{
    Data, Model,
    spatial::{Force, InertiaSum, Motion, skew},
};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};

/// `B(I, v)` as a 6x6 matrix on `[linear; angular]` motion, for a world-frame inertia.
#[inline(always)]
fn coriolis_factor(y: &InertiaSum, v: &Motion) -> Matrix6<f64> {
    let (sw, sv, sh) = (skew(&v.angular), skew(&v.linear), skew(&y.h));
    // A = I (v x) in blocks; v x* I - I v x = -(A + A^T) since v x* = -(v x)^T.
    let a12: Matrix3<f64> = sv * y.mass - sh * sw;
    let a21: Matrix3<f64> = sh * sw;
    let a22: Matrix3<f64> = sh * sv + y.ibar * sw;
    let hv = y.mul_motion(v);
    let (sf, sn) = (skew(&hv.linear), skew(&hv.angular));
    let b12 = -(a12 + a21.transpose()) * 0.5 - sf * 0.5;
    let b21 = -(a21 + a12.transpose()) * 0.5 - sf * 0.5;
    let b22 = -(a22 + a22.transpose()) * 0.5 - sn * 0.5;
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 3).copy_from(&b12);
    b.fixed_view_mut::<3, 3>(3, 0).copy_from(&b21);
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(&b22);
    b
}

#[inline(always)]
fn vec6(m: &Motion) -> Vector6<f64> {
    Vector6::new(
        m.linear.x,
        m.linear.y,
        m.linear.z,
        m.angular.x,
        m.angular.y,
        m.angular.z,
    )
}

#[inline(always)]
fn force6(r: &Vector6<f64>) -> Force {
    Force::new(
        r.fixed_rows::<3>(0).into_owned(),
        r.fixed_rows::<3>(3).into_owned(),
    )
}

/// `C(q, qd)` into `data.c` (returned).
pub fn coriolis_matrix<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    qd: &[f64],
) -> &'d DMatrix<f64> {
    let n = model.njoints();
    for i in 1..n {
        let kind = &model.kinds[i];
        let p = model.parents[i];
        let li = kind.placement(&model.placements[i], q[i - 1]);
        data.li_m_i[i] = li;
        let o = data.o_m_i[p].compose(&li);
        data.o_m_i[i] = o;
        let v = li.act_inv_motion(&data.v[p]) + kind.motion(qd[i - 1]);
        data.v[i] = v;
        let ov = o.act_motion(&v);
        data.ov[i] = ov;
        let y = InertiaSum::from_transformed(&o, &model.inertias[i]);
        data.oycrb[i] = y;
        let jcol = o.act_motion(&kind.motion_subspace());
        data.j[i] = jcol;
        data.dj[i] = ov.cross(&jcol);
        data.b[i] = coriolis_factor(&y, &ov);
    }
    data.c.as_mut_slice().fill(0.0);
    for i in (1..n).rev() {
        let (ji, dji) = (data.j[i], data.dj[i]);
        let y = data.oycrb[i];
        let bi = data.b[i];
        data.dfdv[i] = y.mul_motion(&dji) + force6(&(bi * vec6(&ji)));
        for k in i..=model.subtree_end[i] {
            data.c[(i - 1, k - 1)] = data.dfdv[k].dot(&ji);
        }
        let ag = y.mul_motion(&ji);
        let jb = force6(&bi.tr_mul(&vec6(&ji)));
        let mut j = model.parents[i];
        while j > 0 {
            data.c[(i - 1, j - 1)] = ag.dot(&data.dj[j]) + jb.dot(&data.j[j]);
            j = model.parents[j];
        }
        let p = model.parents[i];
        if p > 0 {
            data.oycrb[p] += y;
            data.b[p] += bi;
        }
    }
    &data.c
}
