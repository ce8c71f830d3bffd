//! `ftarm.Scenario` and `ftarm.RunResult`: the system layer's scenario schema and the
//! supervised run, converted.

use crate::errors::{ftarm_error, plan_to_py, to_py};
use crate::simulate::{SimResult, control_to_py};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// A system error as the Python exception of its kind.
pub fn system_to_py(e: ftarm_system::SystemError) -> PyErr {
    use ftarm_system::SystemError;
    match e {
        SystemError::Scenario { .. } => {
            Python::attach(|py| ftarm_error(py, "ScenarioError", e.to_string()))
        }
        SystemError::Read { .. } => {
            Python::attach(|py| ftarm_error(py, "ScenarioFileError", e.to_string()))
        }
        SystemError::Plan(p) => plan_to_py(p),
        SystemError::Model(m) => to_py(m),
        SystemError::Control(c) => control_to_py(c),
    }
}

/// JSON text to Python values (dicts, lists, numbers, strings).
fn from_json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

/// A run's description: robot, scene, task, planner, smoothing, retiming, controller,
/// simulation, monitor, supervisor and faults, each with its defaults (see the README's
/// scenario schema). Read from TOML files or text, or from dicts with the same keys.
#[pyclass(module = "ftarm._core", frozen)]
pub struct Scenario {
    pub inner: ftarm_system::Scenario,
    /// Where it came from, for errors.
    pub source: String,
}

