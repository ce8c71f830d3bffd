//! Configuration queries: is the arm in collision at q, and how far is it from touching.

use super::narrow;
use super::world::{CollisionData, CollisionWorld};
use parry3d_f64::query;

/// The closest pair at a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// Signed distance (m): the gap between the closest pair, or minus the penetration depth
    /// of the deepest contact found when the arm collides. Padding is not subtracted.
    pub distance: f64,
    /// The pair, as indices into the world's objects.
    pub pair: (usize, usize),
}

impl CollisionData {
    /// The first colliding pair at q (distance <= the pair's padding), if any.
    pub fn first_collision(&mut self, world: &CollisionWorld, q: &[f64]) -> Option<(usize, usize)> {
        if let Some(&p) = world.static_collisions.first() {
            return Some(p);
        }
        self.update(world, q);
        world
            .pairs
            .iter()
            .copied()
            .find(|&(i, j)| self.pair_collides(world, i, j))
    }

    /// Whether the arm collides at q (self-collision included). The pair found colliding last
    /// is tried first (collisions come in runs); the answer does not depend on that order.
    pub fn in_collision(&mut self, world: &CollisionWorld, q: &[f64]) -> bool {
        if !world.static_collisions.is_empty() {
            return true;
        }
        self.update(world, q);
        if let Some(&(i, j)) = world.pairs.get(self.last_hit) {
            if self.pair_collides(world, i, j) {
                return true;
            }
        }
        let skip = self.last_hit;
        match (0..world.pairs.len()).find(|&p| {
            let (i, j) = world.pairs[p];
            p != skip && self.pair_collides(world, i, j)
        }) {
            Some(p) => {
                self.last_hit = p;
                true
            }
            None => false,
        }
    }

    /// Whether the arm collides at q, given that it is free (every pair apart) at a
    /// configuration that differs from q in joint `moved` (0-based) alone, as a lattice
    /// neighbour does. Only the pairs whose distance that joint can change are checked (one
    /// object carried by it, the other not, and not a solid of revolution about its axis): the
    /// others keep their distances, and so stay apart. The answer is `in_collision`'s (which it is, in full, for a `moved` that
    /// names no joint).
    pub fn in_collision_after_move(
        &mut self,
        world: &CollisionWorld,
        q: &[f64],
        moved: usize,
    ) -> bool {
        if moved >= world.dof() {
            return self.in_collision(world, q);
        }
        self.first_collision_after_move(world, q, moved).is_some()
    }

    /// [`first_collision`](Self::first_collision) under the promise of
    /// [`in_collision_after_move`](Self::in_collision_after_move): only the pairs joint
    /// `moved` moves are checked (all of them for a `moved` that names no joint).
    pub(crate) fn first_collision_after_move(
        &mut self,
        world: &CollisionWorld,
        q: &[f64],
        moved: usize,
    ) -> Option<(usize, usize)> {
        if let Some(&p) = world.static_collisions.first() {
            return Some(p);
        }
        self.update(world, q);
        let p = (0..world.pairs.len()).find(|&p| {
            let (i, j) = world.pairs[p];
            world.pair_moved_by(p, moved) && self.pair_collides(world, i, j)
        })?;
        self.last_hit = p;
        Some(world.pairs[p])
    }

    #[inline]
    pub(crate) fn pair_collides(&mut self, world: &CollisionWorld, i: usize, j: usize) -> bool {
        let padding = world.pair_padding(j);
        if self.box_gap_squared(i, j) > padding * padding {
            return false;
        }
        if let Some(d) = narrow::closed_form(self, world, i, j) {
            return d <= padding;
        }
        if narrow::cylinder_lower_bound(self, world, i, j, padding).is_some_and(|lb| lb > padding) {
            return false;
        }
        if narrow::hull_lower_bound(self, world, i, j).is_some_and(|lb| lb > padding) {
            return false;
        }
        let costly = world.objects[i].costly || world.objects[j].costly;
        if costly && !self.obbs_overlap(world, i, j, padding) {
            return false;
        }
        let (pa, pb) = (self.parry_pose(world, i), self.parry_pose(world, j));
        let (oi, oj) = (&world.objects[i], &world.objects[j]);
        match (oi.support_map(), oj.support_map()) {
            (Some(ga), Some(gb)) => narrow::support_maps_within(&pa.inv_mul(&pb), ga, gb, padding),
            _ => narrow::within(&pa, &*oi.shape, &pb, &*oj.shape, padding),
        }
    }

