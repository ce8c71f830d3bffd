//! Checking a path's edges one after another, with fewer distance queries than one certified
//! check per edge.
//!
//! A certified check measures every pair at its edge's midpoint c; pair p then stays apart
//! at every configuration q with `sum_j reach_pj |q_j - c_j| < slack_p` (its distance bound
//! less its padding): the reach bound of `edge.rs`, taken from c along the straight line to
//! q. That set is a weighted L1 ball, convex, so a following edge whose two ends lie in every
//! pair's ball is free without a query. On a finely split path (partial shortcuts split to
//! 0.05 rad) one measurement in open space covers several edges.

use super::edge::EdgeMode;
use super::world::{CollisionData, CollisionWorld};

/// Where the last certified edge's first measurement proved every pair apart.
#[derive(Clone, Debug, Default)]
pub(crate) struct FreeBall {
    /// The configuration measured.
    pub centre: Vec<f64>,
    /// Per pair: its distance lower bound there less its padding (m).
    pub slack: Vec<f64>,
    /// Whether `centre` and `slack` belong to the last edge checked, and it was free.
    pub valid: bool,
    /// Scratch: |q - centre| per joint.
    delta: Vec<f64>,
}

impl FreeBall {
    /// Whether every pair is proven apart at q.
    fn holds(&mut self, world: &CollisionWorld, q: &[f64]) -> bool {
        if !self.valid {
            return false;
        }
        self.delta.clear();
        self.delta
            .extend(q.iter().zip(&self.centre).map(|(a, c)| (a - c).abs()));
        let delta = &self.delta;
        self.slack.iter().enumerate().all(|(p, &slack)| {
            slack == f64::INFINITY || {
                let motion: f64 = world
                    .reach_of_pair(p)
                    .iter()
                    .zip(delta)
                    .map(|(r, d)| r * d)
                    .sum();
                motion < slack
            }
        })
    }
}

/// What [`first_blocked_edge`](CollisionData::first_blocked_edge) found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathCheck {
    /// The first edge not proven free (edge k joins waypoints k and k + 1), `None` when all
    /// are.
    pub blocked: Option<usize>,
    /// Configurations evaluated, as in [`EdgeCheck`](super::edge::EdgeCheck).
    pub evaluations: usize,
}

impl CollisionData {
    /// Check the edges of `path` in order under `mode`, stopping at the first that is not
    /// free. Each edge is checked as by [`check_edge`](Self::check_edge), except that under
    /// [`EdgeMode::Certified`] an edge whose two ends lie in the free ball of the last
    /// certified one is free without a query (so `blocked` is never earlier than edge-by-edge
    /// checking finds, and may be later where the ball proves what one edge's bounds could
    /// not).
    pub fn first_blocked_edge<Q: AsRef<[f64]>>(
        &mut self,
        world: &CollisionWorld,
        path: &[Q],
        mode: EdgeMode,
    ) -> PathCheck {
        self.first_blocked_edge_after_move(world, path, mode, usize::MAX)
    }

    /// [`first_blocked_edge`](Self::first_blocked_edge) for a path each of whose edges
    /// differs from a free edge in joint `moved` alone, each checked as by
    /// [`check_edge_after_move`](Self::check_edge_after_move).
    pub fn first_blocked_edge_after_move<Q: AsRef<[f64]>>(
        &mut self,
        world: &CollisionWorld,
        path: &[Q],
        mode: EdgeMode,
        moved: usize,
    ) -> PathCheck {
        self.ball.valid = false;
        let mut evaluations = 0;
        let mut blocked = None;
        for (k, edge) in path.windows(2).enumerate() {
            let (a, b) = (edge[0].as_ref(), edge[1].as_ref());
            if mode == EdgeMode::Certified && self.ball.holds(world, a) && self.ball.holds(world, b)
            {
                continue;
            }
            let check = self.check_edge_after_move(world, a, b, mode, moved);
            evaluations += check.evaluations;
            if !check.free {
                blocked = Some(k);
                break;
            }
        }
        // The ball belongs to this world and this call only.
        self.ball.valid = false;
        PathCheck {
            blocked,
            evaluations,
        }
    }
}
