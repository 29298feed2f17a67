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
mod figures_2d;
#[cfg(not(target_arch = "wasm32"))]
mod input;
#[cfg(not(target_arch = "wasm32"))]
mod panel;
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
use {
    clap::Parser,
    cli::{Cli, CliError, Command},
    std::process::ExitCode,
};

#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    run()
}

#[cfg(not(target_arch = "wasm32"))]
/// Parses the command line, runs it and turns the outcome into an exit status.
fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                // Help and version go to stdout with status 0 (or 2 for a bare invocation).
                let _ = e.print();
                return ExitCode::from(e.exit_code() as u8);
            }
            // One line: clap's first line, without its "error: " prefix.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("diffusion-guidance: {first} (see --help)");
            return ExitCode::from(2);
        }
    };
    let outcome = match cli.command {
        Command::Solve(a) => crate::report::solve(&a),
        Command::Compare(a) => crate::report::compare(&a),
        Command::Sweep(a) => crate::sweep::run(&a),
        Command::Simulate(a) => crate::simulate::run(&a),
        Command::Figures(a) => crate::figures::run(&a),
        Command::Bench(a) => crate::bench::run(&a),
        Command::Schema(a) => {
            let text = if a.results {
                serde_json::to_string_pretty(&diffusion_guidance::io::result_schema::result_schema())
            } else {
                serde_json::to_string_pretty(&diffusion_guidance::format::schema::schema())
            };
            crate::input::print_stdout(&(text.expect("the schema serialises") + "\n"));
            Ok(())
        }
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("diffusion-guidance: {e}");
            ExitCode::from(match e {
                CliError::Input(_) => 2,
                CliError::Failed(_) => 1,
            })
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}