    /// Exact distance of a pair at the current poses (0 when they overlap).
    #[inline]
    pub(crate) fn exact_distance(&mut self, world: &CollisionWorld, i: usize, j: usize) -> f64 {
        if let Some(d) = narrow::closed_form(self, world, i, j) {
            return d;
        }
        let (pa, pb) = (self.parry_pose(world, i), self.parry_pose(world, j));
        let (oa, ob) = (&world.objects[i], &world.objects[j]);
        let (a, b) = (&*oa.shape, &*ob.shape);
        // A hull against a shape that parry's dispatcher would also measure by GJK on support
        // maps (not a ball, not a half-space): the same GJK, with the hull's climbing support
        // function in place of parry's scan over its vertices. Both give the lowest-index
        // vertex of a tie, so the distance is the same to the bit.
        let by_gjk = |s: &dyn parry3d_f64::shape::Shape| {
            s.as_ball().is_none() && s.as_shape::<parry3d_f64::shape::HalfSpace>().is_none()
        };
        if (oa.climb.is_some() || ob.climb.is_some())
            && by_gjk(a)
            && by_gjk(b)
            && let (Some(ga), Some(gb)) = (oa.support_map(), ob.support_map())
        {
            return parry3d_f64::query::details::distance_support_map_support_map(
                &pa.inv_mul(&pb),
                ga,
                gb,
            );
        }
        narrow::distance(&pa, a, &pb, b)
    }

    /// A lower bound on the distance of a pair: exact for the closed forms, within 0.1% for
    /// convex shapes (GJK stopped at that tolerance), and any value above `threshold` where
    /// the pair is proven farther than that.
    pub(crate) fn distance_or_above(
        &mut self,
        world: &CollisionWorld,
        i: usize,
        j: usize,
        threshold: f64,
    ) -> f64 {
        if let Some(d) = narrow::closed_form(self, world, i, j) {
            return d;
        }
        let (pa, pb) = (self.parry_pose(world, i), self.parry_pose(world, j));
        let (a, b) = (&*world.objects[i].shape, &*world.objects[j].shape);
        match (
            world.objects[i].support_map(),
            world.objects[j].support_map(),
        ) {
            (Some(ga), Some(gb)) => {
                if !self.gjk_warm {
                    return narrow::gjk_lower_bound(&pa.inv_mul(&pb), ga, gb, threshold);
                }
                let k = i * world.objects.len() + j;
                let (last, check) = self.gjk_dir[k];
                let start = (check == self.gjk_check && last != parry3d_f64::math::Vector::ZERO)
                    .then_some(last);
                let (d, dir) =
                    narrow::gjk_lower_bound_from(&pa.inv_mul(&pb), ga, gb, threshold, start);
                self.gjk_dir[k] = (dir, self.gjk_check);
                d
            }
            _ => narrow::distance(&pa, a, &pb, b),
        }
    }

    /// Signed distance of a pair: the gap, or minus the penetration depth when they overlap.
    pub(crate) fn signed_distance(&mut self, world: &CollisionWorld, i: usize, j: usize) -> f64 {
        let d = self.exact_distance(world, i, j);
        if d > 0.0 {
            return d;
        }
        let (pa, pb) = (self.parry_pose(world, i), self.parry_pose(world, j));
        match query::contact(
            &pa,
            &*world.objects[i].shape,
            &pb,
            &*world.objects[j].shape,
            0.0,
        ) {
            Ok(Some(c)) => c.dist.min(0.0),
            _ => 0.0,
        }
    }

