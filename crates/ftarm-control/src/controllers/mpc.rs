//! Linear model-predictive control on the feedback-linearised joint dynamics, the paper's
//! MPC baseline, with the torque limits as constraints, solved as a QP by Clarabel.
//!
//! With tau = M(q) (qdd_ref + v) + h(q, qd) (h = C qd + G of the nominal model) each joint's
//! error e = (q - q_ref, qd - qd_ref) is a double integrator in the acceleration correction v:
//! e_{k+1} = A e_k + B v_k over the prediction step T. Over H steps the QP is
//! min sum_k w_q e_{k,0}^2 + w_v e_{k,1}^2 + r v_k^2, condensed to the 6 H corrections, subject
//! to -tau_max <= M (qdd_ref + v_k) + h <= tau_max at every step (M, h and qdd_ref held over the
//! horizon). The first step's v is applied; the QP is solved again at every tick. When it has
//! no solution (a fault asking more than the limits give), the unconstrained optimum's first
//! step is applied and the drives saturate it.

use super::pid::gains;
use super::{Controller, Tick};
use crate::error::{Result, input};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use ftarm_model::{Data, Model, crba, nonlinear_effects};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpcOptions {
    /// Prediction steps.
    pub horizon: usize,
    /// Prediction step (s).
    pub step: f64,
    /// Weights of the position error (per rad^2), the speed error, and the correction.
    pub position_weight: f64,
    pub velocity_weight: f64,
    pub effort_weight: f64,
}

impl Default for MpcOptions {
    fn default() -> Self {
        // An LQR of these weights on a double integrator has kp = sqrt(w_q / r) = 400 1/s^2,
        // the computed-torque default.
        MpcOptions {
            horizon: 10,
            step: 0.01,
            position_weight: 1.0,
            velocity_weight: 0.0,
            effort_weight: 6.25e-6,
        }
    }
}

pub struct Mpc {
    model: Arc<Model>,
    data: Data,
    o: MpcOptions,
    effort: Vec<f64>,
    /// The condensed cost's Hessian (one joint's H x H block) in CSC, upper triangle, for all
    /// joints (block diagonal), and the map from a joint's e0 to its linear term (H x 2).
    hessian: CscMatrix<f64>,
    /// One joint's Hessian block, factored once for the unconstrained fallback.
    hessian_block: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    linear: DMatrix<f64>,
    settings: DefaultSettings<f64>,
    /// How many ticks fell back to the unconstrained optimum.
    pub fallbacks: usize,
}

impl Mpc {
    pub fn new(model: Arc<Model>, o: &MpcOptions) -> Result<Mpc> {
        let dof = model.dof();
        if !(1..=100).contains(&o.horizon) {
            return Err(input(
                "mpc_horizon",
                format!("must be 1 to 100 steps, got {}", o.horizon),
            ));
        }
        if !(o.step.is_finite() && o.step > 0.0) {
            return Err(input(
                "mpc_step",
                format!("must be positive, got {}", o.step),
            ));
        }
        let w = gains(
            "mpc_weights",
            &[o.position_weight, o.velocity_weight, o.effort_weight],
            3,
        )?;
        if w[2] <= 0.0 {
            return Err(input(
                "mpc_weights[2]",
                "the effort weight must be positive",
            ));
        }
        if let Some(k) = w
            .iter()
            .position(|&x| x != 0.0 && !(MIN_WEIGHT..=MAX_WEIGHT).contains(&x))
        {
            return Err(input(
                &format!("mpc_weights[{k}]"),
                format!(
                    "{} is outside the range the QP solver handles: each weight is 0 or within \
                     [{MIN_WEIGHT:e}, {MAX_WEIGHT:e}] (only their ratios matter)",
                    w[k]
                ),
            ));
        }
        let (h, t) = (o.horizon, o.step);
        // gamma: rows 2k, 2k+1 are e_{k+1} in the corrections; phi: e_{k+1} in e0.
        let mut gamma = DMatrix::zeros(2 * h, h);
        let mut phi = DMatrix::zeros(2 * h, 2);
        for k in 0..h {
            let s = (k + 1) as f64 * t;
            phi[(2 * k, 0)] = 1.0;
            phi[(2 * k, 1)] = s;
            phi[(2 * k + 1, 1)] = 1.0;
            for i in 0..=k {
                // A^(k-i) B with A^n = [1 nT; 0 1], B = (T^2/2, T).
                let n = (k - i) as f64;
                gamma[(2 * k, i)] = 0.5 * t * t + n * t * t;
                gamma[(2 * k + 1, i)] = t;
            }
        }
        let wd = DMatrix::from_diagonal(&DVector::from_fn(2 * h, |r, _| {
            if r % 2 == 0 { w[0] } else { w[1] }
        }));
        let block = gamma.transpose() * &wd * &gamma + DMatrix::identity(h, h) * w[2];
        let factor = factor_hessian(&block)?;
        let linear = gamma.transpose() * &wd * &phi;
        let hessian = block_diagonal_upper(&block, dof);
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        Ok(Mpc {
            data: Data::new(&model),
            effort: (0..dof).map(|j| model.limits[j + 1].effort).collect(),
            o: o.clone(),
            hessian,
            hessian_block: factor,
            linear,
            settings,
            fallbacks: 0,
            model,
        })
    }
}

