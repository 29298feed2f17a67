//! The files the front ends read and write: the result file and the one rule for reading a
//! file as a scenario ([`result`]), and the CSV of a closed loop and of a sweep ([`csv`]).
//!
//! May use: every layer below (format, model, sweep, objective, optimize, analysis); the CLI
//! and the wasm binding call it, never the other way round.

pub mod csv;
pub mod result;
pub mod result_schema;
