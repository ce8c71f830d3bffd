//! numpy in, numpy out: shape and value checks that name the argument at fault.

use crate::errors::input_error;
use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use smallvec::SmallVec;

/// A float64 array read from Python: one vector (`rows == None`) or a batch of rows. Small
/// inputs are copied; a large contiguous batch is read in place under numpy's read borrow.
pub struct States<'py> {
    owned: SmallVec<[f64; 16]>,
    view: Option<PyReadonlyArrayDyn<'py, f64>>,
    pub rows: Option<usize>,
}

impl States<'_> {
    /// All values, row-major.
    #[inline]
    pub fn data(&self) -> &[f64] {
        match &self.view {
            Some(v) => v.as_slice().expect("checked contiguous when read"),
            None => &self.owned,
        }
    }
}

/// `obj` as a float64 numpy array (converting lists and integer or float arrays). Arrays of
/// other kinds (complex, strings, booleans, objects) are refused rather than cast: numpy would
/// drop an imaginary part or parse a string without a word.
fn as_f64_array<'py>(obj: &Bound<'py, PyAny>, arg: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let array = match obj.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => np
            .call_method1("asarray", (obj,))
            .map_err(|e| {
                input_error(format!(
                    "{arg}: cannot be read as an array of numbers ({e})"
                ))
            })?
            .cast_into::<PyUntypedArray>()
            .map_err(|_| input_error(format!("{arg}: cannot be read as an array of numbers")))?,
    };
    let dtype = array.dtype();
    if !matches!(dtype.kind(), b'i' | b'u' | b'f') {
        return Err(input_error(format!(
            "{arg}: expected real numbers, got an array of dtype {}",
            dtype.as_any().str()?
        )));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    np.call_method("asarray", (array,), Some(&kwargs))
        .map_err(|e| input_error(format!("{arg}: cannot be read as a float64 array ({e})")))?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| input_error(format!("{arg}: cannot be read as a float64 array")))
}

/// The values of `a` in logical (row-major) order, whatever its memory layout: a C-ordered
/// array is copied as one block; any other (Fortran order, transposed or strided views,
/// negative strides) element by element through its strides.
fn copy_out(a: &Bound<'_, PyArrayDyn<f64>>) -> SmallVec<[f64; 16]> {
    // SAFETY: the GIL is held for the whole copy and no Rust code in ftarm holds a mutable view
    // of a caller's array, so nothing writes to it meanwhile; the values are copied out before
    // any computation or release of the GIL. This skips numpy's borrow tracker, which costs
    // more than the copy itself for a 6-vector.
    unsafe {
        if a.is_c_contiguous() {
            if let Ok(s) = a.as_slice() {
                return SmallVec::from_slice(s);
            }
        }
        a.as_array().iter().copied().collect()
    }
}

/// A copy of `obj` when it is already a 1-D float64 numpy array of `len` finite values, the
/// common single-state call; None for anything else (the general readers then convert it or
/// name what is wrong).
pub fn finite_vector(obj: &Bound<'_, PyAny>, len: usize) -> Option<SmallVec<[f64; 16]>> {
    let a = obj.cast::<numpy::PyArray1<f64>>().ok()?;
    if !a.is_c_contiguous() {
        return None;
    }
    // SAFETY: as in `copy_out`: the values are copied under the GIL before anything else runs.
    let s = unsafe { a.as_slice() }.ok()?;
    (s.len() == len && s.iter().all(|v| v.is_finite())).then(|| SmallVec::from_slice(s))
}

/// Arrays at least this long are read in place and checked on all cores.
const PARALLEL_COPY: usize = 1 << 16;

/// The values of `a`: a borrowed view for a large contiguous array (numpy's read borrow is
/// held until the call ends), a copy otherwise.
fn read_values<'py>(a: Bound<'py, PyArrayDyn<f64>>) -> PyResult<States<'py>> {
    if a.len() >= PARALLEL_COPY && a.is_c_contiguous() {
        let view = a
            .try_readonly()
            .map_err(|e| input_error(format!("array is not readable: {e}")))?;
        return Ok(States {
            owned: SmallVec::new(),
            view: Some(view),
            rows: None,
        });
    }
    Ok(States {
        owned: copy_out(&a),
        view: None,
        rows: None,
    })
}

/// Index of the first non-finite value, scanning large slices in parallel.
pub fn first_non_finite(data: &[f64]) -> Option<usize> {
    if data.len() >= PARALLEL_COPY {
        data.par_iter().position_first(|v| !v.is_finite())
    } else {
        data.iter().position(|v| !v.is_finite())
    }
}

fn check_finite(arg: &str, data: &[f64], width: usize, batched: bool) -> PyResult<()> {
    if let Some(i) = first_non_finite(data) {
        let at = if batched {
            format!("[{}, {}]", i / width, i % width)
        } else {
            format!("[{i}]")
        };
        return Err(input_error(format!(
            "{arg}{at} is not finite ({})",
            data[i]
        )));
    }
    Ok(())
}

