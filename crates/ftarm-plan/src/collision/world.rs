//! The collision world: the robot's collision bodies (from the URDF, meshes as convex hulls)
//! and a scene's obstacles, with the pairs that are checked: every moving body against every
//! obstacle, and robot bodies against each other except those on the same or on adjacent joints
//! and the pairs a caller disables.

use super::convert::{se3_to_pose, vec_from_parry};
use super::mesh_io::read_mesh;
use super::obstacle::Obstacle;
use super::shape::ShapeSpec;
use crate::error::{PlanError, Result};
use ftarm_model::geometry::Shape;
use ftarm_model::joint::JointKind;
use ftarm_model::spatial::Se3;
use ftarm_model::{Data, Model, forward_kinematics};
use nalgebra::Vector3;
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;
use std::sync::Arc;

/// One rigid shape of the world: a robot link's collision geometry or an obstacle.
#[derive(Clone)]
pub struct Object {
    /// The geometry's own name (`<link>_collision_<k>`, or the obstacle's name).
    pub name: String,
    /// The link it belongs to, or the obstacle's name: what a collision report names.
    pub owner: String,
    pub is_robot: bool,
    /// The joint that carries it (0: fixed to the base or the world).
    pub joint: usize,
    /// Pose of the parry shape in the joint frame (for static objects: in the base frame).
    pub local: Se3,
    pub shape: SharedShape,
    /// Local (parry-frame) bounding box: centre and half extents.
    pub(crate) box_center: Vector3<f64>,
    pub(crate) box_half: Vector3<f64>,
    /// Largest distance from the joint frame's origin to a point of the shape.
    pub(crate) radius_about_joint: f64,
    /// A ball that holds the shape: its centre in the joint frame, and its radius (m).
    pub(crate) ball_centre: Vector3<f64>,
    pub(crate) ball_radius: f64,
    /// The local bounding box as a parry cuboid (an oriented box once posed), for the
    /// separating-axis test that runs before the exact query.
    pub(crate) obb: parry3d_f64::shape::Cuboid,
    /// Meshes: exact queries cost enough that the box test pays for itself.
    pub(crate) costly: bool,
    /// The shape's kind and sizes for the closed-form queries (capsule ends in the joint frame).
    pub(crate) prim: Prim,
    /// Convex hulls: support points by hill climbing (see `hull`), for GJK.
    pub(crate) climb: Option<Arc<super::hull::ClimbingHull>>,
    /// Convex hulls: an enclosing capsule (ends in the joint frame), whose closed-form
    /// distances bound the hull's from below before GJK runs.
    pub(crate) enclosing: Option<super::enclosing::Capsule>,
}

impl Object {
    /// The shape as GJK sees it: hulls through their climbing support, the rest as parry has
    /// them; None for shapes without a support map (triangle meshes).
    #[inline]
    pub(crate) fn support_map(&self) -> Option<&dyn parry3d_f64::shape::SupportMap> {
        match &self.climb {
            Some(h) => Some(&**h),
            None => self.shape.as_support_map(),
        }
    }
}

/// Shapes with closed-form queries; the rest go to parry's dispatcher.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Prim {
    Capsule {
        a: Vector3<f64>,
        b: Vector3<f64>,
        radius: f64,
    },
    Ball {
        radius: f64,
    },
    Cuboid {
        half: Vector3<f64>,
    },
    Cylinder {
        half_height: f64,
        radius: f64,
    },
    Other,
}

/// Options of a collision world.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldOptions {
    /// Robot pairs not to check, by link names (either order), on top of adjacent links.
    pub disabled_pairs: Vec<(String, String)>,
    /// Distance below which a robot shape and an obstacle count as colliding (m, >= 0).
    pub padding: f64,
    /// Distance below which two robot shapes count as colliding (m, >= 0). Kept apart from
    /// `padding` (as Drake's collision checker keeps robot-robot and robot-environment
    /// padding), because a robot's own collision geometry often lies within millimetres of
    /// itself at every configuration (the built-in UR5's base and upper arm: 2.9 mm).
    pub self_padding: f64,
    /// Configurations sampled (seeded, deterministic) to find robot pairs that collide at
    /// every one of them, which make the world unusable and are refused with their names;
    /// 0 skips the search.
    pub always_colliding_samples: usize,
    /// Measurements allowed per robot pair to prove it can never collide (then it is not
    /// checked); 0 keeps every pair.
    pub never_collide_budget: usize,
}

