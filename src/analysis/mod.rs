//! What is computed around an optimum: its error bars ([`accuracy`]), the closed loop it
//! drives ([`simulate`]), the best parked placement ([`stationary`]), the paper's experiment
//! and one point of its sweep ([`compare`](mod@compare)), and the paper's own method kept as
//! a baseline ([`paper_method`]).
//!
//! May use: [`crate::optimize`] and every layer below it; never [`crate::io`] or the bindings.

pub mod accuracy;
pub mod compare;
pub mod paper_method;
pub mod simulate;
pub mod stationary;

pub use compare::{compare, sweep_point, Comparison, SweepPoint};
