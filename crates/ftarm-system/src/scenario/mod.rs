//! The scenario: everything one run needs, in one schema. Each section is a serde struct with
//! its defaults (and units) written once; unknown keys are errors; TOML is read and written.
//!
//! ```toml
//! name = "three boxes"
//! [robot]
//! builtin = "ur5"                 # or urdf = "arm.urdf", package_dirs = ["..."]
//! [scene]
//! builtin = "seed3boxes"          # or file = "cell.json"; plus obstacles/sources inline
//! [task]                          # start, goal: joint values (default: the scene's)
//! [planner.iastar]                # one of iastar, astar, iastar_workspace, astar_workspace,
//! weights = [0.6, 0.3, 0.1]       #   rrt, rrtconnect, sa, teb; its own options
//! [smoothing.joint]               # joint, tool or "none"
//! [retiming]
//! velocity_scale = 0.5
//! [controller.ntsm]               # ct, pid, smc, ntsm or mpc; gains once or per joint
//! eta1 = 60.0
//! [simulation]
//! dt = 0.001
//! [[faults]]
//! kind = "additive"
//! joint = "shoulder_lift_joint"
//! onset = 1.0
//! magnitude = 20.0
//! ```

mod controller;
mod fault;
mod planner;
pub mod random;
mod robot;
mod scene;
pub mod sections;
mod simulation;
mod supervisor;
mod task;

pub use controller::ControllerSpec;
pub use fault::{FaultKindName, FaultSpec, JointRef, ProfileName};
pub use ftarm_control::MonitorOptions;
pub use ftarm_plan::WorldOptions;
pub use planner::{PlannerSpec, SmoothingSpec};
pub use random::{DrawnKind, FaultDrawOptions, random_fault_scenario};
pub use robot::RobotSpec;
pub use scene::SceneSpec;
pub use simulation::{RetimingSpec, SimulationSpec};
pub use supervisor::{ReplanGoal, SupervisorOptions};
pub use task::{PoseSpec, TaskSpec};

use crate::error::{Result, SystemError, field};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The largest seed a scenario holds: TOML's integers are i64, and a scenario must read back
/// from the file it writes.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// The scenarios shipped with ftarm: name and TOML text.
const BUILTIN: &[(&str, &str)] = &[
    (
        "hotcell",
        include_str!("../../assets/scenarios/hotcell.toml"),
    ),
    (
        "seed3boxes",
        include_str!("../../assets/scenarios/seed3boxes.toml"),
    ),
    (
        "indoor_table",
        include_str!("../../assets/scenarios/indoor_table.toml"),
    ),
    (
        "outdoor_yard",
        include_str!("../../assets/scenarios/outdoor_yard.toml"),
    ),
    (
        "fault_tolerance",
        include_str!("../../assets/scenarios/fault_tolerance.toml"),
    ),
];

/// One run: the robot, its scene and task, how to plan, smooth and retime, and how to
/// simulate it under which faults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// A name for reports.
    pub name: String,
    /// What the scenario is for.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The arm.
    pub robot: RobotSpec,
    /// Its surroundings: obstacles and radiation sources.
    pub scene: SceneSpec,
    /// How collisions are checked (padding, pairs left out).
    pub collision: WorldOptions,
    /// Where it starts and where it goes.
    pub task: TaskSpec,
    /// The planner, with its own options.
    pub planner: PlannerSpec,
    /// How the planned path is smoothed.
    pub smoothing: SmoothingSpec,
    /// How the smoothed path is timed.
    pub retiming: RetimingSpec,
    /// The controller, with its own options.
    pub controller: ControllerSpec,
    /// The closed loop's period, plant and sensing.
    pub simulation: SimulationSpec,
    /// The fault monitor: detection, isolation and the estimates the controller sees.
    pub monitor: MonitorOptions,
    /// How the diagnoses are acted on (Fig. 5).
    pub supervisor: SupervisorOptions,
    /// The faults injected in the run.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultSpec>,
    /// Folder against which the scenario's relative paths resolve (the file's); not part of
    /// the schema.
    #[serde(skip)]
    pub base_dir: PathBuf,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "scenario".into(),
            description: String::new(),
            robot: RobotSpec::default(),
            scene: SceneSpec::default(),
            collision: WorldOptions::default(),
            task: TaskSpec::default(),
            planner: PlannerSpec::default(),
            smoothing: SmoothingSpec::default(),
            retiming: RetimingSpec::default(),
            controller: ControllerSpec::default(),
            simulation: SimulationSpec::default(),
            monitor: MonitorOptions::default(),
            supervisor: SupervisorOptions::default(),
            faults: Vec::new(),
            base_dir: PathBuf::from("."),
        }
    }
}