#[pymethods]
impl Scenario {
    /// A scenario from a TOML file (relative paths in it resolve against its folder).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Scenario> {
        let inner = ftarm_system::Scenario::from_file(&path).map_err(system_to_py)?;
        Ok(Scenario {
            inner,
            source: path.display().to_string(),
        })
    }

    /// A scenario from TOML text; relative paths resolve against `base_dir` (default: the
    /// working directory).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None))]
    fn from_toml(text: &str, base_dir: Option<PathBuf>) -> PyResult<Scenario> {
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let inner =
            ftarm_system::Scenario::from_toml_str(text, "<string>", &base).map_err(system_to_py)?;
        Ok(Scenario {
            inner,
            source: "<string>".into(),
        })
    }

    /// A scenario from a dict with a scenario file's keys (`{"planner": {"iastar": {...}}}`).
    #[staticmethod]
    #[pyo3(signature = (scenario, base_dir = None))]
    fn from_dict(scenario: &Bound<'_, PyDict>, base_dir: Option<PathBuf>) -> PyResult<Scenario> {
        let err = |field: &str, message: String| {
            Python::attach(|py| {
                ftarm_error(py, "ScenarioError", format!("<dict>: {field}: {message}"))
            })
        };
        let value = crate::scene::to_json_as(scenario.as_any(), &err)?;
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let inner = ftarm_system::Scenario::from_deserializer(value, "<dict>", &base)
            .map_err(system_to_py)?;
        Ok(Scenario {
            inner,
            source: "<dict>".into(),
        })
    }

    /// A scenario shipped with ftarm (see `builtin_names`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Scenario> {
        let inner = ftarm_system::Scenario::builtin(name).map_err(system_to_py)?;
        Ok(Scenario {
            inner,
            source: format!("builtin:{name}"),
        })
    }

    /// The run of the randomised fault benchmark drawn from `seed`: a scene, a start and a
    /// goal, a speed, a payload and one to three faults drawn within `options`' ranges
    /// (`ftarm.FaultDrawOptions` or a dict with its keys; default: its defaults).
    #[staticmethod]
    #[pyo3(signature = (seed, options = None))]
    fn random_faults(
        py: Python<'_>,
        seed: i128,
        options: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Scenario> {
        let seed = crate::whole::seed(seed, "seed")?;
        let options: ftarm_system::scenario::FaultDrawOptions = match options {
            Some(o) => {
                crate::options::section_from_py(o, "options", "random_faults", "random_faults")?
            }
            None => Default::default(),
        };
        let inner = py
            .detach(|| ftarm_system::scenario::random_fault_scenario(seed, &options))
            .map_err(system_to_py)?;
        Ok(Scenario {
            inner,
            source: format!("random_faults:{seed}"),
        })
    }

    /// The names of the scenarios shipped with ftarm.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        ftarm_system::Scenario::builtin_names()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// What it is for.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The scenario as TOML text (it reads back equal).
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The scenario as a dict with the file's keys (every default filled in).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = serde_json::to_value(&self.inner)
            .map_err(|e| crate::errors::input_error(format!("scenario: {e}")))?;
        from_json(py, &v)
    }

    /// A copy with the simulation's seed (the noise's, the IK restarts') set to `seed`.
    fn with_seed(&self, seed: i128) -> PyResult<Scenario> {
        let mut inner = self.inner.clone();
        inner.simulation.seed = crate::whole::seed(seed, "seed")?;
        if inner.simulation.seed > ftarm_system::scenario::MAX_SEED {
            return Err(crate::errors::input_error(format!(
                "seed: a scenario's seed must be at most 2^63 - 1 (its file's integers are \
                 64-bit signed), got {seed}"
            )));
        }
        Ok(Scenario {
            inner,
            source: self.source.clone(),
        })
    }

    /// The same scenario with another planner: an options object (`ftarm.IastarOptions(...)`)
    /// or a dict with the scenario's `[planner]` keys (`{"iastar": {"weights": [...]}}`).
    fn with_planner(&self, planner: &Bound<'_, PyAny>) -> PyResult<Scenario> {
        let mut inner = self.inner.clone();
        inner.planner =
            crate::options::section_from_py(planner, "planner", "with_planner", "planner")?;
        Ok(Scenario {
            inner,
            source: self.source.clone(),
        })
    }

    /// The robot the scenario names (a `Robot`).
    fn robot(&self, py: Python<'_>) -> PyResult<crate::robot::Robot> {
        let model = py
            .detach(|| self.inner.robot.load(&self.inner.base_dir))
            .map_err(system_to_py)?;
        Ok(crate::robot::Robot::new(model))
    }

    /// The scene the scenario names (a `Scene`: obstacles, sources, background dose rate).
    fn scene(&self, py: Python<'_>) -> PyResult<crate::scene::Scene> {
        let inner = py
            .detach(|| self.inner.scene.load(&self.source, &self.inner.base_dir))
            .map_err(system_to_py)?;
        Ok(crate::scene::Scene { inner })
    }

    /// Build what the scenario names (robot, scene, collision world, start and goal, faults)
    /// without planning: raises the error a run would meet first.
    fn check(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| ftarm_system::run::Setup::new(&self.inner, &self.source))
            .map(|_| ())
            .map_err(system_to_py)
    }

    /// Plan, smooth and retime the scenario's task, without running it: a dict with success,
    /// reason, waypoints (K, dof), t (N,), q (N, dof), planning_time (s), nodes_expanded,
    /// cost (on failure: success, reason, planning_time and nodes_expanded).
    fn plan<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (setup, motion) = py
            .detach(|| {
                let setup = ftarm_system::run::Setup::new(&self.inner, &self.source)?;
                let all: Vec<usize> = (0..setup.model.dof()).collect();
                let m = ftarm_system::run::motion::make_motion(
                    &self.source,
                    &setup.world,
                    &setup.scene,
                    &setup.start,
                    &setup.goal,
                    &all,
                    setup.model.dof(),
                    &self.inner.planner,
                    &self.inner.smoothing,
                    &self.inner.retiming,
                )?;
                Ok((setup, m))
            })
            .map_err(system_to_py)?;
        let dof = setup.model.dof();
        let d = PyDict::new(py);
        d.set_item("planner", self.inner.planner.name())?;
        match motion {
            Ok(m) => {
                d.set_item("success", true)?;
                d.set_item("reason", "")?;
                d.set_item("waypoints", rows(py, &m.plan.path, dof)?)?;
                d.set_item("t", PyArray1::from_slice(py, &m.trajectory.t))?;
                d.set_item("q", rows(py, &m.trajectory.q, dof)?)?;
                d.set_item("planning_time", m.plan.planning_time)?;
                d.set_item("nodes_expanded", m.plan.nodes_expanded)?;
                d.set_item("cost", m.plan.cost)?;
            }
            Err(why) => {
                d.set_item("success", false)?;
                d.set_item("reason", why.reason)?;
                d.set_item("planning_time", why.planning_time)?;
                d.set_item("nodes_expanded", why.nodes_expanded)?;
            }
        }
        Ok(d)
    }

    /// A copy with the supervisor off: the faults act and nothing answers them (the monitor
    /// does not run), as `ftarm simulate` runs a scenario.
    fn without_supervisor(&self) -> Scenario {
        let mut inner = self.inner.clone();
        inner.supervisor.enabled = false;
        Scenario {
            inner,
            source: self.source.clone(),
        }
    }

    /// Plan, then execute under the fault-tolerant supervisor (Fig. 5): faults detected,
    /// isolated and accommodated, a replan when a joint is lost. Returns a RunResult.
    /// `progress`, if given, is called as progress(t, expected_end) every 50 ms of simulated
    /// time (s; the expected end moves when a fault stops the arm or a replan adds motion);
    /// an exception it raises ends the calls and is raised when the run is over.
    #[pyo3(signature = (progress = None))]
    fn run(&self, py: Python<'_>, progress: Option<Py<PyAny>>) -> PyResult<RunResult> {
        if let Some(f) = &progress {
            if !f.bind(py).is_callable() {
                return Err(crate::errors::input_error(format!(
                    "progress: expected a callable progress(t, expected_end), got {}",
                    f.bind(py).get_type().name()?
                )));
            }
        }
        let mut failure: Option<PyErr> = None;
        let r = py.detach(|| {
            let mut tell = |p: ftarm_system::run::Progress| {
                if let (Some(f), None) = (&progress, &failure) {
                    let called =
                        Python::attach(|py| f.call1(py, (p.time, p.expected_end)).map(|_| ()));
                    failure = called.err();
                }
            };
            ftarm_system::run::run_with_progress(&self.inner, &self.source, &mut tell)
        });
        if let Some(e) = failure {
            return Err(e);
        }
        let r = r.map_err(system_to_py)?;
        Ok(RunResult {
            summary: r.summary(&self.inner),
            inner: r,
            scenario: self.inner.clone(),
            source: self.source.clone(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario('{}', robot={}, planner={}, controller={}, {} faults)",
            self.inner.name,
            self.inner
                .robot
                .builtin
                .clone()
                .or_else(|| self
                    .inner
                    .robot
                    .urdf
                    .as_ref()
                    .map(|p| p.display().to_string()))
                .unwrap_or_else(|| "ur5".into()),
            self.inner.planner.name(),
            self.inner.controller.name(),
            self.inner.faults.len()
        )
    }
}

/// What a supervised run did: its status, events, metrics, the closed loop's record and the
/// motions planned (the first and each replan).
#[pyclass(module = "ftarm._core", frozen)]
pub struct RunResult {
    inner: ftarm_system::RunResult,
    summary: serde_json::Value,
    /// The scenario as run, for the viewer (its robot and scene).
    scenario: ftarm_system::Scenario,
    source: String,
}

#[pymethods]
impl RunResult {
    /// The scenario as it was run.
    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario {
            inner: self.scenario.clone(),
            source: self.source.clone(),
        }
    }

    /// Write the run as one self-contained HTML file (the 3-D scene, the paths, the motion as
    /// an animation that plays, pauses and scrubs, from disk with no network); returns its
    /// path. `options`: those of `ftarm.viewer.save_html` (collision, dose_field).
    #[pyo3(signature = (path, **options))]
    fn save_html<'py>(
        slf: &Bound<'py, Self>,
        path: &Bound<'py, PyAny>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let kwargs = viewer_options(slf, options)?;
        py.import("ftarm.viewer")?
            .getattr("save_html")?
            .call((slf, path), Some(&kwargs))
    }

    /// Draw the run in meshcat's live viewer (its server on 127.0.0.1); returns the meshcat
    /// Visualizer, whose `url()` is the page. `options`: those of `ftarm.viewer.view`
    /// (collision, dose_field, open_browser).
    #[pyo3(signature = (**options))]
    fn view<'py>(
        slf: &Bound<'py, Self>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let kwargs = viewer_options(slf, options)?;
        py.import("ftarm.viewer")?
            .getattr("view")?
            .call((slf,), Some(&kwargs))
    }

    /// The run inline in a notebook: an iframe whose page is its `srcdoc`.
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let kwargs = PyDict::new(py);
        kwargs.set_item("scenario", slf.borrow().scenario())?;
        py.import("ftarm.viewer")?
            .getattr("inline_html")?
            .call((slf,), Some(&kwargs))
    }

    /// "goal_reached", "goal_missed", "infeasible" or "time_limit".
    #[getter]
    fn status(&self) -> String {
        self.summary["metrics"]["status"]
            .as_str()
            .unwrap_or_default()
            .to_string()
    }

    /// Why it ended so (empty when the goal was reached).
    #[getter]
    fn reason(&self) -> &str {
        &self.inner.reason
    }

    /// The events in time order: dicts with t (s), kind, joint (or absent), detail.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json(py, &self.summary["events"])
    }

    /// The metrics (see the README): status, errors to the goal (m, rad), detection and
    /// isolation delays (s), replan compute times (s), peak torques as shares of the limits.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json(py, &self.summary["metrics"])
    }

    /// results.json's content: the scenario as run (TOML), the events and the metrics.
    fn summary_json(&self) -> String {
        serde_json::to_string_pretty(&self.summary).unwrap_or_default()
    }

    /// The closed loop's record (a SimResult: t, q, q_ref, torques, diagnoses...).
    #[getter]
    fn sim(&self) -> SimResult {
        SimResult::from(self.inner.sim.clone())
    }

    /// The motions planned: dicts with planned_at (s), held ({joint: position}), waypoints
    /// (K, dof), t (N,) and q (N, dof) of the timed motion (full-arm configurations),
    /// compute_time (s, wall clock), planning_time (s), nodes_expanded.
    #[getter]
    fn motions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let model = self
            .inner
            .sim
            .model
            .as_ref()
            .expect("a run keeps its model");
        let list = PyList::empty(py);
        for m in &self.inner.motions {
            let d = PyDict::new(py);
            d.set_item("planned_at", m.planned_at)?;
            let held = PyDict::new(py);
            for (j, v) in &m.held {
                held.set_item(&model.joint_names[j + 1], v)?;
            }
            d.set_item("held", held)?;
            d.set_item("waypoints", rows(py, &m.waypoints, model.dof())?)?;
            let r = &m.reference;
            let t0 = r.t[0];
            let t: Vec<f64> = r.t.iter().map(|x| x - t0).collect();
            d.set_item("t", PyArray1::from_vec(py, t))?;
            d.set_item("q", rows(py, &r.q, model.dof())?)?;
            d.set_item("compute_time", m.compute_time)?;
            d.set_item("planning_time", m.planning_time)?;
            d.set_item("nodes_expanded", m.nodes_expanded)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The goal's tool pose (4, 4).
    #[getter]
    fn goal_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.inner.goal_pose.to_homogeneous();
        let flat: Vec<f64> = (0..4)
            .flat_map(|i| (0..4).map(move |j| m[(i, j)]))
            .collect();
        PyArray1::from_vec(py, flat).reshape([4, 4])
    }

    fn __repr__(&self) -> String {
        format!(
            "RunResult({}, {} events, {} motions, tool {:.3} mm / {:.4} rad from the goal)",
            self.status(),
            self.inner.events.len(),
            self.inner.motions.len(),
            1e3 * self.inner.position_error,
            self.inner.rotation_error
        )
    }
}

