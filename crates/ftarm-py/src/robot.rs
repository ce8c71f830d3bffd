//! `ftarm.Robot`: the model and a workspace behind a thin, validating Python surface.

use crate::arrays::{
    States, common_rows, finite_vector, first_non_finite, new_array, read_exact, read_states,
    shape_of, write_into,
};
use crate::errors::{input_error, numerical_error, to_py};
use ftarm_model::batch::for_each_row;
use ftarm_model::geometry::{GeometryObject, Shape};
use ftarm_model::spatial::Se3;
use ftarm_model::{self as fm, Data, Model, ReferenceFrame};
use nalgebra::{DMatrix, Matrix3, Matrix4};
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

/// A robot arm: an immutable kinematic and inertial model (from a URDF or built in) with the
/// kinematics and dynamics algorithms. Joint-space arrays are float64 of shape (dof,), or
/// (N, dof) for a batch evaluated in parallel without the GIL.
#[pyclass(module = "ftarm._core", frozen)]
pub struct Robot {
    pub model: Arc<Model>,
    data: Mutex<Data>,
    default_frame: usize,
    /// (name, frame id) pairs, looked up linearly: faster than hashing for a few dozen names.
    frame_ids: Vec<(String, usize)>,
}

fn copy_matrix(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.ncols();
    for r in 0..m.nrows() {
        for c in 0..n {
            out[r * n + c] = m[(r, c)];
        }
    }
}

fn copy_pose(x: &Se3, out: &mut [f64]) {
    let h = x.to_homogeneous();
    for r in 0..4 {
        for c in 0..4 {
            out[4 * r + c] = h[(r, c)];
        }
    }
}

fn copy_jacobian(jac: &[f64], dof: usize, out: &mut [f64]) {
    for c in 0..dof {
        for r in 0..6 {
            out[r * dof + c] = jac[6 * c + r];
        }
    }
}

fn parse_reference(reference: &str) -> PyResult<ReferenceFrame> {
    match reference {
        "world_aligned" | "local_world_aligned" => Ok(ReferenceFrame::LocalWorldAligned),
        "local" => Ok(ReferenceFrame::Local),
        "world" => Ok(ReferenceFrame::World),
        other => Err(input_error(format!(
            "reference: '{other}' is not one of 'world_aligned', 'local', 'world'"
        ))),
    }
}

/// The most damped least-squares iterations one `ik` call may take, over all its attempts.
const MAX_IK_ITERATIONS: f64 = 2e6;

