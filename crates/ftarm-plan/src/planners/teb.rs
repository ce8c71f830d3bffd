//! Timed elastic band (TEB), Table 1's TEB baseline, in joint space (after Rösmann et al.,
//! "Trajectory modification considering dynamic constraints of autonomous robots", 2012).
//!
//! The band is `poses` intermediate configurations q_1..q_N between the fixed start and goal,
//! and the N + 1 time intervals dT_k between consecutive poses (dT_k = exp(tau_k), so they stay
//! positive). Waypoints and intervals are optimised together as one nonlinear least-squares
//! problem (Levenberg-Marquardt, the `levenberg-marquardt` crate), with the residuals:
//! - time: sqrt(w_t) dT_k (the band's duration);
//! - length: sqrt(w_l) (q_{k+1} - q_k) per joint (short, evenly spread bands);
//! - clearance: sqrt(w_o) max(0, d_min - d) at every pose and every midpoint between poses,
//!   with d the signed distance to the obstacles (robot-robot pairs count only when they touch:
//!   links sit closer than d_min to each other by design);
//! - velocity: sqrt(w_v) max(0, |q_{k+1,j} - q_{k,j}| / dT_k - v_max,j);
//! - acceleration: sqrt(w_a) max(0, |v_k,j - v_{k-1},j| / ((dT_{k-1} + dT_k) / 2) - a_max,j),
//!   at rest at both ends;
//! - joint limits: sqrt(w_q) times how far a pose is beyond a limit.
//!
//! The first band is the straight line; should it end in collision, further bands pass through
//! a free configuration drawn around the line's midpoint, farther out with each attempt
//! (seeded ChaCha8: TEB's exploration of other ways round). A band
//! is returned only once every edge between its poses is certified; its time stamps come with
//! it. Clearance gradients are forward differences (only where the hinge is active); the rest
//! of the Jacobian is differentiated numerically too, on arithmetic alone.

use super::{PlanResult, PlanStatus, joint_length};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::error::{Result, input};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::Distribution;
use std::cell::RefCell;
use std::time::Instant;

/// Options of the TEB planner.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TebOptions {
    pub seed: u64,
    /// Intermediate poses of the band.
    pub poses: usize,
    /// The clearance the band keeps from obstacles (m).
    pub min_clearance: f64,
    /// Joint velocity limits (empty: the URDF's).
    pub velocity_limits: Vec<f64>,
    /// Joint acceleration limits (empty: twice the velocity limits, per second).
    pub acceleration_limits: Vec<f64>,
    pub weight_time: f64,
    pub weight_length: f64,
    pub weight_obstacle: f64,
    pub weight_velocity: f64,
    pub weight_acceleration: f64,
    /// Bands tried: the straight line, then through random free configurations.
    pub attempts: usize,
    /// Residual evaluations allowed per band (Levenberg-Marquardt).
    pub max_evaluations: usize,
    pub time_limit: f64,
    pub edge_mode: EdgeMode,
}

impl Default for TebOptions {
    fn default() -> Self {
        TebOptions {
            seed: 0,
            poses: 12,
            min_clearance: 0.03,
            velocity_limits: Vec::new(),
            acceleration_limits: Vec::new(),
            weight_time: 1.0,
            weight_length: 1.0,
            weight_obstacle: 1e4,
            weight_velocity: 100.0,
            weight_acceleration: 10.0,
            attempts: 8,
            max_evaluations: 300,
            time_limit: 5.0,
            edge_mode: EdgeMode::Certified,
        }
    }
}

/// Weight of the joint-limit residuals.
const WEIGHT_LIMITS: f64 = 1e4;
/// Forward-difference step of the clearance gradients (rad).
const FD_STEP: f64 = 1e-5;