/// The viewer's keyword arguments: the caller's, and the scenario the run came from.
fn viewer_options<'py>(
    run: &Bound<'py, RunResult>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let kwargs = match options {
        Some(o) => o.copy()?,
        None => PyDict::new(run.py()),
    };
    kwargs.set_item("scenario", run.borrow().scenario())?;
    Ok(kwargs)
}

fn rows<'py>(py: Python<'py>, r: &[Vec<f64>], dof: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = r.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([r.len(), dof])
}

/// The option sections (`controller.ntsm`, `planner.iastar`, `monitor`, ...).
#[pyfunction]
pub fn option_sections() -> Vec<&'static str> {
    ftarm_system::scenario::sections::SECTIONS.to_vec()
}

/// A section's values as a dict: `values` checked against its schema (unknown keys and wrong
/// types are `ScenarioError`s naming `section.key`), the defaults filling what is left out;
/// without `values`, the defaults.
#[pyfunction]
#[pyo3(signature = (section, values = None))]
pub fn option_values<'py>(
    py: Python<'py>,
    section: &str,
    values: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let err = |field: &str, message: String| {
        Python::attach(|py| {
            ftarm_error(
                py,
                "ScenarioError",
                format!("{section}: {field}: {message}"),
            )
        })
    };
    let value = match values {
        Some(v) => Some(crate::scene::to_json_as(v.as_any(), &err)?),
        None => None,
    };
    let out = ftarm_system::scenario::sections::section_values(section, value, "options")
        .map_err(system_to_py)?;
    from_json(py, &out)
}
