//! `ftarm.simulate`: the closed loop (reference, controller, faults, plant) in one call.

use crate::arrays::{read_optional, read_tuple};
use crate::errors::{ftarm_error, input_error, to_py};
use crate::options::section_from_py;
use crate::robot::Robot;
use crate::system::system_to_py;
use crate::trajectory::{Trajectory, rows};
use ftarm_control::{
    Compensation, ComputedTorque, ComputedTorqueOptions, ControlError, Controller, Elm, Fault,
    Gains, Integrator, MomentumObserver, MonitorOptions, Mpc, MpcOptions, Ntsm, NtsmOptions, OsElm,
    OsElmOptions, Payload, Pid, PidOptions, Plant, PlantOptions, Reference, SimOptions, Smc,
    SmcOptions, SwitchingOptions,
};
use ftarm_system::run::control::{self, Friction};
use ftarm_system::scenario::{ControllerSpec, FaultSpec, SimulationSpec};
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub fn control_to_py(e: ControlError) -> PyErr {
    match e {
        ControlError::Model(m) => to_py(m),
        ControlError::Input { .. } => input_error(e.to_string()),
        ControlError::Diverged { .. } => {
            Python::attach(|py| ftarm_error(py, "SimulationError", e.to_string()))
        }
    }
}

/// The outcome of `simulate`: arrays with a row per control tick.
#[pyclass(module = "ftarm._core", frozen)]
pub struct SimResult {
    inner: ftarm_control::SimResult,
}

impl From<ftarm_control::SimResult> for SimResult {
    fn from(inner: ftarm_control::SimResult) -> SimResult {
        SimResult { inner }
    }
}

#[pymethods]
impl SimResult {
    /// Times (N,) (s).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.t)
    }
    /// True positions (N, dof).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.q)
    }
    /// True speeds (N, dof).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.qd)
    }
    /// Measured positions (N, dof): noise and sensor faults included.
    #[getter]
    fn q_measured<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.q_measured)
    }
    /// The reference positions (N, dof).
    #[getter]
    fn q_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.q_ref)
    }
    /// Commanded torques (N, dof), before saturation.
    #[getter]
    fn tau_command<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.tau_command)
    }
    /// Torques the actuators gave (N, dof): saturated, then the actuator faults.
    #[getter]
    fn tau_actual<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        series(py, &self.inner.tau_actual)
    }
    /// The controller's fault-torque estimate (N, dof) (N m), or None when it keeps none.
    #[getter]
    fn fault_estimate<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        if self.inner.fault_estimate.is_empty() {
            return Ok(None);
        }
        series(py, &self.inner.fault_estimate).map(Some)
    }
    /// The tool point (N, 3) (m, base frame).
    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points(py, &self.inner.tool())
    }
    /// Where the reference puts the tool point (N, 3).
    #[getter]
    fn tool_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points(py, &self.inner.tool_ref())
    }

    /// Tracking metrics over the ticks from `start` s (a time within the run): max_error (per
    /// joint, rad: the largest |q - q_ref|, Fig. 9), rms_error (per joint, rad, the RMS of
    /// q - q_ref), tool_max_deviation (x, y, z, mm: the largest |tool - tool_ref| per axis,
    /// Fig. 10).
    #[pyo3(signature = (start = 0.0))]
    fn metrics<'py>(&self, py: Python<'py>, start: f64) -> PyResult<Bound<'py, PyDict>> {
        self.inner.check_start(start).map_err(control_to_py)?;
        let d = PyDict::new(py);
        d.set_item("max_error", self.inner.max_error(start))?;
        d.set_item("rms_error", self.inner.rms_error(start))?;
        let dev = self.inner.max_tool_deviation(start);
        d.set_item("tool_max_deviation", dev.map(|v| 1e3 * v).to_vec())?;
        Ok(d)
    }

    /// The fault monitor's position estimate (N, dof), sensor faults corrected; None without
    /// a monitor.
    #[getter]
    fn q_estimate<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        if self.inner.q_estimate.is_empty() {
            return Ok(None);
        }
        series(py, &self.inner.q_estimate).map(Some)
    }
    /// The detector's residual torque (N, dof) (N m); None without a monitor.
    #[getter]
    fn residual<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        if self.inner.residual.is_empty() {
            return Ok(None);
        }
        series(py, &self.inner.residual).map(Some)
    }
    /// The payload (kg) the monitor's model carried at the end, learnt while no fault was
    /// suspected; None without a monitor told of an unknown payload (`payload_max` > 0).
    #[getter]
    fn payload_estimate(&self) -> Option<f64> {
        self.inner.payload_estimate
    }
    /// The monitor's diagnoses, in order: dicts with detected and isolated (s), joint (0-based),
    /// kind ("additive", "effectiveness", "free", "locked", "sensor") and the estimates
    /// (magnitude N m; rho; alpha, beta with alpha_std, beta_std).
    #[getter]
    fn diagnoses<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .diagnoses
            .iter()
            .map(|d| diagnosis_dict(py, d))
            .collect()
    }
    /// Per fault given, in order, a dict: detection_delay (s after the onset of the first
    /// diagnosis on its joint and of its class, actuator or sensor; None if none),
    /// diagnosed_as (the type that diagnosis named), isolation_delay (s, when that type is the
    /// fault's, else None); and false_alarms: the diagnoses that match no fault.
    fn diagnosis_report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.inner.diagnosis_report();
        let d = PyDict::new(py);
        let per: PyResult<Vec<_>> = r
            .faults
            .iter()
            .map(|f| {
                let e = PyDict::new(py);
                e.set_item("detection_delay", f.detection_delay)?;
                e.set_item("diagnosed_as", f.diagnosed_as)?;
                e.set_item("isolation_delay", f.isolation_delay)?;
                Ok(e)
            })
            .collect();
        d.set_item("faults", per?)?;
        let wrong: PyResult<Vec<_>> = r
            .false_alarms
            .iter()
            .map(|x| diagnosis_dict(py, x))
            .collect();
        d.set_item("false_alarms", wrong?)?;
        Ok(d)
    }

    fn __len__(&self) -> usize {
        self.inner.t.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "SimResult({} ticks, {:.3} s)",
            self.inner.t.len(),
            self.inner.t.last().copied().unwrap_or(0.0)
        )
    }
}

