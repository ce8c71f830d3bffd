//! Partial shortcuts (Geraerts and Overmars, "Creating high-quality paths for motion
//! planning", IJRR 2007): pick two waypoints of the path and one joint, and move that joint
//! alone along the straight line between them at every waypoint in between, the other joints
//! as they were. A plain shortcut replaces the stretch by one straight edge and fails as soon
//! as any joint's straight motion hits something; moving one joint at a time straightens the
//! joints that can be straightened and keeps the detour of those that cannot, so a path through
//! a narrow passage tightens where plain shortcuts leave it (on the built-in shelf scene, 300
//! tries on each RRT-Connect tree: 9% shorter in the median over 20 seeds, BENCHMARKS.md).
//!
//! A move is kept when the stretch it changes costs less under Eq. 1 (sampled as
//! [`segment_cost`] samples it), by at least [`PARTIAL_SHORTCUT_MIN_GAIN`] of the path's cost,
//! and every changed edge passes the collision check of the given mode. Tries are drawn from a ChaCha8 stream seeded by `seed`: the same seed, the same path.

use super::Halt;
use super::cost::CostModel;
use super::refine::split;
use super::shortcut::{segment_cost, shortcut};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The spacing the path is split to before the tries (rad): the finer, the closer a joint's
/// straightened motion follows the straight line between the two picked waypoints.
pub const PARTIAL_SHORTCUT_SPACING: f64 = 0.05;

/// The least a partial shortcut must save, as a share of the whole path's cost, to be
/// checked and kept. Moves that save less are mostly a joint's steps evened out along a
/// stretch that is already straight; each would cost a certified check of the whole stretch.
/// Chosen on seeds 0-9 of the built-in UR5 at l1 = 1 on seed3boxes and the shelf (300 tries),
/// from 0, 1e-4, 3e-4, 1e-3 and 3e-3: at 1e-3 the shelf's planning time fell from 35 to 19 ms
/// and seed3boxes' from 3.3 to 0.9 ms, the median path 0.4% and 0.1% longer.
pub const PARTIAL_SHORTCUT_MIN_GAIN: f64 = 1e-3;

/// `path` after `tries` partial shortcuts, then plain shortcuts over the waypoints left, and
/// its Eq. 1 cost. Stops early once `halt` is reached. `path`'s own edges must be free
/// under `mode` (they are not checked again).
#[allow(clippy::too_many_arguments)]
pub fn partial_shortcut(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    mode: EdgeMode,
    step: f64,
    tries: usize,
    seed: u64,
    halt: Halt<'_>,
) -> (Vec<Vec<f64>>, f64) {
    let mut p = split(path, PARTIAL_SHORTCUT_SPACING);
    let mut edge: Vec<f64> = p
        .windows(2)
        .map(|e| segment_cost(costs, cd, &e[0], &e[1], step))
        .collect();
    let dof = p[0].len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut trial: Vec<Vec<f64>> = Vec::new();
    let mut trial_edge: Vec<f64> = Vec::new();
    for _ in 0..tries {
        let n = p.len();
        if n < 3 || halt.reached() {
            break;
        }
        let i = rng.random_range(0..n - 2);
        let k = rng.random_range(i + 2..n);
        let j = rng.random_range(0..dof);
        let (from, to) = (p[i][j], p[k][j]);
        trial.clear();
        trial.extend_from_slice(&p[i..=k]);
        let mut changed = false;
        for (m, q) in trial.iter_mut().enumerate().take(k - i).skip(1) {
            let v = from + (to - from) * m as f64 / (k - i) as f64;
            changed |= (q[j] - v).abs() > 1e-12;
            q[j] = v;
        }
        if !changed {
            continue;
        }
        trial_edge.clear();
        trial_edge.extend(
            trial
                .windows(2)
                .map(|e| segment_cost(costs, cd, &e[0], &e[1], step)),
        );
        let before: f64 = edge[i..k].iter().sum();
        let least = PARTIAL_SHORTCUT_MIN_GAIN * edge.iter().sum::<f64>();
        if trial_edge.iter().sum::<f64>() >= before - least.max(1e-12) {
            continue;
        }
        // Plain probes first: most failed moves hit something at a waypoint. The stretch
        // differs from its free self in joint j alone, so only the pairs j moves are checked.
        if trial[1..k - i]
            .iter()
            .any(|q| cd.in_collision_after_move(world, q, j))
            || cd
                .first_blocked_edge_after_move(world, &trial, mode, j)
                .blocked
                .is_some()
        {
            continue;
        }
        p.splice(i..=k, trial.drain(..));
        edge.splice(i..k, trial_edge.drain(..));
    }
    // Every edge is free: the plain shortcuts need check only their own.
    let mut free = |_: &mut CollisionData, _: usize| true;
    match shortcut(world, cd, costs, &p, mode, step, &mut free) {
        Some((q, c)) if c <= edge.iter().sum::<f64>() => (q, c),
        _ => {
            let c = edge.iter().sum();
            (p, c)
        }
    }
}