/// A pose as a rigid transform: (4, 4) homogeneous, rotation orthonormal to 1e-6.
pub fn read_pose(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Se3> {
    let v = read_exact(obj, arg, &[4, 4])?;
    let h = Matrix4::from_row_slice(&v);
    let x = Se3::from_homogeneous(&h);
    let r: Matrix3<f64> = x.rotation;
    let err = (r.transpose() * r - Matrix3::identity()).amax();
    if err > 1e-6 || r.determinant() < 0.0 {
        return Err(input_error(format!(
            "{arg}: the rotation block is not a rotation (|R^T R - I| = {err:.2e})"
        )));
    }
    let bottom = [h[(3, 0)], h[(3, 1)], h[(3, 2)], h[(3, 3)]];
    if bottom != [0.0, 0.0, 0.0, 1.0] {
        return Err(input_error(format!(
            "{arg}: the last row must be [0, 0, 0, 1], got {bottom:?}"
        )));
    }
    Ok(x)
}

impl Robot {
    pub fn new(model: Model) -> Self {
        let default_frame = model.default_frame();
        let data = Mutex::new(Data::new(&model));
        let mut frame_ids: Vec<(String, usize)> = Vec::new();
        for f in &model.frames {
            if !frame_ids.iter().any(|(n, _)| *n == f.name) {
                let id = model.frame_id(&f.name).expect("a frame of the model");
                frame_ids.push((f.name.clone(), id));
            }
        }
        Self {
            model: Arc::new(model),
            data,
            default_frame,
            frame_ids,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Data> {
        self.data.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn frame(&self, frame: Option<&str>) -> PyResult<usize> {
        match frame {
            None => Ok(self.default_frame),
            // the default frame (tool0 on most arms) is by far the most asked for
            Some(name) if name == self.model.frames[self.default_frame].name => {
                Ok(self.default_frame)
            }
            Some(name) => self
                .frame_ids
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, id)| *id)
                .ok_or_else(|| {
                    let names: Vec<&str> =
                        self.model.frames.iter().map(|f| f.name.as_str()).collect();
                    input_error(format!(
                        "frame: unknown frame '{name}' (frames: {})",
                        names.join(", ")
                    ))
                }),
        }
    }

    fn states<'py>(&self, obj: &Bound<'py, PyAny>, arg: &str) -> PyResult<States<'py>> {
        read_states(obj, arg, self.model.dof())
    }

    /// Evaluate `f` on one state or on every row of a batch (rayon, GIL released). The
    /// output has `shape` per state, with a leading N for a batch; it is written into `out`
    /// when the caller gives one (float64, C-contiguous, writeable, of that shape).
    fn eval<'py, const K: usize, F>(
        &self,
        py: Python<'py>,
        inputs: [(&str, &States<'py>); K],
        shape: &[usize],
        out: Option<&Bound<'py, PyAny>>,
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, [&[f64]; K], &mut [f64]) + Sync,
    {
        let dof = self.model.dof();
        let rows = common_rows(&inputs)?;
        let model = &*self.model;
        match rows {
            None => {
                let args: [&[f64]; K] = std::array::from_fn(|i| inputs[i].1.data());
                let mut data = self.lock();
                let mut finite = true;
                let mut run = |o: &mut [f64]| {
                    f(model, &mut data, args, o);
                    finite = o.iter().all(|x| x.is_finite());
                };
                let result = match out {
                    // Into a scratch buffer first: a caller's `out` is left as it was when the
                    // result is not finite.
                    Some(o) => {
                        let mut scratch: smallvec::SmallVec<[f64; 64]> =
                            smallvec::smallvec![0.0; shape.iter().product()];
                        run(&mut scratch);
                        if !finite {
                            return Err(not_finite(None));
                        }
                        write_into(o, shape, |dst| dst.copy_from_slice(&scratch))?;
                        o.clone()
                    }
                    None => new_array(py, shape, run),
                };
                if !finite {
                    return Err(not_finite(None));
                }
                Ok(result)
            }
            Some(n) => {
                let stride: usize = shape.iter().product();
                ftarm_model::limits::check_samples(n as f64, 8 * stride.max(1)).map_err(|e| {
                    input_error(format!("{}: the results of {n} rows {e}", inputs[0].0))
                })?;
                let mut full = vec![n];
                full.extend_from_slice(shape);
                // A fresh array that no Python code can see yet: filled without the GIL.
                let result = numpy::PyArrayDyn::<f64>::zeros(py, full.as_slice(), false);
                {
                    // SAFETY: `result` is new, contiguous and referenced only here.
                    let dst = unsafe { result.as_slice_mut() }.expect("a new array is contiguous");
                    // Read in place without the GIL: a caller must not write to an input array
                    // from another thread during the call (as with numpy's own functions).
                    let values: [&[f64]; K] = std::array::from_fn(|i| inputs[i].1.data());
                    py.detach(|| {
                        for_each_row(model, n, stride, dst, |data, k, row| {
                            let args: [&[f64]; K] =
                                std::array::from_fn(|i| &values[i][k * dof..(k + 1) * dof]);
                            f(model, data, args, row)
                        })
                    });
                    if let Some(i) = first_non_finite(dst) {
                        return Err(not_finite(Some(i / stride.max(1))));
                    }
                }
                match out {
                    Some(o) => {
                        // SAFETY: as above, `result` is still private to this call.
                        let src = unsafe { result.as_slice() }.expect("contiguous");
                        write_into(o, &full, |dst| dst.copy_from_slice(src))?;
                        Ok(o.clone())
                    }
                    None => Ok(result.into_any()),
                }
            }
        }
    }
}

/// The loader's warnings as `ftarm.UrdfWarning`s.
fn warn_all(py: Python<'_>, model: &Model) -> PyResult<()> {
    if model.warnings.is_empty() {
        return Ok(());
    }
    let category = py.import("ftarm.errors")?.getattr("UrdfWarning")?;
    for w in &model.warnings {
        let text = std::ffi::CString::new(w.as_str()).unwrap_or_default();
        PyErr::warn(py, &category, &text, 1)?;
    }
    Ok(())
}

fn not_finite(row: Option<usize>) -> PyErr {
    let at = row.map_or(String::new(), |r| format!(" at row {r}"));
    numerical_error(format!(
        "the result is not finite{at}: the mass matrix is singular (a joint that moves no \
         inertia) or the inputs overflow"
    ))
}

fn geometry_dict<'py>(
    py: Python<'py>,
    model: &Model,
    g: &GeometryObject,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &g.name)?;
    d.set_item("link", &g.link)?;
    d.set_item("parent_joint", &model.joint_names[g.parent_joint])?;
    d.set_item("color", g.color.map(|c| c.to_vec()))?;
    d.set_item(
        "placement",
        new_array(py, &[4, 4], |o| copy_pose(&g.placement, o)),
    )?;
    match &g.shape {
        Shape::Box { size } => {
            d.set_item("type", "box")?;
            d.set_item("size", size.to_vec())?;
        }
        Shape::Cylinder { radius, length } => {
            d.set_item("type", "cylinder")?;
            d.set_item("radius", radius)?;
            d.set_item("length", length)?;
        }
        Shape::Capsule { radius, length } => {
            d.set_item("type", "capsule")?;
            d.set_item("radius", radius)?;
            d.set_item("length", length)?;
        }
        Shape::Sphere { radius } => {
            d.set_item("type", "sphere")?;
            d.set_item("radius", radius)?;
        }
        Shape::Mesh { path, scale } => {
            d.set_item("type", "mesh")?;
            d.set_item("path", path.display().to_string())?;
            d.set_item("scale", scale.to_vec())?;
        }
    }
    Ok(d)
}

