//! `figures`.

use crate::cli::{CliError, CliResult, FiguresArgs};

/// `figures`.
pub fn run(_a: &FiguresArgs) -> CliResult<()> {
    Err(CliError::Failed("figures: not available yet".into()))
}