/// Points as an (N, 3) array.
fn points<'py>(py: Python<'py>, p: &[[f64; 3]]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, p.as_flattened()).reshape([p.len(), 3])
}

/// A series as an (N, width) array, copied once from its flat buffer.
fn series<'py>(py: Python<'py>, r: &ftarm_control::Rows) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_slice(py, r.as_flat()).reshape([r.len(), r.width()])
}

fn diagnosis_dict<'py>(
    py: Python<'py>,
    d: &ftarm_control::Diagnosis,
) -> PyResult<Bound<'py, PyDict>> {
    use ftarm_control::Diagnosed;
    let e = PyDict::new(py);
    e.set_item("detected", d.detected)?;
    e.set_item("isolated", d.isolated)?;
    e.set_item("joint", d.joint)?;
    e.set_item("kind", d.fault.name())?;
    match d.fault {
        Diagnosed::Additive { magnitude } => e.set_item("magnitude", magnitude)?,
        Diagnosed::Effectiveness { rho } => e.set_item("rho", rho)?,
        Diagnosed::Sensor {
            alpha,
            beta,
            alpha_std,
            beta_std,
        } => {
            e.set_item("alpha", alpha)?;
            e.set_item("beta", beta)?;
            e.set_item("alpha_std", alpha_std)?;
            e.set_item("beta_std", beta_std)?;
        }
        Diagnosed::FreeSwinging | Diagnosed::Locked => {}
    }
    Ok(e)
}

/// The monitor's options: None or False (no monitor), True (the defaults, noise from the
/// encoder's), a `MonitorOptions` object (as it is), or a dict overriding some of the
/// defaults (its noise, when left out, the encoder's).
fn monitor_of(
    diagnosis: Option<&Bound<'_, PyAny>>,
    encoder_noise: f64,
) -> PyResult<Option<MonitorOptions>> {
    let Some(v) = diagnosis else {
        return Ok(None);
    };
    if v.is_instance_of::<pyo3::types::PyBool>() {
        let on: bool = v.extract()?;
        return Ok(on.then(|| MonitorOptions {
            noise: encoder_noise,
            ..MonitorOptions::default()
        }));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        if !d.contains("noise")? {
            let d = d.copy()?;
            d.set_item("noise", encoder_noise)?;
            return section_from_py(d.as_any(), "diagnosis", "simulate", "monitor").map(Some);
        }
    } else if !v.hasattr("_scenario_entry")? {
        return Err(input_error(format!(
            "diagnosis: expected True, False or a dict of options (or ftarm.MonitorOptions), got {}",
            v.get_type().name()?
        )));
    }
    section_from_py(v, "diagnosis", "simulate", "monitor").map(Some)
}

/// The trajectory as the closed loop's reference, checked against the robot.
fn reference_of(trajectory: &Trajectory, dof: usize) -> PyResult<Reference> {
    if trajectory.dof != dof {
        return Err(input_error(format!(
            "trajectory: made for {} joints, the robot has {dof}",
            trajectory.dof
        )));
    }
    let tr = &trajectory.inner;
    Reference::new(
        tr.t.clone(),
        tr.q.clone(),
        tr.qd.clone(),
        tr.qdd.clone(),
        dof,
    )
    .map_err(control_to_py)
}

