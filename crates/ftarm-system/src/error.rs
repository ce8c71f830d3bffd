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

/// An out-of-range value found by a core crate, named at its scenario section
/// (`controller.ntsm.eta1[0]`, `monitor.window`, `planner.iastar.resolution`); other errors
/// pass through.
pub(crate) fn in_section(e: SystemError, source_name: &str, section: &str) -> SystemError {
    let (arg, message) = match &e {
        SystemError::Control(ftarm_control::ControlError::Input { arg, message })
        | SystemError::Plan(ftarm_plan::PlanError::Input { arg, message }) => {
            (arg.clone(), message.clone())
        }
        _ => return e,
    };
    // The control crate names the monitor's options `diagnosis.*` and the MPC's `mpc_*`, as
    // `ftarm.simulate` takes them.
    let (section, arg) = match arg.strip_prefix("diagnosis.") {
        Some(rest) => ("monitor".to_string(), rest.to_string()),
        None => (
            section.to_string(),
            arg.strip_prefix("mpc_").unwrap_or(&arg).to_string(),
        ),
    };
    field(source_name, &format!("{section}.{arg}"), message)
}