impl Default for WorldOptions {
    fn default() -> Self {
        WorldOptions {
            disabled_pairs: Vec::new(),
            padding: 0.0,
            self_padding: 0.0,
            always_colliding_samples: 64,
            never_collide_budget: 4096,
        }
    }
}

/// An immutable collision world. Queries take a [`CollisionData`] workspace.
#[derive(Clone)]
pub struct CollisionWorld {
    pub model: Arc<Model>,
    pub objects: Vec<Object>,
    /// Checked pairs (i, j) of `objects`; at least one of each pair moves.
    pub pairs: Vec<(usize, usize)>,
    /// Robot pairs proven never to collide (see `never_collide`), not checked.
    pub never_colliding: Vec<(usize, usize)>,
    /// Pairs of objects that never move relative to each other (both fixed), found in
    /// collision (distance <= padding) when the world was built: every configuration collides.
    pub static_collisions: Vec<(usize, usize)>,
    /// `reach[k * dof + j]`: how far any point of object k can move per radian (or metre) of
    /// joint j+1, whatever the configuration (0 where joint j+1 does not move it).
    pub(crate) reach: Vec<f64>,
    /// `pair_reach[p * dof + j]`: how fast joint j+1 can change the distance of pair p. Joints
    /// that carry both objects move them rigidly together and count 0.
    pub(crate) pair_reach: Vec<f64>,
    /// Per object: the joints that carry it, its own first and the base's last (none for
    /// fixed objects).
    pub(crate) chains: Vec<Vec<usize>>,
    pub padding: f64,
    /// Robot-robot padding (m), see [`WorldOptions::self_padding`].
    pub self_padding: f64,
    /// The obstacles the world was built from, as given: a scene used with this world must
    /// have the same (see [`CollisionWorld::check_scene`]).
    pub obstacles: Vec<Obstacle>,
    /// The arm's largest manipulability per tool frame, estimated once (see
    /// `planners::cost`): (frame, value).
    pub(crate) manipulability_max: Arc<std::sync::Mutex<Vec<(usize, f64)>>>,
}