/// The signed distance the clearance residuals see at q: robot-obstacle pairs as they are,
/// robot-robot pairs plus `safety` (so they matter only when touching), capped at `cap`.
fn band_distance(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    q: &[f64],
    safety: f64,
    cap: f64,
) -> f64 {
    cd.update(world, q);
    let mut best = cap;
    for &(i, j) in &world.pairs {
        let robot_pair = world.objects[j].is_robot;
        let offset = if robot_pair { safety } else { 0.0 };
        if cd.box_gap(i, j) + offset >= best {
            continue;
        }
        best = best.min(cd.signed_distance(world, i, j) + offset);
    }
    for &(i, j) in &world.static_collisions {
        best = best.min(cd.signed_distance(world, i, j));
    }
    best
}

struct Band<'a> {
    world: &'a CollisionWorld,
    cd: RefCell<CollisionData>,
    start: &'a [f64],
    goal: &'a [f64],
    dof: usize,
    n: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    vmax: Vec<f64>,
    amax: Vec<f64>,
    o: &'a TebOptions,
    x: DVector<f64>,
    evaluations: std::cell::Cell<usize>,
}

impl Band<'_> {
    fn pose<'b>(&'b self, x: &'b DVector<f64>, k: usize) -> &'b [f64] {
        if k == 0 {
            self.start
        } else if k == self.n + 1 {
            self.goal
        } else {
            &x.as_slice()[(k - 1) * self.dof..k * self.dof]
        }
    }

    fn dt(&self, x: &DVector<f64>, k: usize) -> f64 {
        x[self.n * self.dof + k].exp()
    }

    /// Residuals without the clearance terms (arithmetic only), appended to `r`.
    fn smooth_residuals(&self, x: &DVector<f64>, r: &mut Vec<f64>) {
        let (dof, n, o) = (self.dof, self.n, self.o);
        let (st, sl, sv, sa) = (
            o.weight_time.sqrt(),
            o.weight_length.sqrt(),
            o.weight_velocity.sqrt(),
            o.weight_acceleration.sqrt(),
        );
        let intervals = n + 1;
        for k in 0..intervals {
            r.push(st * self.dt(x, k));
        }
        for k in 0..intervals {
            let (a, b) = (self.pose(x, k), self.pose(x, k + 1));
            for j in 0..dof {
                r.push(sl * (b[j] - a[j]));
            }
        }
        let velocity = |k: usize, j: usize| -> f64 {
            // At rest before the start and after the goal.
            if k == 0 || k > intervals {
                return 0.0;
            }
            let (a, b) = (self.pose(x, k - 1), self.pose(x, k));
            (b[j] - a[j]) / self.dt(x, k - 1)
        };
        // The hinge terms, mostly inactive, one row per interval or pose (the norm of the
        // joints' excesses: the same sum of squares in fewer rows, so a smaller QR).
        let hypot = |it: &mut dyn Iterator<Item = f64>| it.map(|e| e * e).sum::<f64>().sqrt();
        for k in 1..=intervals {
            r.push(
                sv * hypot(&mut (0..dof).map(|j| (velocity(k, j).abs() - self.vmax[j]).max(0.0))),
            );
        }
        for k in 1..=intervals + 1 {
            let h = 0.5 * (self.dt(x, (k - 1).max(1) - 1) + self.dt(x, k.min(intervals) - 1));
            r.push(
                sa * hypot(&mut (0..dof).map(|j| {
                    let a = (velocity(k, j) - velocity(k - 1, j)) / h;
                    (a.abs() - self.amax[j]).max(0.0)
                })),
            );
        }
        let sq = WEIGHT_LIMITS.sqrt();
        for i in 1..=n {
            let q = self.pose(x, i);
            r.push(
                sq * hypot(
                    &mut (0..dof)
                        .map(|j| (q[j] - self.hi[j]).max(0.0) + (self.lo[j] - q[j]).max(0.0)),
                ),
            );
        }
    }

    /// The configurations the clearance residuals are measured at: poses 1..N, then the
    /// midpoints of the N + 1 edges.
    fn probe(&self, x: &DVector<f64>, m: usize, q: &mut [f64]) {
        if m < self.n {
            q.copy_from_slice(self.pose(x, m + 1));
        } else {
            let k = m - self.n;
            let (a, b) = (self.pose(x, k), self.pose(x, k + 1));
            for j in 0..self.dof {
                q[j] = 0.5 * (a[j] + b[j]);
            }
        }
    }

    fn probes(&self) -> usize {
        2 * self.n + 1
    }

    fn clearance_at(&self, q: &[f64]) -> f64 {
        let dmin = self.o.min_clearance;
        band_distance(self.world, &mut self.cd.borrow_mut(), q, dmin, dmin)
    }

    fn residual_vector(&self, x: &DVector<f64>) -> Vec<f64> {
        self.evaluations.set(self.evaluations.get() + 1);
        let mut r = Vec::new();
        self.smooth_residuals(x, &mut r);
        let so = self.o.weight_obstacle.sqrt();
        let mut q = vec![0.0; self.dof];
        for m in 0..self.probes() {
            self.probe(x, m, &mut q);
            r.push(so * (self.o.min_clearance - self.clearance_at(&q)).max(0.0));
        }
        r
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Band<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.residual_vector(&self.x);
        r.iter()
            .all(|v| v.is_finite())
            .then(|| DVector::from_vec(r))
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let x = &self.x;
        let nx = x.len();
        let mut base = Vec::new();
        self.smooth_residuals(x, &mut base);
        let m_smooth = base.len();
        let rows = m_smooth + self.probes();
        let mut jac = DMatrix::zeros(rows, nx);
        // Arithmetic residuals: central differences.
        let mut xp = x.clone();
        let (mut rp, mut rm) = (Vec::with_capacity(m_smooth), Vec::with_capacity(m_smooth));
        for c in 0..nx {
            let h = 1e-6 * (1.0 + x[c].abs());
            xp[c] = x[c] + h;
            rp.clear();
            self.smooth_residuals(&xp, &mut rp);
            xp[c] = x[c] - h;
            rm.clear();
            self.smooth_residuals(&xp, &mut rm);
            xp[c] = x[c];
            for r in 0..m_smooth {
                jac[(r, c)] = (rp[r] - rm[r]) / (2.0 * h);
            }
        }
        // Clearance residuals: forward differences of d where the hinge is active. A pose moves
        // its own probe and half of each adjacent midpoint.
        let so = self.o.weight_obstacle.sqrt();
        let dmin = self.o.min_clearance;
        let mut q = vec![0.0; self.dof];
        for m in 0..self.probes() {
            self.probe(x, m, &mut q);
            let d = self.clearance_at(&q);
            if d >= dmin {
                continue;
            }
            let mut grad = vec![0.0; self.dof];
            for j in 0..self.dof {
                let keep = q[j];
                q[j] = keep + FD_STEP;
                grad[j] = (self.clearance_at(&q) - d) / FD_STEP;
                q[j] = keep;
            }
            let row = m_smooth + m;
            let owners: Vec<(usize, f64)> = if m < self.n {
                vec![(m + 1, 1.0)]
            } else {
                let k = m - self.n;
                [(k, 0.5), (k + 1, 0.5)]
                    .into_iter()
                    .filter(|&(p, _)| p >= 1 && p <= self.n)
                    .collect()
            };
            for (p, share) in owners {
                for j in 0..self.dof {
                    jac[(row, (p - 1) * self.dof + j)] = -so * share * grad[j];
                }
            }
        }
        jac.iter().all(|v| v.is_finite()).then_some(jac)
    }
}

