//! Conversions at the Python boundary: library errors to Python exceptions, panics to a
//! clean `RuntimeError`, rows to numpy arrays, and dictionary look-ups with clear errors.

use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::conversion::FromPyObjectOwned;
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{AssertUnwindSafe, catch_unwind};
use wheelrail::IntegrationError;
use wheelrail::model::UnknownName;

pyo3::create_exception!(
    wheelrail,
    IntegrationFailed,
    pyo3::exceptions::PyRuntimeError,
    "An integration stopped before its end time (step budget, step-size underflow, a \
     non-finite state, chattering or a grazing crossing). The message names the time, the \
     state and the tolerances."
);

/// A library error as the Python exception a user expects: a bad value is a `ValueError`
/// with the library's message (the name and the rule); a failed integration is
/// `IntegrationFailed`.
pub fn integration_error(e: IntegrationError) -> PyErr {
    match e {
        IntegrationError::Invalid(p) => PyValueError::new_err(p.to_string()),
        other => IntegrationFailed::new_err(other.to_string()),
    }
}

/// A bad value (`ParamError`) as a `ValueError`.
pub fn param_error(e: wheelrail::ParamError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An unknown name (parameter, preset, contact law, …) as a `ValueError` listing the known
/// names.
pub fn unknown_name(e: UnknownName) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Runs `f`, turning a panic (a bug in the library) into a `RuntimeError` instead of letting
/// it unwind into the interpreter.
pub fn no_panic<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(panic_error(payload)),
    }
}

/// The `RuntimeError` for a caught panic payload.
pub fn panic_error(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    PyRuntimeError::new_err(format!(
        "internal error in wheelrail (please report it): {msg}"
    ))
}

/// Rows of equal length `K` as a `(rows, K)` float64 array.
pub fn rows_array<'py, const K: usize>(
    py: Python<'py>,
    rows: impl IntoIterator<Item = [f64; K]>,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.into_iter().flatten().collect();
    let n = flat.len() / K;
    let arr = Array2::from_shape_vec((n, K), flat).expect("n rows of K values");
    PyArray2::from_owned_array(py, arr)
}

/// Rows of length `k` (known at run time) as a `(rows, k)` float64 array.
pub fn flat_array<'py>(py: Python<'py>, flat: Vec<f64>, k: usize) -> Bound<'py, PyArray2<f64>> {
    let n = flat.len().checked_div(k).unwrap_or(0);
    let arr = Array2::from_shape_vec((n, k), flat).expect("n rows of k values");
    PyArray2::from_owned_array(py, arr)
}

/// A vector as a 1-D float64 array.
pub fn vec_array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// `d[key]`, extracted, or a `KeyError` naming the key.
pub fn item<'py, T: FromPyObjectOwned<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) => v.extract::<T>().map_err(|e| {
            let e: PyErr = e.into();
            PyValueError::new_err(format!("`{key}`: {}", e.value(d.py())))
        }),
        None => Err(PyKeyError::new_err(format!("missing key `{key}`"))),
    }
}
