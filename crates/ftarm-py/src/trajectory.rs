//! `SmoothedPath` and `Trajectory`: what `PlanResult.smooth()` and `.retime()` return.

use crate::arrays::read_optional;
use crate::errors::{input_error, plan_to_py, to_py};
use ftarm_model::{Data, Model, frame_forward_kinematics};
use ftarm_plan::{RetimeOptions, SmoothPath};
use ftarm_system::scenario::RetimingSpec;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// Rows as an (N, width) array ((0, width) when there are none).
pub fn rows<'py>(
    py: Python<'py>,
    v: &[Vec<f64>],
    width: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if v.is_empty() {
        return Ok(PyArray2::zeros(py, [0, width], false));
    }
    Ok(PyArray2::from_vec2(py, v)?)
}

/// The arguments of `retime`: a `RetimingOptions` (or a dict with its keys) or the keywords.
pub struct RetimeArgs<'a, 'py> {
    pub velocity_limits: Option<&'a Bound<'py, PyAny>>,
    pub acceleration_limits: Option<&'a Bound<'py, PyAny>>,
    pub velocity_scale: Option<f64>,
    pub dt: Option<f64>,
    pub options: Option<&'a Bound<'py, PyAny>>,
}

/// Joint limits for retiming: the URDF's velocity limits (times `velocity_scale`) unless given;
/// acceleration limits as given, or twice the velocity limits per second.
pub fn retime_options(model: &Model, args: RetimeArgs<'_, '_>) -> PyResult<RetimeOptions> {
    let dof = model.dof();
    let spec: RetimingSpec = match args.options {
        Some(v) => {
            crate::options::refuse_keywords(
                &[
                    ("velocity_limits", args.velocity_limits.is_some()),
                    ("acceleration_limits", args.acceleration_limits.is_some()),
                    ("velocity_scale", args.velocity_scale.is_some()),
                    ("dt", args.dt.is_some()),
                ],
                "options",
                "ftarm.RetimingOptions(velocity_scale=0.5)",
            )?;
            crate::options::section_from_py(v, "options", "retime", "retiming")?
        }
        None => {
            let d = RetimingSpec::default();
            RetimingSpec {
                velocity_scale: args.velocity_scale.unwrap_or(d.velocity_scale),
                dt: args.dt.unwrap_or(d.dt),
                velocity_limits: read_optional(args.velocity_limits, "velocity_limits", dof)?,
                acceleration_limits: read_optional(
                    args.acceleration_limits,
                    "acceleration_limits",
                    dof,
                )?,
            }
        }
    };
    for (name, given) in [
        ("velocity_limits", &spec.velocity_limits),
        ("acceleration_limits", &spec.acceleration_limits),
    ] {
        if let Some(v) = given {
            model.check_vector(name, v).map_err(to_py)?;
        }
    }
    let velocity_scale = spec.velocity_scale;
    if !(velocity_scale.is_finite() && velocity_scale > 0.0 && velocity_scale <= 1.0) {
        return Err(input_error(format!(
            "velocity_scale: must be in (0, 1], got {velocity_scale}"
        )));
    }
    let urdf: Vec<f64> = model.limits.iter().skip(1).map(|l| l.velocity).collect();
    if spec.velocity_limits.is_none() {
        if let Some(j) = urdf.iter().position(|v| !v.is_finite()) {
            return Err(input_error(format!(
                "velocity_limits: joint '{}' has no velocity limit in its URDF (velocity 0 or no \
                 <limit>); give velocity_limits",
                model.joint_names[j + 1]
            )));
        }
    }
    let v = spec.velocity_limits.unwrap_or(urdf);
    let a = spec
        .acceleration_limits
        .unwrap_or_else(|| v.iter().map(|x| 2.0 * x).collect());
    Ok(RetimeOptions {
        velocity_limits: v.iter().map(|x| x * velocity_scale).collect(),
        acceleration_limits: a,
        dt: spec.dt,
        ds: 0.002,
    })
}

/// A path smoothed with certified Bezier corner blends (Eqs. 2-4).
#[pyclass(module = "ftarm._core", frozen)]
pub struct SmoothedPath {
    pub path: SmoothPath,
    pub model: Arc<Model>,
    /// Smoothed in the workspace: the tool path's corners blended and kept sharp.
    pub tool_corners: Option<(usize, usize)>,
}

impl SmoothedPath {
    /// The configurations of `sample(step)` (the error names `step`).
    fn configurations(&self, step: f64) -> PyResult<Vec<Vec<f64>>> {
        let samples = self.path.sample(step, "step").map_err(plan_to_py)?;
        Ok(samples.into_iter().map(|p| p.q).collect())
    }
}