impl CollisionWorld {
    /// The robot's collision bodies and the obstacles. Mesh geometry of the robot becomes its
    /// convex hull.
    pub fn new(model: Arc<Model>, obstacles: &[Obstacle], options: &WorldOptions) -> Result<Self> {
        let padding = options.padding;
        for (name, v) in [("padding", padding), ("self_padding", options.self_padding)] {
            if !(v.is_finite() && (0.0..=ftarm_model::limits::MAX_LENGTH).contains(&v)) {
                return Err(crate::error::input(
                    name,
                    format!(
                        "must be >= 0, finite and at most {} m, got {v}",
                        ftarm_model::limits::MAX_LENGTH
                    ),
                ));
            }
        }
        let mut objects = Vec::new();
        for g in &model.collisions {
            let spec = match &g.shape {
                Shape::Box { size } => ShapeSpec::Box {
                    half_extents: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0],
                },
                Shape::Sphere { radius } => ShapeSpec::Sphere { radius: *radius },
                Shape::Cylinder { radius, length } => ShapeSpec::Cylinder {
                    radius: *radius,
                    half_length: length / 2.0,
                },
                Shape::Capsule { radius, length } => ShapeSpec::Capsule {
                    radius: *radius,
                    half_length: length / 2.0,
                },
                Shape::Mesh { path, scale } => ShapeSpec::ConvexMesh {
                    points: read_mesh(path, *scale)?.0,
                },
            };
            let what = format!("link '{}' collision geometry '{}'", g.link, g.name);
            // The robot's geometry is no scene's: its faults are the robot argument's.
            let (shape, offset) = spec.build(&what).map_err(|e| match e {
                PlanError::Scene { field, message } => {
                    crate::error::input("robot", format!("{field}: {message}"))
                }
                other => other,
            })?;
            objects.push(Object::new(
                g.name.clone(),
                g.link.clone(),
                true,
                g.parent_joint,
                g.placement.compose(&offset),
                shape,
            ));
        }
        let n_robot = objects.len();
        for (i, o) in obstacles.iter().enumerate() {
            if objects[n_robot..].iter().any(|x| x.name == o.name) {
                return Err(PlanError::Scene {
                    field: format!("obstacles[{i}].name"),
                    message: format!("'{}' is used by two obstacles", o.name),
                });
            }
            let (shape, offset) = o.shape.build(&format!("obstacles[{i}] ('{}')", o.name))?;
            objects.push(Object::new(
                o.name.clone(),
                o.name.clone(),
                false,
                0,
                o.pose.compose(&offset),
                shape,
            ));
        }
        let links: Vec<&str> = model.collisions.iter().map(|g| g.link.as_str()).collect();
        for (k, (a, b)) in options.disabled_pairs.iter().enumerate() {
            for name in [a, b] {
                if !links.contains(&name.as_str()) {
                    return Err(crate::error::input(
                        &format!("disabled_pairs[{k}]"),
                        format!(
                            "'{name}' is not a link with collision geometry (links: {})",
                            {
                                let mut l = links.clone();
                                l.dedup();
                                l.join(", ")
                            }
                        ),
                    ));
                }
            }
        }
        let disabled = |a: &Object, b: &Object| {
            options
                .disabled_pairs
                .iter()
                .any(|(x, y)| (a.owner == *x && b.owner == *y) || (a.owner == *y && b.owner == *x))
        };
        let adjacent = |i: usize, j: usize| {
            i == j || (i > 0 && model.parents[i] == j) || (j > 0 && model.parents[j] == i)
        };
        let mut pairs = Vec::new();
        let mut static_pairs = Vec::new();
        for i in 0..objects.len() {
            for j in (i + 1)..objects.len() {
                let (a, b) = (&objects[i], &objects[j]);
                if !a.is_robot && !b.is_robot {
                    continue; // obstacles do not collide with each other
                }
                if a.is_robot && b.is_robot && (adjacent(a.joint, b.joint) || disabled(a, b)) {
                    continue;
                }
                if a.joint == 0 && b.joint == 0 {
                    static_pairs.push((i, j));
                } else {
                    pairs.push((i, j));
                }
            }
        }
        // The rate tables hold a value per pair (and per object) and joint, and every
        // workspace a warm start per robot object and object: bounded before they are made.
        let dof = model.dof().max(1) as f64;
        let n_robot = objects.iter().filter(|o| o.is_robot).count() as f64;
        let entries = (pairs.len() as f64 + objects.len() as f64) * dof
            + n_robot * objects.len() as f64 * 3.0;
        ftarm_model::limits::check_samples(entries, 8).map_err(|e| {
            crate::error::input(
                "scene",
                format!(
                    "a world of {} shapes ({} robot shapes, {} pairs to check) {e}",
                    objects.len(),
                    n_robot,
                    pairs.len()
                ),
            )
        })?;
        let reach = reach_table(&model, &objects);
        let pair_reach = pair_reach_table(&model, &objects, &pairs, &reach);
        let chains = objects
            .iter()
            .map(|o| {
                let mut chain = Vec::new();
                let mut j = o.joint;
                while j > 0 {
                    chain.push(j);
                    j = model.parents[j];
                }
                chain
            })
            .collect();
        let mut world = CollisionWorld {
            model,
            objects,
            pairs,
            never_colliding: Vec::new(),
            static_collisions: Vec::new(),
            reach,
            pair_reach,
            chains,
            padding,
            self_padding: options.self_padding,
            obstacles: obstacles.to_vec(),
            manipulability_max: Default::default(),
        };
        let mut cd = CollisionData::new(&world);
        world.static_collisions = static_pairs
            .into_iter()
            .filter(|&(i, j)| cd.pair_distance(&world, i, j) <= padding)
            .collect();
        if options.never_collide_budget > 0 {
            let proven: Vec<bool> = (0..world.pairs.len())
                .map(|p| {
                    let (i, j) = world.pairs[p];
                    world.objects[i].is_robot
                        && world.objects[j].is_robot
                        && super::never_collide::never_collides(
                            &world,
                            &mut cd,
                            p,
                            options.never_collide_budget,
                        )
                })
                .collect();
            let dof = world.dof();
            let mut kept = Vec::new();
            let mut kept_reach = Vec::new();
            for (p, &pair) in world.pairs.iter().enumerate() {
                if proven[p] {
                    world.never_colliding.push(pair);
                } else {
                    kept.push(pair);
                    kept_reach.extend_from_slice(&world.pair_reach[p * dof..(p + 1) * dof]);
                }
            }
            world.pairs = kept;
            world.pair_reach = kept_reach;
        }
        world.refuse_always_colliding(&mut cd, options.always_colliding_samples)?;
        Ok(world)
    }

    /// The padding of a pair of objects (i < j; robot objects come first, so j is a robot
    /// shape only when both are).
    #[inline(always)]
    pub(crate) fn pair_padding(&self, j: usize) -> f64 {
        if self.objects[j].is_robot {
            self.self_padding
        } else {
            self.padding
        }
    }

    /// An error naming the first robot pair that collides at each of `samples` configurations
    /// drawn uniformly within the joint limits (one turn for unbounded joints): every
    /// configuration would then be reported in collision, most likely because the pair's
    /// shapes overlap or touch by design.
    fn refuse_always_colliding(&self, cd: &mut CollisionData, samples: usize) -> Result<()> {
        use rand::{Rng, SeedableRng};
        let robot_pairs: Vec<(usize, usize)> = self
            .pairs
            .iter()
            .copied()
            .filter(|&(_, j)| self.objects[j].is_robot)
            .collect();
        if samples == 0 || robot_pairs.is_empty() {
            return Ok(());
        }
        let model = &self.model;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut always = robot_pairs.clone();
        let mut closest = vec![f64::INFINITY; always.len()];
        let mut q = vec![0.0; self.dof()];
        for _ in 0..samples {
            for (j, x) in q.iter_mut().enumerate() {
                let l = &model.limits[j + 1];
                let (lo, hi) = (
                    l.lower.max(-std::f64::consts::PI),
                    l.upper.min(std::f64::consts::PI),
                );
                *x = if lo < hi {
                    rng.random_range(lo..hi)
                } else {
                    lo
                };
            }
            cd.update(self, &q);
            let mut k = 0;
            while k < always.len() {
                let (i, j) = always[k];
                if cd.pair_collides(self, i, j) {
                    closest[k] = closest[k].min(cd.exact_distance(self, i, j));
                    k += 1;
                } else {
                    always.swap_remove(k);
                    closest.swap_remove(k);
                }
            }
            if always.is_empty() {
                return Ok(());
            }
        }
        let (i, j) = always[0];
        let (a, b) = (&self.objects[i], &self.objects[j]);
        Err(crate::error::input(
            "self_padding",
            format!(
                "links '{}' and '{}' (geometries '{}' and '{}') are within {} m of each other \
                 at each of {samples} configurations sampled within the joint limits (closest \
                 {:.4} m), so every configuration would collide: their shapes overlap or touch \
                 by design; give a smaller self_padding or disable the pair (disabled_pairs)",
                a.owner, b.owner, a.name, b.name, self.self_padding, closest[0]
            ),
        ))
    }

    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Check that `obstacles` (a scene's, used with this world) are the ones the world was
    /// built from: a world of another scene would answer for the wrong obstacles. `arg` names
    /// the world in the error.
    pub fn check_scene(&self, obstacles: &[Obstacle], arg: &str) -> Result<()> {
        if obstacles == self.obstacles.as_slice() {
            return Ok(());
        }
        let names = |o: &[Obstacle]| {
            let n: Vec<&str> = o.iter().map(|x| x.name.as_str()).collect();
            format!("[{}]", n.join(", "))
        };
        let first = obstacles
            .iter()
            .zip(&self.obstacles)
            .find(|(a, b)| a != b)
            .map(|(a, _)| format!(" (first difference: obstacle '{}')", a.name))
            .unwrap_or_default();
        Err(crate::error::input(
            arg,
            format!(
                "the world was built for the obstacles {}, but the scene has {}{first}; use \
                 one scene for both",
                names(&self.obstacles),
                names(obstacles)
            ),
        ))
    }

    /// Check that `model` has the kinematics and collision geometry of the world's robot (the
    /// same model, or one equal in every part a collision query uses).
    pub fn check_model(&self, model: &Model, arg: &str) -> Result<()> {
        let w = &*self.model;
        let same = std::ptr::eq(w, model)
            || (w.joint_names == model.joint_names
                && w.parents == model.parents
                && w.kinds == model.kinds
                && w.placements == model.placements
                && w.limits == model.limits
                && w.collisions == model.collisions);
        if same {
            Ok(())
        } else {
            Err(crate::error::input(
                arg,
                format!(
                    "built for robot '{}' ({} joints), not for this robot '{}' ({} joints) or \
                     not with its kinematics and collision geometry",
                    w.name,
                    w.dof(),
                    model.name,
                    model.dof()
                ),
            ))
        }
    }

    /// The names a report gives for a pair: link or obstacle names.
    pub fn pair_names(&self, (i, j): (usize, usize)) -> (String, String) {
        (self.objects[i].owner.clone(), self.objects[j].owner.clone())
    }

    /// The reach bounds of object k, one per joint (see `reach_table`).
    pub fn reach_of_object(&self, k: usize) -> &[f64] {
        let d = self.dof();
        &self.reach[k * d..(k + 1) * d]
    }
}

