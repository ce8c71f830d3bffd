//! The plant: the arm's rigid-body dynamics (ABA on a model that may carry a payload the
//! controller does not know of), joint friction, torque saturation at the effort limits, hard
//! stops at the position limits, and locked joints.
//!
//! qdd = ABA(q, qd, tau - tau_friction), tau_friction = b qd + f_c tanh(qd / v_c) per joint
//! (viscous and Coulomb; the tanh, with v_c = 1 mm/s or mrad/s, keeps the Coulomb term
//! continuous for the integrator). A locked joint j has qdd_j = qd_j = 0 and q_j held: the
//! others then follow M_rr qdd_r = (tau - h)_r, with h = C qd + G from RNEA and M from CRBA
//! with the locked rows and columns removed. At a position limit a joint stops inelastically:
//! the stop applies an impulse p on that joint alone, which changes every joint's speed by
//! M^-1 e_j p (the arm's momentum is kept, but for the stop's share), p chosen so that the
//! joint's speed into the limit becomes zero. A joint that locks while it moves (a seized
//! gear, a brake) is stopped the same way: what stops it acts on its own joint alone.

use crate::error::{Result, input};
use ftarm_model::spatial::Inertia;
use ftarm_model::{Data, Model, aba, crba, rnea};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

// The Coulomb friction's smoothing speed is the faults' too.
use crate::fault::COULOMB_SPEED;

/// How the plant's state is advanced over one control period (the torque held constant).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: qd += dt qdd, then q += dt qd.
    #[serde(rename = "euler")]
    SemiImplicitEuler,
    /// Classical fourth-order Runge-Kutta.
    #[serde(rename = "rk4")]
    Rk4,
}

/// A point mass carried at a frame (the tool), unknown to the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// kg
    pub mass: f64,
    /// Its position in the frame (m).
    pub offset: Vector3<f64>,
}

#[derive(Clone, Debug)]
pub struct PlantOptions {
    /// Viscous friction per joint (N m s / rad); empty: the URDF's damping.
    pub viscous: Vec<f64>,
    /// Coulomb friction per joint (N m); empty: the URDF's friction.
    pub coulomb: Vec<f64>,
    pub payload: Option<Payload>,
    pub integrator: Integrator,
}

impl Default for PlantOptions {
    fn default() -> Self {
        PlantOptions {
            viscous: Vec::new(),
            coulomb: Vec::new(),
            payload: None,
            integrator: Integrator::Rk4,
        }
    }
}

/// The simulated arm: its own model (with the payload), friction, limits and workspaces.
pub struct Plant {
    pub model: Model,
    viscous: Vec<f64>,
    coulomb: Vec<f64>,
    effort: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    integrator: Integrator,
    data: Data,
    /// Joints locked, with the position each is held at.
    locked: Vec<Option<f64>>,
    scratch: Vec<f64>,
    /// RK4's stages: accelerations k1..k4, then the stage positions and speeds.
    work: Vec<Vec<f64>>,
}

fn per_joint(
    given: &[f64],
    name: &str,
    dof: usize,
    default: impl Fn(usize) -> f64,
) -> Result<Vec<f64>> {
    if given.is_empty() {
        return Ok((0..dof).map(default).collect());
    }
    if given.len() != dof {
        return Err(input(
            name,
            format!("expected {dof} values, got {}", given.len()),
        ));
    }
    if let Some(j) = given.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(input(
            &format!("{name}[{j}]"),
            format!("must be >= 0, got {}", given[j]),
        ));
    }
    Ok(given.to_vec())
}

