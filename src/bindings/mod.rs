//! The front end the crate itself holds: the browser binding ([`wasm`]), which converts types
//! and errors and decides nothing. (The command-line tool, the other front end, is
//! `src/bin/diffusion-guidance`.)
//!
//! May use: every layer of the crate.

pub mod wasm;
