//! The scenario format: what a scenario file or a share link holds, read and checked.
//!
//! [`scenario`] (the scenario and its validation), [`field`] (one field of the format),
//! [`schema`] (the fields written once: key, meaning, unit, default, range), [`parse`]
//! (reading JSON through that table), [`grid`] (the grids of a sweep), [`projection`] (an
//! initial condition given as samples, onto the sine modes).
//!
//! May use: [`crate::error`] only. Everything else in the crate builds on it.

pub mod edit;
pub mod field;
pub mod field_grid;
pub mod grid;
pub mod parse;
pub mod projection;
pub mod scenario;
pub mod schema;
