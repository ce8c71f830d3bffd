//! Exact pair queries. Capsules, balls and boxes use closed forms on world-space points:
//! segment-segment and point-segment distances (parry's), and the segment-box distance below
//! (exact, and an order of magnitude faster than GJK). Every other pair goes to parry's query
//! dispatcher, after a separation test against a cylinder's bounding box and capsule where
//! one of the pair is a cylinder.

use super::world::{CollisionData, CollisionWorld, Prim};
use ftarm_model::spatial::Se3;
use nalgebra::Vector3;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, PointQuery};
#[cfg(test)]
use parry3d_f64::shape::Cuboid;
use parry3d_f64::shape::{Segment, Shape};

/// Distance between two shapes at their poses (0 when they overlap), by parry's dispatcher.
#[inline]
pub fn distance(pa: &Pose, a: &dyn Shape, pb: &Pose, b: &dyn Shape) -> f64 {
    // Only pairs with no parry query at all (never a convex shape against anything) land on
    // `unwrap_or`: counted as touching, the safe side.
    query::distance(pa, a, pb, b)
        .map(|d| d.distance)
        .unwrap_or(0.0)
}

/// Whether two shapes are within `margin` of each other, by parry's dispatcher.
#[inline]
pub fn within(pa: &Pose, a: &dyn Shape, pb: &Pose, b: &dyn Shape, margin: f64) -> bool {
    if margin == 0.0 {
        query::intersection_test(pa, a, pb, b)
            .map(|r| r.intersecting)
            .unwrap_or(true)
    } else {
        query::distance(pa, a, pb, b)
            .map(|d| d.distance <= margin)
            .unwrap_or(true)
    }
}

/// Whether two convex shapes (`pos12`: the second in the first's frame) are within `margin`
/// of each other (touching or overlapping included): GJK, stopped as soon as it can tell.
pub fn support_maps_within(
    pos12: &Pose,
    a: &dyn parry3d_f64::shape::SupportMap,
    b: &dyn parry3d_f64::shape::SupportMap,
    margin: f64,
) -> bool {
    use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
    let dir = -pos12.translation;
    let dir = if dir.length_squared() > 1e-24 {
        dir.normalize()
    } else {
        Vector::X
    };
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, a, b, dir));
    !matches!(
        gjk::closest_points(pos12, a, b, margin, false, &mut simplex),
        GJKResult::NoIntersection(_)
    )
}

/// A lower bound on the distance between two convex shapes (`pos12`: the second in the
/// first's frame) by GJK, within 0.1% (plus 1 nm) of the distance itself, or any value above
/// `threshold` once the distance is proven to exceed it; 0 when they touch or overlap.
/// Every GJK support point gives the bound of a separating plane; stopping once it meets the
/// simplex's distance to a relative tolerance (where parry asks for machine precision) saves
/// most iterations on round shapes, whose surfaces GJK approaches only linearly.
pub fn gjk_lower_bound(
    pos12: &Pose,
    a: &dyn parry3d_f64::shape::SupportMap,
    b: &dyn parry3d_f64::shape::SupportMap,
    threshold: f64,
) -> f64 {
    gjk_lower_bound_from(pos12, a, b, threshold, None).0
}

/// As [`gjk_lower_bound`], starting from `start` (a direction from the first shape towards
/// the second in its frame, such as a previous answer's); also returns the direction found.
pub fn gjk_lower_bound_from(
    pos12: &Pose,
    a: &dyn parry3d_f64::shape::SupportMap,
    b: &dyn parry3d_f64::shape::SupportMap,
    threshold: f64,
    start: Option<Vector>,
) -> (f64, Vector) {
    use parry3d_f64::query::gjk::{CsoPoint, VoronoiSimplex};
    const REL: f64 = 1e-3;
    const ABS: f64 = 1e-9;
    let dir = start.unwrap_or(-pos12.translation);
    let mut dir = if dir.length_squared() > 1e-24 {
        dir.normalize()
    } else {
        Vector::X
    };
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, a, b, dir));
    let mut best = 0.0f64;
    for _ in 0..100 {
        // The simplex's point closest to the origin: the distance is at most its norm.
        let proj = simplex.project_origin_and_reduce();
        let upper = proj.length();
        if upper <= ABS {
            return (0.0, Vector::ZERO);
        }
        dir = -proj / upper;
        // The support point along dir bounds the distance from below (its separating plane).
        let p = CsoPoint::from_shapes(pos12, a, b, dir);
        best = best.max(-dir.dot(p.point));
        if best > threshold || upper - best <= REL * upper + ABS || !simplex.add_point(p) {
            break;
        }
    }
    (best, dir)
}