/// The faults from their dicts, the scenario's `[[faults]]` tables (each error names
/// `faults[k].field`).
fn faults_of(robot: &Robot, faults: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Fault>> {
    let Some(list) = faults else {
        return Ok(Vec::new());
    };
    let specs: Vec<FaultSpec> = section_from_py(list, "faults", "simulate", "")?;
    specs
        .iter()
        .enumerate()
        .map(|(k, f)| {
            f.to_fault(&robot.model, "simulate", &format!("faults[{k}]"))
                .map_err(crate::options::argument_error)
        })
        .collect()
}

/// Simulate `robot` tracking `trajectory` (a `Trajectory`, e.g. from `retime`) in closed loop,
/// wholly in Rust. The options form: `controller` an options object (`ftarm.NtsmOptions`,
/// `CtOptions`, `PidOptions`, `SmcOptions`, `MpcOptions`) or a dict `{"ntsm": {...}}`;
/// `simulation` a `SimulationOptions` (period, integrator, payload, noise, seed) or a dict;
/// `diagnosis` a `MonitorOptions` (its `learner`: the OS-ELM of Eqs. 7-10) or a dict (noise,
/// when left out, the encoder's) or True; with a monitor, the sliding-mode controllers
/// compensate its fault estimate. The keyword form names the controller and takes its options
/// as keywords, each left out the options' default: "ct" (computed torque on the nominal
/// model; gains `kp`, `kd`), "pid" (per joint, anti-windup, `gravity_compensation`; gains
/// `kp`, `ki`, `kd`) or "smc" (sliding mode, Eqs. 16-20: surface slope `lambda_`, switching
/// gain `k` (N m), boundary layer `phi`; or with `switching="super_twisting"` the
/// super-twisting term, gains `st_k1`, `st_k2` per joint) or "ntsm" (the paper's SM
/// fault-tolerant controller, Eqs. 11-15: gains `eta1`, `eta2`, terminal exponents `p` > 1 and
/// `l` > 0, reaching gain `k` with boundary layer `phi`, both scaled per joint by its authority
/// with `reach_by_authority`); "mpc" (linear MPC on the
/// feedback-linearised dynamics with the torque limits as constraints, a QP solved by Clarabel
/// every tick: `mpc_horizon` steps of `mpc_step` s, `mpc_weights` (position, speed,
/// correction; default (1, 0, 6.25e-6), each 0 or within [1e-12, 1e12])); for smc and ntsm,
/// with `observer_gain` (1/s per joint) a generalised-momentum observer's fault estimate is
/// compensated, Eq. 20, and returned as `fault_estimate`; with `elm_hidden` > 0 an OS-ELM of
/// that many sigmoid units (Eqs. 7-10; ridge `elm_ridge`, default 1e-2, forgetting factor
/// `elm_forgetting`, default 0.995, random layer seeded by `seed`) learns the fault torque as
/// a function of (q, qd) from the observer (or inside the monitor) and its prediction is
/// compensated instead. A keyword the named controller does not take is an error, as is a
/// keyword beside the options object it belongs in. `faults` (a locked joint stays locked,
/// whatever other faults its joint has): dicts, the scenario's `[[faults]]` tables, with kind
/// ("additive" with `magnitude` N m, Eq. 21; "effectiveness" with `rho`; "locked"; "free";
/// "sensor" with `alpha`, `beta`, Eq. 22), `joint` (0-based index or name), `onset` (s) and
/// `profile` ("step", "ramp" with `duration`, "intermittent" with `period` and `duty`). The
/// plant: `integrator` "rk4" or "euler" (semi-implicit), friction `viscous` and `coulomb` per
/// joint (default: the URDF's), an unknown `payload` (kg) at the tool with `payload_offset`
/// (m, tool frame, default 0), torque saturation at the effort limits, hard stops. Sensing:
/// `encoder_noise` (rad, std, seeded by `seed`), speed by a filtered difference
/// (`velocity_cutoff` Hz). The run lasts the trajectory plus `settle` s at `dt`. Raises
/// SimulationError (with the time) if the state turns non-finite or runs away.
#[pyfunction]
#[pyo3(signature = (robot, trajectory, controller = None, faults = None, kp = None, ki = None, kd = None, gravity_compensation = None, lambda_ = None, k = None, phi = None, eta1 = None, eta2 = None, p = None, l = None, observer_gain = None, elm_hidden = None, elm_ridge = None, elm_forgetting = None, dt = None, settle = None, integrator = None, viscous = None, coulomb = None, payload = None, payload_offset = None, encoder_noise = None, velocity_cutoff = None, diagnosis = None, mpc_horizon = None, mpc_step = None, mpc_weights = None, switching = None, st_k1 = None, st_k2 = None, reach_by_authority = None, seed = None, simulation = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    robot: &Robot,
    trajectory: &Trajectory,
    controller: Option<&Bound<'_, PyAny>>,
    faults: Option<&Bound<'_, PyAny>>,
    kp: Option<&Bound<'_, PyAny>>,
    ki: Option<&Bound<'_, PyAny>>,
    kd: Option<&Bound<'_, PyAny>>,
    gravity_compensation: Option<bool>,
    lambda_: Option<&Bound<'_, PyAny>>,
    k: Option<&Bound<'_, PyAny>>,
    phi: Option<f64>,
    eta1: Option<&Bound<'_, PyAny>>,
    eta2: Option<&Bound<'_, PyAny>>,
    p: Option<f64>,
    l: Option<f64>,
    observer_gain: Option<&Bound<'_, PyAny>>,
    elm_hidden: Option<i128>,
    elm_ridge: Option<f64>,
    elm_forgetting: Option<f64>,
    dt: Option<f64>,
    settle: Option<f64>,
    integrator: Option<&str>,
    viscous: Option<&Bound<'_, PyAny>>,
    coulomb: Option<&Bound<'_, PyAny>>,
    payload: Option<f64>,
    payload_offset: Option<&Bound<'_, PyAny>>,
    encoder_noise: Option<f64>,
    velocity_cutoff: Option<f64>,
    diagnosis: Option<&Bound<'_, PyAny>>,
    mpc_horizon: Option<i128>,
    mpc_step: Option<f64>,
    mpc_weights: Option<&Bound<'_, PyAny>>,
    switching: Option<&str>,
    st_k1: Option<&Bound<'_, PyAny>>,
    st_k2: Option<&Bound<'_, PyAny>>,
    reach_by_authority: Option<bool>,
    seed: Option<i128>,
    simulation: Option<&Bound<'_, PyAny>>,
) -> PyResult<SimResult> {
    let model = robot.model.clone();
    let dof = model.dof();
    if dof == 0 {
        return Err(input_error(
            "robot: has no moving joints: there is nothing to simulate",
        ));
    }
    let sim = simulation_of(
        simulation,
        SimulationKeywords {
            dt,
            settle,
            integrator,
            payload,
            payload_offset,
            encoder_noise,
            velocity_cutoff,
            seed,
        },
    )?;
    let monitor = monitor_of(diagnosis, sim.encoder_noise)?;
    let gain = |g, name| read_optional(g, name, dof);
    let friction = Friction {
        viscous: gain(viscous, "viscous")?.unwrap_or_default(),
        coulomb: gain(coulomb, "coulomb")?.unwrap_or_default(),
    };
    let reference = reference_of(trajectory, dof)?;
    let faults = faults_of(robot, faults)?;
    let tool = model.default_frame();
    let mut plant = control::plant(&model, tool, &sim, friction).map_err(system_to_py)?;
    let name = match controller {
        None => Some("ct".to_string()),
        Some(c) => c.extract::<String>().ok(),
    };
    let (mut ctl, monitor) = match (name, controller) {
        (Some(name), _) => keyword_controller(
            &model,
            &name,
            &sim,
            monitor,
            ControllerKeywords {
                kp,
                ki,
                kd,
                gravity_compensation,
                lambda_,
                k,
                phi,
                eta1,
                eta2,
                p,
                l,
                observer_gain,
                elm_hidden,
                elm_ridge,
                elm_forgetting,
                mpc_horizon,
                mpc_step,
                mpc_weights,
                switching,
                st_k1,
                st_k2,
                reach_by_authority,
            },
        )?,
        (None, Some(options)) => {
            crate::options::refuse_keywords(
                &[
                    ("kp", kp.is_some()),
                    ("ki", ki.is_some()),
                    ("kd", kd.is_some()),
                    ("gravity_compensation", gravity_compensation.is_some()),
                    ("lambda_", lambda_.is_some()),
                    ("k", k.is_some()),
                    ("phi", phi.is_some()),
                    ("eta1", eta1.is_some()),
                    ("eta2", eta2.is_some()),
                    ("p", p.is_some()),
                    ("l", l.is_some()),
                    ("observer_gain", observer_gain.is_some()),
                    ("elm_hidden", elm_hidden.is_some()),
                    ("elm_ridge", elm_ridge.is_some()),
                    ("elm_forgetting", elm_forgetting.is_some()),
                    ("mpc_horizon", mpc_horizon.is_some()),
                    ("mpc_step", mpc_step.is_some()),
                    ("mpc_weights", mpc_weights.is_some()),
                    ("switching", switching.is_some()),
                    ("st_k1", st_k1.is_some()),
                    ("st_k2", st_k2.is_some()),
                    ("reach_by_authority", reach_by_authority.is_some()),
                ],
                "controller",
                "ftarm.NtsmOptions(eta1=40.0); the OS-ELM: ftarm.MonitorOptions(learner=...)",
            )?;
            let spec: ControllerSpec =
                section_from_py(options, "controller", "simulate", "controller")?;
            let ctl =
                control::controller(&model, &spec, monitor.is_some()).map_err(system_to_py)?;
            (ctl, monitor)
        }
        (None, None) => unreachable!("no controller is the default name"),
    };
    let o = control::sim_options(&sim, monitor);
    let r = py
        .detach(|| {
            ftarm_control::simulate(
                &model,
                &mut plant,
                ctl.as_mut(),
                &reference,
                &faults,
                tool,
                &o,
            )
        })
        .map_err(control_to_py)?;
    Ok(SimResult { inner: r })
}