/// Read `(width,)` or `(N, width)` finite float64 values.
pub fn read_states<'py>(obj: &Bound<'py, PyAny>, arg: &str, width: usize) -> PyResult<States<'py>> {
    let a = as_f64_array(obj, arg)?;
    let rows = match a.shape() {
        [n] if *n == width => None,
        [r, n] if *n == width => Some(*r),
        _ => {
            return Err(input_error(format!(
                "{arg}: expected shape ({width},) or (N, {width}), got {:?}",
                a.shape()
            )));
        }
    };
    // A batch is copied (or its rows read) in full: bounded before anything is allocated.
    if let Some(n) = rows {
        ftarm_model::limits::check_samples(n as f64, 8 * width.max(1))
            .map_err(|e| input_error(format!("{arg}: a batch of {n} rows {e}")))?;
    }
    let mut states = read_values(a)?;
    states.rows = rows;
    check_finite(arg, states.data(), width, rows.is_some())?;
    Ok(states)
}

/// Read an array of exactly `shape`, finite.
pub fn read_exact(obj: &Bound<'_, PyAny>, arg: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let a = as_f64_array(obj, arg)?;
    if a.shape() != shape {
        return Err(input_error(format!(
            "{arg}: expected shape {shape:?}, got {:?}",
            a.shape()
        )));
    }
    let data = copy_out(&a);
    check_finite(arg, &data, shape.last().copied().unwrap_or(1).max(1), false)?;
    Ok(data.into_vec())
}

/// The shape `obj` has as an array of numbers (to choose between accepted shapes).
pub fn shape_of(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<usize>> {
    Ok(as_f64_array(obj, arg)?.shape().to_vec())
}

/// `read_exact(obj, arg, &[len])` when the argument was given.
pub fn read_optional(
    obj: Option<&Bound<'_, PyAny>>,
    arg: &str,
    len: usize,
) -> PyResult<Option<Vec<f64>>> {
    obj.map(|o| read_exact(o, arg, &[len])).transpose()
}

/// A fixed number of finite values (a tuple such as Eq. 1's weights), each named on error.
pub fn read_tuple<const N: usize>(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<[f64; N]> {
    let v = read_exact(obj, arg, &[N])?;
    let mut out = [0.0; N];
    out.copy_from_slice(&v);
    Ok(out)
}

/// The common batch size of several inputs: all single, or all with the same N.
pub fn common_rows(inputs: &[(&str, &States<'_>)]) -> PyResult<Option<usize>> {
    let first = inputs[0].1.rows;
    for (name, s) in &inputs[1..] {
        if s.rows != first {
            let show =
                |r: Option<usize>| r.map_or("a single vector".to_string(), |n| format!("{n} rows"));
            return Err(input_error(format!(
                "{name}: has {} but {} has {}",
                show(s.rows),
                inputs[0].0,
                show(first)
            )));
        }
    }
    Ok(first)
}

/// A new C-ordered float64 array of `shape`, filled by `fill` (which must write every entry).
pub fn new_array<'py>(
    py: Python<'py>,
    shape: &[usize],
    fill: impl FnOnce(&mut [f64]),
) -> Bound<'py, PyAny> {
    // SAFETY: the array is fresh, contiguous and not yet shared; `fill` writes all of it.
    unsafe {
        let arr = PyArrayDyn::<f64>::new(py, shape, false);
        fill(arr.as_slice_mut().expect("a new array is contiguous"));
        arr.into_any()
    }
}

/// Fill the caller's `out` array (float64, C-contiguous, writeable, exactly `shape`).
pub fn write_into(
    out: &Bound<'_, PyAny>,
    shape: &[usize],
    fill: impl FnOnce(&mut [f64]),
) -> PyResult<()> {
    let arr = out
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| input_error("out: must be a float64 numpy array"))?;
    if arr.shape() != shape {
        return Err(input_error(format!(
            "out: expected shape {shape:?}, got {:?}",
            arr.shape()
        )));
    }
    if !arr.is_c_contiguous() {
        return Err(input_error("out: must be C-contiguous"));
    }
    // SAFETY: a raw flags read of a live array object.
    let writeable =
        unsafe { (*arr.as_array_ptr()).flags & numpy::npyffi::NPY_ARRAY_WRITEABLE != 0 };
    if !writeable {
        return Err(input_error("out: is read-only"));
    }
    // SAFETY: contiguous and writeable (checked above); the GIL is held throughout and ftarm
    // keeps no other view of the caller's arrays (inputs were copied out before), so this is
    // the only access while `fill` runs.
    let dst =
        unsafe { arr.as_slice_mut() }.map_err(|_| input_error("out: must be C-contiguous"))?;
    fill(dst);
    Ok(())
}
