//! The paper's sliding-mode fault-tolerant controller, Eqs. 11-15, with a = q - q_ref (Eq. 11):
//! chi = chi_e + chi_f + chi_a (Eq. 13), where
//! - chi_e = M(q) (qdd_ref - g - eta1 a' - (p eta2 / l) |a|^((p-1)/p) a') (Eq. 14), g being the
//!   acceleration the nominal model's Coriolis and gravity terms give (so M g = -(C qd + G));
//! - chi_f = M(q) Delta (Eq. 15), the fault estimate: here the compensation of the lumped fault
//!   torque, -F_hat (see [`Compensation`]), which is M times the fault's acceleration;
//! - chi_a = -M(q) K sat(sigma / phi), the function (reaching) term (chi_e + chi_a is one
//!   inverse dynamics of (q, qd, qdd_ref - eta1 a' - terminal - K sat(sigma / phi))), on the surface
//!   sigma = a' + eta1 a + (p^2 eta2 / (l (2p - 1))) |a|^((2p-1)/p) sign(a), whose derivative
//!   under chi_e and chi_f is -K sat(sigma / phi): chi_e's terms are exactly sigma's.
//!
//! By authority (`with_reach_by_authority`): each joint's K and phi are scaled by the same
//! factor, its authority (effort limit over M_jj, the largest acceleration its actuator can
//! give) over the least of the joints' authorities, M taken at the first tick's configuration
//! (after construction or `reset`). The reaching term then saturates at the same share of
//! every joint's rating, where a uniform K caps a wrist's correction at the acceleration a
//! shoulder can give (on a UR5, wrist 3 has about 40 times the shoulder lift's authority);
//! inside the boundary layer K / phi, and so the control, is unchanged.
//!
//! Non-singular: with p > 1 the exponent (p - 1) / p lies in (0, 1), so the terminal term and
//! its derivative stay finite at a = 0 (a terminal surface a' + |a|^(q/p) with q < p would not).
//! Gains: eta1, eta2, K >= 0 per joint; p > 1 and l > 0.

use super::compensation::Compensation;
use super::pid::gains;
use super::smc::switching;
use super::{Controller, Tick};
use crate::error::{Result, input};
use ftarm_model::{Data, Model};
use std::sync::Arc;

pub struct Ntsm {
    model: Arc<Model>,
    data: Data,
    eta1: Vec<f64>,
    eta2: Vec<f64>,
    k: Vec<f64>,
    p: f64,
    l: f64,
    phi: f64,
    compensation: Option<Compensation>,
    acc: Vec<f64>,
    reach: Vec<f64>,
    by_authority: bool,
    /// Each joint's factor on K and phi (empty until the first tick measures it).
    scale: Vec<f64>,
}

impl Ntsm {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Arc<Model>,
        eta1: &[f64],
        eta2: &[f64],
        k: &[f64],
        p: f64,
        l: f64,
        phi: f64,
        compensation: Option<Compensation>,
    ) -> Result<Ntsm> {
        let dof = model.dof();
        if !(p.is_finite() && p > 1.0) {
            return Err(input(
                "p",
                format!(
                    "must exceed 1 (the terminal term's exponent (p - 1) / p in (0, 1)), got {p}"
                ),
            ));
        }
        if !(l.is_finite() && l > 0.0) {
            return Err(input("l", format!("must be positive, got {l}")));
        }
        if !(phi.is_finite() && phi >= 0.0) {
            return Err(input("phi", format!("must be >= 0, got {phi}")));
        }
        Ok(Ntsm {
            data: Data::new(&model),
            eta1: gains("eta1", eta1, dof)?,
            eta2: gains("eta2", eta2, dof)?,
            k: gains("k", k, dof)?,
            p,
            l,
            phi,
            compensation,
            acc: vec![0.0; dof],
            reach: vec![0.0; dof],
            by_authority: false,
            scale: Vec::new(),
            model,
        })
    }

    /// Scales each joint's K and phi by its authority (see the module's documentation).
    pub fn with_reach_by_authority(mut self) -> Ntsm {
        self.by_authority = true;
        self
    }

    /// Each joint's factor on K and phi at configuration `q`: 1 without `by_authority`, else
    /// its authority (effort limit over M_jj) over the least of them.
    fn measure_scale(&mut self, q: &[f64]) {
        let n = q.len();
        self.scale = vec![1.0; n];
        if !self.by_authority {
            return;
        }
        let m = ftarm_model::crba(&self.model, &mut self.data, q);
        let authority: Vec<f64> = (0..n)
            .map(|j| self.model.limits[j + 1].effort / m[(j, j)])
            .collect();
        let least = authority.iter().copied().fold(f64::INFINITY, f64::min);
        // A joint without an effort limit (0, or infinite) or a massless one keeps K and phi.
        if least.is_finite() && least > 0.0 {
            for (s, a) in self.scale.iter_mut().zip(&authority) {
                if a.is_finite() {
                    *s = (a / least).max(1.0);
                }
            }
        }
    }

    /// x^e for x >= 0; with the paper's p = 2 the exponents are 1/2 and 3/2, which a square
    /// root gives exactly and far faster than powf.
    fn power(&self, x: f64, e: f64) -> f64 {
        if e == 0.5 {
            x.sqrt()
        } else if e == 1.5 {
            x * x.sqrt()
        } else {
            x.powf(e)
        }
    }

    /// The sliding variable sigma of joint j at error a and its rate ad.
    pub fn sigma(&self, j: usize, a: f64, ad: f64) -> f64 {
        let (p, l) = (self.p, self.l);
        let c = p * p * self.eta2[j] / (l * (2.0 * p - 1.0));
        ad + self.eta1[j] * a + c * self.power(a.abs(), (2.0 * p - 1.0) / p) * a.signum()
    }
}

impl Controller for Ntsm {
    fn torque(&mut self, t: &Tick<'_>, tau: &mut [f64]) {
        let n = tau.len();
        let (p, l) = (self.p, self.l);
        if self.scale.is_empty() {
            self.measure_scale(t.q);
        }
        for j in 0..n {
            let a = t.q[j] - t.q_ref[j];
            let ad = t.qd[j] - t.qd_ref[j];
            let terminal = p * self.eta2[j] / l * self.power(a.abs(), (p - 1.0) / p) * ad;
            self.acc[j] = t.qdd_ref[j] - self.eta1[j] * ad - terminal;
            let s = self.scale[j];
            self.reach[j] = s * self.k[j] * switching(self.sigma(j, a, ad), s * self.phi);
        }
        // chi_e + chi_a = M (qdd_ref - eta1 a' - terminal - K sat(sigma / phi)) + C qd + G: one
        // inverse dynamics.
        for (acc, reach) in self.acc.iter_mut().zip(&self.reach) {
            *acc -= reach;
        }
        t.inverse_dynamics(&self.model, &mut self.data, &self.acc, tau);
        // chi_f: the fault compensation.
        if let Some(c) = &mut self.compensation {
            c.apply(t, tau);
        }
    }

    fn reset(&mut self) {
        self.scale.clear();
        if let Some(c) = &mut self.compensation {
            c.reset();
        }
    }

    fn estimate(&self) -> Option<&[f64]> {
        self.compensation.as_ref().map(Compensation::estimate)
    }
}
