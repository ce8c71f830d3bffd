//! Whole-number arguments (seeds, counts, limits): read as Python gives them and checked where
//! they are used, so that `seed=-1` is an ftarm error naming `seed`, not a bare OverflowError.

use crate::errors::input_error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

/// A Python int of any sign (up to 128 bits). Anything else is a TypeError, which pyo3 reports
/// with the argument's name.
#[derive(Clone, Copy, Debug)]
pub struct Whole(pub i128);

impl<'a, 'py> FromPyObject<'a, 'py> for Whole {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<pyo3::types::PyBool>() {
            return Err(PyTypeError::new_err(format!(
                "expected a whole number, got {}",
                obj.repr()?
            )));
        }
        obj.extract::<i128>().map(Whole).map_err(|_| {
            let shown = obj.repr().map(|r| r.to_string()).unwrap_or_default();
            PyTypeError::new_err(format!("expected a whole number, got {shown}"))
        })
    }
}

impl Whole {
    /// As a count (>= 0); `arg` names it in the error.
    pub fn count(self, arg: &str) -> PyResult<usize> {
        usize::try_from(self.0).map_err(|_| {
            input_error(format!(
                "{arg}: must be a whole number >= 0, got {}",
                self.0
            ))
        })
    }

    /// As a seed (0 to 2^64 - 1); `arg` names it in the error.
    pub fn seed(self, arg: &str) -> PyResult<u64> {
        u64::try_from(self.0).map_err(|_| {
            input_error(format!(
                "{arg}: must be a whole number from 0 to 2^64 - 1, got {}",
                self.0
            ))
        })
    }
}
