//! Radiation dose rate at a point: point sources with inverse-square fall-off, attenuated by
//! the obstacles their rays cross, plus a uniform background.
//!
//! `rate(x) = background + sum_s S_s / max(|x - p_s|, r_min)^2 * exp(-mu * L_s(x))`, with S_s the
//! source's dose rate at 1 m (Sv/h), L_s the length of the segment from the source to x that
//! lies inside obstacles, and mu one attenuation coefficient for every obstacle (1/m; 0 turns
//! attenuation off). r_min (1 cm) keeps the rate finite at a source.

use crate::collision::Obstacle;
use crate::scene::Source;
use nalgebra::Vector3;
use parry3d_f64::query::Ray;
use parry3d_f64::shape::SharedShape;

const MIN_RANGE: f64 = 0.01;

/// The largest dose rate (Sv/h) a source may have at 1 m, or a background everywhere: far
/// above any real source (a spent fuel assembly gives about 1e4 Sv/h at 1 m), and small enough
/// that rates and doses stay finite.
pub const MAX_DOSE_RATE: f64 = 1e6;

/// The dose-rate field of a scene.
#[derive(Clone)]
pub struct DoseField {
    sources: Vec<Source>,
    background: f64,
    attenuation: f64,
    shields: Vec<(parry3d_f64::math::Pose, SharedShape)>,
}

impl DoseField {
    /// `attenuation`: the obstacles' linear attenuation coefficient (1/m, finite and >= 0; an
    /// error naming `attenuation` otherwise).
    pub fn new(
        sources: &[Source],
        background: f64,
        obstacles: &[Obstacle],
        attenuation: f64,
    ) -> crate::Result<DoseField> {
        if !(attenuation.is_finite() && attenuation >= 0.0) {
            return Err(crate::error::input(
                "attenuation",
                format!("must be >= 0 and finite (1/m), got {attenuation}"),
            ));
        }
        let shields = if attenuation > 0.0 {
            obstacles
                .iter()
                .filter_map(|o| {
                    let (shape, offset) = o.shape.build(&o.name).ok()?;
                    let pose = crate::collision::convert::se3_to_pose(&o.pose.compose(&offset));
                    shape.as_support_map()?; // convex shapes have a well-defined chord
                    Some((pose, shape))
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(DoseField {
            sources: sources.to_vec(),
            background,
            attenuation,
            shields,
        })
    }

    pub fn is_zero(&self) -> bool {
        self.background == 0.0 && self.sources.iter().all(|s| s.dose_rate_at_1m == 0.0)
    }

    /// Dose rate at x (Sv/h).
    pub fn rate(&self, x: &Vector3<f64>) -> f64 {
        let mut rate = self.background;
        for s in &self.sources {
            let d = x - s.position;
            let r = d.norm();
            let mut r2 = r.max(MIN_RANGE);
            r2 *= r2;
            let mut through = 0.0;
            if !self.shields.is_empty() && r > 0.0 {
                through = self.chord(&s.position, x, r);
            }
            rate += s.dose_rate_at_1m / r2 * (-self.attenuation * through).exp();
        }
        rate
    }

    /// Length of the segment a -> b (length `len`) inside the convex shields.
    fn chord(&self, a: &Vector3<f64>, b: &Vector3<f64>, len: f64) -> f64 {
        let dir = (b - a) / len;
        let v = |p: &Vector3<f64>| parry3d_f64::math::Vector::new(p.x, p.y, p.z);
        let forward = Ray::new(v(a), v(&dir));
        let backward = Ray::new(v(b), v(&(-dir)));
        let mut total = 0.0;
        for (pose, shape) in &self.shields {
            // Entry from each end (0 when that end is inside): the chord is what lies between.
            let (Some(t0), Some(t1)) = (
                shape.cast_ray(pose, &forward, len, true),
                shape.cast_ray(pose, &backward, len, true),
            ) else {
                continue;
            };
            total += (len - t0 - t1).max(0.0);
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::ShapeSpec;
    use ftarm_model::spatial::Se3;

    fn source(x: f64) -> Source {
        Source {
            name: "s".into(),
            position: Vector3::new(x, 0.0, 0.0),
            dose_rate_at_1m: 2.0,
        }
    }

    #[test]
    fn inverse_square_plus_background() {
        let f = DoseField::new(&[source(0.0)], 1e-3, &[], 0.0).unwrap();
        assert!((f.rate(&Vector3::new(1.0, 0.0, 0.0)) - 2.001).abs() < 1e-12);
        assert!((f.rate(&Vector3::new(0.0, 2.0, 0.0)) - (0.5 + 1e-3)).abs() < 1e-12);
        assert!(f.rate(&Vector3::zeros()).is_finite());
    }

    #[test]
    fn a_wall_attenuates_by_its_thickness() {
        let wall = Obstacle {
            name: "wall".into(),
            shape: ShapeSpec::Box {
                half_extents: [0.05, 1.0, 1.0],
            },
            pose: Se3::new(nalgebra::Matrix3::identity(), Vector3::new(0.5, 0.0, 0.0)),
        };
        let mu = 10.0;
        let f = DoseField::new(&[source(0.0)], 0.0, &[wall], mu).unwrap();
        let behind = f.rate(&Vector3::new(1.0, 0.0, 0.0));
        assert!(
            (behind - 2.0 * (-mu * 0.1f64).exp()).abs() < 1e-9,
            "{behind}"
        );
        // A point beside the wall sees the source unshielded.
        let beside = f.rate(&Vector3::new(0.0, 1.5, 0.0));
        assert!((beside - 2.0 / 2.25).abs() < 1e-12);
        // Inside the wall: only the part crossed so far counts.
        let inside = f.rate(&Vector3::new(0.5, 0.0, 0.0));
        assert!(
            (inside - 2.0 / 0.25 * (-mu * 0.05f64).exp()).abs() < 1e-9,
            "{inside}"
        );
    }
}
