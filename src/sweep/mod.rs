//! The Riccati equation of the Galerkin model, integrated backward in time under a given
//! actuator trajectory and recorded for its adjoint:
//!
//! ```text
//! −dS/dt = A_Nᵀ S + S A_N + Q_N − S B_N(ξ(t)) R⁻¹ B_N(ξ(t))ᵀ S,   S(t_f) = Q_fN
//! ```
//!
//! Two models sit behind the one seam [`Sweep`]: the paper's ([`paper`], A_N diagonal, 1D
//! without flow: fused packed kernels, RK4 or the Strang splitting) and the dense one
//! ([`dense`], advection and the square: RK4 with dense, Kronecker or eigenbasis kernels, or
//! the Strang splitting with exp(A_N h/2)). [`plan`] chooses the time scheme and its step for
//! a scenario, and bounds the sweep's size, once for both.
//!
//! May use: [`crate::model`], [`crate::format`], [`crate::linalg`], [`crate::error`], and
//! [`crate::linalg::spectrum`] .

pub mod dense;
pub mod paper;
pub mod plan;
mod schedule;
mod seam;

pub use seam::{Generator, Sweep, TimeScheme};
