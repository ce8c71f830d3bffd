//! The scenario's option sections by name (`controller.ntsm`, `planner.iastar`, `monitor`):
//! each is a typed struct of a core crate, with its defaults written once there. The
//! bindings build their options classes from these: the defaults, and a check of given
//! values with the same errors as a scenario file.

use crate::error::{Result, field};
use crate::scenario::{FaultDrawOptions, RetimingSpec, SimulationSpec, SupervisorOptions};
use ftarm_control::{
    ComputedTorqueOptions, MonitorOptions, MpcOptions, NtsmOptions, PidOptions, SmcOptions,
};
use ftarm_plan::planners::annealing::AnnealingOptions;
use ftarm_plan::planners::rrt::RrtOptions;
use ftarm_plan::planners::teb::TebOptions;
use ftarm_plan::planners::workspace::WorkspaceOptions;
use ftarm_plan::{AStarOptions, SmoothOptions, ToolSmoothOptions, WorldOptions};
use serde::{Serialize, de::DeserializeOwned};
use serde_json::Value;

/// Every option section, as a scenario names it.
pub const SECTIONS: &[&str] = &[
    "controller.ct",
    "controller.pid",
    "controller.smc",
    "controller.ntsm",
    "controller.mpc",
    "planner.iastar",
    "planner.astar",
    "planner.iastar_workspace",
    "planner.astar_workspace",
    "planner.rrt",
    "planner.rrtconnect",
    "planner.sa",
    "planner.teb",
    "smoothing.joint",
    "smoothing.tool",
    "retiming",
    "simulation",
    "monitor",
    "supervisor",
    "collision",
    "random_faults",
];

/// `value` read as the schema's `T` at `section` (a scenario's table, or an options argument
/// of the bindings: `planner`, `controller`, `monitor`): errors name `section.field`.
pub fn read<T: DeserializeOwned>(value: Value, source: &str, section: &str) -> Result<T> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." {
            section.to_string()
        } else if path.starts_with('[') {
            format!("{section}{path}")
        } else {
            format!("{section}.{path}")
        };
        let message = e.inner().to_string();
        field(source, &at, message.lines().next().unwrap_or_default())
    })
}

/// `value` read as a T (its defaults filling what is left out) and written back; None: the
/// defaults. Errors name `section.field`.
fn through<T: Default + Serialize + DeserializeOwned>(
    value: Option<Value>,
    source: &str,
    section: &str,
) -> Result<Value> {
    let t: T = match value {
        None => T::default(),
        Some(v) => read(v, source, section)?,
    };
    Ok(serde_json::to_value(t).expect("every option struct has a JSON form"))
}

/// A section's values: `value`'s (checked, defaults filled) or, with None, the defaults.
pub fn section_values(section: &str, value: Option<Value>, source: &str) -> Result<Value> {
    let s = source;
    match section {
        "controller.ct" => through::<ComputedTorqueOptions>(value, s, section),
        "controller.pid" => through::<PidOptions>(value, s, section),
        "controller.smc" => through::<SmcOptions>(value, s, section),
        "controller.ntsm" => through::<NtsmOptions>(value, s, section),
        "controller.mpc" => through::<MpcOptions>(value, s, section),
        "planner.iastar" | "planner.astar" => through::<AStarOptions>(value, s, section),
        "planner.iastar_workspace" | "planner.astar_workspace" => {
            through::<WorkspaceOptions>(value, s, section)
        }
        "planner.rrt" | "planner.rrtconnect" => through::<RrtOptions>(value, s, section),
        "planner.sa" => through::<AnnealingOptions>(value, s, section),
        "planner.teb" => through::<TebOptions>(value, s, section),
        "smoothing.joint" => through::<SmoothOptions>(value, s, section),
        "smoothing.tool" => through::<ToolSmoothOptions>(value, s, section),
        "retiming" => through::<RetimingSpec>(value, s, section),
        "simulation" => through::<SimulationSpec>(value, s, section),
        "monitor" => through::<MonitorOptions>(value, s, section),
        "supervisor" => through::<SupervisorOptions>(value, s, section),
        "collision" => through::<WorldOptions>(value, s, section),
        "random_faults" => through::<FaultDrawOptions>(value, s, section),
        other => Err(field(
            source,
            "section",
            format!("unknown '{other}' (sections: {})", SECTIONS.join(", ")),
        )),
    }
}
