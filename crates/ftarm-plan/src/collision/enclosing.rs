//! A capsule that encloses a convex hull, for closed-form lower bounds on its distances.
//!
//! The axis is the vertices' principal axis (the covariance's largest eigenvector) through
//! their centroid, the radius the largest distance of a vertex from that line. With that
//! radius, each end is pulled in as far as every vertex stays within the radius of the
//! segment: a vertex at axial position t and radial distance rho is covered by an end at
//! t -/+ sqrt(r^2 - rho^2). Every vertex inside the capsule means the hull inside it (a capsule
//! is convex), so the distance to the capsule bounds the hull's from below.

use nalgebra::{Matrix3, Vector3};

/// A capsule: the segment [a, b] and its radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the axis.
    pub a: Vector3<f64>,
    /// The other end.
    pub b: Vector3<f64>,
    /// The radius (m).
    pub radius: f64,
}

/// The enclosing capsule of `points` (None for no points).
pub fn enclosing_capsule(points: &[Vector3<f64>]) -> Option<Capsule> {
    let n = points.len();
    if n == 0 {
        return None;
    }
    let centroid = points.iter().sum::<Vector3<f64>>() / n as f64;
    let cov = points.iter().fold(Matrix3::zeros(), |m, p| {
        let d = p - centroid;
        m + d * d.transpose()
    });
    let eig = cov.symmetric_eigen();
    let axis = eig.eigenvectors.column(eig.eigenvalues.imax()).into_owned();
    let axis = if axis.norm() > 0.0 {
        axis.normalize()
    } else {
        Vector3::x()
    };
    let split = |p: &Vector3<f64>| {
        let d = p - centroid;
        let t = d.dot(&axis);
        (t, (d - axis * t).norm())
    };
    let radius = points.iter().map(|p| split(p).1).fold(0.0, f64::max);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        let (t, rho) = split(p);
        let reach = (radius * radius - rho * rho).max(0.0).sqrt();
        lo = lo.min(t + reach);
        hi = hi.max(t - reach);
    }
    if lo <= hi {
        return Some(Capsule {
            a: centroid + axis * lo,
            b: centroid + axis * hi,
            radius,
        });
    }
    // Every vertex within the radius of one point of the axis: a ball there.
    let c = centroid + axis * (0.5 * (lo + hi));
    let radius = points.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
    Some(Capsule { a: c, b: c, radius })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment_distance(c: &Capsule, p: &Vector3<f64>) -> f64 {
        let d = c.b - c.a;
        let t = if d.norm_squared() > 0.0 {
            ((p - c.a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (c.a + d * t)).norm()
    }

    #[test]
    fn the_capsule_holds_every_point_and_fits_a_cylinder_tightly() {
        // Points of a cylinder of radius 0.05 and length 0.4 along a tilted axis, and a cloud.
        let axis = Vector3::new(1.0, 2.0, -0.5).normalize();
        let u = axis.cross(&Vector3::z()).normalize();
        let v = axis.cross(&u);
        let mut cyl = Vec::new();
        for k in 0..40 {
            let phi = k as f64 * std::f64::consts::TAU / 40.0;
            for t in [-0.2, 0.2] {
                cyl.push(axis * t + (u * phi.cos() + v * phi.sin()) * 0.05);
            }
        }
        let c = enclosing_capsule(&cyl).unwrap();
        assert!(
            cyl.iter()
                .all(|p| segment_distance(&c, p) <= c.radius + 1e-12)
        );
        assert!((c.radius - 0.05).abs() < 1e-9, "{c:?}");
        // The ends pulled in to the rims: the axis no longer than the cylinder.
        assert!((c.b - c.a).norm() <= 0.4 + 1e-9, "{c:?}");
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let cloud: Vec<Vector3<f64>> = (0..300)
            .map(|_| Vector3::new(next() * 0.3, next() * 0.1, next() * 0.05))
            .collect();
        let c = enclosing_capsule(&cloud).unwrap();
        assert!(
            cloud
                .iter()
                .all(|p| segment_distance(&c, p) <= c.radius + 1e-12)
        );
        assert!(enclosing_capsule(&[]).is_none());
        let one = enclosing_capsule(&[Vector3::new(1.0, 2.0, 3.0)]).unwrap();
        assert_eq!((one.a, one.radius), (Vector3::new(1.0, 2.0, 3.0), 0.0));
    }
}
