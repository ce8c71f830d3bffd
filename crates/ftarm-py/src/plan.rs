//! `ftarm.plan`: one call from a robot, a scene, a start and a goal to a path.

use crate::collision::CollisionWorld;
use crate::errors::{input_error, plan_to_py};
use crate::robot::Robot;
use crate::scene::Scene;
use crate::trajectory::{RetimeArgs, SmoothedPath, Trajectory, retime_options};
use ftarm_model::frame_forward_kinematics;
use ftarm_plan::planners::joint_length;
use ftarm_plan::{AStarOptions, EdgeMode, WorldOptions};
use ftarm_system::scenario::PlannerSpec;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The outcome of `plan`: `success`, the waypoints `path` (N, dof) from start to goal, the
/// tool point's positions `tool_path` (N, 3), `reason` when it failed, and `stats`.
#[pyclass(module = "ftarm._core", frozen)]
pub struct PlanResult {
    #[pyo3(get)]
    success: bool,
    /// How the query ended: "solved", "time_limit", "expansion_limit" or "no_path".
    #[pyo3(get)]
    status: &'static str,
    #[pyo3(get)]
    reason: String,
    #[pyo3(get)]
    planner: String,
    path: Vec<Vec<f64>>,
    tool: Vec<[f64; 3]>,
    nodes_expanded: usize,
    planning_time: f64,
    cost: f64,
    times: Vec<f64>,
    dof: usize,
    world: Arc<ftarm_plan::CollisionWorld>,
}

