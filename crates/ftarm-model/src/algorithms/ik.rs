//! Inverse kinematics by damped least squares (Wampler 1986; Nakamura and Hanafusa 1986):
//! `dq = J^T (J J^T + lambda^2 I)^-1 e`, with e the world-aligned pose error (position, and the
//! rotation vector `log(R_target R^T)`), clamped to the joint limits, restarted from seeded random
//! configurations when an attempt stalls.

use super::jacobian::{ReferenceFrame, frame_jacobian};
use super::kinematics::frame_placement;
use crate::{Data, Model, spatial::Se3};
use nalgebra::{Matrix6, Rotation3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct IkOptions {
    /// Match the frame origin only, not its orientation.
    pub position_only: bool,
    /// A unit axis of the frame (its own coordinates) about which rotation is left free: the
    /// orientation task is then to point this axis where the target's points (two rotation
    /// rows instead of three), as for an axially symmetric tool. The rotation error is the
    /// angle between the two axes.
    pub free_axis: Option<[f64; 3]>,
    pub max_iterations: usize,
    /// Convergence tolerance on the position error (m).
    pub position_tolerance: f64,
    /// Convergence tolerance on the rotation error (rad).
    pub rotation_tolerance: f64,
    /// Damping lambda^2 of the least-squares step.
    pub damping: f64,
    /// Largest joint step per iteration (rad or m, infinity norm).
    pub max_step: f64,
    /// Attempts from random configurations after the first, from q0.
    pub restarts: usize,
    pub seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            position_only: false,
            free_axis: None,
            max_iterations: 200,
            position_tolerance: 1e-6,
            rotation_tolerance: 1e-6,
            damping: 1e-6,
            max_step: 0.5,
            restarts: 20,
            seed: 0,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct IkResult {
    pub q: Vec<f64>,
    pub success: bool,
    pub position_error: f64,
    pub rotation_error: f64,
    /// Iterations summed over all attempts.
    pub iterations: usize,
    /// Attempts made (1 + restarts used).
    pub attempts: usize,
}

fn pose_error(target: &Se3, current: &Se3) -> (Vector3<f64>, Vector3<f64>) {
    let ep = target.translation - current.translation;
    let rerr = target.rotation * current.rotation.transpose();
    let er = Rotation3::from_matrix_unchecked(rerr).scaled_axis();
    (ep, er)
}

/// The rotation error that points `axis` (frame coordinates, unit) of `current` along the
/// target's: the rotation vector from one axis to the other (perpendicular to both).
fn axis_error(target: &Se3, current: &Se3, axis: &Vector3<f64>) -> Vector3<f64> {
    let (a, b) = (current.rotation * axis, target.rotation * axis);
    let c = a.cross(&b);
    let s = c.norm();
    let angle = s.atan2(a.dot(&b));
    if s > 1e-12 {
        c * (angle / s)
    } else if angle > 1.0 {
        // Opposite axes: any perpendicular turns one onto the other.
        a.cross(&Vector3::x())
            .try_normalize(1e-6)
            .unwrap_or_else(|| a.cross(&Vector3::y()).normalize())
            * angle
    } else {
        Vector3::zeros()
    }
}

/// Two unit vectors perpendicular to unit `a` and to each other.
fn perpendiculars(a: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let seed = if a.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let b1 = a.cross(&seed).normalize();
    (b1, a.cross(&b1))
}

/// A uniform random configuration within the joint limits (a joint without finite limits
/// within [-pi, pi]), into `q`: IK's restarts draw theirs so.
pub fn sample_in_limits(model: &Model, rng: &mut ChaCha8Rng, q: &mut [f64]) {
    for (i, qi) in q.iter_mut().enumerate() {
        let l = &model.limits[i + 1];
        let (lo, hi) = if l.lower.is_finite() && l.upper.is_finite() {
            (l.lower, l.upper)
        } else {
            (-std::f64::consts::PI, std::f64::consts::PI)
        };
        *qi = if hi > lo {
            rng.random_range(lo..=hi)
        } else {
            lo
        };
    }
}

fn clamp_to_limits(model: &Model, q: &mut [f64]) {
    for (i, qi) in q.iter_mut().enumerate() {
        let l = &model.limits[i + 1];
        *qi = qi.clamp(l.lower, l.upper);
    }
}

/// One damped least-squares step on the first `rows` rows of the error, free columns only.
fn dls_step(jac: &[f64], e: &Vector6<f64>, rows: usize, damping: f64, free: &[bool]) -> Vec<f64> {
    let col = |c: usize| {
        let mut v = Vector6::from_column_slice(&jac[6 * c..6 * c + 6]);
        if !free[c] {
            v.fill(0.0);
        }
        v.rows_mut(rows, 6 - rows).fill(0.0);
        v
    };
    let mut jjt = Matrix6::identity() * damping;
    for c in 0..free.len() {
        let v = col(c);
        jjt += v * v.transpose();
    }
    let mut e = *e;
    e.rows_mut(rows, 6 - rows).fill(0.0);
    let y = jjt.cholesky().map(|ch| ch.solve(&e)).unwrap_or(e);
    (0..free.len()).map(|c| col(c).dot(&y)).collect()
}

/// Solve for q such that frame `frame` reaches `target`, starting from `q0`.
pub fn ik(
    model: &Model,
    data: &mut Data,
    target: &Se3,
    frame: usize,
    q0: &[f64],
    opts: &IkOptions,
) -> IkResult {
    let dof = model.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut jac = vec![0.0; 6 * dof];
    let mut q = q0.to_vec();
    let mut best: Option<IkResult> = None;
    let mut free = vec![true; dof];
    let mut iterations = 0;
    let free_axis = opts.free_axis.map(|a| {
        Vector3::from(a)
            .try_normalize(1e-12)
            .unwrap_or_else(Vector3::z)
    });
    for attempt in 0..=opts.restarts {
        if attempt > 0 {
            sample_in_limits(model, &mut rng, &mut q);
        } else {
            clamp_to_limits(model, &mut q);
        }
        let mut converged = false;
        let (mut pe, mut re) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..opts.max_iterations {
            frame_jacobian(
                model,
                data,
                &q,
                frame,
                ReferenceFrame::LocalWorldAligned,
                &mut jac,
            );
            let current = frame_placement(model, data, frame);
            let (ep, mut er) = pose_error(target, &current);
            if let Some(axis) = &free_axis {
                er = axis_error(target, &current, axis);
            }
            pe = ep.norm();
            re = if opts.position_only { 0.0 } else { er.norm() };
            if pe <= opts.position_tolerance && re <= opts.rotation_tolerance {
                converged = true;
                break;
            }
            iterations += 1;
            let mut rows = if opts.position_only { 3 } else { 6 };
            let mut e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
            if let (Some(axis), false) = (&free_axis, opts.position_only) {
                // The two rotation rows perpendicular to the free axis, as it points now.
                let (b1, b2) = perpendiculars(&(current.rotation * axis));
                for c in 0..dof {
                    let w = Vector3::new(jac[6 * c + 3], jac[6 * c + 4], jac[6 * c + 5]);
                    jac[6 * c + 3] = b1.dot(&w);
                    jac[6 * c + 4] = b2.dot(&w);
                    jac[6 * c + 5] = 0.0;
                }
                e = Vector6::new(ep.x, ep.y, ep.z, b1.dot(&er), b2.dot(&er), 0.0);
                rows = 5;
            }
            // Joints at a limit that the step would push further are taken out of the
            // least-squares problem (an active set), so the others carry the motion.
            free.iter_mut().for_each(|f| *f = true);
            let dq = loop {
                let dq = dls_step(&jac, &e, rows, opts.damping, &free);
                let mut changed = false;
                for (k, d) in dq.iter().enumerate() {
                    let l = &model.limits[k + 1];
                    let blocked = (q[k] <= l.lower && *d < 0.0) || (q[k] >= l.upper && *d > 0.0);
                    if free[k] && blocked {
                        free[k] = false;
                        changed = true;
                    }
                }
                if !changed {
                    break dq;
                }
            };
            let step = dq.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let scale = if step > opts.max_step {
                opts.max_step / step
            } else {
                1.0
            };
            for (qi, d) in q.iter_mut().zip(&dq) {
                *qi += scale * d;
            }
            clamp_to_limits(model, &mut q);
        }
        if !converged {
            // The errors of the configuration returned, not of the one before the last step.
            let x = super::kinematics::frame_forward_kinematics(model, data, &q, frame);
            let (ep, mut er) = pose_error(target, &x);
            if let Some(axis) = &free_axis {
                er = axis_error(target, &x, axis);
            }
            pe = ep.norm();
            re = if opts.position_only { 0.0 } else { er.norm() };
            converged = pe <= opts.position_tolerance && re <= opts.rotation_tolerance;
        }
        let res = IkResult {
            q: q.clone(),
            success: converged,
            position_error: pe,
            rotation_error: re,
            iterations,
            attempts: attempt + 1,
        };
        if converged {
            return res;
        }
        let better = best
            .as_ref()
            .is_none_or(|b| pe + re < b.position_error + b.rotation_error);
        if better {
            best = Some(res);
        }
    }
    let mut b = best.expect("at least one attempt is made");
    b.iterations = iterations;
    b.attempts = opts.restarts + 1;
    b
}