impl Plant {
    /// The plant of `model`; the payload sits at `frame` (the tool).
    pub fn new(model: &Model, frame: usize, o: &PlantOptions) -> Result<Plant> {
        let dof = model.dof();
        let mut m = model.clone();
        if let Some(p) = o.payload {
            if !(p.mass.is_finite() && p.mass >= 0.0) {
                return Err(input(
                    "payload.mass",
                    format!("must be >= 0, got {}", p.mass),
                ));
            }
            if !p
                .offset
                .iter()
                .all(|v| ftarm_model::limits::length_in_range(*v))
            {
                return Err(input(
                    "payload.offset",
                    format!(
                        "must be finite and within {} m of the tool, got {:?}",
                        ftarm_model::limits::MAX_LENGTH,
                        p.offset.as_slice()
                    ),
                ));
            }
            let f = &model.frames[frame];
            let at = f.placement.act_point(&p.offset);
            let point = Inertia::new(p.mass, at, Matrix3::zeros());
            m.inertias[f.parent_joint] = m.inertias[f.parent_joint].add(&point);
        }
        let viscous = per_joint(&o.viscous, "viscous", dof, |j| {
            model.joint_dynamics[j + 1].damping
        })?;
        let coulomb = per_joint(&o.coulomb, "coulomb", dof, |j| {
            model.joint_dynamics[j + 1].friction
        })?;
        let effort = (0..dof).map(|j| model.limits[j + 1].effort).collect();
        let data = Data::new(&m);
        Ok(Plant {
            viscous,
            coulomb,
            effort,
            lower: model.lower_limits(),
            upper: model.upper_limits(),
            integrator: o.integrator,
            data,
            locked: vec![None; dof],
            scratch: vec![0.0; dof],
            work: vec![vec![0.0; dof]; 10],
            model: m,
        })
    }

    pub fn dof(&self) -> usize {
        self.effort.len()
    }