#[inline(always)]
fn pv(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// `x^-1 p` without forming the inverse.
#[inline(always)]
fn into_frame(x: &Se3, p: &Vector3<f64>) -> Vector {
    pv(&(x.rotation.tr_mul(&(p - x.translation))))
}

/// The exact distance of pair (i, j) at the workspace's poses when a closed form exists.
#[inline]
pub(crate) fn closed_form(
    cd: &CollisionData,
    world: &CollisionWorld,
    i: usize,
    j: usize,
) -> Option<f64> {
    let (pi, pj) = (world.objects[i].prim, world.objects[j].prim);
    let (si, sj) = (&cd.seg[i], &cd.seg[j]);
    let round = |p: Prim| match p {
        Prim::Capsule { radius, .. } | Prim::Ball { radius } => Some(radius),
        _ => None,
    };
    match (round(pi), round(pj)) {
        (Some(ri), Some(rj)) => {
            let d =
                match (pi, pj) {
                    (Prim::Ball { .. }, Prim::Ball { .. }) => (si[0] - sj[0]).norm(),
                    (Prim::Ball { .. }, _) => Segment::new(pv(&sj[0]), pv(&sj[1]))
                        .distance_to_local_point(pv(&si[0]), true),
                    (_, Prim::Ball { .. }) => Segment::new(pv(&si[0]), pv(&si[1]))
                        .distance_to_local_point(pv(&sj[0]), true),
                    _ => query::details::distance_segment_segment(
                        &Pose::IDENTITY,
                        &Segment::new(pv(&si[0]), pv(&si[1])),
                        &Segment::new(pv(&sj[0]), pv(&sj[1])),
                    ),
                };
            Some((d - ri - rj).max(0.0))
        }
        (Some(r), None) => round_against_box(cd, j, pj, si, r),
        (None, Some(r)) => round_against_box(cd, i, pi, sj, r),
        (None, None) => None,
    }
}

/// A capsule or ball (world segment `s`, radius `r`) against a box object k, exactly.
#[inline]
fn round_against_box(
    cd: &CollisionData,
    k: usize,
    prim: Prim,
    s: &[Vector3<f64>; 2],
    r: f64,
) -> Option<f64> {
    let Prim::Cuboid { half } = prim else {
        return None;
    };
    let x = &cd.world[k];
    let (a, b) = (into_frame(x, &s[0]), into_frame(x, &s[1]));
    Some((segment_box_distance(a, b, pv(&half)) - r).max(0.0))
}

/// A lower bound on the distance of a pair with a cylinder in it (None for other pairs). A
/// cylinder lies inside the capsule on its axis with its radius, so the closed-form distance to
/// that capsule bounds the distance to the cylinder from below; against a capsule or ball, the
/// distance to the cylinder's bounding box is a second bound, and the larger one is returned;
/// the second is not computed when the first already exceeds `enough`.
#[inline]
pub(crate) fn cylinder_lower_bound(
    cd: &CollisionData,
    world: &CollisionWorld,
    i: usize,
    j: usize,
    enough: f64,
) -> Option<f64> {
    let (pi, pj) = (world.objects[i].prim, world.objects[j].prim);
    let as_round = |p: Prim| match p {
        Prim::Capsule { radius, .. } | Prim::Ball { radius } | Prim::Cylinder { radius, .. } => {
            Some(radius)
        }
        _ => None,
    };
    let (ci, cj) = (
        matches!(pi, Prim::Cylinder { .. }),
        matches!(pj, Prim::Cylinder { .. }),
    );
    if !ci && !cj {
        return None;
    }
    let seg = |k: usize| Segment::new(pv(&cd.seg[k][0]), pv(&cd.seg[k][1]));
    let capsuled = match (as_round(pi), as_round(pj)) {
        (Some(ri), Some(rj)) => {
            query::details::distance_segment_segment(&Pose::IDENTITY, &seg(i), &seg(j)) - ri - rj
        }
        (Some(r), None) => round_against_box(cd, j, pj, &cd.seg[i], r)?,
        (None, Some(r)) => round_against_box(cd, i, pi, &cd.seg[j], r)?,
        (None, None) => return None,
    };
    // Already above what the caller needs: the second bound cannot change its answer.
    if capsuled > enough {
        return Some(capsuled);
    }
    // A capsule or ball against the cylinder's bounding box.
    let boxed = match (pi, pj) {
        (
            Prim::Capsule { radius, .. } | Prim::Ball { radius },
            Prim::Cylinder {
                half_height,
                radius: rc,
            },
        ) => round_against_cylinder_box(cd, j, &cd.seg[i], radius, half_height, rc),
        (
            Prim::Cylinder {
                half_height,
                radius: rc,
            },
            Prim::Capsule { radius, .. } | Prim::Ball { radius },
        ) => round_against_cylinder_box(cd, i, &cd.seg[j], radius, half_height, rc),
        _ => 0.0,
    };
    Some(capsuled.max(boxed).max(0.0))
}

/// A lower bound on the distance of a pair with a convex hull in it (None for other pairs,
/// and for pairs with a shape that has no enclosing capsule or box form): each hull replaced
/// by its enclosing capsule (see `enclosing`), a cylinder by the capsule on its axis, and the
/// closed forms then applied. Enclosing shapes are never closer than the shapes they hold.
#[inline]
pub(crate) fn hull_lower_bound(
    cd: &CollisionData,
    world: &CollisionWorld,
    i: usize,
    j: usize,
) -> Option<f64> {
    let (oi, oj) = (&world.objects[i], &world.objects[j]);
    if oi.enclosing.is_none() && oj.enclosing.is_none() {
        return None;
    }
    let round = |k: usize| -> Option<f64> {
        let o = &world.objects[k];
        match o.prim {
            Prim::Capsule { radius, .. }
            | Prim::Ball { radius }
            | Prim::Cylinder { radius, .. } => Some(radius),
            Prim::Other => o.enclosing.map(|e| e.radius),
            Prim::Cuboid { .. } => None,
        }
    };
    let seg = |k: usize| Segment::new(pv(&cd.seg[k][0]), pv(&cd.seg[k][1]));
    let d = match (round(i), round(j)) {
        (Some(ri), Some(rj)) => {
            query::details::distance_segment_segment(&Pose::IDENTITY, &seg(i), &seg(j)) - ri - rj
        }
        (Some(r), None) => round_against_box(cd, j, oj.prim, &cd.seg[i], r)?,
        (None, Some(r)) => round_against_box(cd, i, oi.prim, &cd.seg[j], r)?,
        (None, None) => return None,
    };
    Some(d.max(0.0))
}

fn round_against_cylinder_box(
    cd: &CollisionData,
    k: usize,
    s: &[Vector3<f64>; 2],
    r: f64,
    half_height: f64,
    radius: f64,
) -> f64 {
    let x = &cd.world[k];
    let (a, b) = (into_frame(x, &s[0]), into_frame(x, &s[1]));
    // parry's cylinders stand on y.
    segment_box_distance(a, b, Vector::new(radius, half_height, radius)) - r
}

/// Distance from the segment [a, b] to the box |x_i| <= h_i (exact). The squared distance
/// f(t) = sum_i max(0, |p_i(t)| - h_i)^2 along p(t) = a + t (b - a) is convex and quadratic
/// between the (at most six) parameters where a coordinate crosses a face plane; its minimum
/// on each piece is found in closed form.
pub fn segment_box_distance(a: Vector, b: Vector, h: Vector) -> f64 {
    let (p0, d) = ([a.x, a.y, a.z], {
        let v = b - a;
        [v.x, v.y, v.z]
    });
    let h = [h.x, h.y, h.z];
    let mut cuts = [0.0f64; 8];
    let mut n = 0;
    cuts[n] = 0.0;
    n += 1;
    for i in 0..3 {
        if d[i] != 0.0 {
            for face in [-h[i], h[i]] {
                let t = (face - p0[i]) / d[i];
                if t > 0.0 && t < 1.0 {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
    }
    cuts[n] = 1.0;
    n += 1;
    let cuts = &mut cuts[..n];
    cuts.sort_unstable_by(f64::total_cmp);
    let f = |t: f64| -> f64 {
        (0..3)
            .map(|i| {
                let e = ((p0[i] + t * d[i]).abs() - h[i]).max(0.0);
                e * e
            })
            .sum()
    };
    let mut best = f(0.0).min(f(1.0));
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        if hi <= lo {
            continue;
        }
        // On this piece each coordinate is inside its slab or beyond one fixed face.
        let mid = 0.5 * (lo + hi);
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..3 {
            let x = p0[i] + mid * d[i];
            let face = if x > h[i] {
                h[i]
            } else if x < -h[i] {
                -h[i]
            } else {
                continue;
            };
            num -= d[i] * (p0[i] - face);
            den += d[i] * d[i];
        }
        let t = if den > 0.0 {
            (num / den).clamp(lo, hi)
        } else {
            lo
        };
        best = best.min(f(t));
    }
    best.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn segment_box_distance_matches_gjk_and_dense_sampling() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut r = |s: f64| rng.random_range(-s..s);
        for _ in 0..2000 {
            let h = Vector::new(
                0.05 + r(0.3).abs(),
                0.05 + r(0.3).abs(),
                0.05 + r(0.3).abs(),
            );
            let a = Vector::new(r(0.8), r(0.8), r(0.8));
            let b = Vector::new(r(0.8), r(0.8), r(0.8));
            let ours = segment_box_distance(a, b, h);
            let gjk = query::distance(
                &Pose::IDENTITY,
                &Segment::new(a, b),
                &Pose::IDENTITY,
                &Cuboid::new(h),
            )
            .unwrap()
            .distance;
            assert!(
                (ours - gjk).abs() < 1e-6,
                "{a:?} {b:?} {h:?}: {ours} vs {gjk}"
            );
            // Sampling the segment can only find a larger distance, and not much larger.
            let sampled = (0..=2000)
                .map(|k| {
                    let p = a + (b - a) * (k as f64 / 2000.0);
                    Cuboid::new(h).distance_to_local_point(p, true)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                ours <= sampled + 1e-12 && sampled - ours < 1e-3,
                "{ours} vs {sampled}"
            );
        }
    }
}
