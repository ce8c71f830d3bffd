//! The length of a segment that lies inside a convex solid: in closed form for boxes, balls
//! and cylinders (slabs and quadratics, Kay and Kajiya 1986), by two of parry's ray casts
//! otherwise (the entry from each end; the chord is what lies between).
//!
//! The dose field measures one chord per source, shield and point of the arm: on a hot cell
//! with six shields, parry's generic casts (GJK's for a cylinder) were about 40% of planning.
//! Most of those segments pass far from most shields, so a segment that misses the solid's
//! bounding sphere is answered 0 before any transform or division, and an unrotated solid
//! (most scene boxes) is reached by a translation alone.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::Ray;
use parry3d_f64::shape::SharedShape;

/// A convex solid placed in the world, ready for chords.
#[derive(Clone)]
pub(crate) struct ChordShape {
    /// The inverse of the solid's pose: world to local.
    to_local: Pose,
    /// Whether the pose does not rotate (most scene boxes): local coordinates are then a
    /// translation away.
    aligned: bool,
    /// The world centre of a sphere that holds the solid, and its radius squared (m^2).
    centre: Vector,
    radius_squared: f64,
    kind: Kind,
}

#[derive(Clone)]
enum Kind {
    /// Half-extents.
    Cuboid(Vector),
    Ball(f64),
    /// Axis along local y, as parry's.
    Cylinder {
        half_height: f64,
        radius: f64,
    },
    /// Any other convex shape, by parry's ray casts.
    Other(SharedShape, Pose),
}

impl ChordShape {
    /// `shape` at `pose` (parry's conventions: a cylinder's axis is its local y).
    pub fn new(pose: Pose, shape: SharedShape) -> ChordShape {
        let sphere = shape.compute_bounding_sphere(&pose);
        let kind = if let Some(c) = shape.as_cuboid() {
            Kind::Cuboid(c.half_extents)
        } else if let Some(b) = shape.as_ball() {
            Kind::Ball(b.radius)
        } else if let Some(c) = shape.as_cylinder() {
            Kind::Cylinder {
                half_height: c.half_height,
                radius: c.radius,
            }
        } else {
            Kind::Other(shape, pose)
        };
        ChordShape {
            to_local: pose.inverse(),
            aligned: pose.rotation == parry3d_f64::math::Rotation::IDENTITY,
            centre: sphere.center,
            radius_squared: sphere.radius * sphere.radius,
            kind,
        }
    }

    /// Whether the segment from `a` along `dir` for `len` misses the bounding sphere.
    fn misses_sphere(&self, a: Vector, dir: Vector, len: f64) -> bool {
        let to_centre = self.centre - a;
        let t = to_centre.dot(dir).clamp(0.0, len);
        (to_centre - dir * t).length_squared() > self.radius_squared
    }

    /// The length of the segment from `a` along the unit vector `dir` for `len` that lies
    /// inside the solid (m).
    pub fn chord(&self, a: Vector, dir: Vector, len: f64) -> f64 {
        if self.misses_sphere(a, dir, len) {
            return 0.0;
        }
        let local = || match self.aligned {
            true => (a + self.to_local.translation, dir),
            false => (
                self.to_local.transform_point(a),
                self.to_local.rotation * dir,
            ),
        };
        let (lo, hi) = match &self.kind {
            Kind::Cuboid(h) => {
                let (o, d) = local();
                // Both ends beyond the same face (a wall or a floor seen from inside the
                // cell): no division needed.
                let e = o + d * len;
                if (0..3).any(|i| (o[i] > h[i] && e[i] > h[i]) || (o[i] < -h[i] && e[i] < -h[i])) {
                    return 0.0;
                }
                (0..3).fold((0.0, len), |span, i| slab(span, o[i], d[i], h[i]))
            }
            Kind::Ball(r) => {
                let (o, d) = local();
                round(
                    (0.0, len),
                    o.dot(d),
                    o.length_squared() - r * r,
                    d.length_squared(),
                )
            }
            Kind::Cylinder {
                half_height,
                radius,
            } => {
                let (o, d) = local();
                let span = slab((0.0, len), o.y, d.y, *half_height);
                round(
                    span,
                    o.x * d.x + o.z * d.z,
                    o.x * o.x + o.z * o.z - radius * radius,
                    d.x * d.x + d.z * d.z,
                )
            }
            Kind::Other(shape, pose) => {
                // Entry from each end (0 when that end is inside): the chord lies between.
                let forward = Ray::new(a, dir);
                let backward = Ray::new(a + dir * len, -dir);
                match (
                    shape.cast_ray(pose, &forward, len, true),
                    shape.cast_ray(pose, &backward, len, true),
                ) {
                    (Some(t0), Some(t1)) => (t0, len - t1),
                    _ => EMPTY,
                }
            }
        };
        (hi - lo).max(0.0)
    }
}

