//! `[supervisor]`: how the fault-tolerant supervisor (Fig. 5) acts on the monitor's
//! diagnoses, and when a run counts as having reached its goal.

use serde::{Deserialize, Serialize};

/// What the goal becomes once a joint is lost: the arm that remains has fewer joints than a
/// six-dimensional pose needs, so by default the tool's rotation about its own z axis is
/// left free (an axially symmetric tool or grasp, as a drum or a flask's plug takes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplanGoal {
    /// The tool point's position and the direction of the tool's z axis (5-D).
    PositionAxis,
    /// The whole tool pose (6-D): reachable with five joints only by chance.
    Pose,
    /// The tool point's position only (3-D).
    Position,
}

impl ReplanGoal {
    /// What the goal is, in words.
    pub fn describe(&self) -> &'static str {
        match self {
            ReplanGoal::PositionAxis => "the tool's position and z axis",
            ReplanGoal::Pose => "the whole tool pose",
            ReplanGoal::Position => "the tool's position",
        }
    }
}

/// The supervisor's options; times in s, speeds in rad/s (or m/s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SupervisorOptions {
    /// Run the fault monitor (`[monitor]`) and act on its diagnoses; false: the faults act
    /// and nothing answers them.
    pub enabled: bool,
    /// What the goal becomes after a joint is lost.
    pub replan_goal: ReplanGoal,
    /// The goal's tolerance on the tool point's position (m).
    pub position_tolerance: f64,
    /// The goal's tolerance on the tool's orientation (rad): the whole rotation's angle, or
    /// the z axis' under `position_axis`.
    pub rotation_tolerance: f64,
    /// A joint whose measurement holds still (as `rest_speed` says) for `rest_time` while its
    /// reference is this far away (rad or m) and moves on (ten times `rest_speed`) is taken
    /// as locked, whatever the monitor named it: a servo drive's following-error check. (A
    /// joint that moves but lags is left to the monitor.)
    pub following_error: f64,
    /// Stopping after a joint locks: the stop is planned along the path the arm was on at
    /// this share of its acceleration limits.
    pub stop_acceleration_scale: f64,
    /// The arm counts as at rest when every joint's estimated speed is below this...
    pub rest_speed: f64,
    /// ... for this long.
    pub rest_time: f64,
    /// A free-swinging joint is given this long to come to rest (under gravity, friction or
    /// at its hard stop) before its brake is applied; then the run ends `infeasible`.
    pub free_rest_timeout: f64,
    /// IK attempts (seeded restarts) for the new goal on the arm that remains; the first
    /// collision-free solution within the joint limits is planned to.
    pub ik_restarts: usize,
    /// Simulated time after the last trajectory ends, before the goal is checked.
    pub settle: f64,
    /// The longest run (simulated s); a run that would go on is stopped there.
    pub max_duration: f64,
}

impl Default for SupervisorOptions {
    fn default() -> Self {
        SupervisorOptions {
            enabled: true,
            replan_goal: ReplanGoal::PositionAxis,
            position_tolerance: 1e-3,
            rotation_tolerance: 1e-2,
            following_error: 0.02,
            stop_acceleration_scale: 1.0,
            rest_speed: 0.01,
            rest_time: 0.05,
            free_rest_timeout: 5.0,
            ik_restarts: 100,
            settle: 0.5,
            max_duration: 120.0,
        }
    }
}

impl SupervisorOptions {
    /// Each value within its range; errors name `supervisor.FIELD`.
    pub(crate) fn validate(&self) -> Result<(), (String, String)> {
        let positive = [
            ("position_tolerance", self.position_tolerance),
            ("rotation_tolerance", self.rotation_tolerance),
            ("rest_speed", self.rest_speed),
            ("following_error", self.following_error),
            ("max_duration", self.max_duration),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((name.into(), format!("must be positive, got {v}")));
            }
        }
        let non_negative = [
            ("rest_time", self.rest_time),
            ("free_rest_timeout", self.free_rest_timeout),
            ("settle", self.settle),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err((name.into(), format!("must be >= 0, got {v}")));
            }
        }
        let s = self.stop_acceleration_scale;
        if !(s.is_finite() && s > 0.0 && s <= 1.0) {
            return Err((
                "stop_acceleration_scale".into(),
                format!("must be in (0, 1], got {s}"),
            ));
        }
        if self.max_duration > 3600.0 {
            return Err((
                "max_duration".into(),
                format!("at most 3600 s, got {}", self.max_duration),
            ));
        }
        if self.ik_restarts > 100_000 {
            return Err((
                "ik_restarts".into(),
                format!("at most 100000, got {}", self.ik_restarts),
            ));
        }
        Ok(())
    }
}
