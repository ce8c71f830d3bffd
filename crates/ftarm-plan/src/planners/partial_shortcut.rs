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
//! and every changed edge passes the collision check of the given mode (with mesh shapes: is
//! screened, and proven at the end, see [`partial_shortcut`]). Tries are drawn from a ChaCha8
//! stream seeded by `seed`: the same seed, the same path.

use super::cost::CostModel;
use super::refine::split;
use super::shortcut::{segment_cost, shortcut};
use super::{Halt, SCREEN};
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
///
/// Under the certified check with mesh shapes (whose certificates are iterative distance
/// queries), a move's edges are only screened (plain checks [`SCREEN`] apart) and the edges of
/// the result that moves made are proven at the end; most moves are moved again by later ones.
/// Where one does not prove (a graze between the screen's checks), the tries are run again
/// with every move certified, as with primitives. Either way the result is proven free.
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
    if mode == EdgeMode::Certified && world.has_meshes() {
        let (p, edge, sure) = tighten(world, cd, costs, path, mode, step, tries, seed, halt, true);
        // Kept edges that a move made are proven as the shortcuts keep them.
        let mut prove = |cd: &mut CollisionData, k: usize| {
            sure[k] || cd.check_edge(world, &p[k], &p[k + 1], mode).free
        };
        if let Some(done) = finish(world, cd, costs, &p, &edge, mode, step, &mut prove) {
            return done;
        }
    }
    let (p, edge, _) = tighten(world, cd, costs, path, mode, step, tries, seed, halt, false);
    let mut free = |_: &mut CollisionData, _: usize| true;
    finish(world, cd, costs, &p, &edge, mode, step, &mut free).expect("every edge is free")
}

/// The tries: the path split, tightened, each edge's Eq. 1 cost, and whether each edge is
/// known free (`screened`: a move's edges only screened, so not known; else every edge is).
#[allow(clippy::too_many_arguments)]
fn tighten(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    mode: EdgeMode,
    step: f64,
    tries: usize,
    seed: u64,
    halt: Halt<'_>,
    screened: bool,
) -> (Vec<Vec<f64>>, Vec<f64>, Vec<bool>) {
    let mut p = split(path, PARTIAL_SHORTCUT_SPACING);
    let mut edge: Vec<f64> = p
        .windows(2)
        .map(|e| segment_cost(costs, cd, &e[0], &e[1], step))
        .collect();
    // The path's own edges are free, and so are the pieces they are split into.
    let mut sure = vec![true; edge.len()];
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
        // differs from its self before the move in joint j alone, so only the pairs j moves
        // are checked (that self is free, or, screened, passed the screen).
        if trial[1..k - i]
            .iter()
            .any(|q| cd.in_collision_after_move(world, q, j))
        {
            continue;
        }
        let passes = if screened {
            trial
                .windows(2)
                .all(|e| cd.screen_edge_after_move(world, &e[0], &e[1], SCREEN, j))
        } else {
            cd.first_blocked_edge_after_move(world, &trial, mode, j)
                .blocked
                .is_none()
        };
        if !passes {
            continue;
        }
        p.splice(i..=k, trial.drain(..));
        edge.splice(i..k, trial_edge.drain(..));
        if screened {
            sure[i..k].iter_mut().for_each(|s| *s = false);
        }
    }
    (p, edge, sure)
}

/// Plain shortcuts over the tightened path's waypoints (`edge_free` says whether a kept edge
/// is free), and the cheaper of their path and the tightened one; `None` where a kept edge is
/// not free.
#[allow(clippy::too_many_arguments)]
fn finish(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    p: &[Vec<f64>],
    edge: &[f64],
    mode: EdgeMode,
    step: f64,
    edge_free: &mut dyn FnMut(&mut CollisionData, usize) -> bool,
) -> Option<(Vec<Vec<f64>>, f64)> {
    let total: f64 = edge.iter().sum();
    match shortcut(world, cd, costs, p, mode, step, edge_free) {
        Some((q, c)) if c <= total => Some((q, c)),
        // The tightened path itself: every edge it has must be free.
        _ => (0..edge.len())
            .all(|k| edge_free(cd, k))
            .then(|| (p.to_vec(), total)),
    }
}
