//! Local refinement of a path under Eq. 1: a pattern search on its interior waypoints.
//!
//! The path is first split so that no edge is longer than `spacing`; then each interior
//! waypoint in turn tries a step of +-`step` in each joint, and keeps the first that lowers the
//! Eq. 1 cost of its two edges (sampled as the shortcuts sample them) while the waypoint stays
//! free and within the limits and both edges certify. A sweep over the path that keeps no step
//! halves the step, down to `min_step`. Deterministic: no sampling, no clock (the sweeps are
//! counted), so a query gives the same path on any machine.
//!
//! It finds a local optimum near the path it starts from: where a strong dose weight makes the
//! lattice search give up, the length-only path refined under the full Eq. 1 bends away from
//! the sources, but stays on its side of every obstacle.

use super::cost::CostModel;
use super::shortcut::segment_cost;
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};

/// Options of the refinement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineOptions {
    /// Longest edge before refining (rad): the path is split to this.
    pub spacing: f64,
    /// First step of a waypoint's joint (rad).
    pub step: f64,
    /// The step below which it stops (rad).
    pub min_step: f64,
    /// Most sweeps over the path.
    pub max_sweeps: usize,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            spacing: 0.3,
            step: 0.2,
            min_step: 0.025,
            max_sweeps: 24,
        }
    }
}

impl RefineOptions {
    /// Checks the values; errors name `refine.FIELD`.
    pub fn validate(&self) -> crate::Result<()> {
        for (name, v) in [
            ("spacing", self.spacing),
            ("step", self.step),
            ("min_step", self.min_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::error::input(
                    &format!("refine.{name}"),
                    format!("must be above 0 (rad), got {v}"),
                ));
            }
        }
        Ok(())
    }
}

/// `path` split so that no edge is longer than `spacing`; its waypoints are kept exactly.
pub(crate) fn split(path: &[Vec<f64>], spacing: f64) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    for e in path.windows(2) {
        let n = (super::distance(&e[0], &e[1]) / spacing)
            .ceil()
            .clamp(1.0, 1e6) as usize;
        for k in 1..n {
            let s = k as f64 / n as f64;
            out.push(
                e[0].iter()
                    .zip(&e[1])
                    .map(|(a, b)| a + s * (b - a))
                    .collect(),
            );
        }
        // Not a + 1 (b - a), which may differ from b in the last bit.
        out.push(e[1].clone());
    }
    out
}

/// The refined path and its Eq. 1 cost (sampled every `sample` rad per joint).
pub fn refine(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    mode: EdgeMode,
    sample: f64,
    options: &RefineOptions,
) -> (Vec<Vec<f64>>, f64) {
    let mut p = split(path, options.spacing);
    let mut edge: Vec<f64> = p
        .windows(2)
        .map(|e| segment_cost(costs, cd, &e[0], &e[1], sample))
        .collect();
    if p.len() < 3 {
        let total = edge.iter().sum();
        return (p, total);
    }
    let (lo, hi) = (
        world.model.lower_limits().to_vec(),
        world.model.upper_limits().to_vec(),
    );
    let mut step = options.step;
    let mut trial = vec![0.0; p[0].len()];
    for _ in 0..options.max_sweeps {
        let mut kept = false;
        for i in 1..p.len() - 1 {
            for j in 0..trial.len() {
                for sign in [1.0, -1.0] {
                    trial.copy_from_slice(&p[i]);
                    trial[j] += sign * step;
                    if trial[j] < lo[j] || trial[j] > hi[j] {
                        continue;
                    }
                    let before = edge[i - 1] + edge[i];
                    let c0 = segment_cost(costs, cd, &p[i - 1], &trial, sample);
                    if c0 >= before {
                        continue;
                    }
                    let c1 = segment_cost(costs, cd, &trial, &p[i + 1], sample);
                    if c0 + c1 >= before - 1e-12 {
                        continue;
                    }
                    if cd.in_collision(world, &trial)
                        || !cd.check_edge(world, &p[i - 1], &trial, mode).free
                        || !cd.check_edge(world, &trial, &p[i + 1], mode).free
                    {
                        continue;
                    }
                    p[i].copy_from_slice(&trial);
                    edge[i - 1] = c0;
                    edge[i] = c1;
                    kept = true;
                    break;
                }
            }
        }
        if !kept {
            step /= 2.0;
            if step < options.min_step {
                break;
            }
        }
    }
    let total = edge.iter().sum();
    (p, total)
}