#[pymethods]
impl PlanResult {
    /// Waypoints (N, dof); (0, dof) when planning failed.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if self.path.is_empty() {
            return Ok(PyArray2::zeros(py, [0, self.dof], false));
        }
        Ok(PyArray2::from_vec2(py, &self.path)?)
    }

    /// Time stamps (N,) of the waypoints (s) when the planner times its path (TEB); else None.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        (!self.times.is_empty()).then(|| numpy::PyArray1::from_slice(py, &self.times))
    }

    /// Tool-point positions (N, 3) in the base frame, at the waypoints.
    #[getter]
    fn tool_path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if self.tool.is_empty() {
            return Ok(PyArray2::zeros(py, [0, 3], false));
        }
        let rows: Vec<Vec<f64>> = self.tool.iter().map(|p| p.to_vec()).collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }

    /// planning_time (s), nodes_expanded (A*: expansions; RRT: samples; SA: moves; TEB:
    /// residual evaluations), waypoints, joint_length (rad), tool_length (m; the straight
    /// segments between the tool positions at the waypoints), cost (Eq. 1 for the lattice
    /// planners, else the joint length) and, for a timed path, duration (s).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("planning_time", self.planning_time)?;
        d.set_item("nodes_expanded", self.nodes_expanded)?;
        d.set_item("waypoints", self.path.len())?;
        d.set_item("joint_length", joint_length(&self.path))?;
        let tool_length: f64 = self
            .tool
            .windows(2)
            .map(|w| {
                ((w[1][0] - w[0][0]).powi(2)
                    + (w[1][1] - w[0][1]).powi(2)
                    + (w[1][2] - w[0][2]).powi(2))
                .sqrt()
            })
            .sum();
        d.set_item("tool_length", tool_length)?;
        d.set_item("cost", self.cost)?;
        if let Some(t) = self.times.last() {
            d.set_item("duration", *t)?;
        }
        Ok(d)
    }

    /// Table 1's metrics of the path, sampled every `step` rad along its straight edges:
    /// motion_performance (%: samples with obstacle clearance >= 5 cm, manipulability >= 10%
    /// of the arm's maximum and every joint >= 5% of its range from its limits),
    /// min_clearance (m, to the obstacles), tool_length (m), tool_max_curvature (1/m: the
    /// tool point's curve, |p' x p''| / |p'|^3 estimated through consecutive samples; a corner
    /// reads as about 1 / the sample spacing), max_dose_rate (Sv/h, at the tool point, from
    /// `scene`'s sources) and samples.
    #[pyo3(signature = (scene, step = 0.01, attenuation = 0.0))]
    fn metrics<'py>(
        &self,
        py: Python<'py>,
        scene: &Scene,
        step: f64,
        attenuation: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !self.success {
            return Err(plan_to_py(ftarm_plan::PlanError::Planning {
                what: "metrics".into(),
                message: format!("there is no path to measure ({})", self.reason),
            }));
        }
        self.world
            .check_scene(&scene.inner.obstacles, "scene")
            .map_err(plan_to_py)?;
        let dense =
            ftarm_plan::planners::metrics::densify(&self.path, step, "step").map_err(plan_to_py)?;
        let world = self.world.clone();
        let m = py
            .detach(|| {
                ftarm_plan::planners::metrics::path_metrics(
                    &world,
                    &scene.inner,
                    &dense,
                    attenuation,
                )
            })
            .map_err(plan_to_py)?;
        metrics_dict(py, &m)
    }

    /// Smooth the path with Bezier corner blends (Eqs. 2-4), each proven collision-free in
    /// the world it was planned in. `options`: a `JointSmoothingOptions` (or a dict with its
    /// keys); or the keywords `blend` (the largest share of the shorter adjacent segment a
    /// blend takes, <= 0.5) and `max_blend` (its largest length, rad), the rest its defaults.
    #[pyo3(signature = (blend = None, max_blend = None, options = None))]
    fn smooth(
        &self,
        py: Python<'_>,
        blend: Option<f64>,
        max_blend: Option<f64>,
        options: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<SmoothedPath> {
        if !self.success {
            return Err(plan_to_py(ftarm_plan::PlanError::Planning {
                what: "smooth".into(),
                message: format!("there is no path to smooth ({})", self.reason),
            }));
        }
        let d = ftarm_plan::SmoothOptions::default();
        let o = match options {
            Some(v) => {
                crate::options::refuse_keywords(
                    &[
                        ("blend", blend.is_some()),
                        ("max_blend", max_blend.is_some()),
                    ],
                    "options",
                    "ftarm.JointSmoothingOptions(blend=0.3)",
                )?;
                crate::options::section_from_py(v, "options", "smooth", "smoothing.joint")?
            }
            None => ftarm_plan::SmoothOptions {
                blend: blend.unwrap_or(d.blend),
                max_blend: max_blend.unwrap_or(d.max_blend),
                ..d
            },
        };
        o.validate().map_err(plan_to_py)?;
        let world = self.world.clone();
        let path = py.detach(|| {
            let mut cd = ftarm_plan::CollisionData::new(&world);
            ftarm_plan::smooth(&world, &mut cd, &self.path, &o)
        });
        Ok(SmoothedPath {
            path,
            model: self.world.model.clone(),
            tool_corners: None,
        })
    }

    /// Smooth the path in the tool point's 3-D workspace: the tool's corners become quadratic
    /// Bezier curves (Eqs. 2-4 in 3-D; `blend` share of the shorter segment, at most
    /// `max_blend` m), which the arm follows by position-only IK every `spacing` m, moving no
    /// joint more than `max_joint_step` between samples, every segment certified; where that
    /// fails the blends around it are halved. The samples are then joined with small joint-space
    /// blends so the path can be retimed. Best on paths planned with space="workspace"; raises
    /// PlanningError when no blend at all can be followed.
    /// `options`: a `ToolSmoothingOptions` (or a dict with its keys), or the keywords, the rest
    /// its defaults.
    #[pyo3(signature = (blend = None, max_blend = None, spacing = None, max_joint_step = None, options = None))]
    fn smooth_tool(
        &self,
        py: Python<'_>,
        blend: Option<f64>,
        max_blend: Option<f64>,
        spacing: Option<f64>,
        max_joint_step: Option<f64>,
        options: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<SmoothedPath> {
        if !self.success {
            return Err(plan_to_py(ftarm_plan::PlanError::Planning {
                what: "smooth_tool".into(),
                message: format!("there is no path to smooth ({})", self.reason),
            }));
        }
        let d = ftarm_plan::ToolSmoothOptions::default();
        let o = match options {
            Some(v) => {
                crate::options::refuse_keywords(
                    &[
                        ("blend", blend.is_some()),
                        ("max_blend", max_blend.is_some()),
                        ("spacing", spacing.is_some()),
                        ("max_joint_step", max_joint_step.is_some()),
                    ],
                    "options",
                    "ftarm.ToolSmoothingOptions(spacing=0.01)",
                )?;
                crate::options::section_from_py(v, "options", "smooth_tool", "smoothing.tool")?
            }
            None => ftarm_plan::ToolSmoothOptions {
                blend: blend.unwrap_or(d.blend),
                max_blend: max_blend.unwrap_or(d.max_blend),
                spacing: spacing.unwrap_or(d.spacing),
                max_joint_step: max_joint_step.unwrap_or(d.max_joint_step),
                ..d
            },
        };
        let world = self.world.clone();
        let (tool, path) = py
            .detach(|| {
                let mut cd = ftarm_plan::CollisionData::new(&world);
                let tool = ftarm_plan::smooth_tool_path(&world, &mut cd, &self.path, &o)?;
                let path = tool.success.then(|| {
                    ftarm_plan::smooth(
                        &world,
                        &mut cd,
                        &tool.q,
                        &ftarm_plan::SmoothOptions::default(),
                    )
                });
                Ok((tool, path))
            })
            .map_err(plan_to_py)?;
        let Some(path) = path else {
            return Err(plan_to_py(ftarm_plan::PlanError::Planning {
                what: "smooth_tool".into(),
                message: tool.reason,
            }));
        };
        Ok(SmoothedPath {
            path,
            model: self.world.model.clone(),
            tool_corners: Some((tool.blends, tool.corners_kept)),
        })
    }

    /// Time-parameterise the waypoint path as it is (stopping at every corner); smooth it
    /// first for a path that keeps moving. See `SmoothedPath.retime`.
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
        if !self.success {
            return Err(plan_to_py(ftarm_plan::PlanError::Planning {
                what: "retime".into(),
                message: format!("there is no path to retime ({})", self.reason),
            }));
        }
        let o = retime_options(
            &self.world.model,
            RetimeArgs {
                velocity_limits,
                acceleration_limits,
                velocity_scale,
                dt,
                options,
            },
        )?;
        let path = ftarm_plan::SmoothPath::polyline(&self.path);
        let t = py
            .detach(|| ftarm_plan::retime(&path, &o))
            .map_err(plan_to_py)?;
        Ok(Trajectory {
            inner: t,
            dof: self.dof,
        })
    }

    fn __repr__(&self) -> String {
        if self.success {
            format!(
                "PlanResult({}, success=True, {} waypoints, {:.3} rad, {:.2} ms)",
                self.planner,
                self.path.len(),
                joint_length(&self.path),
                self.planning_time * 1e3
            )
        } else {
            format!(
                "PlanResult({}, success=False, reason={:?})",
                self.planner, self.reason
            )
        }
    }
}

