//! # diffusion-guidance
//!
//! Optimal guidance of a team of mobile actuators controlling the 1D diffusion
//! `z_t = a z_xx + Σ b_i u_i(t) K_i(ξ_i(t))` on [0, 1] with Dirichlet boundaries, when the
//! initial condition is unknown except for its norm (problem AP) or known (problem P1).
//! The same problems with advection, `z_t = aΔz − v·∇z + …`, on [0, 1] or the square [0, 1]²
//! (`../shared/design/advection-2d.md`) go through [`sweep::dense`] instead of [`sweep::paper`].
//!
//! The crate is layered; each folder's module comment says what it holds and what it may
//! use, and no module uses one above it:
//!
//! | layer | holds |
//! |---|---|
//! | [`format`](mod@format) | the scenario format: fields, schema, parsing, validation, sweep grids |
//! | [`linalg`] | slice kernels, packed symmetric storage, λ_max and its smoothing |
//! | [`model`] | the Galerkin model, actuator motion, the criterion, the scenario's symmetries |
//! | [`sweep`] | the Riccati sweep and its adjoint behind one seam, and the time-step plan |
//! | [`objective`] | AP and P1 costs and gradients over the guidance |
//! | [`optimize`] | L-BFGS runs, the smoothing continuation, the multistart |
//! | [`analysis`] | error bars, the closed loop, parked actuators, the paper's experiment |
//! | [`io`] | the result file and reading a file as a scenario |
//! | [`bindings`] | the browser binding (the CLI is `src/bin/diffusion-guidance`) |
//!
//! [`error`] is used by every layer.

pub mod analysis;
pub mod bindings;
pub mod error;
pub mod format;
pub mod io;
pub mod linalg;
pub mod model;
pub mod objective;
pub mod optimize;
pub mod sweep;

pub use error::{Error, Result};

/// Parses and validates scenario text for solving: a scenario or a result file
/// ([`io::result::read_input`]) and the bound on the Riccati sweep's size
/// ([`sweep::plan::check_size`]). Every front end reads scenarios through this (or
/// [`validate_value`]), so a scenario it accepts is never refused later for its size.
pub fn validate(text: &str) -> Result<Scenario> {
    validate_value(&format::parse::json_value(text)?)
}

/// [`validate`] for a parsed JSON value.
pub fn validate_value(value: &serde_json::Value) -> Result<Scenario> {
    Ok(io::result::read_for_solving(value)?.scenario)
}

// The unit tests run natively and, compiled for wasm32, in headless Chromium
// (`wasm-pack test --headless --chrome -- --lib`): each test module imports
// wasm-bindgen-test's attribute as `test` on that target.
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
pub use format::scenario::{Actuator, InitialCondition, Scenario};
pub use objective::{Criterion, Evaluation, Objective};
