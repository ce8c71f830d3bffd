//! Exact pair queries. Capsule-capsule and capsule-ball pairs go straight to parry's
//! segment-segment and point-segment distances (exact and an order of magnitude faster than
//! GJK); every other pair goes to parry's query dispatcher.

use parry3d_f64::math::Pose;
use parry3d_f64::query::{self, PointQuery};
use parry3d_f64::shape::Shape;

/// Distance between two shapes at their poses (0 when they overlap).
#[inline]
pub fn distance(pa: &Pose, a: &dyn Shape, pb: &Pose, b: &dyn Shape) -> f64 {
    if let Some(d) = fast_distance(pa, a, pb, b) {
        return d;
    }
    // Only pairs with no parry query at all (never a convex shape against anything) land on
    // `unwrap_or`: counted as touching, the safe side.
    query::distance(pa, a, pb, b)
        .map(|d| d.distance)
        .unwrap_or(0.0)
}

/// Whether two shapes are within `margin` of each other (overlap when `margin` is 0).
#[inline]
pub fn within(pa: &Pose, a: &dyn Shape, pb: &Pose, b: &dyn Shape, margin: f64) -> bool {
    if let Some(d) = fast_distance(pa, a, pb, b) {
        return d <= margin;
    }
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

#[inline]
fn fast_distance(pa: &Pose, a: &dyn Shape, pb: &Pose, b: &dyn Shape) -> Option<f64> {
    let (ca, cb) = (a.as_capsule(), b.as_capsule());
    if let (Some(ca), Some(cb)) = (ca, cb) {
        let pos12 = pa.inv_mul(pb);
        let d = query::details::distance_segment_segment(&pos12, &ca.segment, &cb.segment);
        return Some((d - ca.radius - cb.radius).max(0.0));
    }
    if let (Some(c), Some(ball)) = (ca, b.as_ball()) {
        let p = pa.inverse_transform_point(pb.translation);
        let d = c.segment.distance_to_local_point(p, true);
        return Some((d - c.radius - ball.radius).max(0.0));
    }
    if let (Some(ball), Some(c)) = (a.as_ball(), cb) {
        let p = pb.inverse_transform_point(pa.translation);
        let d = c.segment.distance_to_local_point(p, true);
        return Some((d - c.radius - ball.radius).max(0.0));
    }
    None
}
