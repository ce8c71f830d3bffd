//! Running a scenario: build what it names, plan, and execute under the fault-tolerant
//! supervisor.

pub mod control;
pub mod events;
pub mod motion;
mod report;
pub mod setup;
pub mod supervisor;

pub use events::{Event, EventKind};
pub use setup::Setup;
pub use supervisor::{MotionRecord, Progress, RunResult, RunStatus, run, run_with_progress};
