//! Time parameterisation: a geometric path to q(t), qd(t), qdd(t) within joint velocity and
//! acceleration limits, sampled at the control rate.
//!
//! Along the path's arc length s (joint space), with q' = dq/ds and q'' = d2q/ds2 from the
//! path, qd = q' sd and qdd = q'' sd^2 + q' sdd. With x = sd^2 and u = sdd, every limit is
//! linear in (x, u): |q'_j| x^(1/2) <= v_j and -a_j <= q''_j x + q'_j u <= a_j. On a grid s_0 ..
//! s_N with u constant between grid points (x_{k+1} = x_k + 2 ds_k u_k), this is TOPP-RA's
//! reachability analysis (Pham and Pham, IEEE T-RO 2018): a backward pass gives, at each grid
//! point, the largest x from which the arm can still come to rest at the goal within the
//! limits (each an exact two-variable linear program); a forward pass from rest then takes the
//! largest u that stays in those sets. Each step's accelerations are bounded at both of its
//! ends (TOPP-RA's interpolation scheme), so that a curvature that starts between two grid
//! points is not passed too fast. The result is the time-optimal profile on the grid,
//! each joint's whole acceleration limit in use (not split between the path's curvature and
//! its tangential acceleration). x is 0 at the ends and at any corner where the tangent jumps.

use crate::error::{Result, input};
use crate::smoothing::{PathSample, SmoothPath};

/// Limits and rates of the time parameterisation.
#[derive(Clone, Debug)]
pub struct RetimeOptions {
    /// Per joint (rad/s), e.g. the URDF's.
    pub velocity_limits: Vec<f64>,
    /// Per joint (rad/s^2).
    pub acceleration_limits: Vec<f64>,
    /// Output period (s): the control rate.
    pub dt: f64,
    /// Path resolution for the profile (rad of arc length).
    pub ds: f64,
}

/// A trajectory sampled every dt: t (N), q, qd, qdd (N x dof).
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
}

impl Trajectory {
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

pub fn retime(path: &SmoothPath, o: &RetimeOptions) -> Result<Trajectory> {
    if !(o.dt.is_finite() && o.dt > 0.0) {
        return Err(input("dt", format!("must be positive, got {}", o.dt)));
    }
    let samples = path.sample(o.ds, "ds")?;
    let dof = samples.first().map_or(0, |p| p.q.len());
    for (name, lim) in [
        ("velocity_limits", &o.velocity_limits),
        ("acceleration_limits", &o.acceleration_limits),
    ] {
        if lim.len() != dof {
            return Err(input(
                name,
                format!("expected {dof} values, got {}", lim.len()),
            ));
        }
        if let Some((j, v)) = lim
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(input(
                &format!("{name}[{j}]"),
                format!("must be positive and finite, got {v}"),
            ));
        }
    }
    let n = samples.len();
    if n < 2 {
        let q = samples.first().map(|p| p.q.clone()).unwrap_or_default();
        return Ok(Trajectory {
            t: vec![0.0],
            q: vec![q],
            qd: vec![vec![0.0; dof]],
            qdd: vec![vec![0.0; dof]],
        });
    }
    let sd = time_optimal_speeds(&samples, o);
    // Times at the samples.
    let mut times = vec![0.0; n];
    for k in 0..n - 1 {
        let ds = samples[k + 1].s - samples[k].s;
        let v = sd[k] + sd[k + 1];
        times[k + 1] = times[k] + if v > 0.0 { 2.0 * ds / v } else { 0.0 };
    }
    let total = times[n - 1];
    // Each output sample holds t and three joint vectors.
    let steps =
        ftarm_model::limits::check_samples(total / o.dt, 8 + 3 * (24 + 8 * dof)).map_err(|e| {
            input(
                "dt",
                format!(
                    "the trajectory lasts {total:.3e} s at these velocity and acceleration \
                     limits; sampled every {} s it {e}",
                    o.dt
                ),
            )
        })?;
    let mut traj = Trajectory::default();
    let mut k = 0;
    for m in 0..=steps {
        let t = (m as f64 * o.dt).min(total);
        while k + 1 < n - 1 && times[k + 1] <= t {
            k += 1;
        }
        let (a, b) = (&samples[k], &samples[k + 1]);
        let ds = b.s - a.s;
        let sdd = if ds > 0.0 {
            (sd[k + 1] * sd[k + 1] - sd[k] * sd[k]) / (2.0 * ds)
        } else {
            0.0
        };
        let tau = t - times[k];
        let s_rel = (sd[k] * tau + 0.5 * sdd * tau * tau).clamp(0.0, ds);
        let sdot = (sd[k] + sdd * tau).max(0.0);
        let f = if ds > 0.0 { s_rel / ds } else { 0.0 };
        let lerp = |x: &[f64], y: &[f64]| -> Vec<f64> {
            x.iter().zip(y).map(|(p, r)| p + f * (r - p)).collect()
        };
        let q = lerp(&a.q, &b.q);
        let d1 = lerp(&a.dq, &b.dq);
        let d2 = lerp(&a.ddq, &b.ddq);
        traj.t.push(t);
        traj.qd.push(d1.iter().map(|x| x * sdot).collect());
        traj.qdd.push(
            d2.iter()
                .zip(&d1)
                .map(|(x, y)| x * sdot * sdot + y * sdd)
                .collect(),
        );
        traj.q.push(q);
    }
    // Exactly at rest at the goal.
    if let (Some(qd), Some(qdd), Some(q)) =
        (traj.qd.last_mut(), traj.qdd.last_mut(), traj.q.last_mut())
    {
        qd.iter_mut().for_each(|x| *x = 0.0);
        qdd.iter_mut().for_each(|x| *x = 0.0);
        *q = samples[n - 1].q.clone();
    }
    Ok(traj)
}

