//! Errors of the system layer. Each names the file and the field's path at fault.

/// What went wrong in reading a scenario or building what it names.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    /// A scenario field that is unknown, of the wrong type or out of its range.
    #[error("{source_name}: {path}: {message}")]
    Scenario {
        /// The file, or `<string>` for text given directly.
        source_name: String,
        /// The field's path, e.g. `planner.iastar.weights[2]`; `(document)` for the whole.
        path: String,
        /// What was expected and what was found.
        message: String,
    },
    /// A file that cannot be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// From the planning crate (a scene, a mesh, a planner's option).
    #[error(transparent)]
    Plan(#[from] ftarm_plan::PlanError),
    /// From the robot model (a URDF).
    #[error(transparent)]
    Model(#[from] ftarm_model::ModelError),
    /// From the control crate (a controller's option, or a run that diverged).
    #[error(transparent)]
    Control(#[from] ftarm_control::ControlError),
}

/// Results of the system layer.
pub type Result<T> = std::result::Result<T, SystemError>;

/// A scenario error at `path`.
pub(crate) fn field(source_name: &str, path: &str, message: impl Into<String>) -> SystemError {
    SystemError::Scenario {
        source_name: source_name.to_string(),
        path: if path.is_empty() {
            "(document)".into()
        } else {
            path.to_string()
        },
        message: message.into(),
    }
}
