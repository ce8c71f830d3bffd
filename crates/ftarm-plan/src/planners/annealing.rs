//! Simulated annealing (SA) over the waypoint sequence, Table 1's SA baseline.
//!
//! The state is `waypoints` intermediate configurations between the fixed start and goal,
//! first spread evenly along the straight line. Its energy is the joint-space length plus
//! `collision_weight` times the length of the path found in collision (edges sampled every
//! `resolution` rad). A move displaces one waypoint by a Gaussian step whose size shrinks with
//! the temperature; it is accepted with the Metropolis rule exp(-dE / T), and T cools
//! geometrically from `t0` to `t1` over `iterations`. The best state seen whose edges are free
//! at the samples and then certified is returned; none is a failure with that reason. Seeded
//! (ChaCha8): the same seed gives the same path, unless `time_limit` cuts the run short.

use super::{PlanResult, PlanStatus, distance, joint_length};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use crate::error::{Result, input};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::time::Instant;

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnnealingOptions {
    pub seed: u64,
    /// Intermediate waypoints.
    pub waypoints: usize,
    pub iterations: usize,
    /// Start and end temperatures (in units of the energy, rad).
    pub t0: f64,
    pub t1: f64,
    /// Largest step of a move (rad, at t0; scaled by sqrt(T / t0)).
    pub step: f64,
    pub collision_weight: f64,
    /// Sampling of the edges for the energy (rad).
    pub resolution: f64,
    pub time_limit: f64,
    pub edge_mode: EdgeMode,
}

impl Default for AnnealingOptions {
    fn default() -> Self {
        AnnealingOptions {
            seed: 0,
            waypoints: 4,
            iterations: 4000,
            t0: 1.0,
            t1: 1e-3,
            step: 0.8,
            collision_weight: 20.0,
            resolution: 0.05,
            time_limit: 5.0,
            edge_mode: EdgeMode::Certified,
        }
    }
}

/// Length of edge a -> b in collision, from samples every `res`.
fn colliding_length(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    a: &[f64],
    b: &[f64],
    res: f64,
    q: &mut [f64],
) -> f64 {
    let len = distance(a, b);
    let span = a
        .iter()
        .zip(b)
        .map(|(x, y)| (y - x).abs())
        .fold(0.0, f64::max);
    let n = ((span / res).ceil() as usize).max(1);
    let mut hits = 0;
    for k in 1..n {
        let s = k as f64 / n as f64;
        for ((x, p), r) in q.iter_mut().zip(a).zip(b) {
            *x = p + s * (r - p);
        }
        hits += cd.in_collision(world, q) as usize;
    }
    len * hits as f64 / n as f64
}

