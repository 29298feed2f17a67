//! `diffusion-guidance`: the command-line tool, a thin layer over the library.
//!
//! Subcommands: `solve`, `compare`, `sweep`, `simulate`, `figures`, `bench`, `schema`. Bad input (a
//! missing file, malformed JSON, an invalid field, a bad option value) gives one line on
//! stderr naming the problem and exit status 2; a computation that fails gives one line and
//! exit status 1.
//!
//! The tool is built natively only; for wasm32 (where its dependency clap is not compiled)
//! the binary is an empty stub, so that `cargo test --target wasm32-unknown-unknown` can
//! still build every target.

#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(not(target_arch = "wasm32"))]
mod figures;
#[cfg(not(target_arch = "wasm32"))]
mod input;
#[cfg(not(target_arch = "wasm32"))]
mod progress;
#[cfg(not(target_arch = "wasm32"))]
mod report;
#[cfg(not(target_arch = "wasm32"))]
mod simulate;
#[cfg(not(target_arch = "wasm32"))]
mod svg;
#[cfg(not(target_arch = "wasm32"))]
mod sweep;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