/// Table 1's metrics (see `PlanResult.metrics`) of configurations `q` (N, dof) taken in order
/// along a path, dense enough to stand for it, in `world` with `scene`'s radiation sources.
#[pyfunction]
#[pyo3(signature = (world, scene, q, attenuation = 0.0))]
pub fn path_metrics<'py>(
    py: Python<'py>,
    world: &CollisionWorld,
    scene: &Scene,
    q: &Bound<'py, PyAny>,
    attenuation: f64,
) -> PyResult<Bound<'py, PyDict>> {
    world
        .world
        .check_scene(&scene.inner.obstacles, "scene")
        .map_err(plan_to_py)?;
    let dof = world.world.dof();
    let states = crate::arrays::read_states(q, "q", dof)?;
    let data = states.data();
    let rows: Vec<Vec<f64>> = (0..states.rows.unwrap_or(1))
        .map(|k| data[k * dof..(k + 1) * dof].to_vec())
        .collect();
    if rows.is_empty() {
        return Err(input_error("q: needs at least one configuration"));
    }
    let w = world.world.clone();
    let m = py
        .detach(|| {
            ftarm_plan::planners::metrics::path_metrics(&w, &scene.inner, &rows, attenuation)
        })
        .map_err(plan_to_py)?;
    metrics_dict(py, &m)
}

pub fn metrics_dict<'py>(
    py: Python<'py>,
    m: &ftarm_plan::planners::metrics::PathMetrics,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("motion_performance", 100.0 * m.motion_performance)?;
    d.set_item("min_clearance", m.min_clearance)?;
    d.set_item("tool_length", m.tool_length)?;
    d.set_item("tool_max_curvature", m.tool_max_curvature)?;
    d.set_item("max_dose_rate", m.max_dose_rate)?;
    d.set_item("samples", m.samples)?;
    Ok(d)
}