impl CollisionWorld {
    /// For object k and each joint j+1, in `out[j]`: a bound on |dp/dq_{j+1}| over every point
    /// p of k, for every configuration within `half` of the one whose joint poses `fk` holds
    /// along a motion of `dq[i]` per unit of time in joint i+1. A revolute joint moves p at
    /// its distance to the joint's axis, at most the distance of the ball that holds k (its
    /// centre's, plus its radius). The joints before it move the axis and the ball as one;
    /// those between them move the centre by at most their reach times their motion, and that
    /// bounds how much the distance can change over the piece. Never above the reach bound,
    /// which holds for every configuration; 0 where the joint does not carry k.
    pub fn piece_reach(&self, k: usize, fk: &Data, dq: &[f64], half: f64, out: &mut [f64]) {
        let dof = self.model.dof();
        out[..dof].fill(0.0);
        let o = &self.objects[k];
        let chain = &self.chains[k];
        if chain.is_empty() {
            return;
        }
        let centre = fk.o_m_i[o.joint].act_point(&o.ball_centre);
        let reach = &self.reach[k * dof..(k + 1) * dof];
        // How far the joints after this one in the chain move the centre per unit time.
        let mut growth = 0.0;
        for &j in chain {
            let bound = reach[j - 1];
            out[j - 1] = match &self.model.kinds[j] {
                JointKind::Revolute(axis) => {
                    let m = &fk.o_m_i[j];
                    let a = m.rotation * axis.vector();
                    let now = (centre - m.translation).cross(&a).norm() + o.ball_radius;
                    (now + growth * half).min(bound)
                }
                JointKind::Prismatic(_) => bound,
            };
            growth += bound * dq[j - 1];
        }
    }

