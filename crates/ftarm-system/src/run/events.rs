//! What happened in a run, in order: the supervisor's record of faults and its answers.

use serde::Serialize;

/// The kind of an [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The first motion was planned (at time 0).
    Planned,
    /// A fault began, as injected (the scenario's onset).
    FaultOnset,
    /// The monitor's alarm: something is wrong on this joint.
    Detected,
    /// The monitor named the fault's type (and size).
    Isolated,
    /// The fault is answered without stopping (compensated, or a sensor replaced).
    Accommodated,
    /// The arm is brought to rest along its path.
    Stopping,
    /// Every joint is at rest.
    AtRest,
    /// A free-swinging joint's brake was applied where the joint came to rest.
    BrakeApplied,
    /// A new motion was planned for the arm that remains.
    Replanned,
    /// The motion goes on (after a replan).
    Resumed,
    /// The goal cannot be reached with the joints left; the arm holds where it stopped.
    Infeasible,
    /// The last motion ended and the tool is at the goal, within the tolerances.
    GoalReached,
    /// The last motion ended with the tool off the goal.
    GoalMissed,
    /// The run was stopped at the longest duration allowed.
    TimeLimit,
    /// The plant left its valid range; the run ends there.
    Diverged,
}

/// One event: when (s, simulated), what, on which joint, and the details. Events are the
/// same for the same seed (wall-clock times are in the metrics, not here).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Event {
    /// Simulated time (s).
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
    /// The joint concerned, by name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint: Option<String>,
    /// Details for a reader.
    pub detail: String,
}

/// The events of a run as they are told, naming joints by the robot's names.
pub(crate) struct EventLog {
    pub events: Vec<Event>,
    joint_names: Vec<String>,
}

impl EventLog {
    /// An empty log for a robot whose joints (after the root) are `joint_names[1..]`.
    pub fn new(joint_names: &[String]) -> EventLog {
        EventLog {
            events: Vec::new(),
            joint_names: joint_names[1..].to_vec(),
        }
    }

    /// Tell an event (joint: an index into the arm's joints).
    pub fn push(&mut self, t: f64, kind: EventKind, joint: Option<usize>, detail: String) {
        self.events.push(Event {
            t,
            kind,
            joint: joint.map(|j| self.joint_names[j].clone()),
            detail,
        });
    }

    /// The events in time order (a diagnosis is told at its isolation, with its alarm's
    /// earlier time).
    pub fn into_sorted(mut self) -> Vec<Event> {
        self.events.sort_by(|a, b| a.t.total_cmp(&b.t));
        self.events
    }
}
