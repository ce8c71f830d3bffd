//! URDF loading (urdf-rs) into a [`Model`]. Moving joints become tree joints in depth-first
//! order (children sorted by joint name, as urdfdom lists them, so joint order matches
//! Pinocchio's); fixed joints are folded away: their child links' inertias and geometry are
//! merged into the moving joint that carries them, and they remain as frames.

use crate::error::{ModelError, Result};
use crate::geometry::{GeometryObject, Shape};
use crate::joint::{Axis, JointKind};
use crate::model::{Frame, FrameKind, JointDynamics, JointLimits, Model};
use crate::spatial::{Inertia, Se3};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Where to look for mesh files.
#[derive(Clone, Debug, Default)]
pub struct MeshResolver {
    /// Folders holding ROS packages: `package://NAME/rest` is looked up as `DIR/NAME/rest`
    /// (and as `DIR/rest` when DIR is itself named NAME).
    pub package_dirs: Vec<PathBuf>,
    /// Folder against which relative mesh paths are resolved (the URDF's folder).
    pub base_dir: Option<PathBuf>,
}

impl MeshResolver {
    fn candidates(&self, filename: &str) -> Vec<PathBuf> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (pkg, tail) = rest.split_once('/').unwrap_or((rest, ""));
            let mut out = Vec::new();
            for d in &self.package_dirs {
                out.push(d.join(pkg).join(tail));
                if d.file_name().is_some_and(|n| n == pkg) {
                    out.push(d.join(tail));
                }
            }
            out
        } else if let Some(abs) = filename.strip_prefix("file://") {
            vec![PathBuf::from(abs)]
        } else {
            let p = PathBuf::from(filename);
            if p.is_absolute() {
                vec![p]
            } else {
                vec![self.base_dir.clone().unwrap_or_default().join(p)]
            }
        }
    }

    /// Resolve a URDF mesh filename to an existing file.
    pub fn resolve(&self, link: &str, filename: &str) -> Result<PathBuf> {
        let cands = self.candidates(filename);
        if let Some(found) = cands.iter().find(|p| p.is_file()) {
            return Ok(found.clone());
        }
        let searched = if cands.is_empty() {
            "no package_dirs were given".to_string()
        } else {
            cands
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        Err(ModelError::MeshNotFound {
            link: link.into(),
            path: filename.into(),
            searched,
        })
    }
}

/// Load a URDF file; package_dirs resolve `package://` mesh paths.
pub fn model_from_urdf_file(path: &Path, package_dirs: &[PathBuf]) -> Result<Model> {
    let read_error = |message: String| ModelError::UrdfRead {
        path: path.to_path_buf(),
        message,
    };
    let bytes = crate::limits::read_bounded(path).map_err(|e| read_error(e.to_string()))?;
    let xml = String::from_utf8(bytes).map_err(|e| read_error(format!("not UTF-8 text: {e}")))?;
    let resolver = MeshResolver {
        package_dirs: package_dirs.to_vec(),
        base_dir: path.parent().map(Path::to_path_buf),
    };
    model_from_urdf_str(&xml, &path.display().to_string(), &resolver)
}

/// Load a URDF from a string; `source_name` names it in errors.
pub fn model_from_urdf_str(xml: &str, source_name: &str, resolver: &MeshResolver) -> Result<Model> {
    let limit = crate::limits::MAX_XML_DEPTH;
    if crate::limits::xml_depth(xml, limit) > limit {
        return Err(ModelError::UrdfParse {
            source_name: source_name.into(),
            message: format!("elements nested more than {limit} deep"),
        });
    }
    let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::UrdfParse {
        source_name: source_name.into(),
        message: e.to_string(),
    })?;
    Builder::new(&robot, source_name, resolver)?.build()
}

struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    source: &'a str,
    resolver: &'a MeshResolver,
    links: HashMap<&'a str, usize>,
    children: HashMap<&'a str, Vec<usize>>,
    root: usize,
    model: Model,
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl<'a> Builder<'a> {
    fn err(&self, element: String, message: impl Into<String>) -> ModelError {
        ModelError::UrdfElement {
            source_name: self.source.into(),
            element,
            message: message.into(),
        }
    }

    fn new(robot: &'a urdf_rs::Robot, source: &'a str, resolver: &'a MeshResolver) -> Result<Self> {
        let mut b = Builder {
            robot,
            source,
            resolver,
            links: HashMap::new(),
            children: HashMap::new(),
            root: 0,
            model: Model {
                name: robot.name.clone(),
                joint_names: vec!["universe".into()],
                parents: vec![0],
                kinds: vec![JointKind::Revolute(Axis::Z)],
                placements: vec![Se3::identity()],
                inertias: vec![Inertia::zero()],
                limits: vec![JointLimits {
                    lower: 0.0,
                    upper: 0.0,
                    velocity: 0.0,
                    effort: 0.0,
                }],
                joint_dynamics: vec![JointDynamics::default()],
                frames: Vec::new(),
                visuals: Vec::new(),
                collisions: Vec::new(),
                gravity: Vector3::new(0.0, 0.0, -9.81),
                subtree_end: Vec::new(),
                warnings: Vec::new(),
            },
        };
        if robot.links.is_empty() {
            return Err(b.err("robot".into(), "has no <link>"));
        }
        for (i, l) in robot.links.iter().enumerate() {
            if b.links.insert(l.name.as_str(), i).is_some() {
                return Err(b.err(format!("link '{}'", l.name), "defined twice"));
            }
        }
        let mut has_parent = vec![false; robot.links.len()];
        let mut joint_names = HashMap::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            let el = format!("joint '{}'", joint.name);
            if joint_names.insert(joint.name.as_str(), j).is_some() {
                return Err(b.err(el, "defined twice"));
            }
            let Some(&_p) = b.links.get(joint.parent.link.as_str()) else {
                return Err(b.err(
                    el,
                    format!("parent link '{}' does not exist", joint.parent.link),
                ));
            };
            let Some(&c) = b.links.get(joint.child.link.as_str()) else {
                return Err(b.err(
                    el,
                    format!("child link '{}' does not exist", joint.child.link),
                ));
            };
            if has_parent[c] {
                return Err(b.err(
                    el,
                    format!("link '{}' has two parent joints", joint.child.link),
                ));
            }
            has_parent[c] = true;
            b.children
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(j);
        }
        for list in b.children.values_mut() {
            list.sort_by(|&x, &y| robot.joints[x].name.cmp(&robot.joints[y].name));
        }
        let roots: Vec<usize> = (0..robot.links.len()).filter(|&i| !has_parent[i]).collect();
        match roots.as_slice() {
            [r] => b.root = *r,
            [] => return Err(b.err("robot".into(), "the joints form a loop: no root link")),
            many => {
                let names: Vec<&str> = many.iter().map(|&i| robot.links[i].name.as_str()).collect();
                return Err(b.err(
                    "robot".into(),
                    format!("more than one root link (not a tree): {}", names.join(", ")),
                ));
            }
        }
        Ok(b)
    }

    /// Walk the tree depth-first from the root (an explicit stack, so no depth can overflow
    /// the call stack), creating a model joint for each moving joint as its child is reached.
    fn build(mut self) -> Result<Model> {
        // (link, parent model joint, pose of the URDF joint's frame in it, URDF joint reached by)
        let mut stack: Vec<(usize, usize, Se3, Option<usize>)> =
            vec![(self.root, 0, Se3::identity(), None)];
        let mut visited = 0usize;
        while let Some((li, parent, origin, via)) = stack.pop() {
            visited += 1;
            let (joint, placement) = match via {
                None => (0, Se3::identity()),
                Some(j) => self.add_joint(j, parent, origin)?,
            };
            let link = &self.robot.links[li];
            self.visit_link(link, joint, placement)?;
            let children = self
                .children
                .get(link.name.as_str())
                .cloned()
                .unwrap_or_default();
            for &j in children.iter().rev() {
                let uj = &self.robot.joints[j];
                let el = format!("joint '{}'", uj.name);
                let origin = placement.compose(&self.pose(&el, &uj.origin)?);
                stack.push((self.links[uj.child.link.as_str()], joint, origin, Some(j)));
            }
        }
        if visited < self.robot.links.len() {
            return Err(self.err(
                "robot".into(),
                "some links are not connected to the root (a loop of joints?)",
            ));
        }
        self.model.subtree_end = Model::compute_subtrees(&self.model.parents);
        Ok(self.model)
    }

    fn pose(&self, el: &str, p: &urdf_rs::Pose) -> Result<Se3> {
        if !finite3(&p.xyz) || !finite3(&p.rpy) {
            return Err(self.err(el.to_string(), "origin has a non-finite value"));
        }
        if !p.xyz.iter().all(|&x| crate::limits::length_in_range(x)) {
            return Err(self.err(
                el.to_string(),
                format!(
                    "origin xyz {:?} lies beyond {} m, outside what ftarm handles",
                    p.xyz.0,
                    crate::limits::MAX_LENGTH
                ),
            ));
        }
        Ok(Se3::from_rpy_xyz(p.rpy.0, p.xyz.0))
    }

    /// Attach `link`, posed `placement` in model joint `joint`'s frame.
    fn visit_link(&mut self, link: &'a urdf_rs::Link, joint: usize, placement: Se3) -> Result<()> {
        self.model.frames.push(Frame {
            name: link.name.clone(),
            parent_joint: joint,
            placement,
            kind: FrameKind::Body,
        });
        let y = self.link_inertia(link)?;
        if let Some(w) = triangle_inequality_warning(link) {
            self.model.warnings.push(w);
        }
        let y = placement.act_inertia(&y);
        self.model.inertias[joint] = self.model.inertias[joint].add(&y);
        self.add_geometry(link, joint, &placement)
    }

    /// Add URDF joint `j`, whose frame sits at `origin` in model joint `joint`'s frame: a
    /// moving joint becomes a model joint, a fixed one a frame. Returns the model joint and pose
    /// at which its child link attaches.
    fn add_joint(&mut self, j: usize, joint: usize, origin: Se3) -> Result<(usize, Se3)> {
        let uj = &self.robot.joints[j];
        let el = format!("joint '{}'", uj.name);
        use urdf_rs::JointType as T;
        match uj.joint_type {
            T::Fixed => {
                self.model.frames.push(Frame {
                    name: uj.name.clone(),
                    parent_joint: joint,
                    placement: origin,
                    kind: FrameKind::FixedJoint,
                });
                Ok((joint, origin))
            }
            T::Revolute | T::Continuous | T::Prismatic => {
                let a = Vector3::from(uj.axis.xyz.0);
                if !finite3(&uj.axis.xyz.0) || a.norm() < 1e-12 {
                    return Err(self.err(el, "axis must be a finite non-zero vector"));
                }
                let axis = Axis::from_unit(a / a.norm());
                let kind = if matches!(uj.joint_type, T::Prismatic) {
                    JointKind::Prismatic(axis)
                } else {
                    JointKind::Revolute(axis)
                };
                let limits = self.limits(uj, &el)?;
                let dynamics = uj
                    .dynamics
                    .as_ref()
                    .map(|d| JointDynamics {
                        damping: d.damping,
                        friction: d.friction,
                    })
                    .unwrap_or_default();
                for (name, v) in [
                    ("damping", dynamics.damping),
                    ("friction", dynamics.friction),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(
                            self.err(el, format!("dynamics {name}={v} must be finite and >= 0"))
                        );
                    }
                }
                if let Some(m) = &uj.mimic {
                    self.model.warnings.push(format!(
                        "joint '{}': <mimic joint=\"{}\"> is not supported; the joint moves on its \
                         own, as a degree of freedom of its own",
                        uj.name, m.joint
                    ));
                }
                if matches!(uj.joint_type, T::Prismatic)
                    && !(limits.lower.abs() <= crate::limits::MAX_LENGTH
                        && limits.upper.abs() <= crate::limits::MAX_LENGTH)
                {
                    return Err(self.err(
                        el,
                        format!(
                            "prismatic limits [{}, {}] reach beyond {} m, outside what ftarm handles",
                            limits.lower,
                            limits.upper,
                            crate::limits::MAX_LENGTH
                        ),
                    ));
                }
                let id = self.model.parents.len();
                self.model.joint_names.push(uj.name.clone());
                self.model.parents.push(joint);
                self.model.kinds.push(kind);
                self.model.placements.push(origin);
                self.model.inertias.push(Inertia::zero());
                self.model.limits.push(limits);
                self.model.joint_dynamics.push(dynamics);
                self.model.frames.push(Frame {
                    name: uj.name.clone(),
                    parent_joint: id,
                    placement: Se3::identity(),
                    kind: FrameKind::Joint,
                });
                Ok((id, Se3::identity()))
            }
            ref other => {
                let msg = format!("type {other:?} is not supported");
                Err(self.err(el, msg + " (revolute, continuous, prismatic and fixed are)"))
            }
        }
    }

    fn limits(&self, uj: &urdf_rs::Joint, el: &str) -> Result<JointLimits> {
        let l = &uj.limit;
        let (lower, upper) = if matches!(uj.joint_type, urdf_rs::JointType::Continuous) {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (l.lower, l.upper)
        };
        if lower.is_nan() || upper.is_nan() || lower > upper {
            return Err(self.err(
                el.to_string(),
                format!("limit lower={lower} upper={upper} is not an interval"),
            ));
        }
        if l.velocity.is_nan() || l.effort.is_nan() || l.velocity < 0.0 || l.effort < 0.0 {
            return Err(self.err(el.to_string(), "limit velocity and effort must be >= 0"));
        }
        let unbounded = |x: f64| if x > 0.0 { x } else { f64::INFINITY };
        Ok(JointLimits {
            lower,
            upper,
            velocity: unbounded(l.velocity),
            effort: unbounded(l.effort),
        })
    }

    fn link_inertia(&self, link: &urdf_rs::Link) -> Result<Inertia> {
        let el = format!("link '{}' inertial", link.name);
        let i = &link.inertial;
        let m = i.mass.value;
        let t = &i.inertia;
        let vals = [m, t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(self.err(el, "has a non-finite value"));
        }
        if m < 0.0 {
            return Err(self.err(el, format!("mass {m} is negative")));
        }
        let frame = self.pose(&el, &i.origin)?;
        let ic = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        let moments = principal_moments(&ic);
        // A rounding error's worth below zero is zero; anything more is not a body.
        let tolerance = 1e-12
            * moments
                .iter()
                .fold(0.0f64, |a, b| a.max(b.abs()))
                .max(1e-12);
        if moments.iter().any(|&p| p < -tolerance) {
            return Err(self.err(
                el,
                format!(
                    "the inertia matrix is not positive semi-definite: principal moments \
                     {:.6e}, {:.6e}, {:.6e} kg m^2 (a body's are all >= 0)",
                    moments[0], moments[1], moments[2]
                ),
            ));
        }
        Ok(Inertia::new(
            m,
            frame.translation,
            frame.rotation * ic * frame.rotation.transpose(),
        ))
    }

    fn shape(&self, link: &str, g: &urdf_rs::Geometry) -> Result<Shape> {
        let s = self.shape_unchecked(link, g)?;
        let el = format!("link '{link}' geometry");
        let within = |x: f64| crate::limits::length_in_range(x);
        let ok = match &s {
            Shape::Box { size } => size.iter().all(|&x| within(x)),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                within(*radius) && within(*length)
            }
            Shape::Sphere { radius } => within(*radius),
            Shape::Mesh { scale, .. } => scale.iter().all(|&x| within(x)),
        };
        if !ok {
            return Err(self.err(
                el,
                format!(
                    "{s:?}: sizes beyond {} m are outside what the collision code handles",
                    crate::limits::MAX_LENGTH
                ),
            ));
        }
        Ok(s)
    }

    fn shape_unchecked(&self, link: &str, g: &urdf_rs::Geometry) -> Result<Shape> {
        let el = format!("link '{link}' geometry");
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let s = match g {
            urdf_rs::Geometry::Box { size } => Shape::Box { size: size.0 },
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
                radius: *radius,
                length: *length,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.map(|s| s.0).unwrap_or([1.0; 3]);
                if !finite3(&scale) || scale.contains(&0.0) {
                    return Err(self.err(
                        el,
                        format!("mesh scale {scale:?} must be finite and non-zero"),
                    ));
                }
                Shape::Mesh {
                    path: self.resolver.resolve(link, filename)?,
                    scale,
                }
            }
        };
        let ok = match &s {
            Shape::Box { size } => size.iter().all(|&x| positive(x)),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                positive(*radius) && positive(*length)
            }
            Shape::Sphere { radius } => positive(*radius),
            Shape::Mesh { .. } => true,
        };
        if !ok {
            return Err(self.err(el, format!("{s:?}: sizes must be finite and positive")));
        }
        Ok(s)
    }

    /// A visual's colour: its material's own, else the robot-level material of that name; a
    /// colour outside [0, 1] or not finite is left out (drawn in the default colour).
    fn color(&self, material: Option<&urdf_rs::Material>) -> Option<[f64; 4]> {
        let m = material?;
        let c = match &m.color {
            Some(c) => Some(c.rgba.0),
            None => self
                .robot
                .materials
                .iter()
                .find(|r| r.name == m.name)
                .and_then(|r| r.color.as_ref().map(|c| c.rgba.0)),
        }?;
        c.iter()
            .all(|v| v.is_finite() && (0.0..=1.0).contains(v))
            .then_some(c)
    }

    fn add_geometry(&mut self, link: &urdf_rs::Link, joint: usize, placement: &Se3) -> Result<()> {
        for (k, v) in link.visual.iter().enumerate() {
            let el = format!("link '{}' visual {k}", link.name);
            let obj = GeometryObject {
                name: format!("{}_visual_{k}", link.name),
                link: link.name.clone(),
                parent_joint: joint,
                placement: placement.compose(&self.pose(&el, &v.origin)?),
                shape: self.shape(&link.name, &v.geometry)?,
                color: self.color(v.material.as_ref()),
            };
            self.model.visuals.push(obj);
        }
        for (k, c) in link.collision.iter().enumerate() {
            let el = format!("link '{}' collision {k}", link.name);
            let obj = GeometryObject {
                name: format!("{}_{k}", link.name),
                link: link.name.clone(),
                parent_joint: joint,
                placement: placement.compose(&self.pose(&el, &c.origin)?),
                shape: self.shape(&link.name, &c.geometry)?,
                color: None,
            };
            self.model.collisions.push(obj);
        }
        Ok(())
    }
}

/// The principal moments of a symmetric inertia matrix, in increasing order.
fn principal_moments(ic: &Matrix3<f64>) -> [f64; 3] {
    let e = ic.symmetric_eigenvalues();
    let mut m = [e[0], e[1], e[2]];
    m.sort_by(f64::total_cmp);
    m
}

/// A warning naming the link when its principal moments break the triangle inequality
/// (the largest exceeds the sum of the other two): no rigid body has such an inertia, though
/// some published URDFs do (example-robot-data's UR5 wrists); their dynamics still run.
fn triangle_inequality_warning(link: &urdf_rs::Link) -> Option<String> {
    let t = &link.inertial.inertia;
    let ic = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let [a, b, c] = principal_moments(&ic);
    let excess = c - (a + b);
    (excess > 1e-9 * (a + b + c).max(1e-300)).then(|| {
        format!(
            "link '{}': the principal moments of inertia {a:.6e}, {b:.6e}, {c:.6e} kg m^2 break \
             the triangle inequality (the largest exceeds the sum of the other two): no rigid \
             body has this inertia",
            link.name
        )
    })
}
