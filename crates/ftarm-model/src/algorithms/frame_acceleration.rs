//! The classical (point) acceleration of a frame's origin, from the body velocities and
//! accelerations an RNEA pass leaves in `Data` (Featherstone, RBDA 2.11: the classical
//! acceleration of a point is the spatial one plus omega x v at that point).

use crate::{Data, Model};
use nalgebra::Vector3;

/// The world-frame acceleration of `frame`'s origin from the last [`crate::rnea`] or
/// [`crate::nonlinear_effects`] pass in `data` (its `v` and `a`) and the joint poses in
/// `data.o_m_i` (from [`crate::forward_kinematics`] at the same q). Those passes start the base
/// at -gravity, so this is the point's acceleration less gravity: a point mass m there needs
/// the force m times it (its weight and its inertial force together).
pub fn frame_classical_acceleration(model: &Model, data: &Data, frame: usize) -> Vector3<f64> {
    let fr = &model.frames[frame];
    let b = fr.parent_joint;
    let (v, a) = (&data.v[b], &data.a[b]);
    let p = fr.placement.translation;
    let v_p = v.linear + v.angular.cross(&p);
    let local = a.linear + a.angular.cross(&p) + v.angular.cross(&v_p);
    data.o_m_i[b].rotation * local
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{forward_kinematics, frame_forward_kinematics, nonlinear_effects, rnea};

    /// Against the second difference of the frame's position along q(t) = q + qd t + qdd t^2 / 2.
    #[test]
    fn matches_the_second_difference_of_the_position() {
        let model = crate::builtin("ur5").unwrap();
        let frame = model.default_frame();
        let mut data = Data::new(&model);
        let q = [0.3, -1.1, 1.2, -0.7, 0.9, 0.4];
        let qd = [0.8, -0.6, 1.1, 0.5, -0.9, 1.3];
        for qdd in [[0.0; 6], [1.5, -2.0, 0.7, 3.0, -1.0, 2.5]] {
            let at = |data: &mut Data, t: f64| {
                let qt: Vec<f64> = (0..6)
                    .map(|j| q[j] + qd[j] * t + 0.5 * qdd[j] * t * t)
                    .collect();
                frame_forward_kinematics(&model, data, &qt, frame).translation
            };
            let h = 1e-4;
            let numeric =
                (at(&mut data, h) - 2.0 * at(&mut data, 0.0) + at(&mut data, -h)) / (h * h);
            if qdd == [0.0; 6] {
                nonlinear_effects(&model, &mut data, &q, &qd);
            } else {
                rnea(&model, &mut data, &q, &qd, &qdd);
            }
            forward_kinematics(&model, &mut data, &q);
            let got = frame_classical_acceleration(&model, &data, frame) + model.gravity;
            assert!(
                (got - numeric).norm() < 1e-5 * (1.0 + numeric.norm()),
                "{got} vs {numeric}"
            );
        }
        // At rest: the reaction to gravity alone.
        nonlinear_effects(&model, &mut data, &q, &[0.0; 6]);
        forward_kinematics(&model, &mut data, &q);
        let still = frame_classical_acceleration(&model, &data, frame);
        assert!((still + model.gravity).norm() < 1e-12);
    }
}
