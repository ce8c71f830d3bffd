//! Errors of the planning crate. Each names the argument, field, obstacle or pair at fault.

/// What went wrong in building a scene or collision world, or in planning.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A scene description (dict or file) with a missing or bad field.
    #[error("scene: {field}: {message}")]
    Scene { field: String, message: String },
    /// A mesh file that cannot be read or holds no usable geometry.
    #[error("mesh '{path}': {message}")]
    Mesh { path: String, message: String },
    /// A bad argument of a query or planner.
    #[error("{arg}: {message}")]
    Input { arg: String, message: String },
    /// A start or goal that cannot be planned from (in collision, outside the limits).
    #[error("{what}: {message}")]
    Planning { what: String, message: String },
    #[error(transparent)]
    Model(#[from] ftarm_model::ModelError),
}

pub type Result<T> = std::result::Result<T, PlanError>;

pub(crate) fn input(arg: &str, message: impl Into<String>) -> PlanError {
    PlanError::Input {
        arg: arg.to_string(),
        message: message.into(),
    }
}
