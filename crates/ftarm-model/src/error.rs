use std::path::PathBuf;

/// Errors of the robot model crate. Each names the file, element, argument or field at fault.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("cannot read URDF file {path}: {message}")]
    UrdfRead { path: PathBuf, message: String },
    #[error("invalid URDF {source_name}: {message}")]
    UrdfParse {
        source_name: String,
        message: String,
    },
    #[error("invalid URDF {source_name}: {element}: {message}")]
    UrdfElement {
        source_name: String,
        element: String,
        message: String,
    },
    #[error("link '{link}': mesh '{path}' not found (searched: {searched})")]
    MeshNotFound {
        link: String,
        path: String,
        searched: String,
    },
    #[error("unknown joint '{0}'")]
    UnknownJoint(String),
    #[error("unknown frame '{0}'")]
    UnknownFrame(String),
    #[error("unknown built-in robot '{name}' (available: {available})")]
    UnknownBuiltin { name: String, available: String },
    #[error("{arg}: expected length {expected}, got {got}")]
    Dimension {
        arg: String,
        expected: usize,
        got: usize,
    },
    #[error("{arg}[{index}] is not finite ({value})")]
    NonFinite {
        arg: String,
        index: usize,
        value: f64,
    },
    #[error("{arg}: {message}")]
    InvalidArgument { arg: String, message: String },
}

pub type Result<T> = std::result::Result<T, ModelError>;

/// Check that `x` has `expected` entries, all finite.
pub fn check_vector(arg: &str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(ModelError::Dimension {
            arg: arg.to_string(),
            expected,
            got: x.len(),
        });
    }
    check_finite(arg, x)
}

/// Check that every entry of `x` is finite.
pub fn check_finite(arg: &str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(ModelError::NonFinite {
            arg: arg.to_string(),
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}