pub fn plan(
    world: &CollisionWorld,
    start: &[f64],
    goal: &[f64],
    o: &AnnealingOptions,
) -> Result<PlanResult> {
    let t_start = Instant::now();
    if o.waypoints == 0 || o.iterations == 0 {
        return Err(input(
            "waypoints",
            "waypoints and iterations must be at least 1",
        ));
    }
    if !(o.t0 > o.t1 && o.t1 > 0.0 && o.t0.is_finite()) {
        return Err(input(
            "t0",
            format!(
                "temperatures must satisfy t0 > t1 > 0, got {} and {}",
                o.t0, o.t1
            ),
        ));
    }
    if !(o.step > 0.0 && o.resolution > 0.0 && o.collision_weight >= 0.0) {
        return Err(input(
            "step",
            "step and resolution must be positive, collision_weight >= 0",
        ));
    }
    o.edge_mode.validate("edge_mode")?;
    if !(o.time_limit.is_finite() && o.time_limit > 0.0) {
        return Err(input(
            "time_limit",
            format!("must be positive, got {}", o.time_limit),
        ));
    }
    let mut cd = CollisionData::new(world);
    if let Some(r) = super::screen_endpoints(world, &mut cd, start, goal, t_start)? {
        return Ok(r);
    }
    if let Some(r) = super::already_there(start, goal, t_start) {
        return Ok(r);
    }
    let model = &*world.model;
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    let dof = model.dof();
    let k = o.waypoints;
    let mut path: Vec<Vec<f64>> = (0..k + 2)
        .map(|i| {
            let s = i as f64 / (k + 1) as f64;
            start
                .iter()
                .zip(goal)
                .map(|(a, b)| a + s * (b - a))
                .collect()
        })
        .collect();
    let mut scratch = vec![0.0; dof];
    // Per edge: its colliding length (with its end waypoint's own collision counted in), and
    // its energy, length + weight * colliding length.
    let mut edge_hit: Vec<f64> = path
        .windows(2)
        .map(|w| colliding_length(world, &mut cd, &w[0], &w[1], o.resolution, &mut scratch))
        .collect();
    let mut edge_energy: Vec<f64> = path
        .windows(2)
        .zip(&edge_hit)
        .map(|(w, h)| distance(&w[0], &w[1]) + o.collision_weight * h)
        .collect();
    let mut energy: f64 = edge_energy.iter().sum();
    let mut best: Option<(f64, Vec<Vec<f64>>)> = None;
    if edge_hit.iter().all(|h| *h == 0.0)
        && cd
            .first_blocked_edge(world, &path, o.edge_mode)
            .blocked
            .is_none()
    {
        best = Some((energy, path.clone()));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let cooling = (o.t1 / o.t0).powf(1.0 / o.iterations as f64);
    let mut t = o.t0;
    let mut done = 0;
    for it in 0..o.iterations {
        if it % 64 == 0 && t_start.elapsed().as_secs_f64() > o.time_limit {
            break;
        }
        done += 1;
        let i = rng.random_range(1..=k);
        let sigma = o.step * (t / o.t0).sqrt();
        let old = path[i].clone();
        let mut moved = old.clone();
        for j in 0..dof {
            let g: f64 = StandardNormal.sample(&mut rng);
            moved[j] = (moved[j] + sigma * g).clamp(lo[j], hi[j]);
        }
        path[i] = moved;
        // The moved waypoint itself counts as a short colliding stretch.
        let point = if cd.in_collision(world, &path[i]) {
            o.resolution
        } else {
            0.0
        };
        let h_in = colliding_length(
            world,
            &mut cd,
            &path[i - 1],
            &path[i],
            o.resolution,
            &mut scratch,
        ) + point;
        let h_out = colliding_length(
            world,
            &mut cd,
            &path[i],
            &path[i + 1],
            o.resolution,
            &mut scratch,
        );
        let e_in = distance(&path[i - 1], &path[i]) + o.collision_weight * h_in;
        let e_out = distance(&path[i], &path[i + 1]) + o.collision_weight * h_out;
        let delta = e_in + e_out - edge_energy[i - 1] - edge_energy[i];
        if delta <= 0.0 || rng.random::<f64>() < (-delta / t).exp() {
            edge_energy[i - 1] = e_in;
            edge_energy[i] = e_out;
            edge_hit[i - 1] = h_in;
            edge_hit[i] = h_out;
            energy += delta;
            let free = edge_hit.iter().all(|h| *h == 0.0);
            // A better state free at the samples is kept only once its edges are proven.
            if free
                && best.as_ref().is_none_or(|(e, _)| energy < *e)
                && cd
                    .first_blocked_edge(world, &path, o.edge_mode)
                    .blocked
                    .is_none()
            {
                best = Some((energy, path.clone()));
            }
        } else {
            path[i] = old;
        }
        t *= cooling;
    }
    let mut result = PlanResult {
        nodes_expanded: done,
        ..PlanResult::default()
    };
    match best {
        Some((_, p)) => {
            // The energy sampled the edges; the result must be proven free.
            if let Some(e) = cd.first_blocked_edge(world, &p, o.edge_mode).blocked {
                result.reason = format!(
                    "the best sampled-free path has an edge ({e}) that cannot be certified"
                );
            } else {
                result.cost = joint_length(&p);
                result.path = p;
                result.status = PlanStatus::Solved;
            }
        }
        None => {
            result.status = if done < o.iterations {
                PlanStatus::TimeLimit
            } else {
                PlanStatus::ExpansionLimit
            };
            result.reason =
                format!("no collision-free waypoint sequence found in {done} iterations")
        }
    }
    result.planning_time = t_start.elapsed().as_secs_f64();
    Ok(result)
}

/// Simulated annealing as a [`Planner`](super::Planner).
#[derive(Clone, Debug)]
pub struct Annealing(pub AnnealingOptions);

impl super::Planner for Annealing {
    fn name(&self) -> &'static str {
        "sa"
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
