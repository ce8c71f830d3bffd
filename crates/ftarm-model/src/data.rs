//! The reusable workspace of the algorithms: allocated once per model, so that calling an
//! algorithm allocates nothing.

use crate::model::Model;
use crate::spatial::{
    ArticulatedInertia, Force, Inertia, InertiaSum, Motion, PaddedInertia, PaddedSe3, Se3,
};
use nalgebra::{DMatrix, Matrix6};

#[derive(Clone, Debug)]
pub struct Data {
    /// Pose of each joint frame in its parent's frame, at the last q.
    pub li_m_i: Vec<Se3>,
    /// Pose of each joint frame in the world (base) frame.
    pub o_m_i: Vec<Se3>,
    /// Body twists (joint frames).
    pub v: Vec<Motion>,
    /// Body accelerations (joint frames), gravity included where the algorithm says.
    pub a: Vec<Motion>,
    /// Body forces (joint frames).
    pub f: Vec<Force>,
    /// Joint torques from RNEA / gravity.
    pub tau: Vec<f64>,
    /// Joint accelerations from ABA.
    pub ddq: Vec<f64>,
    /// Joint-space mass matrix M(q) (full, symmetric).
    pub m: DMatrix<f64>,
    /// M(q)^-1.
    pub minv: DMatrix<f64>,
    /// Coriolis matrix C(q, qd).
    pub c: DMatrix<f64>,
    /// Sparse L^T D L factor of M (L below the diagonal, D on it).
    pub ltdl: DMatrix<f64>,
    /// Jacobian columns (motion vectors), one per joint.
    pub j: Vec<Motion>,
    /// Time derivatives of the world-frame Jacobian columns.
    pub dj: Vec<Motion>,
    /// World-frame twists.
    pub ov: Vec<Motion>,
    /// Composite inertias, joint frames (CRBA).
    pub ycrb: Vec<Inertia>,
    /// Composite inertias, world frame.
    pub oycrb: Vec<InertiaSum>,
    /// Composite Coriolis factors B (Coriolis matrix algorithm), world frame.
    pub b: Vec<Matrix6<f64>>,
    /// dF/dv columns of the Coriolis matrix algorithm.
    pub dfdv: Vec<Force>,
    /// ABA: articulated inertias, bias forces, U = I S, 1/D, u.
    pub yaba: Vec<ArticulatedInertia>,
    pub pa: Vec<Force>,
    pub u: Vec<Force>,
    pub d_inv: Vec<f64>,
    pub u_tau: Vec<f64>,
    /// Scratch joint-space vector.
    pub tmp: Vec<f64>,
    /// The AVX2 CRBA's joint placements and composite inertias (about each joint's origin).
    pub padded_x: Vec<PaddedSe3>,
    /// The AVX2 forward kinematics' joint poses in the world (entry 0, the base, the identity).
    pub padded_o: Vec<PaddedSe3>,
    pub padded_y: Vec<PaddedInertia>,
}

impl Data {
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        let dof = model.dof();
        Self {
            li_m_i: vec![Se3::identity(); n],
            o_m_i: vec![Se3::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            tau: vec![0.0; dof],
            ddq: vec![0.0; dof],
            m: DMatrix::zeros(dof, dof),
            minv: DMatrix::zeros(dof, dof),
            c: DMatrix::zeros(dof, dof),
            ltdl: DMatrix::zeros(dof, dof),
            j: vec![Motion::zero(); n],
            dj: vec![Motion::zero(); n],
            ov: vec![Motion::zero(); n],
            ycrb: vec![Inertia::zero(); n],
            oycrb: vec![InertiaSum::zero(); n],
            b: vec![Matrix6::zeros(); n],
            dfdv: vec![Force::zero(); n],
            yaba: vec![ArticulatedInertia::zero(); n],
            pa: vec![Force::zero(); n],
            u: vec![Force::zero(); n],
            d_inv: vec![0.0; n],
            u_tau: vec![0.0; n],
            tmp: vec![0.0; dof],
            padded_x: vec![PaddedSe3::default(); n],
            padded_o: vec![PaddedSe3::identity(); n],
            padded_y: vec![PaddedInertia::default(); n],
        }
    }
}
