//! Edge validity: is the straight joint-space segment between two configurations free?
//!
//! Two modes. `Sampled` checks configurations spaced at most `resolution` apart (the usual
//! motion validator of sampling planners; it can miss a thin collision between samples).
//! `Certified` proves the whole segment free: along q(s) = qa + s (qb - qa), a point of object
//! k moves at most `rate_k |s' - s|` with `rate_k = sum_j |qb_j - qa_j| reach_kj` (see
//! `reach_table`), so a pair at distance d at s stays apart over `|s' - s| < d / (rate_a +
//! rate_b)`. Pieces not yet covered are measured at their midpoints, breadth first, until the
//! whole segment is covered or a configuration in collision is found. On long edges, up to
//! seven plain checks at eighths of the edge come first: they find most collisions for less.
//!
//! Within a piece, `reach_kj` gives way to a bound from where the arm is at the piece's
//! middle (`CollisionWorld::piece_reach`): a revolute joint moves k's points no faster than
//! the distance of k's bounding ball to the joint's axis there, grown by what the joints
//! between them can move the ball over the piece. An arm that does not stretch away from
//! the axis moves its links more slowly than the worst case, so the pieces are longer.

use super::world::{CollisionData, CollisionWorld};
use std::collections::VecDeque;

/// How an edge is checked.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum EdgeMode {
    /// Configurations at most `resolution` apart in every joint (rad or m), at least
    /// [`ftarm_model::limits::MIN_RESOLUTION`].
    Sampled { resolution: f64 },
    /// Proven free between the samples as well (the default).
    #[default]
    Certified,
}

