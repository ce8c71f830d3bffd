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
    /// The share of each joint's command its actuator applies, as the monitor diagnosed it
    /// (1 healthy, 1 - rho after a loss of effectiveness, 0 for a joint that swings free),
    /// when a monitor runs.
    pub effective: Option<&'a [f64]>,
}

impl Tick<'_> {
    /// Inverse dynamics of the nominal model at the tick's (q, qd) for acceleration `acc`, into
    /// `tau`: from the monitor's M and bias when the tick has them, else by RNEA.
    ///
    /// Joints the monitor named free-swinging apply no torque, so their accelerations are not
    /// the controller's to choose: the others' torques are those that give them `acc` while
    /// the free joints move as the dynamics make them (collocated partial feedback
    /// linearisation, Spong 1994): with A the actuated joints and P the free ones,
    /// qdd_P = -M_PP^-1 (M_PA acc_A + h_P) and tau_A = M_AA acc_A + M_AP qdd_P + h_A. Without
    /// that, the free joint's tracking error, through M_AP acc_P, pushes on the joints it is
    /// coupled to, and can feed its swing. A free joint's own command is left as it was.
    pub fn inverse_dynamics(
        &self,
        model: &ftarm_model::Model,
        data: &mut ftarm_model::Data,
        acc: &[f64],
        tau: &mut [f64],
    ) {
        match (self.mass, self.bias) {
            (Some(m), Some(h)) => {
                if let Some(free) = self.effective.filter(|e| e.contains(&0.0)) {
                    return collocated_inverse_dynamics(m, h, acc, free, tau);
                }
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

/// See [`Tick::inverse_dynamics`]: `effective[j] == 0` marks joint j free.
fn collocated_inverse_dynamics(
    m: &nalgebra::DMatrix<f64>,
    h: &[f64],
    acc: &[f64],
    effective: &[f64],
    tau: &mut [f64],
) {
    let free: Vec<usize> = (0..acc.len()).filter(|&j| effective[j] == 0.0).collect();
    let mut rhs = nalgebra::DVector::from_fn(free.len(), |r, _| {
        let p = free[r];
        -(h[p]
            + (0..acc.len())
                .filter(|k| effective[*k] != 0.0)
                .map(|k| m[(p, k)] * acc[k])
                .sum::<f64>())
    });
    let mpp = nalgebra::DMatrix::from_fn(free.len(), free.len(), |r, c| m[(free[r], free[c])]);
    // M is positive definite, and so is any principal block of it.
    match mpp.cholesky() {
        Some(chol) => chol.solve_mut(&mut rhs),
        None => rhs.fill(0.0),
    }
    let mut qdd = acc.to_vec();
    for (r, &p) in free.iter().enumerate() {
        qdd[p] = rhs[r];
    }
    for (i, ti) in tau.iter_mut().enumerate() {
        let a: &[f64] = if effective[i] == 0.0 { acc } else { &qdd };
        *ti = h[i]
            + a.iter()
                .enumerate()
                .map(|(j, x)| m[(i, j)] * x)
                .sum::<f64>();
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

    const Q: [f64; 6] = [0.3, -1.1, 1.2, -0.4, 0.9, 0.1];
    const QD: [f64; 6] = [0.2, -0.3, 0.5, 0.1, -0.7, 0.4];
    const ACC: [f64; 6] = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];

    /// The built-in UR5, its data, and M and C qd + G at (Q, QD).
    fn ur5_at_the_test_state() -> (ftarm_model::Model, Data, nalgebra::DMatrix<f64>, Vec<f64>) {
        let model = ftarm_model::builtin("ur5").unwrap();
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, &Q).clone();
        let h = nonlinear_effects(&model, &mut data, &Q, &QD).to_vec();
        (model, data, m, h)
    }

    /// A tick at (q, qd) whose reference rests at q.
    fn at_rest_reference<'a>(
        q: &'a [f64],
        qd: &'a [f64],
        zero: &'a [f64],
        mass: Option<&'a nalgebra::DMatrix<f64>>,
        bias: Option<&'a [f64]>,
        effective: Option<&'a [f64]>,
    ) -> Tick<'a> {
        Tick {
            t: 0.0,
            dt: 1e-3,
            q,
            qd,
            q_ref: q,
            qd_ref: zero,
            qdd_ref: zero,
            disturbance: None,
            mass,
            bias,
            effective,
        }
    }

    #[test]
    fn inverse_dynamics_from_the_monitors_terms_is_rnea() {
        let (model, mut data, m, h) = ur5_at_the_test_state();
        let (q, qd, acc) = (Q, QD, ACC);
        let expected = rnea(&model, &mut data, &q, &qd, &acc).to_vec();
        let zero = [0.0; 6];
        for (mass, bias) in [(Some(&m), Some(h.as_slice())), (None, None)] {
            let tick = at_rest_reference(&q, &qd, &zero, mass, bias, None);
            let mut tau = [0.0; 6];
            tick.inverse_dynamics(&model, &mut data, &acc, &mut tau);
            for (a, b) in tau.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-9, "{a} {b}");
            }
        }
    }

    #[test]
    fn with_free_joints_the_others_get_their_accelerations_and_the_free_ones_none_of_the_torque() {
        let (model, mut data, m, h) = ur5_at_the_test_state();
        let (q, qd, acc) = (Q, QD, ACC);
        let zero = [0.0; 6];
        for free in [vec![2], vec![1, 3], vec![0, 4, 5]] {
            let mut effective = [1.0, 0.6, 1.0, 0.8, 1.0, 1.0];
            for &p in &free {
                effective[p] = 0.0;
            }
            let tick = at_rest_reference(&q, &qd, &zero, Some(&m), Some(&h), Some(&effective));
            let mut tau = [0.0; 6];
            tick.inverse_dynamics(&model, &mut data, &acc, &mut tau);
            // The free joints apply nothing: the arm's forward dynamics under the others'
            // torques alone give them the asked accelerations.
            let mut applied = tau;
            for &p in &free {
                applied[p] = 0.0;
            }
            let qdd = ftarm_model::aba(&model, &mut data, &q, &qd, &applied).to_vec();
            for j in (0..6).filter(|j| !free.contains(j)) {
                assert!(
                    (qdd[j] - acc[j]).abs() < 1e-8,
                    "{free:?}: joint {j} {} {}",
                    qdd[j],
                    acc[j]
                );
            }
            // A free joint's own command is the plain inverse dynamics', as without it.
            let plain = rnea(&model, &mut data, &q, &qd, &acc).to_vec();
            for &p in &free {
                assert!((tau[p] - plain[p]).abs() < 1e-9);
            }
        }
    }
}
