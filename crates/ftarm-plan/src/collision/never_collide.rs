//! Robot pairs proven never to collide, whatever the configuration, so queries skip them.
//!
//! A pair's distance depends only on the joints between its two objects (joints carrying both
//! move them rigidly together). Over the box of those joints' ranges (one turn for a revolute
//! joint), cells are measured at their centres: a cell whose centre distance exceeds the
//! cell's half-widths times the pair's rate bounds (`pair_reach_table`) is free throughout.
//! Cells are split along their widest term until the box is covered (the pair can never
//! collide: dropped), a centre is found in collision, or the budget of measurements runs out
//! (kept: the proof is exact or not made at all).

use super::world::{CollisionData, CollisionWorld};
use std::f64::consts::PI;

/// Most joints a pair may depend on for a proof to be tried.
const MAX_JOINTS: usize = 3;

/// Whether robot pair `p` of the world is proven never to come within its padding.
pub fn never_collides(
    world: &CollisionWorld,
    cd: &mut CollisionData,
    p: usize,
    budget: usize,
) -> bool {
    let dof = world.dof();
    let rates = world.reach_of_pair(p);
    let joints: Vec<usize> = (0..dof).filter(|&j| rates[j] > 0.0).collect();
    if joints.is_empty() || joints.len() > MAX_JOINTS {
        return false;
    }
    let mut lo = vec![0.0; joints.len()];
    let mut hi = vec![0.0; joints.len()];
    for (k, &j) in joints.iter().enumerate() {
        let l = &world.model.limits[j + 1];
        let revolute = matches!(
            world.model.kinds[j + 1],
            ftarm_model::joint::JointKind::Revolute(_)
        );
        let full_turn =
            (l.upper - l.lower).partial_cmp(&(2.0 * PI)) != Some(std::cmp::Ordering::Less);
        let (a, b) = if revolute && full_turn {
            (-PI, PI) // a full turn covers every pose of a revolute joint
        } else {
            (l.lower, l.upper)
        };
        if !(a.is_finite() && b.is_finite()) {
            return false;
        }
        lo[k] = a;
        hi[k] = b;
    }
    let (i, j) = world.pairs[p];
    let mut q = vec![0.0; dof];
    let mut stack = vec![(lo, hi)];
    let mut evaluations = 0;
    while let Some((lo, hi)) = stack.pop() {
        evaluations += 1;
        if evaluations > budget {
            return false;
        }
        let mut widest = (0, -1.0);
        let mut bound = 0.0;
        for (k, &jj) in joints.iter().enumerate() {
            q[jj] = 0.5 * (lo[k] + hi[k]);
            let term = 0.5 * (hi[k] - lo[k]) * rates[jj];
            bound += term;
            if term > widest.1 {
                widest = (k, term);
            }
        }
        cd.update(world, &q);
        let d = cd.exact_distance(world, i, j);
        let slack = d - world.pair_padding(j);
        if slack <= 0.0 {
            return false;
        }
        if slack > bound {
            continue;
        }
        let k = widest.0;
        let mid = 0.5 * (lo[k] + hi[k]);
        let (mut lo2, mut hi1) = (lo.clone(), hi.clone());
        hi1[k] = mid;
        lo2[k] = mid;
        stack.push((lo, hi1));
        stack.push((lo2, hi));
    }
    true
}
