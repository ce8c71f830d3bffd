//! Shapes as users describe them (URDF conventions: cylinder and capsule axes along z), built
//! into parry shapes.

use crate::error::{PlanError, Result};
use ftarm_model::limits::{MAX_LENGTH, length_in_range};
use ftarm_model::spatial::Se3;
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::shape::{
    Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, Shape, SharedShape, TriMesh,
};

/// A collision shape in its own frame, SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeSpec {
    Box {
        half_extents: [f64; 3],
    },
    Sphere {
        radius: f64,
    },
    /// Axis along z, centred on the origin.
    Cylinder {
        radius: f64,
        half_length: f64,
    },
    /// Axis along z, centred on the origin; `half_length` excludes the caps.
    Capsule {
        radius: f64,
        half_length: f64,
    },
    /// The convex hull of these points.
    ConvexMesh {
        points: Vec<[f64; 3]>,
    },
    /// A triangle surface: it collides where its triangles are crossed, so a shape wholly inside
    /// a closed mesh is not reported (use `ConvexMesh` for solids).
    TriMesh {
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
    },
}

impl ShapeSpec {
    pub fn kind(&self) -> &'static str {
        match self {
            ShapeSpec::Box { .. } => "box",
            ShapeSpec::Sphere { .. } => "sphere",
            ShapeSpec::Cylinder { .. } => "cylinder",
            ShapeSpec::Capsule { .. } => "capsule",
            ShapeSpec::ConvexMesh { .. } => "convex_mesh",
            ShapeSpec::TriMesh { .. } => "mesh",
        }
    }

    /// The parry shape, with the pose of parry's shape frame in this shape's frame (parry's
    /// cylinders stand on y; ours on z). `what` names the shape in errors.
    pub fn build(&self, what: &str) -> Result<(SharedShape, Se3)> {
        let bad = |message: String| PlanError::Scene {
            field: what.to_string(),
            message,
        };
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v <= MAX_LENGTH {
                Ok(v)
            } else {
                Err(bad(format!(
                    "{name} must be positive and at most {MAX_LENGTH} m (what the collision \
                     queries handle), got {v}"
                )))
            }
        };
        let identity = Se3::identity();
        Ok(match self {
            ShapeSpec::Box { half_extents: h } => {
                for (k, v) in h.iter().enumerate() {
                    positive(&format!("half_extents[{k}]"), *v)?;
                }
                (
                    SharedShape::new(Cuboid::new(Vector::new(h[0], h[1], h[2]))),
                    identity,
                )
            }
            ShapeSpec::Sphere { radius } => (
                SharedShape::new(Ball::new(positive("radius", *radius)?)),
                identity,
            ),
            ShapeSpec::Cylinder {
                radius,
                half_length,
            } => {
                let c = Cylinder::new(
                    positive("length", *half_length)?,
                    positive("radius", *radius)?,
                );
                // Rx(+90 deg) takes parry's y axis onto z.
                let y_to_z = Se3::new(
                    Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
                    Vector3::zeros(),
                );
                (SharedShape::new(c), y_to_z)
            }
            ShapeSpec::Capsule {
                radius,
                half_length,
            } => {
                let r = positive("radius", *radius)?;
                if !(half_length.is_finite() && (0.0..=MAX_LENGTH).contains(half_length)) {
                    return Err(bad(format!(
                        "length must be >= 0 and at most {MAX_LENGTH} m, got {half_length}"
                    )));
                }
                (SharedShape::new(Capsule::new_z(*half_length, r)), identity)
            }
            ShapeSpec::ConvexMesh { points } => {
                let pts = finite_points(points, what)?;
                let degenerate = || {
                    bad(format!(
                        "the convex hull of {} points is degenerate (flat or fewer than 4 points)",
                        pts.len()
                    ))
                };
                let hull = ConvexPolyhedron::from_convex_hull(&pts).ok_or_else(degenerate)?;
                if hull.points().len() < 4 || hull.mass_properties(1.0).mass() <= 0.0 {
                    return Err(degenerate());
                }
                (SharedShape::new(hull), identity)
            }
            ShapeSpec::TriMesh {
                vertices,
                triangles,
            } => {
                let pts = finite_points(vertices, what)?;
                if triangles.is_empty() {
                    return Err(bad("a mesh needs at least one triangle".into()));
                }
                if let Some((t, tri)) = triangles
                    .iter()
                    .enumerate()
                    .find(|(_, tri)| tri.iter().any(|&i| i as usize >= pts.len()))
                {
                    return Err(bad(format!(
                        "triangles[{t}] = {tri:?} refers to a vertex beyond the {} given",
                        pts.len()
                    )));
                }
                let mesh = TriMesh::new(pts, triangles.clone())
                    .map_err(|e| bad(format!("invalid triangle mesh: {e:?}")))?;
                (SharedShape::new(mesh), identity)
            }
        })
    }
}

fn finite_points(points: &[[f64; 3]], what: &str) -> Result<Vec<Vector>> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if p.iter().all(|v| length_in_range(*v)) {
                Ok(Vector::new(p[0], p[1], p[2]))
            } else {
                Err(PlanError::Scene {
                    field: what.to_string(),
                    message: format!(
                        "point {i} is not finite or lies beyond {MAX_LENGTH} m: {p:?}"
                    ),
                })
            }
        })
        .collect()
}