    /// The rate bounds of pair p, one per joint (see `pair_reach_table`).
    pub fn reach_of_pair(&self, p: usize) -> &[f64] {
        let d = self.dof();
        &self.pair_reach[p * d..(p + 1) * d]
    }

    /// Whether any object is a mesh (a convex hull or a triangle mesh), whose distance bounds
    /// come from iterative queries rather than closed forms.
    pub(crate) fn has_meshes(&self) -> bool {
        self.objects.iter().any(|o| o.costly)
    }

    /// Whether joint `moved` (0-based) can change pair p's distance: it carries one of the
    /// objects and not the other, which is not a solid of revolution about its axis (the
    /// pair's rate bound for it is not 0). A `moved` that names no joint moves every pair.
    #[inline]
    pub(crate) fn pair_moved_by(&self, p: usize, moved: usize) -> bool {
        let d = self.dof();
        moved >= d || self.pair_reach[p * d + moved] > 0.0
    }
}

impl Object {
    fn new(
        name: String,
        owner: String,
        is_robot: bool,
        joint: usize,
        local: Se3,
        shape: SharedShape,
    ) -> Object {
        let aabb = shape.compute_local_aabb();
        let costly = shape.as_convex_polyhedron().is_some() || shape.as_trimesh().is_some();
        let prim = if let Some(c) = shape.as_capsule() {
            Prim::Capsule {
                a: local.act_point(&vec_from_parry(c.segment.a)),
                b: local.act_point(&vec_from_parry(c.segment.b)),
                radius: c.radius,
            }
        } else if let Some(b) = shape.as_ball() {
            Prim::Ball { radius: b.radius }
        } else if let Some(c) = shape.as_cuboid() {
            Prim::Cuboid {
                half: vec_from_parry(c.half_extents),
            }
        } else if let Some(c) = shape.as_cylinder() {
            Prim::Cylinder {
                half_height: c.half_height,
                radius: c.radius,
            }
        } else {
            Prim::Other
        };
        let (mins, maxs) = (vec_from_parry(aabb.mins), vec_from_parry(aabb.maxs));
        let sphere = shape.compute_local_bounding_sphere();
        let climb = shape
            .as_convex_polyhedron()
            .map(|h| Arc::new(super::hull::ClimbingHull::new(h)));
        let center = local.act_point(&vec_from_parry(sphere.center));
        let enclosing = shape.as_convex_polyhedron().and_then(|h| {
            let points: Vec<Vector3<f64>> = h.points().iter().map(|p| vec_from_parry(*p)).collect();
            super::enclosing::enclosing_capsule(&points).map(|c| super::enclosing::Capsule {
                a: local.act_point(&c.a),
                b: local.act_point(&c.b),
                radius: c.radius,
            })
        });
        Object {
            name,
            owner,
            is_robot,
            joint,
            local,
            shape,
            box_center: (mins + maxs) / 2.0,
            box_half: (maxs - mins) / 2.0,
            radius_about_joint: center.norm() + sphere.radius,
            ball_centre: center,
            ball_radius: sphere.radius,
            obb: parry3d_f64::shape::Cuboid::new(super::convert::vec_to_parry(
                &((maxs - mins) / 2.0),
            )),
            costly,
            prim,
            climb,
            enclosing,
        }
    }
}