/// The keyword form's simulation values (None: the `[simulation]` defaults).
struct SimulationKeywords<'a, 'py> {
    dt: Option<f64>,
    settle: Option<f64>,
    integrator: Option<&'a str>,
    payload: Option<f64>,
    payload_offset: Option<&'a Bound<'py, PyAny>>,
    encoder_noise: Option<f64>,
    velocity_cutoff: Option<f64>,
    seed: Option<i128>,
}

/// The closed loop's options: `simulation` (a `SimulationOptions` or a dict) or the keywords.
fn simulation_of(
    simulation: Option<&Bound<'_, PyAny>>,
    k: SimulationKeywords<'_, '_>,
) -> PyResult<SimulationSpec> {
    if let Some(v) = simulation {
        crate::options::refuse_keywords(
            &[
                ("dt", k.dt.is_some()),
                ("settle", k.settle.is_some()),
                ("integrator", k.integrator.is_some()),
                ("payload", k.payload.is_some()),
                ("payload_offset", k.payload_offset.is_some()),
                ("encoder_noise", k.encoder_noise.is_some()),
                ("velocity_cutoff", k.velocity_cutoff.is_some()),
                ("seed", k.seed.is_some()),
            ],
            "simulation",
            "ftarm.SimulationOptions(dt=1e-3, seed=1)",
        )?;
        return section_from_py(v, "simulation", "simulate", "simulation");
    }
    let d = SimulationSpec::default();
    let payload = k.payload.unwrap_or(d.payload);
    if k.payload_offset.is_some() && payload == 0.0 {
        return Err(input_error(
            "payload_offset: given without a payload (payload = 0 kg)",
        ));
    }
    let integrator = match k.integrator {
        None => d.integrator,
        Some("rk4") => Integrator::Rk4,
        Some("euler") => Integrator::SemiImplicitEuler,
        Some(other) => {
            return Err(input_error(format!(
                "integrator: expected 'rk4' or 'euler', got '{other}'"
            )));
        }
    };
    Ok(SimulationSpec {
        dt: k.dt.unwrap_or(d.dt),
        settle: k.settle.unwrap_or(d.settle),
        integrator,
        payload,
        payload_offset: match k.payload_offset {
            Some(o) => read_tuple::<3>(o, "payload_offset")?,
            None => d.payload_offset,
        },
        encoder_noise: k.encoder_noise.unwrap_or(d.encoder_noise),
        velocity_cutoff: k.velocity_cutoff.unwrap_or(d.velocity_cutoff),
        seed: match k.seed {
            Some(s) => crate::whole::seed(s, "seed")?,
            None => d.seed,
        },
    })
}

