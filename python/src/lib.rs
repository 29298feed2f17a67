//! `diffusion_guidance._core`: the Python binding of the diffusion-guidance library.
//!
//! Like the wasm binding (`src/bindings/wasm.rs`) it converts types and errors and decides
//! nothing: every number comes from the library, every default and range is the library's.
//! The pure-Python layer (`diffusion_guidance/__init__.py`) adds the progress bar, the
//! DataFrame and the Dask sweep.

use pyo3::prelude::*;

mod convert;
mod errors;
mod result;
mod solve;
mod sweep;

/// Parses JSON text as the CLI reads an input file: at most the library's bound on a result
/// file ([`diffusion_guidance::io::result::MAX_RESULT_BYTES`]).
pub fn read_json(text: &str) -> PyResult<serde_json::Value> {
    diffusion_guidance::format::parse::json_within(
        text,
        diffusion_guidance::io::result::MAX_RESULT_BYTES,
    )
    .map_err(errors::to_py)
}

/// The scenario of a scenario or result file (JSON text), as the CLI reads it
/// ([`diffusion_guidance::validate_value`]).
pub fn read_scenario(text: &str) -> PyResult<diffusion_guidance::Scenario> {
    diffusion_guidance::validate_value(&read_json(text)?).map_err(errors::to_py)
}

/// The scenario format's description, as `diffusion-guidance schema` prints it (JSON text).
#[pyfunction]
fn schema() -> String {
    serde_json::to_string_pretty(&diffusion_guidance::format::schema::schema())
        .expect("the schema serialises")
}

/// The complete scenario (every default filled in) of a scenario or result file (JSON text),
/// as JSON text; a bad one raises ScenarioError.
#[pyfunction]
fn validate(scenario: &str) -> PyResult<String> {
    Ok(read_scenario(scenario)?.to_json())
}

/// The scenario (or result file) `text` with each `PATH=VALUE` of `assignments` applied in
/// turn, as the CLI's `--set` applies them (`format::edit::apply`): JSON text. The edited
/// scenario is validated where it is used, as any other.
#[pyfunction]
fn edit(text: &str, assignments: Vec<String>) -> PyResult<String> {
    let mut value = read_json(text)?;
    diffusion_guidance::format::edit::apply(&mut value, &assignments).map_err(errors::to_py)?;
    Ok(value.to_string())
}

/// The library's version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(edit, m)?)?;
    m.add_class::<result::Solved>()?;
    m.add_class::<result::Comparison>()?;
    m.add_function(wrap_pyfunction!(solve::solve, m)?)?;
    m.add_function(wrap_pyfunction!(solve::compare, m)?)?;
    m.add_function(wrap_pyfunction!(solve::stationary, m)?)?;
    m.add_function(wrap_pyfunction!(solve::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(solve::simulate_result, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_grid, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_point, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_csv, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::parse_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_header, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_check, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::field_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::field_point, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::field_csv, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::parse_field_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_provenance, m)?)?;
    Ok(())
}