/// u <= slope x + offset (an upper bound on sdd) or u >= slope x + offset (a lower one).
#[derive(Clone, Copy)]
struct Line {
    slope: f64,
    offset: f64,
}

impl Line {
    fn at(self, x: f64) -> f64 {
        self.slope * x + self.offset
    }
}

/// The limits at one grid point: the bounds on u as lines in x, and x's own cap.
struct Stage {
    upper: Vec<Line>,
    lower: Vec<Line>,
    cap: f64,
}

impl Stage {
    /// The limits on the step from `p` to `next` (`ds` further along): velocities at `p`, and
    /// each joint's acceleration at both ends, where x is x_k and x_k + 2 ds u (so the limits
    /// hold where the path's curvature starts or ends between two samples too).
    fn new(p: &PathSample, next: Option<(&PathSample, f64)>, o: &RetimeOptions) -> Stage {
        let dof = p.dq.len();
        let mut st = Stage {
            upper: Vec::with_capacity(2 * dof + 1),
            lower: Vec::with_capacity(2 * dof + 1),
            cap: f64::INFINITY,
        };
        for j in 0..dof {
            let (v, a) = (o.velocity_limits[j], o.acceleration_limits[j]);
            if p.dq[j].abs() > 1e-12 {
                st.cap = st.cap.min((v / p.dq[j]).powi(2));
            }
            st.bound(p.ddq[j], p.dq[j], a);
            if let Some((q, ds)) = next {
                st.bound(q.ddq[j], q.dq[j] + 2.0 * ds * q.ddq[j], a);
            }
        }
        st
    }

    /// -a <= cx x + cu u <= a: two bounds on u, or one on x where u has no part in it.
    fn bound(&mut self, cx: f64, cu: f64, a: f64) {
        if cu.abs() > 1e-12 {
            let slope = -cx / cu;
            self.upper.push(Line {
                slope,
                offset: a / cu.abs(),
            });
            self.lower.push(Line {
                slope,
                offset: -a / cu.abs(),
            });
        } else if cx != 0.0 {
            self.cap = self.cap.min(a / cx.abs());
        }
    }

    /// The largest x in [0, cap] at which some u meets every bound: upper(x) >= lower(x) for
    /// each pair, a bound on x wherever the pair's lines close (x = 0, at rest, always works).
    fn largest_feasible(&self) -> f64 {
        let mut best = self.cap;
        for up in &self.upper {
            for lo in &self.lower {
                let closing = up.slope - lo.slope;
                if closing < 0.0 {
                    best = best.min((lo.offset - up.offset) / closing);
                }
            }
        }
        best.max(0.0)
    }
}

/// sd at each sample: the time-optimal profile from rest to rest (see the module's doc).
fn time_optimal_speeds(samples: &[PathSample], o: &RetimeOptions) -> Vec<f64> {
    let n = samples.len();
    let mut stages: Vec<Stage> = (0..n)
        .map(|k| {
            let next = samples
                .get(k + 1)
                .map(|q| (q, q.s - samples[k].s))
                .filter(|(_, ds)| *ds > 0.0);
            Stage::new(&samples[k], next, o)
        })
        .collect();
    stages[0].cap = 0.0;
    stages[n - 1].cap = 0.0;
    // A tangent that jumps (an unblended corner) must be passed at rest.
    for k in 1..n - 1 {
        let jump = samples[k]
            .dq
            .iter()
            .zip(&samples[k + 1].dq)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if jump > 1e-6
            && samples[k + 1].ddq.iter().all(|x| *x == 0.0)
            && samples[k].ddq.iter().all(|x| *x == 0.0)
        {
            stages[k].cap = 0.0;
        }
    }
    // Backward: reach[k], the largest x at k from which rest at the goal stays reachable.
    let mut reach = vec![0.0f64; n];
    for k in (0..n - 1).rev() {
        let ds = samples[k + 1].s - samples[k].s;
        let st = &mut stages[k];
        if ds <= 0.0 {
            reach[k] = st.cap.min(reach[k + 1]);
            continue;
        }
        // x + 2 ds u must land in [0, reach[k + 1]].
        st.upper.push(Line {
            slope: -0.5 / ds,
            offset: 0.5 * reach[k + 1] / ds,
        });
        st.lower.push(Line {
            slope: -0.5 / ds,
            offset: 0.0,
        });
        reach[k] = st.largest_feasible();
    }
    // Forward: from rest, the largest u that keeps the next point reachable.
    let mut x = vec![0.0f64; n];
    for k in 0..n - 1 {
        let ds = samples[k + 1].s - samples[k].s;
        if ds <= 0.0 {
            x[k + 1] = x[k].min(reach[k + 1]);
            continue;
        }
        let u = stages[k]
            .upper
            .iter()
            .map(|l| l.at(x[k]))
            .fold(f64::INFINITY, f64::min);
        x[k + 1] = (x[k] + 2.0 * ds * u).clamp(0.0, reach[k + 1]);
    }
    x.iter().map(|v| v.sqrt()).collect()
}
