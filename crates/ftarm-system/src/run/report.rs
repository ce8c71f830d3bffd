//! A run's summary as JSON (results.json): the scenario as run, every event, the metrics.

use super::supervisor::RunResult;
use crate::scenario::Scenario;
use serde_json::{Value, json};

impl RunResult {
    /// The metrics: how the run ended, the tool's error to the goal, the faults' detection,
    /// the replans' compute times, the torque against its limits.
    pub fn metrics(&self) -> Value {
        let sim = &self.sim;
        let model = sim.model.as_ref().expect("a run's record keeps its model");
        let dof = model.dof();
        let effort: Vec<f64> = (0..dof).map(|j| model.limits[j + 1].effort).collect();
        // The largest applied and commanded torque per joint, as a share of its limit.
        let share = |rows: &ftarm_control::Rows| -> Vec<f64> {
            (0..dof)
                .map(|j| {
                    let peak = rows.iter().fold(0.0f64, |m, r| m.max(r[j].abs()));
                    if effort[j].is_finite() && effort[j] > 0.0 {
                        peak / effort[j]
                    } else {
                        0.0
                    }
                })
                .collect()
        };
        let saturated = sim
            .tau_command
            .iter()
            .filter(|r| (0..dof).any(|j| effort[j] > 0.0 && r[j].abs() > effort[j]))
            .count();
        let report = sim.diagnosis_report();
        let faults: Vec<Value> = report
            .faults
            .iter()
            .zip(&sim.faults)
            .map(|(o, f)| {
                json!({
                    "joint": model.joint_names[f.joint + 1],
                    "onset": f.onset,
                    "detection_delay": o.detection_delay,
                    "diagnosed_as": o.diagnosed_as,
                    "isolation_delay": o.isolation_delay,
                })
            })
            .collect();
        let replans: Vec<f64> = self
            .motions
            .iter()
            .skip(1)
            .map(|m| m.compute_time)
            .collect();
        json!({
            "status": self.status,
            "reason": self.reason,
            "duration": sim.t.last().copied().unwrap_or(0.0),
            "position_error": self.position_error,
            "rotation_error": self.rotation_error,
            "held_joints": self.held.iter().map(|(j, v)| json!({"joint": model.joint_names[j + 1], "position": v})).collect::<Vec<_>>(),
            "first_plan_time": self.motions.first().map(|m| m.compute_time),
            "replan_times": replans,
            "decision_times": self.decision_times,
            "faults": faults,
            "false_alarms": report.false_alarms.len(),
            "peak_torque_share": share(&sim.tau_actual),
            "peak_command_share": share(&sim.tau_command),
            "saturated_ticks": saturated,
            "rms_error": sim.rms_error(0.0),
        })
    }

    /// results.json: the scenario as run (its TOML text), the events and the metrics.
    pub fn summary(&self, scenario: &Scenario) -> Value {
        json!({
            "scenario": scenario.name,
            "scenario_toml": scenario.to_toml_string(),
            "events": self.events,
            "metrics": self.metrics(),
        })
    }
}