#[pymethods]
impl SmoothedPath {
    /// Samples at most `step` rad apart in joint-space arc length: (N, dof).
    #[pyo3(signature = (step = 0.01))]
    fn sample<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.configurations(step)?;
        rows(py, &q, self.model.dof())
    }

    /// The tool point along `sample(step)`: (N, 3).
    #[pyo3(signature = (step = 0.01))]
    fn tool_path<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut data = Data::new(&self.model);
        let tool = self.model.default_frame();
        let pts: Vec<Vec<f64>> = self
            .configurations(step)?
            .iter()
            .map(|q| {
                frame_forward_kinematics(&self.model, &mut data, q, tool)
                    .translation
                    .iter()
                    .copied()
                    .collect()
            })
            .collect();
        rows(py, &pts, 3)
    }

    /// length (rad), max_curvature (joint space, Eq. 4 generalised; inf when a corner had
    /// to be kept), pieces, blends, corners_kept; smoothed in the workspace, also tool_blends
    /// and tool_corners_kept (the tool path's corners).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let blends = self
            .path
            .pieces
            .iter()
            .filter(|p| matches!(p, ftarm_plan::smoothing::Piece::Blend(_)))
            .count();
        d.set_item("length", self.path.length())?;
        d.set_item("max_curvature", self.path.max_curvature())?;
        d.set_item("pieces", self.path.pieces.len())?;
        d.set_item("blends", blends)?;
        d.set_item("corners_kept", self.path.corners_kept)?;
        if let Some((blended, kept)) = self.tool_corners {
            d.set_item("tool_blends", blended)?;
            d.set_item("tool_corners_kept", kept)?;
        }
        Ok(d)
    }

    /// Table 1's metrics (see `PlanResult.metrics`) along `sample(step)`.
    #[pyo3(signature = (world, scene, step = 0.01, attenuation = 0.0))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        world: &crate::collision::CollisionWorld,
        scene: &crate::scene::Scene,
        step: f64,
        attenuation: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let w = world.world.clone();
        w.check_model(&self.model, "world").map_err(plan_to_py)?;
        w.check_scene(&scene.inner.obstacles, "scene")
            .map_err(plan_to_py)?;
        let dense = self.configurations(step)?;
        let m = py
            .detach(|| {
                ftarm_plan::planners::metrics::path_metrics(&w, &scene.inner, &dense, attenuation)
            })
            .map_err(plan_to_py)?;
        crate::plan::metrics_dict(py, &m)
    }

    /// Time-parameterise within joint limits (see `Trajectory`), sampled every `dt` s.
    /// `options`: a `RetimingOptions` (or a dict with its keys), or the keywords, the rest its
    /// defaults.
    #[pyo3(signature = (velocity_limits = None, acceleration_limits = None, velocity_scale = None, dt = None, options = None))]
    fn retime(
        &self,
        py: Python<'_>,
        velocity_limits: Option<&Bound<'_, PyAny>>,
        acceleration_limits: Option<&Bound<'_, PyAny>>,
        velocity_scale: Option<f64>,
        dt: Option<f64>,
        options: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Trajectory> {
        let o = retime_options(
            &self.model,
            RetimeArgs {
                velocity_limits,
                acceleration_limits,
                velocity_scale,
                dt,
                options,
            },
        )?;
        let t = py
            .detach(|| ftarm_plan::retime(&self.path, &o))
            .map_err(plan_to_py)?;
        Ok(Trajectory {
            inner: t,
            dof: self.model.dof(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "SmoothedPath({} pieces, {:.3} rad, {} corners kept)",
            self.path.pieces.len(),
            self.path.length(),
            self.path.corners_kept
        )
    }
}

/// A trajectory sampled at the control rate: `t` (N,), `q`, `qd`, `qdd` (N, dof), within the
/// velocity and acceleration limits it was made for; at rest at both ends.
#[pyclass(module = "ftarm._core", frozen)]
pub struct Trajectory {
    pub inner: ftarm_plan::Trajectory,
    pub dof: usize,
}

#[pymethods]
impl Trajectory {
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.t)
    }
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.q, self.dof)
    }
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.qd, self.dof)
    }
    #[getter]
    fn qdd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        rows(py, &self.inner.qdd, self.dof)
    }
    /// Total time (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }
    /// The dose (Sv) the tool point accumulates along the trajectory from `scene`'s sources
    /// and background: the trapezoidal integral over t of the dose rate (Sv/h) at the tool
    /// (`world`'s robot, its default frame); `attenuation`: the linear attenuation coefficient
    /// (1/m) of the obstacles without one of their own.
    #[pyo3(signature = (world, scene, attenuation = 0.0))]
    fn accumulated_dose(
        &self,
        py: Python<'_>,
        world: &crate::collision::CollisionWorld,
        scene: &crate::scene::Scene,
        attenuation: f64,
    ) -> PyResult<f64> {
        if world.world.dof() != self.dof {
            return Err(input_error(format!(
                "world: built for a robot with {} joints, the trajectory has {}",
                world.world.dof(),
                self.dof
            )));
        }
        world
            .world
            .check_scene(&scene.inner.obstacles, "scene")
            .map_err(plan_to_py)?;
        let w = world.world.clone();
        py.detach(|| {
            ftarm_plan::planners::metrics::trajectory_dose(
                &w,
                &scene.inner,
                &self.inner.t,
                &self.inner.q,
                attenuation,
            )
        })
        .map_err(plan_to_py)
    }
    /// A repeated task: `cycles` round trips along this trajectory, out to its end and back
    /// to its start (the way back is the way out reversed in time), as a pick-and-place cycle
    /// runs; 2 `cycles` times the duration.
    fn round_trips(&self, cycles: i128) -> PyResult<Trajectory> {
        let cycles = crate::whole::count(cycles, "cycles")?;
        let inner = self.inner.round_trips(cycles).map_err(plan_to_py)?;
        Ok(Trajectory {
            inner,
            dof: self.dof,
        })
    }
    fn __len__(&self) -> usize {
        self.inner.t.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Trajectory({} samples, {:.3} s)",
            self.inner.t.len(),
            self.inner.duration()
        )
    }
}