/// For each object k and joint j: a bound on |dp/dq_j| over every point p of k and every
/// configuration. A revolute joint moves p by at most |dq| times p's distance to the joint's
/// origin, itself at most the lengths of the links between them (plus the full travel of any
/// prismatic joint on the way) and the object's radius about its own joint; a prismatic joint
/// moves every point by |dq|.
fn reach_table(model: &Model, objects: &[Object]) -> Vec<f64> {
    let dof = model.dof();
    let mut reach = vec![0.0; objects.len() * dof];
    for (k, o) in objects.iter().enumerate() {
        let mut lever = o.radius_about_joint;
        let mut j = o.joint;
        while j > 0 {
            reach[k * dof + j - 1] = match model.kinds[j] {
                JointKind::Revolute(_) => lever,
                JointKind::Prismatic(_) => 1.0,
            };
            lever += model.placements[j].translation.norm();
            if let JointKind::Prismatic(_) = model.kinds[j] {
                let l = &model.limits[j];
                lever += l.lower.abs().max(l.upper.abs());
            }
            j = model.parents[j];
        }
    }
    reach
}

/// Whether object `o` is a solid of revolution about the axis of revolute joint `j` and sits on
/// the body that joint turns against (its parent): turning the joint then rotates everything
/// it carries about the object's own axis, which leaves their distance to it unchanged. A
/// ball centred on the axis, or a capsule or cylinder whose axis is the joint's.
fn symmetric_about(model: &Model, o: &Object, j: usize) -> bool {
    const TOL: f64 = 1e-9;
    let JointKind::Revolute(axis) = &model.kinds[j] else {
        return false;
    };
    if o.joint != model.parents[j] {
        return false;
    }
    let placement = &model.placements[j];
    let dir = placement.rotation * axis.vector();
    let off_axis = |p: Vector3<f64>| (p - placement.translation).cross(&dir).norm() <= TOL;
    match o.prim {
        Prim::Ball { .. } => off_axis(o.local.translation),
        Prim::Capsule { a, b, .. } => {
            let d = b - a;
            d.norm() > 0.0 && d.normalize().cross(&dir).norm() <= TOL && off_axis(a)
        }
        Prim::Cylinder { .. } => {
            let d = o.local.rotation * Vector3::y();
            d.cross(&dir).norm() <= TOL && off_axis(o.local.translation)
        }
        Prim::Cuboid { .. } | Prim::Other => false,
    }
}

