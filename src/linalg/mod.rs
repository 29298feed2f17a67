//! Small kernels on vectors and matrices stored as slices: [`packed`] (symmetric matrices by
//! their upper triangle) and [`vector`] (dot products, axpy, the φ₁ function of exponential
//! integrators).
//!
//! May use: nothing of the crate.

pub mod packed;
pub mod spectrum;
pub mod vector;
