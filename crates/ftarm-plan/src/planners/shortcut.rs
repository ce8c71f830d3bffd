//! Greedy shortcuts: from each kept waypoint, jump to the farthest later waypoint whose
//! straight edge is free and costs no more (Eq. 1, sampled at the lattice resolution) than
//! the stretch of path it replaces. The path's own edges need not be checked beforehand: the
//! few that are kept are checked by the caller's `edge_free` (lazy A*).

use super::cost::CostModel;
use super::{SCREEN, distance};
use crate::collision::{CollisionData, CollisionWorld, EdgeMode};

/// Eq. 1 cost of the straight segment a -> b, in pieces no longer than `step` per joint.
pub fn segment_cost(
    costs: &mut CostModel<'_>,
    cd: &mut CollisionData,
    a: &[f64],
    b: &[f64],
    step: f64,
) -> f64 {
    let uses_terms = costs.weights.0[1] > 0.0 || costs.weights.0[2] > 0.0;
    let len = distance(a, b);
    if !uses_terms {
        return costs.weights.0[0] * len;
    }
    let n = pieces(a, b, step);
    let mut q = a.to_vec();
    let mut total = 0.0;
    for k in 1..=n {
        let s = k as f64 / n as f64;
        for ((x, p), r) in q.iter_mut().zip(a).zip(b) {
            *x = p + s * (r - p);
        }
        let pc = costs.weighed_at(cd, &q);
        total += costs.edge(len / n as f64, &pc);
    }
    total
}

/// The pieces [`segment_cost`] samples a -> b in: none longer than `step` in any joint (as a
/// sampled edge check cuts it).
pub(crate) fn pieces(a: &[f64], b: &[f64], step: f64) -> usize {
    crate::collision::edge::sampled_pieces(a, b, step)
}

/// The shortcut path and its Eq. 1 cost; `None` as soon as `edge_free(cd, k)` finds that the
/// kept edge `path[k] -> path[k + 1]` is not free.
pub fn shortcut(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    costs: &mut CostModel<'_>,
    path: &[Vec<f64>],
    mode: EdgeMode,
    step: f64,
    edge_free: &mut dyn FnMut(&mut CollisionData, usize) -> bool,
) -> Option<(Vec<Vec<f64>>, f64)> {
    if path.len() < 3 {
        for k in 0..path.len().saturating_sub(1) {
            if !edge_free(cd, k) {
                return None;
            }
        }
        let c = path
            .windows(2)
            .map(|w| segment_cost(costs, cd, &w[0], &w[1], step))
            .sum();
        return Some((path.to_vec(), c));
    }
    // Prefix sums of the original edges' costs.
    let mut prefix = vec![0.0];
    for w in path.windows(2) {
        let c = segment_cost(costs, cd, &w[0], &w[1], step);
        prefix.push(prefix.last().unwrap() + c);
    }
    // With meshes a jump that collides between its probes costs more to refute by its
    // certificate than by plain checks: those come first (a hit there is a hit).
    let screen = mode == EdgeMode::Certified && world.has_meshes();
    let last = path.len() - 1;
    let mut out = vec![path[0].clone()];
    let mut total = 0.0;
    let mut i = 0;
    while i < last {
        let mut next = i + 1;
        let mut next_cost = prefix[i + 1] - prefix[i];
        for j in ((i + 2)..=last).rev() {
            // Every edge costs at least l1 times its length: skip what cannot pay.
            if costs.weights.0[0] * distance(&path[i], &path[j]) > prefix[j] - prefix[i] + 1e-12 {
                continue;
            }
            // The cheapest test first: a certified check's plain probes, then the cost, then
            // (with meshes, after the screen) the certificate (a free long edge costs more to
            // certify than to cost).
            let free_so_far = match mode {
                EdgeMode::Certified => cd.probe_edge(world, &path[i], &path[j]).is_ok(),
                EdgeMode::Sampled { .. } => cd.check_edge(world, &path[i], &path[j], mode).free,
            };
            if !free_so_far {
                continue;
            }
            let c = segment_cost(costs, cd, &path[i], &path[j], step);
            if c <= prefix[j] - prefix[i] + 1e-12
                && (mode != EdgeMode::Certified
                    || ((!screen
                        || cd.screen_edge_after_move(
                            world,
                            &path[i],
                            &path[j],
                            SCREEN,
                            usize::MAX,
                        ))
                        && cd.certify_edge(world, &path[i], &path[j], &[]).free))
            {
                next = j;
                next_cost = c;
                break;
            }
        }
        if next == i + 1 && !edge_free(cd, i) {
            return None;
        }
        out.push(path[next].clone());
        total += next_cost;
        i = next;
    }
    Some((out, total))
}