/// The band's waypoints: the start, its poses (clamped into the limits), the goal.
fn band_path(band: &Band<'_>, lo: &[f64], hi: &[f64]) -> Vec<Vec<f64>> {
    let mut path = vec![band.start.to_vec()];
    for i in 1..=band.n {
        path.push(
            band.pose(&band.x, i)
                .iter()
                .zip(lo.iter().zip(hi))
                .map(|(v, (a, b))| v.clamp(*a, *b))
                .collect(),
        );
    }
    path.push(band.goal.to_vec());
    path
}

/// Poses spread evenly by joint-space arc length along the polyline `via`.
fn spread(via: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let lengths: Vec<f64> = via
        .windows(2)
        .map(|w| super::distance(&w[0], &w[1]))
        .collect();
    let total: f64 = lengths.iter().sum();
    (1..=n)
        .map(|i| {
            let mut s = total * i as f64 / (n + 1) as f64;
            for (k, l) in lengths.iter().enumerate() {
                if s <= *l || k + 1 == lengths.len() {
                    let t = if *l > 0.0 { (s / l).min(1.0) } else { 0.0 };
                    return via[k]
                        .iter()
                        .zip(&via[k + 1])
                        .map(|(a, b)| a + t * (b - a))
                        .collect();
                }
                s -= l;
            }
            unreachable!("the loop returns at the last segment")
        })
        .collect()
}