/// The keyword form's controller values (None: the controller's default).
struct ControllerKeywords<'a, 'py> {
    kp: Option<&'a Bound<'py, PyAny>>,
    ki: Option<&'a Bound<'py, PyAny>>,
    kd: Option<&'a Bound<'py, PyAny>>,
    gravity_compensation: Option<bool>,
    lambda_: Option<&'a Bound<'py, PyAny>>,
    k: Option<&'a Bound<'py, PyAny>>,
    phi: Option<f64>,
    eta1: Option<&'a Bound<'py, PyAny>>,
    eta2: Option<&'a Bound<'py, PyAny>>,
    p: Option<f64>,
    l: Option<f64>,
    observer_gain: Option<&'a Bound<'py, PyAny>>,
    elm_hidden: Option<i128>,
    elm_ridge: Option<f64>,
    elm_forgetting: Option<f64>,
    mpc_horizon: Option<i128>,
    mpc_step: Option<f64>,
    mpc_weights: Option<&'a Bound<'py, PyAny>>,
    switching: Option<&'a str>,
    st_k1: Option<&'a Bound<'py, PyAny>>,
    st_k2: Option<&'a Bound<'py, PyAny>>,
    reach_by_authority: Option<bool>,
}

/// The controller the keyword form names, with its compensation (its own observer, the
/// monitor's estimate, an OS-ELM on either), and the monitor (with the ELM when it learns
/// there). A keyword the named controller does not take is an error, not ignored.
fn keyword_controller(
    model: &std::sync::Arc<ftarm_model::Model>,
    controller: &str,
    sim: &SimulationSpec,
    monitor: Option<MonitorOptions>,
    kw: ControllerKeywords<'_, '_>,
) -> PyResult<(Box<dyn Controller + Send>, Option<MonitorOptions>)> {
    let dof = model.dof();
    let seed = sim.seed;
    let super_twisting = match kw.switching.unwrap_or("boundary") {
        "boundary" => false,
        "super_twisting" => true,
        other => {
            return Err(input_error(format!(
                "switching: expected 'boundary' or 'super_twisting', got '{other}'"
            )));
        }
    };
    if super_twisting && controller != "smc" {
        return Err(input_error(format!(
            "switching: super-twisting is an option of the 'smc' controller, not of '{controller}'"
        )));
    }
    let elm_hidden = crate::whole::count(kw.elm_hidden.unwrap_or(0), "elm_hidden")?;
    // A gain the chosen controller does not use would be ignored without a word.
    let used: &[&str] = match controller {
        "ct" => &["kp", "kd"],
        "pid" => &["kp", "ki", "kd", "gravity_compensation"],
        "smc" if super_twisting => &["lambda_", "k", "phi", "observer_gain", "st_k1", "st_k2"],
        "smc" => &["lambda_", "k", "phi", "observer_gain"],
        "ntsm" => &[
            "eta1",
            "eta2",
            "k",
            "p",
            "l",
            "phi",
            "observer_gain",
            "reach_by_authority",
        ],
        "mpc" => &["mpc_horizon", "mpc_step", "mpc_weights"],
        other => {
            return Err(input_error(format!(
                "controller: unknown '{other}' (ct, pid, smc, ntsm, mpc; or an options object \
                 such as ftarm.NtsmOptions())"
            )));
        }
    };
    for (name, given) in [
        ("kp", kw.kp.is_some()),
        ("ki", kw.ki.is_some()),
        ("kd", kw.kd.is_some()),
        ("gravity_compensation", kw.gravity_compensation.is_some()),
        ("lambda_", kw.lambda_.is_some()),
        ("k", kw.k.is_some()),
        ("phi", kw.phi.is_some()),
        ("eta1", kw.eta1.is_some()),
        ("eta2", kw.eta2.is_some()),
        ("p", kw.p.is_some()),
        ("l", kw.l.is_some()),
        ("observer_gain", kw.observer_gain.is_some()),
        ("st_k1", kw.st_k1.is_some()),
        ("st_k2", kw.st_k2.is_some()),
        ("reach_by_authority", kw.reach_by_authority.is_some()),
        ("mpc_horizon", kw.mpc_horizon.is_some()),
        ("mpc_step", kw.mpc_step.is_some()),
        ("mpc_weights", kw.mpc_weights.is_some()),
    ] {
        if given && !used.contains(&name) {
            let hint = if name.starts_with("st_") {
                " without switching='super_twisting'"
            } else {
                ""
            };
            return Err(input_error(format!(
                "{name}: not an option of the '{controller}' controller{hint} (its options: {})",
                used.join(", ")
            )));
        }
    }
    let gain = |g, name| read_optional(g, name, dof);
    let (kp, ki, kd) = (gain(kw.kp, "kp")?, gain(kw.ki, "ki")?, gain(kw.kd, "kd")?);
    let (lambda_, k) = (gain(kw.lambda_, "lambda_")?, gain(kw.k, "k")?);
    let (eta1, eta2) = (gain(kw.eta1, "eta1")?, gain(kw.eta2, "eta2")?);
    let observer_gain = gain(kw.observer_gain, "observer_gain")?;
    let (st_k1, st_k2) = (gain(kw.st_k1, "st_k1")?, gain(kw.st_k2, "st_k2")?);
    if elm_hidden > ftarm_control::elm::MAX_HIDDEN {
        return Err(input_error(format!(
            "elm_hidden: at most {} hidden units (its recursive least squares keeps a matrix \
             of elm_hidden^2 values), got {elm_hidden}",
            ftarm_control::elm::MAX_HIDDEN
        )));
    }
    if elm_hidden > 0 && !matches!(controller, "smc" | "ntsm") {
        return Err(input_error(format!(
            "elm_hidden: the OS-ELM's fault estimate is compensated by the sliding-mode \
             controllers (smc, ntsm), not by '{controller}'"
        )));
    }
    for (name, given) in [
        ("elm_ridge", kw.elm_ridge.is_some()),
        ("elm_forgetting", kw.elm_forgetting.is_some()),
    ] {
        if given && elm_hidden == 0 {
            return Err(input_error(format!(
                "{name}: an option of the OS-ELM, which runs only with elm_hidden > 0"
            )));
        }
    }
    // The keyword form's OS-ELM: a light ridge and slow forgetting.
    let (elm_ridge, elm_forgetting) = (
        kw.elm_ridge.unwrap_or(1e-2),
        kw.elm_forgetting.unwrap_or(0.995),
    );
    let observer_gain_given = observer_gain.is_some();
    // The compensated estimate: the controller's own observer's, else the monitor's.
    let source = match (observer_gain, &monitor) {
        (Some(g), _) => Some(Compensation::new(
            MomentumObserver::new(model.clone(), &g).map_err(control_to_py)?,
            model,
        )),
        (None, Some(_)) if matches!(controller, "smc" | "ntsm") => {
            Some(Compensation::from_monitor(model))
        }
        (None, _) if elm_hidden > 0 => {
            return Err(input_error(
                "elm_hidden: the ELM learns from a disturbance estimate: give observer_gain or diagnosis",
            ));
        }
        (None, _) => None,
    };
    // Without an observer of its own the learner works inside the monitor.
    let elm_in_monitor = elm_hidden > 0 && !observer_gain_given && monitor.is_some();
    let compensation = match source {
        Some(c) if elm_hidden > 0 && !elm_in_monitor => {
            let elm = Elm::new(2 * dof, elm_hidden, dof, seed).map_err(control_to_py)?;
            let learner = OsElm::new(elm, elm_ridge, elm_forgetting)
                .map_err(|e| input_error(format!("elm_{e}")))?;
            Some(c.with_learner(learner).map_err(control_to_py)?)
        }
        other => other,
    };
    if compensation.is_some() && !matches!(controller, "smc" | "ntsm") {
        return Err(input_error(format!(
            "observer_gain: fault compensation is part of the sliding-mode controllers (smc, ntsm), not of '{controller}'"
        )));
    }
    // Gains not given are the controllers' own defaults (`ftarm_control`'s option structs).
    let given = |g: Option<Vec<f64>>, default: Gains| g.map_or(default, Gains::PerJoint);
    let m = model.clone();
    let ctl: Box<dyn Controller + Send> = match controller {
        "ct" => {
            let d = ComputedTorqueOptions::default();
            let o = ComputedTorqueOptions {
                kp: given(kp, d.kp),
                kd: given(kd, d.kd),
            };
            Box::new(ComputedTorque::from_options(m, &o).map_err(control_to_py)?)
        }
        "pid" => {
            let d = PidOptions::default();
            let o = PidOptions {
                kp: given(kp, d.kp),
                ki: given(ki, d.ki),
                kd: given(kd, d.kd),
                gravity_compensation: kw.gravity_compensation.unwrap_or(d.gravity_compensation),
            };
            Box::new(Pid::from_options(m, &o).map_err(control_to_py)?)
        }
        "smc" => {
            let d = SmcOptions::default();
            let switching = match (super_twisting, SmcOptions::super_twisting()) {
                (true, SwitchingOptions::SuperTwisting { k1, k2 }) => {
                    SwitchingOptions::SuperTwisting {
                        k1: given(st_k1, k1),
                        k2: given(st_k2, k2),
                    }
                }
                _ => SwitchingOptions::Boundary,
            };
            let o = SmcOptions {
                lambda: given(lambda_, d.lambda),
                k: given(k, d.k),
                phi: kw.phi.unwrap_or(d.phi),
                switching,
            };
            Box::new(Smc::from_options(m, &o, compensation).map_err(control_to_py)?)
        }
        "ntsm" => {
            let d = NtsmOptions::default();
            let o = NtsmOptions {
                eta1: given(eta1, d.eta1),
                eta2: given(eta2, d.eta2),
                k: given(k, d.k),
                p: kw.p.unwrap_or(d.p),
                l: kw.l.unwrap_or(d.l),
                phi: kw.phi.unwrap_or(d.phi),
                reach_by_authority: kw.reach_by_authority.unwrap_or(d.reach_by_authority),
            };
            Box::new(Ntsm::from_options(m, &o, compensation).map_err(control_to_py)?)
        }
        _ => {
            let d = MpcOptions::default();
            let w = match kw.mpc_weights {
                Some(w) => read_tuple::<3>(w, "mpc_weights")?,
                None => [d.position_weight, d.velocity_weight, d.effort_weight],
            };
            let horizon = match kw.mpc_horizon {
                Some(h) => crate::whole::count(h, "mpc_horizon")?,
                None => d.horizon,
            };
            Box::new(
                Mpc::new(
                    m,
                    &MpcOptions {
                        horizon,
                        step: kw.mpc_step.unwrap_or(d.step),
                        position_weight: w[0],
                        velocity_weight: w[1],
                        effort_weight: w[2],
                    },
                )
                .map_err(control_to_py)?,
            )
        }
    };
    let monitor = monitor.map(|m| MonitorOptions {
        learner: elm_in_monitor.then_some(OsElmOptions {
            hidden: elm_hidden,
            ridge: elm_ridge,
            forgetting: elm_forgetting,
            seed,
        }),
        ..m
    });
    Ok((ctl, monitor))
}