impl Scenario {
    /// A scenario from TOML text; `source_name` names it in errors, relative paths resolve
    /// against `base_dir`.
    pub fn from_toml_str(text: &str, source_name: &str, base_dir: &Path) -> Result<Scenario> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let at = e
                .span()
                .map(|s| {
                    let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                    format!("line {line}")
                })
                .unwrap_or_else(|| "(document)".into());
            field(source_name, &at, format!("not valid TOML: {}", e.message()))
        })?;
        Scenario::from_deserializer(toml::Value::Table(table), source_name, base_dir)
    }

    /// A scenario from a TOML file.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let read = |message: String| SystemError::Read {
            path: path.display().to_string(),
            message,
        };
        let bytes = ftarm_model::limits::read_bounded(path).map_err(|e| read(e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|e| read(format!("not UTF-8 text: {e}")))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scenario::from_toml_str(&text, &path.display().to_string(), base)
    }

    /// A scenario from any serde representation with the same keys (a JSON value, the
    /// bindings' dicts); errors name the field's path.
    pub fn from_deserializer<'de, D>(
        value: D,
        source_name: &str,
        base_dir: &Path,
    ) -> Result<Scenario>
    where
        D: serde::Deserializer<'de>,
        D::Error: std::fmt::Display,
    {
        let mut s: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            // The message's first line: a TOML value's error appends its context lines.
            let message = e.inner().to_string();
            let first = message
                .lines()
                .next()
                .unwrap_or_default()
                .trim()
                .to_string();
            field(source_name, &path, first)
        })?;
        s.base_dir = base_dir.to_path_buf();
        s.validate(source_name)?;
        Ok(s)
    }

    /// The names of the scenarios shipped with ftarm.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A scenario shipped with ftarm (see [`Scenario::builtin_names`]).
    pub fn builtin(name: &str) -> Result<Scenario> {
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            field(
                "scenario",
                "(name)",
                format!(
                    "no built-in scenario '{name}' (available: {})",
                    Scenario::builtin_names().join(", ")
                ),
            )
        })?;
        Scenario::from_toml_str(text, &format!("builtin:{name}"), Path::new("."))
    }

    /// The scenario as TOML; it reads back equal.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("every field of a scenario has a TOML form")
    }

    /// The checks that span fields (each section checks its own values where it is used).
    fn validate(&self, source_name: &str) -> Result<()> {
        if self.simulation.seed > MAX_SEED {
            return Err(field(
                source_name,
                "simulation.seed",
                format!(
                    "must be at most 2^63 - 1 (a scenario file's integers are 64-bit signed), got {}",
                    self.simulation.seed
                ),
            ));
        }
        self.robot.validate(source_name)?;
        self.scene.validate(source_name)?;
        if self.task.goal.is_some() && self.task.goal_pose.is_some() {
            return Err(field(
                source_name,
                "task.goal_pose",
                "give goal (joint values) or goal_pose, not both",
            ));
        }
        if let Some(p) = &self.task.goal_pose {
            for (name, v) in [("xyz", p.xyz), ("rpy", p.rpy)] {
                if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                    return Err(field(
                        source_name,
                        &format!("task.goal_pose.{name}[{k}]"),
                        format!("expected a finite number, got {}", v[k]),
                    ));
                }
            }
        }
        let smoothing = match &self.smoothing {
            SmoothingSpec::Joint(o) => o.validate(),
            SmoothingSpec::Tool(o) => o.validate(),
            SmoothingSpec::None => Ok(()),
        };
        smoothing.map_err(|e| {
            crate::error::in_section(e.into(), source_name, self.smoothing.section())
        })?;
        self.supervisor
            .validate()
            .map_err(|(f, m)| field(source_name, &format!("supervisor.{f}"), m))?;
        for (k, f) in self.faults.iter().enumerate() {
            f.validate(source_name, &format!("faults[{k}]"))?;
        }
        Ok(())
    }
}