impl EdgeMode {
    /// Check a sampled mode's resolution: finite and no finer than
    /// [`ftarm_model::limits::MIN_RESOLUTION`]; `arg` names it in the error.
    pub fn validate(&self, arg: &str) -> crate::Result<()> {
        use ftarm_model::limits::MIN_RESOLUTION;
        match *self {
            EdgeMode::Sampled { resolution }
                if !(resolution.is_finite() && resolution >= MIN_RESOLUTION) =>
            {
                Err(crate::error::input(
                    arg,
                    format!(
                        "a sampled edge check needs a finite resolution of at least \
                         {MIN_RESOLUTION:e} rad, got {resolution}"
                    ),
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The outcome of an edge check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeCheck {
    pub free: bool,
    /// Where along the edge (0..1) the collision was found (meaningless when free).
    pub s: f64,
    /// The colliding pair (objects) when not free.
    pub pair: (usize, usize),
    /// Configurations evaluated.
    pub evaluations: usize,
}

/// The pieces a sampled check cuts qa -> qb into: none longer than `resolution` in any joint.
pub(crate) fn sampled_pieces(qa: &[f64], qb: &[f64], resolution: f64) -> usize {
    let span = qa
        .iter()
        .zip(qb)
        .map(|(a, b)| (b - a).abs())
        .fold(0.0, f64::max);
    ((span / resolution).ceil() as usize).max(1)
}

/// The interior sample indices 1..n of an edge cut into n pieces, in halving strides (the
/// middle first), generated as they are checked (an edge may take millions of samples).
fn halving_strides(n: usize) -> impl Iterator<Item = usize> {
    let top = n.next_power_of_two();
    std::iter::successors(Some(top / 2), |s| (*s > 1).then_some(*s / 2))
        .filter(|s| *s >= 1)
        .flat_map(move |stride| (stride..n).step_by(2 * stride))
}

/// Joint travel (rad) per plain probe before a certified check, up to seven probes.
const PROBE_SPACING: f64 = 0.15;

/// Pieces shorter than this motion (m) that still cannot be proven free count as touching.
const TOUCH: f64 = 1e-9;

/// The certified check's working lists, kept between checks so that a check allocates
/// nothing once they have grown.
#[derive(Clone, Debug, Default)]
pub(crate) struct CertifyScratch {
    /// Per pair: its padding plus what a tube adds (m).
    margin: Vec<f64>,
    /// Pairs still unproven, each piece's a range of it.
    active: Vec<u32>,
    /// Pieces still to prove: (lo, hi, range of `active`).
    queue: VecDeque<(f64, f64, usize, usize)>,
    /// Per measured pair: its free radius.
    radii: Vec<(u32, f64)>,
    /// |qb - qa| per joint.
    dq: Vec<f64>,
    /// Per object and joint: the piece's reach bounds (see `CollisionWorld::piece_reach`).
    speeds: Vec<f64>,
    /// Per object: the evaluation its `speeds` were measured at (0: none yet).
    measured_at: Vec<usize>,
}

impl CollisionData {
    /// Check the segment from `qa` to `qb` (both of the model's length).
    pub fn check_edge(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        mode: EdgeMode,
    ) -> EdgeCheck {
        match mode {
            EdgeMode::Sampled { resolution } => self.check_sampled(world, qa, qb, resolution),
            EdgeMode::Certified => self.check_certified(world, qa, qb, &[]),
        }
    }

    /// [`check_edge`](Self::check_edge) for an edge that differs from a free one in joint
    /// `moved` (0-based) alone: the joint's own motion replaced, every other joint's as it
    /// was, as when one joint of a stretch of path is straightened. A configuration held
    /// still is such an edge too, so a one-joint step from a free configuration qualifies.
    /// Under [`EdgeMode::Certified`] only the pairs `moved` moves relative to each other are
    /// checked (see [`in_collision_after_move`](Self::in_collision_after_move)): the others
    /// move exactly as along the free edge. A sampled check, whose samples need not fall
    /// where the free edge's did, runs in full, as does a `moved` that names no joint.
    pub fn check_edge_after_move(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        mode: EdgeMode,
        moved: usize,
    ) -> EdgeCheck {
        match mode {
            EdgeMode::Sampled { resolution } => self.check_sampled(world, qa, qb, resolution),
            EdgeMode::Certified => match self.probe_pairs(world, qa, qb, moved) {
                Err(hit) => hit,
                Ok(probes) => {
                    let mut check = self.certify_pairs(world, qa, qb, &[], moved);
                    check.evaluations += probes;
                    check
                }
            },
        }
    }

    /// Certify a tube around the segment qa -> qb: every configuration within `tube[j]` of the
    /// segment in joint j (for instance a curve that stays that close to its chord). `free`
    /// is false when that cannot be proven (not necessarily a collision: a thinner tube may
    /// still pass).
    pub fn check_tube(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        tube: &[f64],
    ) -> EdgeCheck {
        self.check_certified(world, qa, qb, tube)
    }

    /// Whether the plain checks at most `resolution` apart (in every joint) inside the edge
    /// qa -> qb find no collision, under the promise of
    /// [`check_edge_after_move`](Self::check_edge_after_move) (only the pairs joint `moved`
    /// moves are checked). The ends are not checked. A screen, not a proof: what passes it
    /// must still be certified.
    pub(crate) fn screen_edge_after_move(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        resolution: f64,
        moved: usize,
    ) -> bool {
        let n = sampled_pieces(qa, qb, resolution);
        for k in halving_strides(n) {
            self.set_q(qa, qb, k as f64 / n as f64);
            let q = std::mem::take(&mut self.q);
            let hit = self.first_collision_after_move(world, &q, moved);
            self.q = q;
            if hit.is_some() {
                return false;
            }
        }
        true
    }

    fn set_q(&mut self, qa: &[f64], qb: &[f64], s: f64) {
        for ((x, a), b) in self.q.iter_mut().zip(qa).zip(qb) {
            *x = a + s * (b - a);
        }
    }

    fn check_sampled(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        resolution: f64,
    ) -> EdgeCheck {
        let n = sampled_pieces(qa, qb, resolution);
        let mut evaluations = 0;
        // Endpoints first, then halving strides, so a collision is found early.
        for k in [0, n].into_iter().chain(halving_strides(n)) {
            let s = k as f64 / n as f64;
            self.set_q(qa, qb, s);
            let q = std::mem::take(&mut self.q);
            let hit = self.first_collision(world, &q);
            self.q = q;
            evaluations += 1;
            if let Some(pair) = hit {
                return EdgeCheck {
                    free: false,
                    s,
                    pair,
                    evaluations,
                };
            }
        }
        EdgeCheck {
            free: true,
            s: 1.0,
            pair: (usize::MAX, usize::MAX),
            evaluations,
        }
    }

    fn check_certified(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        tube: &[f64],
    ) -> EdgeCheck {
        match self.probe_edge(world, qa, qb) {
            Err(hit) => hit,
            Ok(probes) => {
                let mut check = self.certify_edge(world, qa, qb, tube);
                check.evaluations += probes;
                check
            }
        }
    }

    /// The plain checks a certified check starts with: up to seven configurations at eighths
    /// of the edge (one per `PROBE_SPACING` of the largest joint's travel), the middle first.
    /// The configurations checked when all are free, else the collision found (at once,
    /// before any probe, when two fixed objects collide).
    pub(crate) fn probe_edge(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
    ) -> Result<usize, EdgeCheck> {
        self.probe_pairs(world, qa, qb, usize::MAX)
    }

    /// [`probe_edge`](Self::probe_edge) on the pairs joint `moved` moves (all pairs for a
    /// `moved` that names no joint).
    fn probe_pairs(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        moved: usize,
    ) -> Result<usize, EdgeCheck> {
        if let Some(&pair) = world.static_collisions.first() {
            return Err(EdgeCheck {
                free: false,
                s: 0.0,
                pair,
                evaluations: 0,
            });
        }
        // Most long edges that collide do so over a stretch: a few plain checks (cheaper than
        // the distance bounds) find those first. Short edges go straight to the bounds.
        let mut evaluations = 0;
        let span = qa
            .iter()
            .zip(qb)
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
        let probes = ((span / PROBE_SPACING) as usize).min(7);
        for &k in &[4, 2, 6, 1, 3, 5, 7][..probes] {
            let s = k as f64 / 8.0;
            self.set_q(qa, qb, s);
            let q = std::mem::take(&mut self.q);
            let hit = self.first_collision_after_move(world, &q, moved);
            self.q = q;
            evaluations += 1;
            if let Some(pair) = hit {
                return Err(EdgeCheck {
                    free: false,
                    s,
                    pair,
                    evaluations,
                });
            }
        }
        Ok(evaluations)
    }

    /// A certified check after [`probe_edge`](Self::probe_edge) found nothing: the distance
    /// bounds alone.
    pub(crate) fn certify_edge(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        tube: &[f64],
    ) -> EdgeCheck {
        self.certify_pairs(world, qa, qb, tube, usize::MAX)
    }

    /// [`certify_edge`](Self::certify_edge) on the pairs joint `moved` moves (all pairs for
    /// a `moved` that names no joint). The free ball it leaves counts the other pairs as
    /// apart everywhere: it holds only for edges under the same promise.
    fn certify_pairs(
        &mut self,
        world: &CollisionWorld,
        qa: &[f64],
        qb: &[f64],
        tube: &[f64],
        moved: usize,
    ) -> EdgeCheck {
        let mut evaluations = 0;
        // |qb - qa| per joint, once (in the configuration scratch, set again below).
        for (x, (a, b)) in self.q.iter_mut().zip(qa.iter().zip(qb)) {
            *x = (b - a).abs();
        }
        self.rate.clear();
        for p in 0..world.pairs.len() {
            let rate = if world.pair_moved_by(p, moved) {
                let r = world.reach_of_pair(p);
                r.iter().zip(&self.q).map(|(r, d)| r * d).sum()
            } else {
                0.0
            };
            self.rate.push(rate);
        }
        let pair_rate = std::mem::take(&mut self.rate);
        // A tube widens every pair's motion by a fixed amount.
        let CertifyScratch {
            mut margin,
            mut active,
            mut queue,
            mut radii,
            mut dq,
            mut speeds,
            mut measured_at,
        } = std::mem::take(&mut self.certify);
        dq.clear();
        dq.extend(qa.iter().zip(qb).map(|(a, b)| (b - a).abs()));
        let dof = dq.len();
        speeds.resize(world.objects.len() * dof, 0.0);
        measured_at.clear();
        measured_at.resize(world.objects.len(), 0);
        margin.clear();
        margin.extend((0..world.pairs.len()).map(|p| {
            let r = world.reach_of_pair(p);
            tube.iter().zip(r).map(|(t, r)| t * r).sum::<f64>()
                + world.pair_padding(world.pairs[p].1)
        }));
        let max_rate = pair_rate.iter().copied().fold(0.0, f64::max);
        let min_piece = if max_rate > 0.0 {
            TOUCH / max_rate
        } else {
            1.0
        };
        // Leftovers thinner than a thousandth of the touching piece are rounding, not gaps.
        let sliver = 1e-3 * min_piece;
        self.gjk_check += 1;
        self.gjk_warm = true;
        // Pieces still to prove, each with the pairs not yet proven free over all of it (a
        // range of `active`): a pair whose free interval around a piece's midpoint covers a
        // child piece is not measured again there.
        active.clear();
        active.extend(
            (0..world.pairs.len() as u32).filter(|&p| world.pair_moved_by(p as usize, moved)),
        );
        queue.clear();
        queue.push_back((0.0f64, 1.0f64, 0usize, active.len()));
        // The first measurement (the midpoint, every pair) is kept as a free ball for the next
        // edges of a path; a tube's margins are not a plain segment's, so not then.
        self.ball.valid = false;
        let record = tube.is_empty();
        if record {
            // Pairs left out are apart along the whole edge by the caller's promise.
            self.ball.slack.clear();
            self.ball.slack.resize(world.pairs.len(), f64::INFINITY);
        }
        while let Some((lo, hi, from, to)) = queue.pop_front() {
            let s = 0.5 * (lo + hi);
            let half = 0.5 * (hi - lo);
            self.set_q(qa, qb, s);
            let q = std::mem::take(&mut self.q);
            self.update(world, &q);
            if record && evaluations == 0 {
                self.ball.centre.clone_from(&q);
            }
            self.q = q;
            evaluations += 1;
            // The free radius around s: the smallest over pairs of (d - margin) / rate.
            let mut radius = f64::INFINITY;
            let mut limiting = 0;
            radii.clear();
            for &p in &active[from..to] {
                let p = p as usize;
                let (a, b) = world.pairs[p];
                let (mut r, m) = (pair_rate[p], margin[p]);
                // A pair whose boxes are apart over the whole piece at the rate that holds
                // everywhere needs no more; the others get this piece's rate, from where the
                // arm is at its middle (see `CollisionWorld::piece_reach`).
                if self.box_gap(a, b) <= m + r * half {
                    for k in [a, b] {
                        if measured_at[k] != evaluations {
                            let out = &mut speeds[k * dof..(k + 1) * dof];
                            world.piece_reach(k, &self.fk, &dq, half, out);
                            measured_at[k] = evaluations;
                        }
                    }
                    let pair_reach = world.reach_of_pair(p);
                    let mut piece_rate = 0.0;
                    for j in 0..dof {
                        if pair_reach[j] > 0.0 {
                            piece_rate += (speeds[a * dof + j] + speeds[b * dof + j]) * dq[j];
                        }
                    }
                    r = r.min(piece_rate);
                }
                let slack = self.pair_bound(world, p, m + r * half) - m;
                if record && evaluations == 1 {
                    self.ball.slack[p] = slack;
                }
                let t = if slack <= 0.0 {
                    -1.0
                } else if r > 0.0 {
                    slack / r
                } else {
                    f64::INFINITY
                };
                if t < radius {
                    radius = t;
                    limiting = p;
                }
                radii.push((p as u32, t));
            }
            if radius < 0.0 || (radius < half && half < min_piece) {
                self.rate = pair_rate;
                self.gjk_warm = false;
                self.certify = CertifyScratch {
                    margin,
                    active,
                    queue,
                    radii,
                    dq,
                    speeds,
                    measured_at,
                };
                return EdgeCheck {
                    free: false,
                    s,
                    pair: world.pairs[limiting],
                    evaluations,
                };
            }
            if s - radius > lo + sliver {
                let start = active.len();
                active.extend(
                    radii
                        .iter()
                        .filter(|&&(_, t)| s - t > lo + sliver)
                        .map(|&(p, _)| p),
                );
                queue.push_back((lo, s - radius, start, active.len()));
            }
            if s + radius < hi - sliver {
                let start = active.len();
                active.extend(
                    radii
                        .iter()
                        .filter(|&&(_, t)| s + t < hi - sliver)
                        .map(|&(p, _)| p),
                );
                queue.push_back((s + radius, hi, start, active.len()));
            }
        }
        self.rate = pair_rate;
        self.gjk_warm = false;
        self.certify = CertifyScratch {
            margin,
            active,
            queue,
            radii,
            dq,
            speeds,
            measured_at,
        };
        self.ball.valid = record;
        EdgeCheck {
            free: true,
            s: 1.0,
            pair: (usize::MAX, usize::MAX),
            evaluations,
        }
    }
}
