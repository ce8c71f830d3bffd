//! The extreme learning machine of Eqs. 7-10 and its online form (OS-ELM).
//!
//! A single hidden layer of L sigmoid units with random input weights w and biases b (seeded,
//! uniform in [-1, 1], never trained): for an input x, h(x) = sigmoid(w x + b) (a row of the
//! hidden-layer matrix J of Eq. 7). Only the output weights rho are fitted, as the least-squares
//! solution of J rho = Y (Eq. 7), rho = J^* Y (Eq. 8) with J^* the Moore-Penrose pseudo-inverse.
//! Eqs. 9-10 write J^* = (J^T J)^-1 J^T, which squares J's condition number; here J^* comes from
//! the SVD of J, with an optional ridge term: rho = V diag(s / (s^2 + ridge)) U^T Y, which is the
//! pseudo-inverse at ridge = 0 and Tikhonov-regularised least squares otherwise.
//!
//! OS-ELM (Liang et al., 2006) learns the same rho sample by sample by recursive least squares:
//! P = P - P h^T h P / (mu + h P h^T) (with forgetting, below), rho += P h^T (y - h rho), from P = I / ridge and
//! rho = 0, with a forgetting factor mu in (0, 1] (1: every sample counts alike, and after N
//! samples rho is exactly the ridge solution of those N; below 1 old samples fade, so the
//! machine follows a fault that changes). Forgetting is directional: only along the sample's
//! hidden activations, so P stays bounded where the inputs do not excite it.

