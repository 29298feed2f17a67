//! # diffusion-guidance
//!
//! Optimal guidance of a team of mobile actuators controlling the 1D diffusion
//! `z_t = a z_xx + Σ b_i u_i(t) K_i(ξ_i(t))` on [0, 1] with Dirichlet boundaries, when the
//! initial condition is unknown except for its norm (problem AP) or known (problem P1).
//! The same problems with advection, `z_t = aΔz − v·∇z + …`, on [0, 1] or the square [0, 1]²
//! (`../shared/design/advection-2d.md`) go through [`dense`] instead of [`riccati`].
//!
//! The modules follow the mathematics:
//! [`scenario`] (the input format and its field tables, read by [`parse`], described for the
//! page by [`schema`]; a field is a [`field::Field`]; the sweep's grids in [`grid`]), [`galerkin`] (sine-mode model), [`motion`] (actuator
//! motion and mobility cost), [`riccati`] (the backward sweep; [`dense`] the sweep and its
//! adjoint for advection and the 2D square; [`splitting`] its stiff-case
//! scheme, [`packed`] the symmetric storage), [`adjoint`] (its reverse sweep), [`spectrum`] (λ_max and its smoothing), [`objective`] (AP and P1 costs and
//! gradients), [`symmetry`] (the maps of the domain and the team that leave a scenario
//! unchanged), [`optimize`] (L-BFGS runs and the multistart), [`stationary`] (parked
//! actuators), [`simulate`] (the closed loop), [`wasm`] (the browser binding).

pub mod accuracy;
pub mod adjoint;
pub mod csv;
pub mod dense;
pub mod dense_splitting;
pub mod eigenbasis;
pub mod error;
pub mod field;
pub mod galerkin;
pub mod grid;
pub mod motion;
pub mod objective;
pub mod optimize;
pub mod packed;
pub mod paper_method;
pub mod parse;
pub mod result;
pub mod riccati;
pub mod scenario;
pub mod schema;
pub mod simulate;
pub mod spectrum;
pub mod splitting;
pub mod stationary;
pub mod symmetry;
pub mod wasm;

pub use error::{Error, Result};

/// Parses and validates scenario text for solving: a scenario or a result file
/// ([`result::read_input`]) and the bound on the Riccati sweep's size
/// ([`objective::check_size`]). Every front end reads scenarios through this (or
/// [`validate_value`]), so a scenario it accepts is never refused later for its size.
pub fn validate(text: &str) -> Result<Scenario> {
    validate_value(&parse::json_value(text)?)
}

/// [`validate`] for a parsed JSON value.
pub fn validate_value(value: &serde_json::Value) -> Result<Scenario> {
    Ok(result::read_for_solving(value)?.scenario)
}

// The unit tests run natively and, compiled for wasm32, in headless Chromium
// (`wasm-pack test --headless --chrome -- --lib`): each test module imports
// wasm-bindgen-test's attribute as `test` on that target.
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
pub use objective::{Criterion, Evaluation, Objective};
pub use scenario::{Actuator, InitialCondition, Scenario};