fn joint_vector(
    obj: Option<&Bound<'_, PyAny>>,
    fallback: Option<Vec<f64>>,
    arg: &str,
    dof: usize,
) -> PyResult<Vec<f64>> {
    match obj {
        Some(o) => crate::arrays::read_exact(o, arg, &[dof]),
        None => fallback
            .ok_or_else(|| input_error(format!("{arg}: not given, and the scene carries none"))),
    }
}

/// Plan a collision-free path for `robot` in `scene` from `start` to `goal` (defaults: the
/// scene's own). `planner` is an options object (`ftarm.IastarOptions(weights=...)`,
/// `ftarm.RrtConnectOptions(seed=...)`, ...: the scenario's `[planner.NAME]`, defaults and
/// all) or a dict `{"iastar": {...}}` with the same keys; or, the keyword form, a name whose
/// options are the keywords below. The planners: "iastar" (the paper's improved A*, cost of
/// Eq. 1 with `weights` (l1, l2, l3), default (0.6, 0.3, 0.1)), "astar" (plain A*: uniform
/// cost, no shortcuts), "rrt" or "rrtconnect" (sampling, seeded by `seed`, edges at most
/// `range` rad; RRT's `goal_bias`) or "sa" (simulated annealing over 4 waypoints, seeded) or
/// "teb" (a timed elastic band of 12 poses and their time intervals, optimised together;
/// later bands through seeded random configurations; `PlanResult.times` holds its time
/// stamps). The improved A* passes `seed` to its RRT-Connect fallback (where its lattice
/// search gives up, as in narrow passages); plain A* ignores it. `space`: the A*
/// planners search the joint-space lattice (step `resolution` rad, "joint") or the tool
/// point's 3-D grid ("workspace": step `workspace_resolution` m, each node an IK solution
/// moving no joint more than `max_joint_step` from its parent; the whole arm checked); in the
/// options form, `IastarWorkspaceOptions`. Keywords left out take the options' defaults.
/// `world`: a `CollisionWorld` built once for this robot and scene (its obstacles must be the
/// scene's, and `padding`, when given, its padding); without it a world is built with
/// `padding` (m, default 0).
#[pyfunction]
#[pyo3(signature = (robot, scene, start = None, goal = None, planner = None, weights = None, resolution = None, inflation = None, time_limit = None, max_expansions = None, edge_check = None, attenuation = None, padding = None, seed = None, world = None, range = None, goal_bias = None, max_samples = None, space = None, workspace_resolution = None, max_joint_step = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    robot: &Robot,
    scene: &Scene,
    start: Option<&Bound<'_, PyAny>>,
    goal: Option<&Bound<'_, PyAny>>,
    planner: Option<&Bound<'_, PyAny>>,
    weights: Option<&Bound<'_, PyAny>>,
    resolution: Option<f64>,
    inflation: Option<f64>,
    time_limit: Option<f64>,
    max_expansions: Option<i128>,
    edge_check: Option<&str>,
    attenuation: Option<f64>,
    padding: Option<f64>,
    seed: Option<i128>,
    world: Option<&CollisionWorld>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    max_samples: Option<i128>,
    space: Option<&str>,
    workspace_resolution: Option<f64>,
    max_joint_step: Option<f64>,
) -> PyResult<PlanResult> {
    let model = robot.model.clone();
    let dof = model.dof();
    if dof == 0 {
        return Err(input_error(
            "robot: has no moving joints: there is nothing to plan",
        ));
    }
    let start = joint_vector(start, scene.inner.start.clone(), "start", dof)?;
    let goal = joint_vector(goal, scene.inner.goal.clone(), "goal", dof)?;
    let name = match planner {
        None => Some("iastar".to_string()),
        Some(p) => p.extract::<String>().ok(),
    };
    let spec = match (name, planner) {
        (Some(name), _) => keyword_planner(
            &name,
            KeywordOptions {
                weights,
                resolution,
                inflation,
                time_limit,
                max_expansions,
                edge_check,
                attenuation,
                seed,
                range,
                goal_bias,
                max_samples,
                space,
                workspace_resolution,
                max_joint_step,
            },
        )?,
        (None, Some(options)) => {
            crate::options::refuse_keywords(
                &[
                    ("weights", weights.is_some()),
                    ("resolution", resolution.is_some()),
                    ("inflation", inflation.is_some()),
                    ("time_limit", time_limit.is_some()),
                    ("max_expansions", max_expansions.is_some()),
                    ("edge_check", edge_check.is_some()),
                    ("attenuation", attenuation.is_some()),
                    ("seed", seed.is_some()),
                    ("range", range.is_some()),
                    ("goal_bias", goal_bias.is_some()),
                    ("max_samples", max_samples.is_some()),
                    ("space", space.is_some()),
                    ("workspace_resolution", workspace_resolution.is_some()),
                    ("max_joint_step", max_joint_step.is_some()),
                ],
                "planner",
                "ftarm.IastarOptions(inflation=3.0)",
            )?;
            crate::options::section_from_py::<PlannerSpec>(options, "planner", "plan", "planner")?
        }
        (None, None) => unreachable!("no planner is the default name"),
    };
    let s = &scene.inner;
    let world: Arc<ftarm_plan::CollisionWorld> = match world {
        Some(w) => {
            let w = &w.world;
            w.check_model(&model, "world").map_err(plan_to_py)?;
            w.check_scene(&s.obstacles, "world").map_err(plan_to_py)?;
            if let Some(p) = padding {
                if p != w.padding {
                    return Err(input_error(format!(
                        "padding: {p} m was given, but the world was built with padding {} m; \
                         build the world with this padding, or leave padding out",
                        w.padding
                    )));
                }
            }
            w.clone()
        }
        None => {
            let opts = WorldOptions {
                padding: padding.unwrap_or(0.0),
                ..WorldOptions::default()
            };
            Arc::new(
                py.detach(|| ftarm_plan::CollisionWorld::new(model.clone(), &s.obstacles, &opts))
                    .map_err(plan_to_py)?,
            )
        }
    };
    let chosen = spec.planner();
    let r = py
        .detach(|| chosen.plan(&world, s, &start, &goal))
        .map_err(plan_to_py)?;
    // A start or goal that cannot be planned from is raised (PlanningError), as it always was.
    if matches!(
        r.status,
        ftarm_plan::PlanStatus::InvalidStart | ftarm_plan::PlanStatus::InvalidGoal
    ) {
        return Err(Python::attach(|py| {
            crate::errors::ftarm_error(py, "PlanningError", r.reason.clone())
        }));
    }
    let mut data = ftarm_model::Data::new(&model);
    let tool = model.default_frame();
    let tool_path = r
        .path
        .iter()
        .map(|q| {
            let x = frame_forward_kinematics(&model, &mut data, q, tool);
            [x.translation.x, x.translation.y, x.translation.z]
        })
        .collect();
    Ok(PlanResult {
        success: r.success(),
        status: r.status.name(),
        reason: r.reason,
        planner: spec.name().to_string(),
        path: r.path,
        tool: tool_path,
        nodes_expanded: r.nodes_expanded,
        planning_time: r.planning_time,
        cost: r.cost,
        times: r.times,
        dof,
        world,
    })
}