    /// The closest pair at q and its signed distance. Pairs whose boxes are farther apart than
    /// the best distance found so far are not measured exactly.
    pub fn clearance(&mut self, world: &CollisionWorld, q: &[f64]) -> Clearance {
        self.update(world, q);
        let mut order: Vec<(f64, usize)> = world
            .pairs
            .iter()
            .enumerate()
            .map(|(p, &(i, j))| (self.box_gap(i, j), p))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut best = Clearance {
            distance: f64::INFINITY,
            pair: (usize::MAX, usize::MAX),
        };
        let static_pairs = world.static_collisions.iter().map(|&p| (0.0, p));
        let candidates = static_pairs.chain(order.iter().map(|&(gap, p)| (gap, world.pairs[p])));
        for (gap, (i, j)) in candidates {
            // A pair whose boxes are apart is at least that far: no closer than the best.
            if gap > 0.0 && gap >= best.distance {
                break;
            }
            let d = self.signed_distance(world, i, j);
            if d < best.distance {
                best = Clearance {
                    distance: d,
                    pair: (i, j),
                };
            }
        }
        best
    }

    /// The clearance at q, capped at `cap`: min(distance of the closest pair, cap), measuring
    /// only the pairs whose boxes are closer than the cap (unsigned: 0 in collision; convex
    /// pairs without a closed form to within 0.1%, from below).
    /// With `obstacles_only`, robot-robot pairs are left out.
    pub fn clearance_capped(
        &mut self,
        world: &CollisionWorld,
        q: &[f64],
        cap: f64,
        obstacles_only: bool,
    ) -> f64 {
        self.update(world, q);
        // The pairs that may be nearer than the cap, nearest lower bound first, so that the
        // cap falls fast and the far pairs are ruled out by their bounds alone.
        let mut order = std::mem::take(&mut self.clearance_order);
        order.clear();
        for (p, &(i, j)) in world.pairs.iter().enumerate() {
            if obstacles_only && world.objects[j].is_robot {
                continue;
            }
            let gap = self.box_gap(i, j);
            if gap < cap {
                let lb = narrow::hull_lower_bound(self, world, i, j).map_or(gap, |h| h.max(gap));
                if lb < cap {
                    order.push((lb, p));
                }
            }
        }
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut best = cap;
        for &(lb, p) in &order {
            if lb >= best {
                break;
            }
            let (i, j) = world.pairs[p];
            if narrow::cylinder_lower_bound(self, world, i, j, best).is_some_and(|lb| lb >= best) {
                continue;
            }
            best = best.min(self.distance_or_above(world, i, j, best));
            if best <= 0.0 {
                best = 0.0;
                break;
            }
        }
        self.clearance_order = order;
        best
    }

    /// A lower bound on the distance of checked pair `p` at the current poses: the box gap (or a
    /// cylinder pair's closed-form bound) where it exceeds `exact_below`, the distance (see
    /// `distance_or_above`) otherwise.
    #[inline]
    pub(crate) fn pair_bound(&mut self, world: &CollisionWorld, p: usize, exact_below: f64) -> f64 {
        let (i, j) = world.pairs[p];
        let gap = self.box_gap(i, j);
        if gap > exact_below {
            return gap;
        }
        // A cylinder pair's closed-form lower bound: used when it covers a good share of the
        // piece (a few more pieces to check cost less than GJK on a round shape).
        if let Some(lb) = narrow::cylinder_lower_bound(self, world, i, j, exact_below) {
            if lb > 0.25 * exact_below && lb > 0.0 {
                return lb;
            }
        }
        self.distance_or_above(world, i, j, exact_below)
    }
}