/// No t at all (stays empty under any narrowing).
const EMPTY: (f64, f64) = (f64::INFINITY, f64::NEG_INFINITY);

/// `span` narrowed to where `|o + t d| <= h` (one axis).
fn slab((lo, hi): (f64, f64), o: f64, d: f64, h: f64) -> (f64, f64) {
    if d == 0.0 {
        return if o.abs() <= h { (lo, hi) } else { EMPTY };
    }
    let (t1, t2) = ((-h - o) / d, (h - o) / d);
    (lo.max(t1.min(t2)), hi.min(t1.max(t2)))
}

/// `span` narrowed to where `a t^2 + 2 b t + c <= 0` (a >= 0): inside a ball (or a cylinder's
/// round side) whose centre (axis) is at distance^2 `c + r^2` from the start.
fn round((lo, hi): (f64, f64), b: f64, c: f64, a: f64) -> (f64, f64) {
    if a <= 0.0 {
        // Parallel to the axis: inside over the whole span or not at all.
        return if c <= 0.0 { (lo, hi) } else { EMPTY };
    }
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return EMPTY;
    }
    let root = disc.sqrt();
    (lo.max((-b - root) / a), hi.min((-b + root) / a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::math::Rotation;
    use parry3d_f64::shape::{Ball, Cuboid, Cylinder};
    use rand::{Rng, SeedableRng};

    /// parry's two casts alone: no bounding sphere, no closed form.
    fn by_rays(shape: &SharedShape, pose: &Pose, a: Vector, dir: Vector, len: f64) -> f64 {
        ChordShape {
            to_local: pose.inverse(),
            aligned: false,
            centre: pose.translation,
            radius_squared: f64::INFINITY,
            kind: Kind::Other(shape.clone(), *pose),
        }
        .chord(a, dir, len)
    }

    #[test]
    fn closed_forms_agree_with_parrys_ray_casts() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let shapes = [
            SharedShape::new(Cuboid::new(Vector::new(0.3, 0.1, 0.2))),
            SharedShape::new(Ball::new(0.25)),
            SharedShape::new(Cylinder::new(0.2, 0.15)),
        ];
        let mut inside = [0; 3];
        for (k, shape) in shapes.iter().enumerate() {
            for _ in 0..2000 {
                let mut v = |s: f64| {
                    Vector::new(
                        rng.random_range(-s..s),
                        rng.random_range(-s..s),
                        rng.random_range(-s..s),
                    )
                };
                // A quarter of the solids unrotated: the aligned case's own path.
                let (rotation, translation) = (Rotation::from_scaled_axis(v(2.0)), v(0.5));
                let pose = match v(1.0).x > 0.5 {
                    true => Pose::from_translation(translation),
                    false => Pose::from_parts(translation, rotation),
                };
                let (a, b) = (pose.translation + v(0.6), pose.translation + v(0.6));
                let len = (b - a).length();
                let dir = (b - a) / len;
                let closed = ChordShape::new(pose, shape.clone()).chord(a, dir, len);
                let rays = by_rays(shape, &pose, a, dir, len);
                // parry's casts on a cylinder are GJK's, to its tolerance.
                assert!(
                    (closed - rays).abs() < 1e-6,
                    "shape {k}: closed form {closed}, rays {rays}"
                );
                assert!((0.0..=len + 1e-12).contains(&closed));
                inside[k] += usize::from(closed > 0.0);
            }
        }
        // Segments that cross, start or end inside, and miss: each case taken many times.
        assert!(inside.iter().all(|&n| n > 300 && n < 1700), "{inside:?}");
    }

    #[test]
    fn a_segment_along_a_cylinders_axis_and_through_a_box_face() {
        let cyl = ChordShape::new(Pose::IDENTITY, SharedShape::new(Cylinder::new(0.2, 0.1)));
        let up = Vector::new(0.0, 1.0, 0.0);
        // On the axis, from below to inside: 0.25 of the 0.5 m lies within.
        let c = cyl.chord(Vector::new(0.05, -0.5, 0.0), up, 0.5);
        assert!((c - 0.2).abs() < 1e-12, "{c}");
        // Parallel to the axis, outside the radius.
        assert_eq!(cyl.chord(Vector::new(0.15, -0.5, 0.0), up, 1.0), 0.0);
        let cube = ChordShape::new(
            Pose::from_translation(Vector::new(1.0, 0.0, 0.0)),
            SharedShape::new(Cuboid::new(Vector::splat(0.5))),
        );
        let c = cube.chord(Vector::ZERO, Vector::new(1.0, 0.0, 0.0), 3.0);
        assert!((c - 1.0).abs() < 1e-12, "{c}");
    }
}