/// Plan from `start` to `goal` with a timed elastic band. On success, `PlanResult::times`
/// holds the time stamps of the waypoints (s).
pub fn plan(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    o: &TebOptions,
) -> Result<PlanResult> {
    let t0 = Instant::now();
    if o.poses == 0 || o.attempts == 0 || o.max_evaluations == 0 {
        return Err(input(
            "poses",
            "poses, attempts and max_evaluations must be at least 1",
        ));
    }
    if !(o.min_clearance.is_finite() && o.min_clearance > 0.0) {
        return Err(input(
            "min_clearance",
            format!("must be positive, got {}", o.min_clearance),
        ));
    }
    for (name, w) in [
        ("weight_time", o.weight_time),
        ("weight_length", o.weight_length),
        ("weight_obstacle", o.weight_obstacle),
        ("weight_velocity", o.weight_velocity),
        ("weight_acceleration", o.weight_acceleration),
    ] {
        if !(w.is_finite() && w >= 0.0) {
            return Err(input(name, format!("must be >= 0, got {w}")));
        }
    }
    if !(o.time_limit.is_finite() && o.time_limit > 0.0) {
        return Err(input(
            "time_limit",
            format!("must be positive, got {}", o.time_limit),
        ));
    }
    o.edge_mode.validate("edge_mode")?;
    let mut cd = CollisionData::new(world);
    if let Some(r) = super::screen_endpoints(world, &mut cd, start, goal, t0)? {
        return Ok(r);
    }
    if let Some(mut r) = super::already_there(start, goal, t0) {
        r.times = vec![0.0];
        return Ok(r);
    }
    let model = &*world.model;
    let dof = model.dof();
    let limits = |given: &[f64], name: &str, default: &dyn Fn(usize) -> f64| -> Result<Vec<f64>> {
        if given.is_empty() {
            return Ok((0..dof).map(default).collect());
        }
        if given.len() != dof {
            return Err(input(
                name,
                format!("expected {dof} values, got {}", given.len()),
            ));
        }
        match given.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            Some(j) => Err(input(
                &format!("{name}[{j}]"),
                format!("must be positive, got {}", given[j]),
            )),
            None => Ok(given.to_vec()),
        }
    };
    let vmax = limits(&o.velocity_limits, "velocity_limits", &|j| {
        model.limits[j + 1].velocity
    })?;
    let amax = limits(&o.acceleration_limits, "acceleration_limits", &|j| {
        2.0 * vmax[j]
    })?;
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let n = o.poses;
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let mut result = PlanResult::default();
    let mut evaluations = 0;
    let mut last_reason = String::new();
    let mut timed_out = false;
    for attempt in 0..o.attempts {
        if t0.elapsed().as_secs_f64() > o.time_limit {
            last_reason = format!("time limit of {} s reached", o.time_limit);
            timed_out = true;
            break;
        }
        let via = if attempt == 0 {
            vec![start.to_vec(), goal.to_vec()]
        } else {
            // A free configuration drawn around the straight line's midpoint, farther out with
            // each attempt (a normal spread of 0.5 rad per attempt, within the limits).
            let sigma = 0.5 * attempt as f64;
            let mut q = vec![0.0; dof];
            let mut found = false;
            for _ in 0..100 {
                for j in 0..dof {
                    let g: f64 = rand_distr::StandardNormal.sample(&mut rng);
                    q[j] = (0.5 * (start[j] + goal[j]) + sigma * g).clamp(lo[j], hi[j]);
                }
                if !cd.in_collision(world, &q) {
                    found = true;
                    break;
                }
            }
            if !found {
                continue;
            }
            vec![start.to_vec(), q, goal.to_vec()]
        };
        let poses = spread(&via, n);
        let mut x = DVector::zeros(n * dof + n + 1);
        for (i, p) in poses.iter().enumerate() {
            x.as_mut_slice()[i * dof..(i + 1) * dof].copy_from_slice(p);
        }
        // First intervals: each edge at half the slowest joint's velocity limit.
        for k in 0..=n {
            let (a, b) = (
                if k == 0 { start } else { &poses[k - 1][..] },
                if k == n { goal } else { &poses[k][..] },
            );
            let t = (0..dof)
                .map(|j| (b[j] - a[j]).abs() / (0.5 * vmax[j]))
                .fold(1e-3, f64::max);
            x[n * dof + k] = t.ln();
        }
        let mut band = Band {
            world,
            cd: RefCell::new(CollisionData::new(world)),
            start,
            goal,
            dof,
            n,
            lo: lo.clone(),
            hi: hi.clone(),
            vmax: vmax.clone(),
            amax: amax.clone(),
            o,
            x,
            evaluations: std::cell::Cell::new(0),
        };
        // Levenberg-Marquardt in rounds of (parameters + 1) residual evaluations; after each
        // round the band is checked, and the first one proven free is returned. Tolerances of a
        // planner, not of machine precision: a band that moves by less than a millionth is done.
        let lm = LevenbergMarquardt::new()
            .with_ftol(1e-6)
            .with_xtol(1e-6)
            .with_gtol(1e-9)
            .with_patience(1);
        let mut outcome = None;
        while outcome.is_none() && band.evaluations.get() < o.max_evaluations {
            let (b, report) = lm.minimize(band);
            band = b;
            let path = band_path(&band, &lo, &hi);
            let blocked = cd.first_blocked_edge(world, &path, o.edge_mode).blocked;
            let Some(e) = blocked else {
                outcome = Some(path);
                break;
            };
            last_reason = format!(
                "{} band(s) tried; the last collides between waypoints {e} and {}",
                attempt + 1,
                e + 1
            );
            // Settled in collision (a local minimum): on to the next band.
            if !matches!(
                report.termination,
                levenberg_marquardt::TerminationReason::LostPatience
            ) {
                break;
            }
            if t0.elapsed().as_secs_f64() > o.time_limit {
                break;
            }
        }
        evaluations += band.evaluations.get();
        let Some(path) = outcome else { continue };
        let mut times = vec![0.0];
        for k in 0..=n {
            times.push(times[k] + band.dt(&band.x, k));
        }
        result.cost = joint_length(&path);
        result.path = path;
        result.times = times;
        result.status = PlanStatus::Solved;
        break;
    }
    if !result.success() {
        result.status = if timed_out {
            PlanStatus::TimeLimit
        } else {
            PlanStatus::NoPath
        };
        result.reason = if last_reason.is_empty() {
            "no band could be started (no free configuration drawn)".into()
        } else {
            last_reason
        };
    }
    result.nodes_expanded = evaluations;
    result.planning_time = t0.elapsed().as_secs_f64();
    Ok(result)
}

/// The timed elastic band as a [`Planner`](super::Planner).
#[derive(Clone, Debug)]
pub struct Teb(pub TebOptions);

impl super::Planner for Teb {
    fn name(&self) -> &'static str {
        "teb"
    }

    fn plan(
        &self,
        world: &CollisionWorld,
        _scene: &crate::scene::Scene,
        start: &[f64],
        goal: &[f64],
    ) -> Result<PlanResult> {
        plan(world, start, goal, &self.0)
    }
}
