//! Reading scenario and result files (the bytes; what they hold is the library's rule,
//! [`diffusion_guidance::io::result`]), and writing outputs.

use std::io::{Read, Write};
use std::path::Path;

use diffusion_guidance::io::result::MAX_RESULT_BYTES;
use diffusion_guidance::Scenario;
use serde_json::Value;

use crate::cli::{CliError, CliResult};

/// Largest input file read, in bytes: the library's bound on a result file, which the page's
/// import has too.
const MAX_INPUT_BYTES: u64 = MAX_RESULT_BYTES as u64;

/// A JSON input: its name for messages and its parsed value.
pub struct Input {
    /// The file name as given, `<stdin>`, or `the paper's example`.
    pub name: String,
    /// The parsed JSON.
    pub value: Value,
}

/// Reads and parses `path` (`-`: standard input; `None`: the paper's example, `{}`), then
/// applies the edits `set` (`--set PATH=VALUE`, [`diffusion_guidance::format::edit`]) to the
/// scenario it holds.
pub fn read_json(path: Option<&str>, set: &[String]) -> CliResult<Input> {
    let mut input = read_file(path)?;
    diffusion_guidance::format::edit::apply(&mut input.value, set)
        .map_err(|e| CliError::library(&input.name, e))?;
    Ok(input)
}

fn read_file(path: Option<&str>) -> CliResult<Input> {
    let (name, text) = match path {
        None => ("the paper's example".to_string(), "{}".to_string()),
        Some("-") => {
            let mut text = String::new();
            std::io::stdin()
                .take(MAX_INPUT_BYTES + 1)
                .read_to_string(&mut text)
                .map_err(|e| CliError::Input(format!("cannot read standard input: {e}")))?;
            ("<stdin>".to_string(), text)
        }
        Some(p) => {
            let file = std::fs::File::open(p)
                .map_err(|e| CliError::Input(format!("cannot read {p}: {}", io_reason(&e))))?;
            let mut text = String::new();
            file.take(MAX_INPUT_BYTES + 1)
                .read_to_string(&mut text)
                .map_err(|e| CliError::Input(format!("cannot read {p}: {}", io_reason(&e))))?;
            (p.to_string(), text)
        }
    };
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(CliError::Input(format!(
            "{name}: larger than {} MiB",
            MAX_INPUT_BYTES >> 20
        )));
    }
    let value = diffusion_guidance::format::parse::json_within(&text, MAX_RESULT_BYTES)
        .map_err(|e| CliError::library(&name, e))?;
    Ok(Input { name, value })
}

/// The OS error without Rust's "(os error 2)" suffix.
fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        std::io::ErrorKind::InvalidData => "not UTF-8 text".to_string(),
        std::io::ErrorKind::IsADirectory => "is a directory".to_string(),
        _ => e.to_string(),
    }
}

impl Input {
    /// The scenario in this input: the object itself, or the scenario of a result (written
    /// by `solve`, `compare`, `simulate` or the page), by the library's one rule
    /// ([`diffusion_guidance::io::result::read_input`]).
    pub fn scenario(&self) -> CliResult<Scenario> {
        diffusion_guidance::validate_value(&self.value)
            .map_err(|e| CliError::library(&self.name, e))
    }
}

/// Reads the scenario argument of a subcommand, with its edits (`--set`).
pub fn scenario(path: Option<&str>, set: &[String]) -> CliResult<(String, Scenario)> {
    let input = read_json(path, set)?;
    let s = input.scenario()?;
    Ok((input.name, s))
}

/// Checks, before any long computation, that `path` can be an output file: `-`, or a file
/// in an existing directory.
pub fn check_output(path: &Path) -> CliResult<()> {
    if path.as_os_str() == "-" {
        return Ok(());
    }
    if path.is_dir() {
        return Err(CliError::Input(format!(
            "cannot write {}: it is a directory",
            path.display()
        )));
    }
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(CliError::Input(format!(
                "cannot write {}: the directory {} does not exist",
                path.display(),
                dir.display()
            )));
        }
    }
    Ok(())
}

/// Writes `text` to `path` (`-`: standard output).
pub fn write_output(path: &Path, text: &str) -> CliResult<()> {
    if path.as_os_str() == "-" {
        print_stdout(text);
        return Ok(());
    }
    check_output(path)?;
    std::fs::write(path, text).map_err(|e| CliError::write(path, e))
}

/// Writes to standard output; a closed pipe (`| head`) is not an error.
pub fn print_stdout(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

/// Writes to standard error, ignoring failures.
pub fn print_stderr(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|_| err.flush());
}