/// For each pair and joint: a bound on how fast the joint changes the pair's distance, the sum
/// of its reach over the pair's objects, except that a joint carrying both moves them as one
/// rigid body and cannot change it, and one carrying only one of them, about an axis the other
/// is a solid of revolution around, cannot either (the base's cylinder and the pan joint).
fn pair_reach_table(
    model: &Model,
    objects: &[Object],
    pairs: &[(usize, usize)],
    reach: &[f64],
) -> Vec<f64> {
    let dof = model.dof();
    let mut out = vec![0.0; pairs.len() * dof];
    for (p, &(a, b)) in pairs.iter().enumerate() {
        let (ja, jb) = (objects[a].joint, objects[b].joint);
        for j in 1..=dof {
            let carries_a = ja != 0 && model.supports(j, ja);
            let carries_b = jb != 0 && model.supports(j, jb);
            let still = if carries_a { b } else { a };
            if carries_a != carries_b && !symmetric_about(model, &objects[still], j) {
                out[p * dof + j - 1] = reach[a * dof + j - 1] + reach[b * dof + j - 1];
            }
        }
    }
    out
}

/// How many of the world's objects are the robot's (they come first).
fn robot_objects(world: &CollisionWorld) -> usize {
    world.objects.iter().take_while(|o| o.is_robot).count()
}

/// The reusable workspace of collision queries: joint poses, the objects' world poses and
/// boxes at the last configuration.
#[derive(Clone)]
pub struct CollisionData {
    pub(crate) fk: Data,
    pub(crate) world: Vec<Se3>,
    pub(crate) pose: Vec<Pose>,
    pub(crate) pose_ready: Vec<bool>,
    /// Whether `world[k]` is current (capsules are posed lazily).
    pub(crate) world_ready: Vec<bool>,
    pub(crate) box_min: Vec<Vector3<f64>>,
    pub(crate) box_max: Vec<Vector3<f64>>,
    /// World endpoints of each capsule's segment (ball: its centre twice; cylinder: its axis).
    pub(crate) seg: Vec<[Vector3<f64>; 2]>,
    /// Scratch: per-pair distance rates of an edge.
    pub(crate) rate: Vec<f64>,
    /// Scratch: the configuration being checked.
    pub(crate) q: Vec<f64>,
    /// GJK's last separating direction per object pair (`i * n + j`), reused as the next start
    /// within one edge check (nearby configurations) only, so that every check's outcome
    /// depends on its own inputs: an entry counts only when stamped with the current check's
    /// `gjk_check` (no clearing of the whole table per check).
    pub(crate) gjk_dir: Vec<(parry3d_f64::math::Vector, u64)>,
    /// The current edge check's stamp for `gjk_dir`.
    pub(crate) gjk_check: u64,
    pub(crate) gjk_warm: bool,
    /// Scratch of the certified check.
    pub(crate) certify: super::edge::CertifyScratch,
    /// Scratch of `clearance_capped`: (lower bound, pair) of the pairs it measures.
    pub(crate) clearance_order: Vec<(f64, usize)>,
    /// The pair `in_collision` found colliding last (index into the world's pairs).
    pub(crate) last_hit: usize,
    /// The free ball of the last certified edge, carried along a path by
    /// [`first_blocked_edge`](CollisionData::first_blocked_edge).
    pub(crate) ball: super::path::FreeBall,
}

impl CollisionData {
    pub fn new(world: &CollisionWorld) -> CollisionData {
        let n = world.objects.len();
        let mut cd = CollisionData {
            fk: Data::new(&world.model),
            world: vec![Se3::identity(); n],
            pose: vec![Pose::IDENTITY; n],
            pose_ready: vec![false; n],
            world_ready: vec![false; n],
            box_min: vec![Vector3::zeros(); n],
            box_max: vec![Vector3::zeros(); n],
            seg: vec![[Vector3::zeros(); 2]; n],
            rate: vec![0.0; n],
            q: vec![0.0; world.dof()],
            // Indexed by i * n + j with i a robot object (pairs list robot objects first).
            gjk_dir: vec![(parry3d_f64::math::Vector::ZERO, 0); robot_objects(world) * n],
            gjk_check: 0,
            gjk_warm: false,
            certify: Default::default(),
            clearance_order: Vec::new(),
            last_hit: usize::MAX,
            ball: super::path::FreeBall::default(),
        };
        for k in 0..n {
            cd.place(world, k);
            cd.pose_ready[k] = false;
        }
        cd
    }

    /// Pose every moving object at q (FK once). `q` must have the model's length.
    pub fn update(&mut self, world: &CollisionWorld, q: &[f64]) {
        forward_kinematics(&world.model, &mut self.fk, q);
        for (k, o) in world.objects.iter().enumerate() {
            if o.joint != 0 {
                self.place(world, k);
            }
        }
    }