    /// The effort limits commands are saturated at (N m or N; infinite or 0: none).
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort
    }

    /// The command clamped to the effort limits.
    pub fn saturate(&self, tau: &mut [f64]) {
        for (t, e) in tau.iter_mut().zip(&self.effort) {
            if e.is_finite() && *e > 0.0 {
                *t = t.clamp(-e, *e);
            }
        }
    }

    /// Lock joint j where it is, at q[j]. If it moves, it is stopped by an impulse on joint j
    /// alone, as at a hard stop: every joint's speed in `qd` changes by M^-1 e_j p, the rest
    /// of the arm keeping its momentum but for the lock's share (zeroing qd_j alone would be
    /// an impulse M e_j qd_j, on every joint's actuator).
    pub fn lock(&mut self, j: usize, q: &[f64], qd: &mut [f64]) {
        if self.locked[j].is_some() {
            return;
        }
        if qd[j] != 0.0 {
            self.stop_impulse(q, qd, j, qd[j]);
        }
        self.locked[j] = Some(q[j]);
    }

    /// Free a locked joint (from rest: its speed stays the zero it was held at).
    pub fn release(&mut self, j: usize) {
        self.locked[j] = None;
    }

    pub fn is_locked(&self, j: usize) -> bool {
        self.locked[j].is_some()
    }

    /// qdd at (q, qd) under the actuator torque `tau`, into `qdd`.
    pub fn acceleration(&mut self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        for j in 0..tau.len() {
            self.scratch[j] =
                tau[j] - self.viscous[j] * qd[j] - self.coulomb[j] * (qd[j] / COULOMB_SPEED).tanh();
        }
        if self.locked.iter().all(Option::is_none) {
            qdd.copy_from_slice(aba(&self.model, &mut self.data, q, qd, &self.scratch));
            return;
        }
        // Locked joints: the reduced system of the free ones.
        let free: Vec<usize> = (0..tau.len())
            .filter(|&j| self.locked[j].is_none())
            .collect();
        let zeros = vec![0.0; tau.len()];
        let h: Vec<f64> = rnea(&self.model, &mut self.data, q, qd, &zeros).to_vec();
        let m: DMatrix<f64> = crba(&self.model, &mut self.data, q).clone();
        let mr = DMatrix::from_fn(free.len(), free.len(), |a, b| m[(free[a], free[b])]);
        let rhs = DVector::from_fn(free.len(), |a, _| self.scratch[free[a]] - h[free[a]]);
        let x = mr
            .cholesky()
            .map(|c| c.solve(&rhs))
            .unwrap_or_else(|| DVector::zeros(free.len()));
        qdd.iter_mut().for_each(|v| *v = 0.0);
        for (a, &j) in free.iter().enumerate() {
            qdd[j] = x[a];
        }
    }

    /// Advance (q, qd) by dt under the torque `tau` (held constant). Allocates nothing
    /// (unless a joint is locked).
    pub fn step(&mut self, q: &mut [f64], qd: &mut [f64], tau: &[f64], dt: f64) {
        let n = q.len();
        let mut w = std::mem::take(&mut self.work);
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                self.acceleration(q, qd, tau, &mut w[0]);
                for j in 0..n {
                    qd[j] += dt * w[0][j];
                    q[j] += dt * qd[j];
                }
            }
            Integrator::Rk4 => {
                // w[0..4]: k1..k4 (accelerations); w[4..7]: stage positions; w[7..10]: speeds.
                let (k, rest) = w.split_at_mut(4);
                let (qs, vs) = rest.split_at_mut(3);
                self.acceleration(q, qd, tau, &mut k[0]);
                for (stage, h) in [(0usize, 0.5 * dt), (1, 0.5 * dt), (2, dt)] {
                    for j in 0..n {
                        let (qprev, vprev) = if stage == 0 {
                            (qd[j], k[0][j])
                        } else {
                            (vs[stage - 1][j], k[stage][j])
                        };
                        qs[stage][j] = q[j] + h * qprev;
                        vs[stage][j] = qd[j] + h * vprev;
                    }
                    self.acceleration(&qs[stage], &vs[stage], tau, &mut k[stage + 1]);
                }
                for j in 0..n {
                    let v0 = qd[j];
                    q[j] += dt / 6.0 * (v0 + 2.0 * vs[0][j] + 2.0 * vs[1][j] + vs[2][j]);
                    qd[j] += dt / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
                }
            }
        }
        self.work = w;
        for j in 0..n {
            if let Some(at) = self.locked[j] {
                q[j] = at;
                qd[j] = 0.0;
            }
        }
        for j in 0..n {
            if self.locked[j].is_some() {
                continue;
            }
            let into = if q[j] < self.lower[j] {
                q[j] = self.lower[j];
                qd[j].min(0.0)
            } else if q[j] > self.upper[j] {
                q[j] = self.upper[j];
                qd[j].max(0.0)
            } else {
                0.0
            };
            if into != 0.0 {
                self.stop_impulse(q, qd, j, into);
            }
        }
    }

    /// A hard stop (or a lock) on joint j, whose speed into it is `into`: the impulse on joint
    /// j alone that brings that speed to zero, through the inertia of the joints not locked
    /// (allocates; stops are rare).
    fn stop_impulse(&mut self, q: &[f64], qd: &mut [f64], j: usize, into: f64) {
        let free: Vec<usize> = (0..q.len()).filter(|&k| self.locked[k].is_none()).collect();
        let m = crba(&self.model, &mut self.data, q);
        let mr = DMatrix::from_fn(free.len(), free.len(), |a, b| m[(free[a], free[b])]);
        let Some(at) = free.iter().position(|&k| k == j) else {
            return;
        };
        let unit = DVector::from_fn(free.len(), |a, _| f64::from(u8::from(a == at)));
        let Some(x) = mr.cholesky().map(|c| c.solve(&unit)) else {
            qd[j] -= into;
            return;
        };
        // x = M^-1 e_j; the impulse p = -into / x_j sets joint j's speed to zero.
        let p = -into / x[at];
        for (a, &k) in free.iter().enumerate() {
            qd[k] += p * x[a];
        }
        qd[j] = 0.0;
    }
}