/// The range of a non-zero MPC weight: beyond it the QP's entries dwarf (or vanish beside)
/// its constraints' and the solver loses its accuracy and takes seconds a tick.
pub const MIN_WEIGHT: f64 = 1e-12;
/// See [`MIN_WEIGHT`].
pub const MAX_WEIGHT: f64 = 1e12;

/// The Cholesky factor of the condensed Hessian, or an error naming `mpc_weights` when the
/// weights make it singular (it is positive definite for an effort weight > 0).
fn factor_hessian(block: &DMatrix<f64>) -> Result<nalgebra::Cholesky<f64, nalgebra::Dyn>> {
    block.clone().cholesky().ok_or_else(|| {
        input(
            "mpc_weights",
            "these weights give the QP a Hessian that is not positive definite",
        )
    })
}

/// The upper triangle of `dof` copies of `block` on the diagonal, in CSC.
fn block_diagonal_upper(block: &DMatrix<f64>, dof: usize) -> CscMatrix<f64> {
    let h = block.nrows();
    let mut colptr = vec![0];
    let (mut rows, mut vals) = (Vec::new(), Vec::new());
    for j in 0..dof {
        for c in 0..h {
            for r in 0..=c {
                rows.push(j * h + r);
                vals.push(block[(r, c)]);
            }
            colptr.push(rows.len());
        }
    }
    CscMatrix::new(dof * h, dof * h, colptr, rows, vals)
}

impl Controller for Mpc {
    fn torque(&mut self, t: &Tick<'_>, tau: &mut [f64]) {
        let n = tau.len();
        let h = self.o.horizon;
        let m = match t.mass {
            Some(m) => m.clone(),
            None => crba(&self.model, &mut self.data, t.q).clone(),
        };
        let bias = match t.bias {
            Some(b) => b.to_vec(),
            None => nonlinear_effects(&self.model, &mut self.data, t.q, t.qd).to_vec(),
        };
        // Linear term per joint from its current error.
        let mut lin = vec![0.0; n * h];
        for j in 0..n {
            let e0 = nalgebra::Vector2::new(t.q[j] - t.q_ref[j], t.qd[j] - t.qd_ref[j]);
            let l = &self.linear * e0;
            lin[j * h..(j + 1) * h].copy_from_slice(l.as_slice());
        }
        // tau_k = M (qdd_ref + v_k) + h: rows M v_k <= tau_max - h - M qdd_ref, and
        // -M v_k <= tau_max + h + M qdd_ref.
        let feed = &m * DVector::from_column_slice(t.qdd_ref);
        let rows = 2 * n * h;
        let mut colptr = vec![0];
        let (mut ri, mut vals) = (Vec::new(), Vec::new());
        let mut b = vec![0.0; rows];
        for j in 0..n {
            for k in 0..h {
                // Column of v_{j,k}: joint i's torque at step k in rows (k n + i) and its negation.
                for i in 0..n {
                    if m[(i, j)] != 0.0 {
                        ri.push(k * n + i);
                        vals.push(m[(i, j)]);
                    }
                }
                for i in 0..n {
                    if m[(i, j)] != 0.0 {
                        ri.push(n * h + k * n + i);
                        vals.push(-m[(i, j)]);
                    }
                }
                colptr.push(ri.len());
            }
        }
        for k in 0..h {
            for i in 0..n {
                let lim = if self.effort[i].is_finite() && self.effort[i] > 0.0 {
                    self.effort[i]
                } else {
                    1e9
                };
                b[k * n + i] = lim - bias[i] - feed[i];
                b[n * h + k * n + i] = lim + bias[i] + feed[i];
            }
        }
        // CSC needs sorted rows within each column: the upper rows come first, then the lower.
        let a = CscMatrix::new(rows, n * h, colptr, ri, vals);
        let cones = [NonnegativeConeT(rows)];
        let first: Vec<f64> =
            match DefaultSolver::new(&self.hessian, &lin, &a, &b, &cones, self.settings.clone()) {
                Ok(mut solver) => {
                    solver.solve();
                    if matches!(
                        solver.solution.status,
                        SolverStatus::Solved | SolverStatus::AlmostSolved
                    ) {
                        (0..n).map(|j| solver.solution.x[j * h]).collect()
                    } else {
                        self.fallbacks += 1;
                        self.unconstrained(&lin)
                    }
                }
                Err(_) => {
                    self.fallbacks += 1;
                    self.unconstrained(&lin)
                }
            };
        let acc = DVector::from_fn(n, |j, _| t.qdd_ref[j] + first[j]);
        let out = &m * acc;
        for i in 0..n {
            tau[i] = out[i] + bias[i];
        }
    }

    fn reset(&mut self) {
        self.fallbacks = 0;
    }
}

impl Mpc {
    /// The first step of each joint's unconstrained optimum, -P^-1 q.
    fn unconstrained(&self, lin: &[f64]) -> Vec<f64> {
        let h = self.o.horizon;
        lin.chunks(h)
            .map(|l| -self.hessian_block.solve(&DVector::from_column_slice(l))[0])
            .collect()
    }
}
