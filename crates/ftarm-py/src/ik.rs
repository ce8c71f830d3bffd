//! `ftarm.IkResult`.

use numpy::PyArray1;
use pyo3::prelude::*;

/// Outcome of `Robot.ik`: the configuration reached and how close it came.
#[pyclass(module = "ftarm._core", frozen, get_all)]
pub struct IkResult {
    /// Joint configuration (dof,): the solution, or the best attempt if `success` is False.
    pub q: Py<PyArray1<f64>>,
    pub success: bool,
    /// Distance from the target position (m).
    pub position_error: f64,
    /// Angle between the reached and target orientations (rad); 0 for position-only.
    pub rotation_error: f64,
    pub iterations: usize,
    pub attempts: usize,
}

impl From<ftarm_model::IkResult> for IkResult {
    fn from(r: ftarm_model::IkResult) -> Self {
        let q = Python::attach(|py| PyArray1::from_vec(py, r.q).unbind());
        Self {
            q,
            success: r.success,
            position_error: r.position_error,
            rotation_error: r.rotation_error,
            iterations: r.iterations,
            attempts: r.attempts,
        }
    }
}

#[pymethods]
impl IkResult {
    fn __repr__(&self) -> String {
        format!(
            "IkResult(success={}, position_error={:.3e}, rotation_error={:.3e}, iterations={}, attempts={})",
            if self.success { "True" } else { "False" },
            self.position_error,
            self.rotation_error,
            self.iterations,
            self.attempts
        )
    }
}
