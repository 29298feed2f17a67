//! The model a scenario describes: the Galerkin approximation on the sine basis
//! ([`galerkin`], and the eigenbasis of a flow's generator, [`eigenbasis`]), the actuators'
//! motion and mobility cost ([`motion`]), which PDE cost is asked for ([`criterion`]), and the
//! maps of the domain and the team that leave a scenario unchanged ([`symmetry`]).
//!
//! May use: [`crate::format`], [`crate::linalg`], [`crate::error`].

pub mod criterion;
pub mod eigenbasis;
pub mod galerkin;
pub mod motion;
pub mod symmetry;

pub use criterion::Criterion;