#[pymethods]
impl Robot {
    /// Load a URDF file. `package_dirs` are folders holding ROS packages, against which
    /// `package://NAME/...` mesh paths are resolved; relative paths resolve against the URDF's
    /// folder.
    #[staticmethod]
    #[pyo3(signature = (path, package_dirs = None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        package_dirs: Option<Vec<PathBuf>>,
    ) -> PyResult<Self> {
        let dirs = package_dirs.unwrap_or_default();
        let model = py
            .detach(|| fm::model_from_urdf_file(&path, &dirs))
            .map_err(to_py)?;
        warn_all(py, &model)?;
        Ok(Self::new(model))
    }

    /// Load a URDF from its XML text.
    #[staticmethod]
    #[pyo3(signature = (xml, package_dirs = None, base_dir = None))]
    fn from_urdf_string(
        py: Python<'_>,
        xml: &str,
        package_dirs: Option<Vec<PathBuf>>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let resolver = fm::MeshResolver {
            package_dirs: package_dirs.unwrap_or_default(),
            base_dir,
        };
        let model = fm::model_from_urdf_str(xml, "<string>", &resolver).map_err(to_py)?;
        warn_all(py, &model)?;
        Ok(Self::new(model))
    }

    /// A robot shipped with ftarm: `"ur5"` (UR5 kinematics and inertias, capsule geometry).
    #[staticmethod]
    #[pyo3(signature = (name = "ur5"))]
    fn builtin(name: &str) -> PyResult<Self> {
        fm::builtin(name).map(Self::new).map_err(to_py)
    }

    /// A copy with the named joints locked at their values in `q_ref` (a joint that seized):
    /// their bodies merge into the moving parent; frames and geometry are kept.
    fn reduced(&self, locked: Vec<String>, q_ref: &Bound<'_, PyAny>) -> PyResult<Self> {
        let q = read_exact(q_ref, "q_ref", &[self.model.dof()])?;
        let names: Vec<&str> = locked.iter().map(String::as_str).collect();
        self.model
            .reduced_by_name(&names, &q)
            .map(Self::new)
            .map_err(to_py)
    }

    /// A copy with another gravity vector (m/s^2, base frame).
    fn with_gravity(&self, gravity: &Bound<'_, PyAny>) -> PyResult<Self> {
        let g = read_exact(gravity, "gravity", &[3])?;
        let mut m = (*self.model).clone();
        m.gravity = nalgebra::Vector3::new(g[0], g[1], g[2]);
        Ok(Self::new(m))
    }

    #[getter]
    fn name(&self) -> &str {
        &self.model.name
    }

    /// Degrees of freedom (the length of q, qd, qdd and tau).
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Names of the moving joints, in the order of q.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joint_names[1..].to_vec()
    }

    /// Names of every frame (links, joints, fixed joints, added frames).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames.iter().map(|f| f.name.clone()).collect()
    }

    /// The frame used when none is named: `tool0` if present, else the last frame of the
    /// last joint.
    #[getter]
    fn default_frame(&self) -> String {
        self.model.frames[self.default_frame].name.clone()
    }

    /// Joint limits: a dict of (dof,) arrays `lower`, `upper` (rad or m; infinite for
    /// continuous joints), `velocity` (rad/s or m/s) and `effort` (N m or N).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let l = &self.model.limits[1..];
        let n = l.len();
        d.set_item(
            "lower",
            new_array(py, &[n], |o| {
                o.iter_mut().zip(l).for_each(|(x, l)| *x = l.lower)
            }),
        )?;
        d.set_item(
            "upper",
            new_array(py, &[n], |o| {
                o.iter_mut().zip(l).for_each(|(x, l)| *x = l.upper)
            }),
        )?;
        d.set_item(
            "velocity",
            new_array(py, &[n], |o| {
                o.iter_mut().zip(l).for_each(|(x, l)| *x = l.velocity)
            }),
        )?;
        d.set_item(
            "effort",
            new_array(py, &[n], |o| {
                o.iter_mut().zip(l).for_each(|(x, l)| *x = l.effort)
            }),
        )?;
        Ok(d)
    }

    /// Gravity vector in the base frame (m/s^2).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let g = self.model.gravity;
        new_array(py, &[3], |o| o.copy_from_slice(g.as_slice()))
    }

    /// Total mass of the moving bodies (kg).
    #[getter]
    fn mass(&self) -> f64 {
        // + 0.0: the empty sum (a robot without moving joints) is -0.0
        self.model.inertias[1..].iter().map(|y| y.mass).sum::<f64>() + 0.0
    }

    /// Collision (`kind="collision"`) or visual (`kind="visual"`) geometry: a list of dicts
    /// with name, link, parent_joint, placement (4x4 in the parent joint frame), color (the
    /// URDF material's rgba, or None), type and sizes.
    #[pyo3(signature = (kind = "collision"))]
    fn geometries<'py>(&self, py: Python<'py>, kind: &str) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let list = match kind {
            "collision" => &self.model.collisions,
            "visual" => &self.model.visuals,
            other => {
                return Err(input_error(format!(
                    "kind: '{other}' is not 'collision' or 'visual'"
                )));
            }
        };
        list.iter()
            .map(|g| geometry_dict(py, &self.model, g))
            .collect()
    }

    /// Pose (4, 4) of `frame` in the base frame at q; (N, 4, 4) for a batch.
    #[pyo3(signature = (q, frame = None, out = None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fid = self.frame(frame)?;
        // One state in a float64 array and no `out`: the pose without the general reader's
        // batch and output handling (FK is called often enough for that to show).
        if out.is_none()
            && let Some(qv) = finite_vector(q, self.model.dof())
        {
            let x = fm::frame_forward_kinematics(&self.model, &mut self.lock(), &qv, fid);
            if !(x.rotation.iter().all(|v| v.is_finite())
                && x.translation.iter().all(|v| v.is_finite()))
            {
                return Err(not_finite(None));
            }
            return Ok(new_array(py, &[4, 4], |o| copy_pose(&x, o)));
        }
        let q = self.states(q, "q")?;
        self.eval(py, [("q", &q)], &[4, 4], out, |m, d, [q], out| {
            copy_pose(&fm::frame_forward_kinematics(m, d, q, fid), out)
        })
    }

    /// Poses (G, 4, 4) in the base frame of every visual (`kind="visual"`) or collision shape
    /// at q, in the order of `geometries(kind)`; (N, G, 4, 4) for a batch (N, dof).
    #[pyo3(signature = (q, kind = "visual", out = None))]
    fn geometry_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        kind: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let visual = match kind {
            "visual" => true,
            "collision" => false,
            other => {
                return Err(input_error(format!(
                    "kind: '{other}' is not 'collision' or 'visual'"
                )));
            }
        };
        let count = if visual {
            self.model.visuals.len()
        } else {
            self.model.collisions.len()
        };
        let q = self.states(q, "q")?;
        self.eval(py, [("q", &q)], &[count, 4, 4], out, |m, d, [q], out| {
            fm::forward_kinematics(m, d, q);
            let list = if visual { &m.visuals } else { &m.collisions };
            for (k, g) in list.iter().enumerate() {
                copy_pose(
                    &fm::geometry_placement(d, g),
                    &mut out[16 * k..16 * (k + 1)],
                );
            }
        })
    }

    /// Poses of every link at q (one state): a dict link name -> (4, 4).
    fn link_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = read_exact(q, "q", &[self.model.dof()])?;
        let mut data = self.lock();
        fm::forward_kinematics(&self.model, &mut data, &q);
        let d = PyDict::new(py);
        for (k, f) in self.model.frames.iter().enumerate() {
            if f.kind == fm::FrameKind::Body {
                let x = fm::frame_placement(&self.model, &data, k);
                d.set_item(&f.name, new_array(py, &[4, 4], |o| copy_pose(&x, o)))?;
            }
        }
        Ok(d)
    }

    /// Geometric Jacobian (6, dof) of `frame`, rows linear then angular. `reference`:
    /// "world_aligned" (origin velocity and angular velocity in base axes, the default),
    /// "local" (the same in the frame's axes) or "world" (spatial twist at the base origin).
    #[pyo3(signature = (q, frame = None, reference = "world_aligned", out = None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        reference: &str,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fid = self.frame(frame)?;
        let rf = parse_reference(reference)?;
        let q = self.states(q, "q")?;
        let dof = self.model.dof();
        self.eval(py, [("q", &q)], &[6, dof], out, |m, d, [q], out| {
            let mut jac = [0.0; 6 * 64];
            if dof <= 64 {
                fm::frame_jacobian(m, d, q, fid, rf, &mut jac[..6 * dof]);
                copy_jacobian(&jac[..6 * dof], dof, out);
            } else {
                let mut jac = vec![0.0; 6 * dof];
                fm::frame_jacobian(m, d, q, fid, rf, &mut jac);
                copy_jacobian(&jac, dof, out);
            }
        })
    }

    /// Yoshikawa manipulability sqrt(det(J J^T)) of `frame` (position rows only if
    /// `position_only`); a float, or (N,) for a batch.
    #[pyo3(signature = (q, frame = None, position_only = false))]
    fn manipulability<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
        position_only: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fid = self.frame(frame)?;
        let q = self.states(q, "q")?;
        let dof = self.model.dof();
        let single = q.rows.is_none();
        let r = self.eval(py, [("q", &q)], &[1], None, |m, d, [q], out| {
            let mut jac = vec![0.0; 6 * dof];
            out[0] = fm::manipulability(m, d, q, fid, position_only, &mut jac);
        })?;
        if single {
            r.get_item(0)
        } else {
            r.call_method1("reshape", (-1,))
        }
    }

    /// Inverse kinematics by damped least squares within the joint limits: `pose` is a (4, 4)
    /// target for `frame`, or a (3,) position with `position_only=True`. `free_axis`: a (3,)
    /// axis of the frame about which rotation is left free (the orientation task is to point
    /// that axis where the target's points, as for an axially symmetric tool; the rotation
    /// error is then the angle between the axes). Starts from `q0` (default: mid-range),
    /// then up to `restarts` seeded random starts. Returns an IkResult.
    #[pyo3(signature = (pose, q0 = None, frame = None, seed = 0, position_only = false, restarts = 20,
                        max_iterations = 200, tolerance = 1e-6, damping = 1e-6, free_axis = None))]
    #[allow(clippy::too_many_arguments)]
    fn ik(
        &self,
        py: Python<'_>,
        pose: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        frame: Option<&str>,
        seed: i128,
        position_only: bool,
        restarts: i128,
        max_iterations: i128,
        tolerance: f64,
        damping: f64,
        free_axis: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::ik::IkResult> {
        let free_axis = match free_axis {
            Some(a) => {
                let a = crate::arrays::read_tuple::<3>(a, "free_axis")?;
                let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                if !(n.is_finite() && n > 1e-9) {
                    return Err(input_error("free_axis: must be a non-zero finite axis"));
                }
                if position_only {
                    return Err(input_error(
                        "free_axis: position_only leaves all rotation free already",
                    ));
                }
                Some([a[0] / n, a[1] / n, a[2] / n])
            }
            None => None,
        };
        let seed = crate::whole::seed(seed, "seed")?;
        let restarts = crate::whole::count(restarts, "restarts")?;
        let max_iterations = crate::whole::count(max_iterations, "max_iterations")?;
        let fid = self.frame(frame)?;
        let dof = self.model.dof();
        let target = if position_only && shape_of(pose, "pose")? == [3] {
            let p = read_exact(pose, "pose", &[3])?;
            Se3::new(
                Matrix3::identity(),
                nalgebra::Vector3::new(p[0], p[1], p[2]),
            )
        } else {
            read_pose(pose, "pose")?
        };
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(input_error(format!(
                "tolerance: must be positive, got {tolerance}"
            )));
        }
        if !(damping >= 0.0 && damping.is_finite()) {
            return Err(input_error(format!("damping: must be >= 0, got {damping}")));
        }
        // bounded so that a typo cannot turn one call into an hours-long hang
        if max_iterations == 0 || max_iterations > 100_000 {
            return Err(input_error(format!(
                "max_iterations: must be in 1..=100000, got {max_iterations}"
            )));
        }
        if restarts > 10_000 {
            return Err(input_error(format!(
                "restarts: must be at most 10000, got {restarts}"
            )));
        }
        let total = (restarts as f64 + 1.0) * max_iterations as f64;
        if total > MAX_IK_ITERATIONS {
            return Err(input_error(format!(
                "max_iterations: (restarts + 1) x max_iterations = {total:.0} iterations, more \
                 than the {MAX_IK_ITERATIONS:.0} one call may take (about a second)"
            )));
        }
        let q0 = match q0 {
            Some(q) => read_exact(q, "q0", &[dof])?,
            None => self.model.limits[1..]
                .iter()
                .map(|l| {
                    if l.lower.is_finite() && l.upper.is_finite() {
                        0.5 * (l.lower + l.upper)
                    } else {
                        0.0
                    }
                })
                .collect(),
        };
        let opts = fm::IkOptions {
            position_only,
            free_axis,
            max_iterations,
            position_tolerance: tolerance,
            rotation_tolerance: tolerance,
            damping,
            restarts,
            seed,
            ..fm::IkOptions::default()
        };
        let model = &*self.model;
        let res = py.detach(|| {
            let mut data = Data::new(model);
            fm::ik(model, &mut data, &target, fid, &q0, &opts)
        });
        Ok(crate::ik::IkResult::from(res))
    }

    /// Inverse dynamics (RNEA): tau = M(q) qdd + C(q, qd) qd + G(q).
    #[pyo3(signature = (q, qd, qdd, out = None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, qd, qdd) = (
            self.states(q, "q")?,
            self.states(qd, "qd")?,
            self.states(qdd, "qdd")?,
        );
        let dof = self.model.dof();
        self.eval(
            py,
            [("q", &q), ("qd", &qd), ("qdd", &qdd)],
            &[dof],
            out,
            |m, d, [q, qd, qdd], out| out.copy_from_slice(fm::rnea(m, d, q, qd, qdd)),
        )
    }

    /// Nonlinear effects C(q, qd) qd + G(q).
    #[pyo3(signature = (q, qd, out = None))]
    fn nle<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, qd) = (self.states(q, "q")?, self.states(qd, "qd")?);
        let dof = self.model.dof();
        self.eval(
            py,
            [("q", &q), ("qd", &qd)],
            &[dof],
            out,
            |m, d, [q, qd], out| out.copy_from_slice(fm::nonlinear_effects(m, d, q, qd)),
        )
    }

    /// Joint-space mass matrix M(q) (CRBA), (dof, dof).
    #[pyo3(signature = (q, out = None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = self.states(q, "q")?;
        let dof = self.model.dof();
        self.eval(py, [("q", &q)], &[dof, dof], out, |m, d, [q], out| {
            copy_matrix(fm::crba(m, d, q), out)
        })
    }

    /// M(q)^-1, (dof, dof).
    #[pyo3(signature = (q, out = None))]
    fn mass_matrix_inverse<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = self.states(q, "q")?;
        let dof = self.model.dof();
        self.eval(py, [("q", &q)], &[dof, dof], out, |m, d, [q], out| {
            copy_matrix(fm::minverse(m, d, q), out)
        })
    }

    /// Coriolis matrix C(q, qd), (dof, dof), with dM/dt - 2C skew-symmetric (Pinocchio's).
    #[pyo3(signature = (q, qd, out = None))]
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, qd) = (self.states(q, "q")?, self.states(qd, "qd")?);
        let dof = self.model.dof();
        self.eval(
            py,
            [("q", &q), ("qd", &qd)],
            &[dof, dof],
            out,
            |m, d, [q, qd], out| copy_matrix(fm::coriolis_matrix(m, d, q, qd), out),
        )
    }

    /// Generalised gravity G(q).
    #[pyo3(signature = (q, out = None))]
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = self.states(q, "q")?;
        let dof = self.model.dof();
        self.eval(py, [("q", &q)], &[dof], out, |m, d, [q], out| {
            out.copy_from_slice(fm::gravity(m, d, q))
        })
    }

    /// Forward dynamics (ABA): qdd = M(q)^-1 (tau - C(q, qd) qd - G(q)).
    #[pyo3(signature = (q, qd, tau, out = None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        out: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, qd, tau) = (
            self.states(q, "q")?,
            self.states(qd, "qd")?,
            self.states(tau, "tau")?,
        );
        let dof = self.model.dof();
        self.eval(
            py,
            [("q", &q), ("qd", &qd), ("tau", &tau)],
            &[dof],
            out,
            |m, d, [q, qd, tau], out| out.copy_from_slice(fm::aba(m, d, q, qd, tau)),
        )
    }

    /// Kinetic plus potential energy (J) at (q, qd); a float, or (N,) for a batch.
    fn energy<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (q, qd) = (self.states(q, "q")?, self.states(qd, "qd")?);
        let single = q.rows.is_none();
        let r = self.eval(
            py,
            [("q", &q), ("qd", &qd)],
            &[1],
            None,
            |m, d, [q, qd], out| {
                out[0] = fm::kinetic_energy(m, d, q, qd) + fm::potential_energy(m, d, q)
            },
        )?;
        if single {
            r.get_item(0)
        } else {
            r.call_method1("reshape", (-1,))
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name='{}', dof={}, frames={})",
            self.model.name,
            self.model.dof(),
            self.model.frames.len()
        )
    }
}