    /// Pose object k at the current joint poses. Capsules and balls get their world segment
    /// and box only; their full pose is made when a parry query needs it.
    fn place(&mut self, world: &CollisionWorld, k: usize) {
        let o = &world.objects[k];
        let m = &self.fk.o_m_i[o.joint];
        self.pose_ready[k] = false;
        if let Prim::Capsule { a, b, radius } = o.prim {
            let (wa, wb) = (m.act_point(&a), m.act_point(&b));
            let r = Vector3::repeat(radius);
            self.box_min[k] = wa.inf(&wb) - r;
            self.box_max[k] = wa.sup(&wb) + r;
            self.seg[k] = [wa, wb];
            self.world_ready[k] = false;
            return;
        }
        if let Some(e) = &o.enclosing {
            self.seg[k] = [m.act_point(&e.a), m.act_point(&e.b)];
        }
        let x = m.compose(&o.local);
        let c = x.act_point(&o.box_center);
        let r = x.rotation.abs() * o.box_half;
        self.box_min[k] = c - r;
        self.box_max[k] = c + r;
        match o.prim {
            Prim::Ball { .. } => self.seg[k] = [x.translation, x.translation],
            // A cylinder's axis (y in parry), for the bounds of its capsule.
            Prim::Cylinder { half_height, .. } => {
                let h = x.rotation.column(1) * half_height;
                self.seg[k] = [x.translation - h, x.translation + h];
            }
            _ => {}
        }
        self.world[k] = x;
        self.world_ready[k] = true;
    }

    #[inline]
    pub(crate) fn parry_pose(&mut self, world: &CollisionWorld, k: usize) -> Pose {
        if !self.pose_ready[k] {
            if !self.world_ready[k] {
                let o = &world.objects[k];
                self.world[k] = self.fk.o_m_i[o.joint].compose(&o.local);
                self.world_ready[k] = true;
            }
            self.pose[k] = se3_to_pose(&self.world[k]);
            self.pose_ready[k] = true;
        }
        self.pose[k]
    }

    /// Whether the oriented bounding boxes of objects i and j, one grown by `margin`, overlap
    /// (parry's separating-axis test).
    #[inline]
    pub(crate) fn obbs_overlap(
        &mut self,
        world: &CollisionWorld,
        i: usize,
        j: usize,
        margin: f64,
    ) -> bool {
        let centre = |cd: &CollisionData, k: usize| {
            super::convert::vec_to_parry(&((cd.box_min[k] + cd.box_max[k]) / 2.0))
        };
        let pa = Pose::from_parts(centre(self, i), self.parry_pose(world, i).rotation);
        let pb = Pose::from_parts(centre(self, j), self.parry_pose(world, j).rotation);
        let a = &world.objects[i].obb;
        let mut b = world.objects[j].obb;
        if margin > 0.0 {
            b.half_extents += parry3d_f64::math::Vector::splat(margin);
        }
        parry3d_f64::query::details::intersection_test_cuboid_cuboid(&pa.inv_mul(&pb), a, &b)
    }

    /// A lower bound on the distance between objects i and j: the gap between their boxes.
    #[inline]
    pub(crate) fn box_gap(&self, i: usize, j: usize) -> f64 {
        self.box_gap_squared(i, j).sqrt()
    }

    /// The square of `box_gap` (no square root, for comparisons).
    #[inline(always)]
    pub(crate) fn box_gap_squared(&self, i: usize, j: usize) -> f64 {
        let (ai, bi, aj, bj) = (
            &self.box_min[i],
            &self.box_max[i],
            &self.box_min[j],
            &self.box_max[j],
        );
        let g = (aj - bi).sup(&(ai - bj)).sup(&Vector3::zeros());
        g.norm_squared()
    }

    /// Exact distance between objects i and j at the current poses (0 when they overlap).
    pub fn pair_distance(&self, world: &CollisionWorld, i: usize, j: usize) -> f64 {
        let (a, b) = (&world.objects[i], &world.objects[j]);
        if let Some(d) = super::narrow::closed_form(self, world, i, j) {
            return d;
        }
        let at = |k: usize| {
            let o = &world.objects[k];
            se3_to_pose(&self.fk.o_m_i[o.joint].compose(&o.local))
        };
        let (pa, pb) = (at(i), at(j));
        super::narrow::distance(&pa, &*a.shape, &pb, &*b.shape)
    }
}