/// Iterative learning control (Eqs. 5-6): `trials` closed-loop runs of `trajectory` with a PD
/// (`kp`, `kd`; no gravity compensation) plus a feed-forward torque learnt from trial to trial,
/// u_{k+1}(t) = u_k(t) + `gamma_p` e_k(t) + `gamma_d` e_k'(t), under the same `faults`,
/// `payload`, `encoder_noise` and `seed` (as in `simulate`). Returns a dict: rms_error
/// (trials, dof) per trial and joint, first and last (the first and last trials' SimResult),
/// feed_forward (N, dof) learnt.
#[pyfunction]
#[pyo3(signature = (robot, trajectory, trials = 10, kp = None, kd = None, gamma_p = None, gamma_d = None, faults = None, payload = 0.0, encoder_noise = 0.0, dt = 1e-3, seed = 0))]
#[allow(clippy::too_many_arguments)]
pub fn ilc<'py>(
    py: Python<'py>,
    robot: &Robot,
    trajectory: &Trajectory,
    trials: i128,
    kp: Option<&Bound<'py, PyAny>>,
    kd: Option<&Bound<'py, PyAny>>,
    gamma_p: Option<&Bound<'py, PyAny>>,
    gamma_d: Option<&Bound<'py, PyAny>>,
    faults: Option<&Bound<'py, PyAny>>,
    payload: f64,
    encoder_noise: f64,
    dt: f64,
    seed: i128,
) -> PyResult<Bound<'py, PyDict>> {
    let (seed, trials) = (
        crate::whole::seed(seed, "seed")?,
        crate::whole::count(trials, "trials")?,
    );
    let model = robot.model.clone();
    let dof = model.dof();
    if dof == 0 {
        return Err(input_error(
            "robot: has no moving joints: there is nothing to simulate",
        ));
    }
    let gain = |g, name| read_optional(g, name, dof);
    let (kp, kd) = (gain(kp, "kp")?, gain(kd, "kd")?);
    let (gamma_p, gamma_d) = (gain(gamma_p, "gamma_p")?, gain(gamma_d, "gamma_d")?);
    let reference = reference_of(trajectory, dof)?;
    let faults = faults_of(robot, faults)?;
    let tool = model.default_frame();
    let plant_options = PlantOptions {
        payload: (payload != 0.0).then_some(Payload {
            mass: payload,
            offset: Vector3::zeros(),
        }),
        ..PlantOptions::default()
    };
    let mut plant = Plant::new(&model, tool, &plant_options).map_err(control_to_py)?;
    let o = SimOptions {
        dt,
        encoder_noise,
        seed,
        ..SimOptions::default()
    };
    let (kp, kd) = (
        kp.unwrap_or_else(|| vec![300.0; dof]),
        kd.unwrap_or_else(|| vec![30.0; dof]),
    );
    let (gp, gd) = (
        gamma_p.unwrap_or_else(|| vec![150.0; dof]),
        gamma_d.unwrap_or_else(|| vec![10.0; dof]),
    );
    let r = py
        .detach(|| {
            ftarm_control::ilc(
                &model, &mut plant, &reference, &faults, tool, &o, trials, &kp, &kd, &gp, &gd,
            )
        })
        .map_err(control_to_py)?;
    let d = PyDict::new(py);
    d.set_item("rms_error", rows(py, &r.rms_error, dof)?)?;
    d.set_item("feed_forward", rows(py, &r.feed_forward, dof)?)?;
    d.set_item("first", SimResult { inner: r.first })?;
    d.set_item("last", SimResult { inner: r.last })?;
    Ok(d)
}
