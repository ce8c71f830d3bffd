//! Time parameterisation: a geometric path to q(t), qd(t), qdd(t) within joint velocity and
//! acceleration limits, sampled at the control rate.
//!
//! Along the path's arc length s (joint space), with q' = dq/ds and q'' = d2q/ds2 from the
//! path, qd = q' sd and qdd = q'' sd^2 + q' sdd. Half of each joint's acceleration limit a_j is
//! given to each term: sd <= sqrt(a_j / (2 |q''_j|)) and |sdd| <= a_j / (2 |q'_j|); with the
//! velocity limits sd <= v_j / |q'_j|, that bounds sd(s) from above (the velocity limit
//! curve; 0 at the ends and at any corner where the tangent jumps). A forward pass (accelerate
//! as hard as allowed) and a backward pass (brake as hard as allowed) then give the fastest
//! profile under that curve: time-optimal for the split acceleration budget.

use crate::error::{Result, input};
use crate::smoothing::SmoothPath;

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
    // The velocity limit curve and the tangential acceleration bound, per sample.
    let mut cap = vec![f64::INFINITY; n];
    let mut acc = vec![f64::INFINITY; n];
    for (k, p) in samples.iter().enumerate() {
        for j in 0..dof {
            let (v, a) = (o.velocity_limits[j], o.acceleration_limits[j]);
            let (d1, d2) = (p.dq[j].abs(), p.ddq[j].abs());
            if d1 > 0.0 {
                cap[k] = cap[k].min(v / d1);
                acc[k] = acc[k].min(0.5 * a / d1);
            }
            if d2 > 0.0 {
                cap[k] = cap[k].min((0.5 * a / d2).sqrt());
            }
        }
    }
    cap[0] = 0.0;
    cap[n - 1] = 0.0;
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
            cap[k] = 0.0;
        }
    }
    let mut sd = cap.clone();
    for k in 0..n - 1 {
        let ds = samples[k + 1].s - samples[k].s;
        let a = acc[k].min(acc[k + 1]);
        sd[k + 1] = sd[k + 1].min((sd[k] * sd[k] + 2.0 * a * ds).sqrt());
    }
    for k in (0..n - 1).rev() {
        let ds = samples[k + 1].s - samples[k].s;
        let a = acc[k].min(acc[k + 1]);
        sd[k] = sd[k].min((sd[k + 1] * sd[k + 1] + 2.0 * a * ds).sqrt());
    }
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