use crate::error::{Result, input};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The most hidden units a machine may have (OS-ELM's P is hidden x hidden: 32 MB here).
pub const MAX_HIDDEN: usize = 2048;

#[derive(Clone, Debug)]
pub struct Elm {
    /// Input weights (L x inputs) and biases (L).
    w: DMatrix<f64>,
    b: DVector<f64>,
    /// Output weights rho (L x outputs).
    pub rho: DMatrix<f64>,
}

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Elm {
    /// `hidden` units for `inputs` inputs and `outputs` outputs; the random layer from `seed`.
    pub fn new(inputs: usize, hidden: usize, outputs: usize, seed: u64) -> Result<Elm> {
        if inputs == 0 || hidden == 0 || outputs == 0 {
            return Err(input(
                "hidden",
                "inputs, hidden units and outputs must each be at least 1",
            ));
        }
        if hidden > MAX_HIDDEN {
            return Err(input(
                "hidden",
                format!(
                    "at most {MAX_HIDDEN} units (OS-ELM keeps a hidden x hidden matrix), got {hidden}"
                ),
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let w = DMatrix::from_fn(hidden, inputs, |_, _| rng.random_range(-1.0..=1.0));
        let b = DVector::from_fn(hidden, |_, _| rng.random_range(-1.0..=1.0));
        Ok(Elm {
            w,
            b,
            rho: DMatrix::zeros(hidden, outputs),
        })
    }

    pub fn hidden_units(&self) -> usize {
        self.b.len()
    }

    pub fn input_count(&self) -> usize {
        self.w.ncols()
    }

    /// h(x) into `h` (length L).
    pub fn hidden(&self, x: &[f64], h: &mut [f64]) {
        // w x + b column by column (w is stored by columns), then the sigmoid.
        let l = h.len();
        h.copy_from_slice(self.b.as_slice());
        for (col, xi) in self.w.as_slice().chunks_exact(l).zip(x) {
            for (hk, wk) in h.iter_mut().zip(col) {
                *hk += wk * xi;
            }
        }
        for hk in h.iter_mut() {
            *hk = sigmoid(*hk);
        }
    }

    /// The output h(x) rho into `out`.
    pub fn predict(&self, x: &[f64], out: &mut [f64]) {
        let mut h = vec![0.0; self.hidden_units()];
        self.hidden(x, &mut h);
        for (o, out_o) in out.iter_mut().enumerate() {
            *out_o = h
                .iter()
                .enumerate()
                .map(|(k, hk)| hk * self.rho[(k, o)])
                .sum();
        }
    }

    /// Fit rho to the samples (rows of `x` and `y`) by the SVD pseudo-inverse (Eqs. 7-10),
    /// with `ridge` >= 0 (0: the plain pseudo-inverse).
    pub fn fit(&mut self, x: &[Vec<f64>], y: &[Vec<f64>], ridge: f64) -> Result<()> {
        if x.len() != y.len() || x.is_empty() {
            return Err(input(
                "y",
                format!(
                    "{} targets for {} inputs (at least one needed)",
                    y.len(),
                    x.len()
                ),
            ));
        }
        if !(ridge.is_finite() && ridge >= 0.0) {
            return Err(input("ridge", format!("must be >= 0, got {ridge}")));
        }
        let (l, m) = (self.hidden_units(), self.rho.ncols());
        let mut j = DMatrix::zeros(x.len(), l);
        let mut h = vec![0.0; l];
        for (r, xr) in x.iter().enumerate() {
            self.hidden(xr, &mut h);
            for k in 0..l {
                j[(r, k)] = h[k];
            }
        }
        let target = DMatrix::from_fn(y.len(), m, |r, c| y[r][c]);
        let svd = j.svd(true, true);
        let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
        let largest = svd.singular_values.max();
        // Singular values below the rounding floor carry no information (pseudo-inverse).
        let floor = largest * 1e-12 * x.len().max(l) as f64;
        let inv = svd.singular_values.map(|s| {
            if ridge > 0.0 {
                s / (s * s + ridge)
            } else if s > floor {
                1.0 / s
            } else {
                0.0
            }
        });
        let uty = u.transpose() * target;
        let scaled = DMatrix::from_fn(uty.nrows(), m, |r, c| inv[r] * uty[(r, c)]);
        self.rho = vt.transpose() * scaled;
        Ok(())
    }
}

/// The online sequential ELM: recursive least squares on the output weights.
#[derive(Clone, Debug)]
pub struct OsElm {
    pub elm: Elm,
    /// The inverse information matrix of the recursive least squares (symmetric: its lower
    /// triangle holds it).
    pub p: DMatrix<f64>,
    forgetting: f64,
    h: DVector<f64>,
    ph: DVector<f64>,
}

impl OsElm {
    /// From rho = 0 and P = I / ridge (ridge > 0), forgetting factor in (0, 1].
    pub fn new(elm: Elm, ridge: f64, forgetting: f64) -> Result<OsElm> {
        if !(ridge.is_finite() && ridge > 0.0) {
            return Err(input("ridge", format!("must be positive, got {ridge}")));
        }
        if !(forgetting > 0.0 && forgetting <= 1.0) {
            return Err(input(
                "forgetting",
                format!("must be in (0, 1], got {forgetting}"),
            ));
        }
        let l = elm.hidden_units();
        let mut elm = elm;
        elm.rho.fill(0.0);
        Ok(OsElm {
            elm,
            p: DMatrix::identity(l, l) / ridge,
            forgetting,
            h: DVector::zeros(l),
            ph: DVector::zeros(l),
        })
    }

    /// Learn one sample (x, y).
    pub fn update(&mut self, x: &[f64], y: &[f64]) {
        self.elm.hidden(x, self.h.as_mut_slice());
        self.learn(y);
    }

    /// Learn (x, y), then predict at x into `out`: the hidden layer is evaluated once.
    pub fn update_predict(&mut self, x: &[f64], y: &[f64], out: &mut [f64]) {
        self.elm.hidden(x, self.h.as_mut_slice());
        self.learn(y);
        let l = self.elm.hidden_units();
        let h = self.h.as_slice();
        for (v, col) in out.iter_mut().zip(self.elm.rho.as_slice().chunks_exact(l)) {
            *v = col.iter().zip(h).map(|(r, hk)| r * hk).sum();
        }
    }

    /// One recursive least-squares step on the hidden activations in `h`, with directional
    /// forgetting (Kulhavy, 1987): only the information along h is forgotten, by mu, so P does
    /// not grow in directions the inputs leave unexcited (the windup of P / mu). With
    /// r = h P h and ph = P h, P <- P + ph ph^T ((1 - mu) / (mu r) - 1 / (mu (mu + r))) and the
    /// gain is ph / (mu + r); at mu = 1 this is plain RLS.
    fn learn(&mut self, y: &[f64]) {
        let l = self.elm.hidden_units();
        // P is symmetric: only its lower triangle is read and kept up to date.
        self.ph.sygemv(1.0, &self.p, &self.h, 0.0);
        let mu = self.forgetting;
        let r = self.h.dot(&self.ph);
        let denom = mu + r;
        let forget = if mu < 1.0 && r > 0.0 {
            (1.0 - mu) / (mu * r)
        } else {
            0.0
        };
        self.p
            .syger(forget - 1.0 / (mu * denom), &self.ph, &self.ph, 1.0);
        // rho += k (y - h rho) with the gain k = P_old h / (mu + h P_old h) = ph / denom; rho's
        // columns (one per output) are contiguous.
        let (h, ph) = (self.h.as_slice(), self.ph.as_slice());
        for (col, yo) in self.elm.rho.as_mut_slice().chunks_exact_mut(l).zip(y) {
            let pred: f64 = col.iter().zip(h).map(|(r, hk)| r * hk).sum();
            let err = (yo - pred) / denom;
            for (r, pk) in col.iter_mut().zip(ph) {
                *r += pk * err;
            }
        }
    }

    pub fn predict(&self, x: &[f64], out: &mut [f64]) {
        self.elm.predict(x, out);
    }

    pub fn input_count(&self) -> usize {
        self.elm.input_count()
    }

    /// Ok when the learner maps (q, qd), 2 dof inputs, to dof outputs, as the observers and the
    /// monitor use it; an error naming `elm` otherwise.
    pub fn check_joint_space(&self, dof: usize) -> Result<()> {
        if self.elm.rho.ncols() != dof || self.input_count() != 2 * dof {
            return Err(input(
                "elm",
                format!("must map {} inputs (q, qd) to {dof} outputs", 2 * dof),
            ));
        }
        Ok(())
    }
}

/// How to build an OS-ELM: hidden units, ridge, forgetting factor, and the random layer's seed
/// (each defaulted when left out of a scenario's `[monitor.learner]`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OsElmOptions {
    /// Sigmoid hidden units.
    pub hidden: usize,
    /// Ridge of the initial least squares (Eq. 9).
    pub ridge: f64,
    /// Forgetting factor of the recursive update (1: none).
    pub forgetting: f64,
    /// Seed of the random hidden layer.
    pub seed: u64,
}

impl Default for OsElmOptions {
    /// The learner of the fault-tolerance benchmark's "ntsm + monitor + OS-ELM" row. Its ridge
    /// (P = I / ridge at the start: how fast the first samples move the weights) is 100: at 1,
    /// 10 of 60 long repeated-task runs on tuning seeds diverged, at 100 none did
    /// (`benches/state_faults.py`, BENCHMARKS).
    fn default() -> Self {
        OsElmOptions {
            hidden: 32,
            ridge: 100.0,
            forgetting: 0.999,
            seed: 0,
        }
    }
}

impl OsElmOptions {
    /// The learner for `inputs` inputs and `outputs` outputs.
    pub fn build(&self, inputs: usize, outputs: usize) -> Result<OsElm> {
        let elm = Elm::new(inputs, self.hidden, outputs, self.seed)?;
        OsElm::new(elm, self.ridge, self.forgetting).map_err(|e| match e {
            crate::ControlError::Input { arg, message } => input(&format!("elm_{arg}"), message),
            other => other,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_learner_of_the_wrong_shape_for_the_joints_is_named() {
        let o = OsElmOptions {
            hidden: 8,
            ridge: 1.0,
            forgetting: 1.0,
            seed: 0,
        };
        assert!(o.build(12, 6).unwrap().check_joint_space(6).is_ok());
        for (inputs, outputs) in [(12, 5), (10, 6)] {
            let err = o
                .build(inputs, outputs)
                .unwrap()
                .check_joint_space(6)
                .unwrap_err();
            assert!(
                matches!(&err, crate::ControlError::Input { arg, message }
                    if arg == "elm" && message.contains("12 inputs (q, qd) to 6 outputs")),
                "{err:?}"
            );
        }
    }
}
