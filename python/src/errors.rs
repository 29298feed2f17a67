//! The library's errors as Python exceptions: a bad scenario is `ScenarioError` (a
//! `ValueError`) with the report's field path, what was given and what is allowed; a
//! computation that fails is `SolveError` (a `RuntimeError`). Both classes live in the
//! pure-Python layer (`diffusion_guidance/_errors.py`); their text is the library's message,
//! the one the CLI prints after the file's name.

use diffusion_guidance::Error;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Whether the error is the input's fault (the CLI's exit status 2), as the CLI sorts them.
fn is_input(e: &Error) -> bool {
    matches!(
        e,
        Error::Json { .. }
            | Error::InvalidField { .. }
            | Error::UnknownField { .. }
            | Error::GuidanceLength { .. }
    )
}

/// An exception of class `name` of `diffusion_guidance._errors`, or the error it hit.
fn raise(py: Python<'_>, name: &str, message: &str, kwargs: Bound<'_, PyDict>) -> PyErr {
    let made = py
        .import("diffusion_guidance._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call((message,), Some(&kwargs)));
    match made {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

/// The library error `e` as `ScenarioError` or `SolveError`.
pub fn to_py(e: Error) -> PyErr {
    to_py_in("", e)
}

/// [`to_py`], the message after `what: ` (as the CLI puts the file's or the point's name).
pub fn to_py_in(what: &str, e: Error) -> PyErr {
    Python::attach(|py| {
        let report = e.report();
        let kwargs = PyDict::new(py);
        let fields = [
            ("path", &report.path),
            ("got", &report.got),
            ("allowed", &report.allowed),
        ];
        for (key, value) in fields {
            if let Err(err) = kwargs.set_item(key, value) {
                return err;
            }
        }
        let class = if is_input(&e) {
            "ScenarioError"
        } else {
            "SolveError"
        };
        let message = if what.is_empty() {
            report.message
        } else {
            format!("{what}: {}", report.message)
        };
        raise(py, class, &message, kwargs)
    })
}

/// A `ScenarioError` that is not a library error: an option of a Python call (`xi0`,
/// `which`) with what is wrong in words.
pub fn option(path: &str, message: &str, allowed: Option<&str>) -> PyErr {
    Python::attach(|py| {
        let kwargs = PyDict::new(py);
        let set = kwargs
            .set_item("path", path)
            .and_then(|_| kwargs.set_item("got", message))
            .and_then(|_| kwargs.set_item("allowed", allowed));
        if let Err(err) = set {
            return err;
        }
        raise(py, "ScenarioError", &format!("{path}: {message}"), kwargs)
    })
}
