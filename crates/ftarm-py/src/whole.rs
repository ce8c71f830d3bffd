//! Whole-number arguments (seeds, counts, limits): taken as Python ints of any sign (`i128`,
//! so that the signature keeps its literal default) and range-checked where they are used,
//! so that `seed=-1` is an ftarm error naming `seed`, not a bare OverflowError.

use crate::errors::input_error;
use pyo3::prelude::*;

/// As a count (>= 0); `arg` names it in the error.
pub fn count(v: i128, arg: &str) -> PyResult<usize> {
    usize::try_from(v)
        .map_err(|_| input_error(format!("{arg}: must be a whole number >= 0, got {v}")))
}

/// As a seed (0 to 2^64 - 1); `arg` names it in the error.
pub fn seed(v: i128, arg: &str) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| {
        input_error(format!(
            "{arg}: must be a whole number from 0 to 2^64 - 1, got {v}"
        ))
    })
}
