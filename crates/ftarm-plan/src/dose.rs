//! Radiation dose rate at a point: point sources with inverse-square fall-off, attenuated by
//! the obstacles their rays cross, plus a uniform background.
//!
//! `rate(x) = background + survey(x) + sum_s S_s / max(|x - p_s|, r_min)^2 * exp(-sum_o mu_o L_so(x))`, with
//! S_s the source's dose rate at 1 m (Sv/h), L_so the length of the segment from the source to
//! x that lies inside obstacle o, and mu_o that obstacle's linear attenuation coefficient (1/m;
//! its own, from the scene's `attenuation` or `material`, else the default given here, 0 by
//! default: no shielding), and survey(x) the map of the scene's survey readings when it has
//! one ([`survey`](crate::survey)). Narrow beam, no build-up: scattered photons are not counted, so
//! a thick shield is credited with somewhat more than it stops. Only convex shapes shield (a
//! chord through a non-convex mesh is not one interval). r_min (1 cm) keeps the rate finite at
//! a source.

use crate::collision::chord::ChordShape;
use crate::collision::{Obstacle, ShapeSpec};
use crate::scene::{Scene, Source};
use nalgebra::Vector3;

const MIN_RANGE: f64 = 0.01;

/// The largest dose rate (Sv/h) a source may have at 1 m, or a background everywhere: far
/// above any real source (a spent fuel assembly gives about 1e4 Sv/h at 1 m), and small enough
/// that rates and doses stay finite.
pub const MAX_DOSE_RATE: f64 = 1e6;

/// Shielding materials a scene may name, with their narrow-beam linear attenuation
/// coefficients (1/m) for 662 keV gamma rays (Cs-137): NIST XCOM mass attenuation
/// coefficients, interpolated log-log between 0.6 and 0.8 MeV, times the density. Half-value
/// layers: lead 5.5 mm, steel 12 mm, concrete 39 mm, water 81 mm. For other energies give
/// `attenuation` (1/m) instead.
pub const MATERIALS: &[(&str, f64)] = &[
    // 0.111 cm^2/g x 11.35 g/cm^3
    ("lead", 126.0),
    // iron: 0.0729 cm^2/g x 7.87 g/cm^3
    ("steel", 57.4),
    // ordinary concrete: 0.0770 cm^2/g x 2.30 g/cm^3
    ("concrete", 17.7),
    // 0.0857 cm^2/g x 1.00 g/cm^3
    ("water", 8.57),
];

/// The attenuation coefficient (1/m) of a material of [`MATERIALS`], by name.
pub fn material_attenuation(name: &str) -> Option<f64> {
    MATERIALS
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, mu)| *mu)
}

/// The dose-rate field of a scene.
#[derive(Clone)]
pub struct DoseField {
    sources: Vec<Source>,
    background: f64,
    /// The map from the scene's survey readings, added to the sources' rates.
    survey: Option<crate::survey::Survey>,
    /// The convex obstacles that shield, each with its coefficient (1/m).
    shields: Vec<(ChordShape, f64)>,
}

impl DoseField {
    /// `default_attenuation`: the coefficient (1/m, finite and >= 0; an error naming
    /// `attenuation` otherwise) of the obstacles that have none of their own; 0: they do not
    /// shield.
    pub fn new(
        sources: &[Source],
        background: f64,
        obstacles: &[Obstacle],
        default_attenuation: f64,
    ) -> crate::Result<DoseField> {
        if !(default_attenuation.is_finite() && default_attenuation >= 0.0) {
            return Err(crate::error::input(
                "attenuation",
                format!("must be >= 0 and finite (1/m), got {default_attenuation}"),
            ));
        }
        let shields = obstacles
            .iter()
            .filter_map(|o| {
                let mu = o.attenuation.unwrap_or(default_attenuation);
                if mu <= 0.0 || matches!(o.shape, ShapeSpec::TriMesh { .. }) {
                    return None;
                }
                let (shape, offset) = o.shape.build(&o.name).ok()?;
                let pose = crate::collision::convert::se3_to_pose(&o.pose.compose(&offset));
                shape.as_support_map()?;
                Some((ChordShape::new(pose, shape), mu))
            })
            .collect();
        Ok(DoseField {
            sources: sources.to_vec(),
            background,
            survey: None,
            shields,
        })
    }