/// The keyword form's values (None: the options' default).
struct KeywordOptions<'a, 'py> {
    weights: Option<&'a Bound<'py, PyAny>>,
    resolution: Option<f64>,
    inflation: Option<f64>,
    time_limit: Option<f64>,
    max_expansions: Option<i128>,
    edge_check: Option<&'a str>,
    attenuation: Option<f64>,
    seed: Option<i128>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    max_samples: Option<i128>,
    space: Option<&'a str>,
    workspace_resolution: Option<f64>,
    max_joint_step: Option<f64>,
}

/// The planner the keyword form names, as the options object it stands for. A keyword the
/// named planner does not take is an error, not ignored.
fn keyword_planner(planner: &str, k: KeywordOptions<'_, '_>) -> PyResult<PlannerSpec> {
    use ftarm_plan::planners::{annealing, rrt, teb, workspace};
    let lattice = AStarOptions::default();
    let sampling = rrt::RrtOptions::default();
    let seed = k.seed.map(|s| crate::whole::seed(s, "seed")).transpose()?;
    let max_expansions = crate::whole::count(
        k.max_expansions.unwrap_or(lattice.max_expansions as i128),
        "max_expansions",
    )?;
    let max_samples = crate::whole::count(
        k.max_samples.unwrap_or(sampling.max_samples as i128),
        "max_samples",
    )?;
    let is_lattice = matches!(planner, "iastar" | "astar");
    let weights = match k.weights {
        Some(_) if planner != "iastar" => {
            return Err(input_error(format!(
                "weights: Eq. 1's weights are the improved A*'s (planner='iastar'); '{planner}' \
                 does not use them"
            )));
        }
        Some(w) => crate::arrays::read_tuple::<3>(w, "weights")?,
        None => lattice.weights,
    };
    let resolution = k.resolution.unwrap_or(lattice.resolution);
    // The lattice step, and a quarter of it for sampled edges: no finer than the bound.
    if !(resolution.is_finite() && resolution >= 4.0 * ftarm_model::limits::MIN_RESOLUTION) {
        return Err(input_error(format!(
            "resolution: must be finite and at least {:e} rad, got {resolution}",
            4.0 * ftarm_model::limits::MIN_RESOLUTION
        )));
    }
    let workspace = match (k.space.unwrap_or("joint"), is_lattice) {
        ("joint", _) => false,
        ("workspace", true) => true,
        ("workspace", false) => {
            return Err(input_error(format!(
                "space: 'workspace' is a search space of the A* planners (iastar, astar), not of '{planner}'"
            )));
        }
        (other, _) => {
            return Err(input_error(format!(
                "space: expected 'joint' or 'workspace', got '{other}'"
            )));
        }
    };
    let grid = workspace::WorkspaceOptions::default();
    let workspace_resolution = k.workspace_resolution.unwrap_or(grid.resolution);
    if workspace && !(workspace_resolution.is_finite() && workspace_resolution >= 1e-4) {
        return Err(input_error(format!(
            "workspace_resolution: must be finite and at least 1e-4 m, got {workspace_resolution}"
        )));
    }
    let edge_mode = match k.edge_check.unwrap_or("certified") {
        "certified" => EdgeMode::Certified,
        "sampled" => EdgeMode::Sampled {
            resolution: resolution / 4.0,
        },
        other => {
            return Err(input_error(format!(
                "edge_check: expected 'certified' or 'sampled', got '{other}'"
            )));
        }
    };
    let attenuation = k.attenuation.unwrap_or(lattice.attenuation);
    if !(attenuation.is_finite() && attenuation >= 0.0) {
        return Err(input_error(format!(
            "attenuation: must be >= 0, got {attenuation}"
        )));
    }
    let time_limit = k.time_limit.unwrap_or(lattice.time_limit);
    let inflation = k.inflation.unwrap_or(lattice.inflation);
    let astar = AStarOptions {
        weights,
        resolution,
        inflation,
        time_limit,
        max_expansions,
        edge_mode,
        shortcut: true,
        attenuation,
        seed: seed.unwrap_or(lattice.seed),
        ..lattice.clone()
    };
    let grid = workspace::WorkspaceOptions {
        weights,
        resolution: workspace_resolution,
        inflation,
        max_joint_step: k.max_joint_step.unwrap_or(grid.max_joint_step),
        time_limit,
        max_expansions,
        edge_mode,
        shortcut: true,
        attenuation,
    };
    let sampling = rrt::RrtOptions {
        seed: seed.unwrap_or(sampling.seed),
        range: k.range.unwrap_or(sampling.range),
        goal_bias: k.goal_bias.unwrap_or(sampling.goal_bias),
        time_limit,
        max_samples,
        edge_mode,
    };
    Ok(match planner {
        "iastar" if workspace => PlannerSpec::IastarWorkspace(grid),
        "astar" if workspace => PlannerSpec::AstarWorkspace(grid),
        "iastar" => PlannerSpec::Iastar(astar),
        "astar" => PlannerSpec::Astar(astar),
        "rrt" => PlannerSpec::Rrt(sampling),
        "rrtconnect" => PlannerSpec::Rrtconnect(sampling),
        "sa" => PlannerSpec::Sa(annealing::AnnealingOptions {
            seed: seed.unwrap_or_default(),
            time_limit,
            edge_mode,
            ..Default::default()
        }),
        "teb" => PlannerSpec::Teb(teb::TebOptions {
            seed: seed.unwrap_or_default(),
            time_limit,
            edge_mode,
            ..Default::default()
        }),
        other => {
            return Err(input_error(format!(
                "planner: unknown '{other}' (available: iastar, astar, rrt, rrtconnect, sa, teb; \
                 or an options object such as ftarm.IastarOptions())"
            )));
        }
    })
}
