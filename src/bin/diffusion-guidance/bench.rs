//! `bench`: the paper's method against ours.

use crate::cli::{BenchArgs, CliError, CliResult};

/// `bench`.
pub fn run(_a: &BenchArgs) -> CliResult<()> {
    Err(CliError::Failed("bench: not available yet".into()))
}
