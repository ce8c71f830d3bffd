//! Yoshikawa's manipulability `w = sqrt(det(J J^T))` of a frame (Yoshikawa, 1985).

use super::jacobian::{ReferenceFrame, frame_jacobian_from_kinematics};
use super::kinematics::forward_kinematics;
use crate::{Data, Model};
use nalgebra::{Matrix3, Matrix6};

/// Manipulability of `frame` at q; `position_only` uses the 3 linear rows of the Jacobian.
/// `jac` is a 6 x dof column-major scratch buffer.
pub fn manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    position_only: bool,
    jac: &mut [f64],
) -> f64 {
    forward_kinematics(model, data, q);
    manipulability_from_kinematics(model, data, frame, position_only, jac)
}

/// As [`manipulability`], from the joint poses already in `data` (a
/// [`forward_kinematics`] call made for something else at the same q).
pub fn manipulability_from_kinematics(
    model: &Model,
    data: &Data,
    frame: usize,
    position_only: bool,
    jac: &mut [f64],
) -> f64 {
    frame_jacobian_from_kinematics(model, data, frame, ReferenceFrame::LocalWorldAligned, jac);
    let dof = model.dof();
    // A square Jacobian: det(J J^T) = det(J)^2, one determinant instead of a product and one.
    let rows = if position_only { 3 } else { 6 };
    if dof == rows {
        let det = if position_only {
            Matrix3::from_fn(|r, c| jac[6 * c + r]).determinant()
        } else {
            Matrix6::from_column_slice(&jac[..36]).determinant()
        };
        return det.abs();
    }
    let det = if position_only {
        let mut jjt = Matrix3::zeros();
        for c in 0..dof {
            let col = nalgebra::Vector3::from_column_slice(&jac[6 * c..6 * c + 3]);
            jjt += col * col.transpose();
        }
        jjt.determinant()
    } else {
        let mut jjt = Matrix6::zeros();
        for c in 0..dof {
            let col = nalgebra::Vector6::from_column_slice(&jac[6 * c..6 * c + 6]);
            jjt += col * col.transpose();
        }
        jjt.determinant()
    };
    det.max(0.0).sqrt()
}
