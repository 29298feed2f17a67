//! Rust values to Python ones: serde values through JSON (so a dict holds exactly the
//! numbers the result file does), and row lists to NumPy arrays of the shapes the package
//! documents.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use serde::Serialize;

/// A serialisable value as the Python object `json.loads` makes of it.
pub fn to_object<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).expect("a library value serialises");
    py.import("json")?.call_method1("loads", (text,))
}

/// A Python object (a dict, list or number) as JSON text, through `json.dumps`.
pub fn to_json(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.py()
        .import("json")?
        .call_method1("dumps", (obj,))?
        .extract()
}

/// Equal-length rows of `width` values as an array of `shape`: `[rows, width]`, or
/// `[rows, width / d, d]` when `d` = 2 (one (x, y) pair per actuator).
pub fn rows<'py>(py: Python<'py>, rows: &[Vec<f64>], d: usize) -> PyResult<Bound<'py, PyAny>> {
    let width = rows.first().map_or(0, Vec::len);
    let flat = PyArray1::from_vec(py, rows.concat());
    if d == 2 {
        Ok(flat.reshape([rows.len(), width / 2, 2])?.into_any())
    } else {
        Ok(flat.reshape([rows.len(), width])?.into_any())
    }
}

/// A flat vector as a 1D array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, v).into_any()
}

/// A flat vector as an array of `shape`.
pub fn shaped<'py>(py: Python<'py>, v: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, v)
        .reshape(shape.to_vec())?
        .into_any())
}
