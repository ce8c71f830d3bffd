//! Rust errors to Python exceptions: the tree under `ftarm.Error` defined in `ftarm/errors.py`.

use ftarm_model::ModelError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// Raise `ftarm.errors.<name>(msg)`.
pub fn ftarm_error(py: Python<'_>, name: &'static str, msg: String) -> PyErr {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    let cls = MODULE
        .get_or_try_init(py, || py.import("ftarm.errors").map(Bound::unbind))
        .and_then(|m| m.bind(py).getattr(name))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match cls {
        Ok(cls) => PyErr::from_type(cls, msg),
        Err(e) => e,
    }
}

/// A bad argument: `ftarm.InputError`, a `ValueError`.
pub fn input_error(msg: impl Into<String>) -> PyErr {
    Python::attach(|py| ftarm_error(py, "InputError", msg.into()))
}

pub fn to_py(e: ModelError) -> PyErr {
    let msg = e.to_string();
    let kind = match e {
        ModelError::UrdfRead { .. } | ModelError::MeshNotFound { .. } => "UrdfFileError",
        ModelError::UrdfParse { .. } | ModelError::UrdfElement { .. } => "UrdfError",
        _ => "InputError",
    };
    Python::attach(|py| ftarm_error(py, kind, msg))
}

/// A non-finite result: `ftarm.NumericalError`, an `ArithmeticError`.
pub fn numerical_error(msg: impl Into<String>) -> PyErr {
    Python::attach(|py| ftarm_error(py, "NumericalError", msg.into()))
}

/// Errors of the planning crate: scene fields (`SceneError`), mesh files (`MeshError`),
/// arguments (`InputError`), starts and goals that cannot be planned from (`PlanningError`).
pub fn plan_to_py(e: ftarm_plan::PlanError) -> PyErr {
    use ftarm_plan::PlanError;
    let msg = e.to_string();
    let kind = match e {
        PlanError::Scene { .. } => "SceneError",
        PlanError::Mesh { .. } => "MeshError",
        PlanError::Input { .. } => "InputError",
        PlanError::Planning { .. } => "PlanningError",
        PlanError::Model(m) => return to_py(m),
    };
    Python::attach(|py| ftarm_error(py, kind, msg))
}
