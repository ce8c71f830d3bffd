//! Errors of the control crate, each naming the argument or field at fault.

#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A bad argument, option, gain or fault description.
    #[error("{arg}: {message}")]
    Input { arg: String, message: String },
    /// The simulation left the physically meaningful: a non-finite state or a runaway speed.
    #[error("simulation diverged at t = {t:.4} s: {message}")]
    Diverged { t: f64, message: String },
    #[error(transparent)]
    Model(#[from] ftarm_model::ModelError),
}

pub type Result<T> = std::result::Result<T, ControlError>;

pub(crate) fn input(arg: &str, message: impl Into<String>) -> ControlError {
    ControlError::Input {
        arg: arg.to_string(),
        message: message.into(),
    }
}
