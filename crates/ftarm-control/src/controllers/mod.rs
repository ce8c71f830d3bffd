//! Controllers: each turns the measured state and the reference into a torque command, on the
//! nominal model (it knows nothing of the payload, the friction or the faults).

pub mod compensation;
pub mod computed_torque;
pub mod mpc;
pub mod ntsm;
pub mod options;
pub mod pid;
pub mod smc;

pub use compensation::Compensation;
pub use computed_torque::ComputedTorque;
pub use mpc::{Mpc, MpcOptions};
pub use ntsm::Ntsm;
pub use options::{
    ComputedTorqueOptions, Gains, NtsmOptions, PidOptions, SmcOptions, SwitchingOptions,
};
pub use pid::Pid;
pub use smc::{Smc, Switching};

/// What a controller sees at one tick.
pub struct Tick<'a> {
    pub t: f64,
    pub dt: f64,
    /// Measured positions and the speed estimate (the fault monitor's estimates, sensor faults
    /// corrected, when a monitor runs).
    pub q: &'a [f64],
    pub qd: &'a [f64],
    /// The reference.
    pub q_ref: &'a [f64],
    pub qd_ref: &'a [f64],
    pub qdd_ref: &'a [f64],
    /// The fault monitor's estimate of the lumped fault torque, when a monitor runs.
    pub disturbance: Option<&'a [f64]>,
    /// The nominal mass matrix at `q`, when a monitor has it (saves the controller a CRBA).
    pub mass: Option<&'a nalgebra::DMatrix<f64>>,
    /// C(q, qd) qd + G(q) of the nominal model at (q, qd), when a monitor has it: with `mass`,
    /// inverse dynamics is M a + bias, with no RNEA.
    pub bias: Option<&'a [f64]>,
}

impl Tick<'_> {
    /// Inverse dynamics of the nominal model at the tick's (q, qd) for acceleration `acc`, into
    /// `tau`: from the monitor's M and bias when the tick has them, else by RNEA.
    pub fn inverse_dynamics(
        &self,
        model: &ftarm_model::Model,
        data: &mut ftarm_model::Data,
        acc: &[f64],
        tau: &mut [f64],
    ) {
        match (self.mass, self.bias) {
            (Some(m), Some(h)) => {
                for (i, ti) in tau.iter_mut().enumerate() {
                    *ti = h[i]
                        + acc
                            .iter()
                            .enumerate()
                            .map(|(j, a)| m[(i, j)] * a)
                            .sum::<f64>();
                }
            }
            _ => tau.copy_from_slice(ftarm_model::rnea(model, data, self.q, self.qd, acc)),
        }
    }
}

pub trait Controller {
    /// The torque command for this tick, into `tau`.
    fn torque(&mut self, tick: &Tick<'_>, tau: &mut [f64]);
    /// Back to the state before the first tick (integrators, filters).
    fn reset(&mut self);
    /// The controller's current estimate of the fault torque per joint, if it keeps one.
    fn estimate(&self) -> Option<&[f64]> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftarm_model::{Data, crba, nonlinear_effects, rnea};

    #[test]
    fn inverse_dynamics_from_the_monitors_terms_is_rnea() {
        let model = ftarm_model::builtin("ur5").unwrap();
        let mut data = Data::new(&model);
        let (q, qd) = (
            [0.3, -1.1, 1.2, -0.4, 0.9, 0.1],
            [0.2, -0.3, 0.5, 0.1, -0.7, 0.4],
        );
        let acc = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        let m = crba(&model, &mut data, &q).clone();
        let h = nonlinear_effects(&model, &mut data, &q, &qd).to_vec();
        let expected = rnea(&model, &mut data, &q, &qd, &acc).to_vec();
        let zero = [0.0; 6];
        for (mass, bias) in [(Some(&m), Some(h.as_slice())), (None, None)] {
            let tick = Tick {
                t: 0.0,
                dt: 1e-3,
                q: &q,
                qd: &qd,
                q_ref: &q,
                qd_ref: &zero,
                qdd_ref: &zero,
                disturbance: None,
                mass,
                bias,
            };
            let mut tau = [0.0; 6];
            tick.inverse_dynamics(&model, &mut data, &acc, &mut tau);
            for (a, b) in tau.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-9, "{a} {b}");
            }
        }
    }
}