    /// The field of `scene`: its sources, background and obstacles as in [`DoseField::new`],
    /// plus the map of its survey readings when it has one.
    pub fn of_scene(scene: &Scene, default_attenuation: f64) -> crate::Result<DoseField> {
        let mut field = DoseField::new(
            &scene.sources,
            scene.background_dose_rate,
            &scene.obstacles,
            default_attenuation,
        )?;
        field.survey = scene.survey.clone();
        Ok(field)
    }

    /// Whether the rate is 0 everywhere (no background, no source with a rate, no survey).
    pub fn is_zero(&self) -> bool {
        self.background == 0.0
            && self.survey.is_none()
            && self.sources.iter().all(|s| s.dose_rate_at_1m == 0.0)
    }

    /// Dose rate at x (Sv/h).
    pub fn rate(&self, x: &Vector3<f64>) -> f64 {
        let mut rate = self.background;
        if let Some(map) = &self.survey {
            rate += map.rate(x);
        }
        for s in &self.sources {
            let d = x - s.position;
            let r = d.norm();
            let mut r2 = r.max(MIN_RANGE);
            r2 *= r2;
            let mut optical_depth = 0.0;
            if !self.shields.is_empty() && r > 0.0 {
                optical_depth = self.optical_depth(&s.position, x, r);
            }
            let unshielded = s.dose_rate_at_1m / r2;
            rate += if optical_depth > 0.0 {
                unshielded * (-optical_depth).exp()
            } else {
                unshielded
            };
        }
        rate
    }

    /// The sum over the shields of mu times the length of the segment a -> b (length `len`)
    /// inside it.
    fn optical_depth(&self, a: &Vector3<f64>, b: &Vector3<f64>, len: f64) -> f64 {
        let v = |p: &Vector3<f64>| parry3d_f64::math::Vector::new(p.x, p.y, p.z);
        let (a, dir) = (v(a), v(&((b - a) / len)));
        self.shields
            .iter()
            .map(|(shape, mu)| mu * shape.chord(a, dir, len))
            .sum()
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

    fn wall(x: f64, thickness: f64, attenuation: Option<f64>) -> Obstacle {
        Obstacle {
            name: format!("wall_{x}"),
            shape: ShapeSpec::Box {
                half_extents: [thickness / 2.0, 1.0, 1.0],
            },
            pose: Se3::new(nalgebra::Matrix3::identity(), Vector3::new(x, 0.0, 0.0)),
            attenuation,
        }
    }

    #[test]
    fn each_obstacle_shields_with_its_own_coefficient() {
        // 1 cm of lead, then 5 cm of concrete, then a crate that does not shield; the
        // default (2 /m) applies to the crate only when given.
        let lead = material_attenuation("lead").unwrap();
        let concrete = material_attenuation("concrete").unwrap();
        let walls = [
            wall(0.3, 0.01, Some(lead)),
            wall(0.5, 0.05, Some(concrete)),
            wall(0.7, 0.1, None),
        ];
        let x = Vector3::new(1.0, 0.0, 0.0);
        let expected = 2.0 * (-(lead * 0.01 + concrete * 0.05)).exp();
        let f = DoseField::new(&[source(0.0)], 0.0, &walls, 0.0).unwrap();
        assert!(
            (f.rate(&x) - expected).abs() < 1e-9 * expected,
            "{}",
            f.rate(&x)
        );
        let f = DoseField::new(&[source(0.0)], 0.0, &walls, 2.0).unwrap();
        let with_crate = expected * (-2.0 * 0.1f64).exp();
        assert!((f.rate(&x) - with_crate).abs() < 1e-9 * expected);
        // The half-value layers stated in MATERIALS.
        for (name, hvl) in [
            ("lead", 5.5e-3),
            ("steel", 12e-3),
            ("concrete", 39e-3),
            ("water", 81e-3),
        ] {
            let mu = material_attenuation(name).unwrap();
            assert!((2f64.ln() / mu - hvl).abs() < 0.05 * hvl, "{name}");
        }
    }

    #[test]
    fn a_wall_attenuates_by_its_thickness() {
        let wall = Obstacle {
            name: "wall".into(),
            shape: ShapeSpec::Box {
                half_extents: [0.05, 1.0, 1.0],
            },
            pose: Se3::new(nalgebra::Matrix3::identity(), Vector3::new(0.5, 0.0, 0.0)),
            attenuation: None,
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
