//! Typed errors. A failed run is an error; "did not converge" or "cancelled" are outcomes of
//! a run (see [`crate::optimize::Termination`]), not errors.

use serde::Serialize;
use thiserror::Error;

/// Everything that can go wrong between a scenario's bytes and a result.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The scenario text is not JSON (or is too large to be read at all).
    #[error("scenario is not valid JSON: {message}")]
    Json {
        /// What the JSON reader reported.
        message: String,
    },
    /// A field holds a value outside its allowed range or of the wrong type.
    #[error("{field}: {problem}; allowed: {allowed}")]
    InvalidField {
        /// Path of the field, e.g. `actuators[1].half_width`.
        field: String,
        /// What is wrong with the value given.
        problem: String,
        /// The allowed values, in words.
        allowed: String,
    },
    /// A field that the format does not define.
    #[error("{field}: unknown field{}; allowed fields here: {allowed}", did_you_mean(.suggestion))]
    UnknownField {
        /// Path of the unknown field.
        field: String,
        /// The field names allowed in that object.
        allowed: String,
        /// The allowed field it most likely meant (a typo, or the paper's symbol for it).
        suggestion: Option<String>,
    },
    /// The Riccati sweep or the closed loop produced a non-finite value.
    #[error("the {stage} produced a non-finite value at t = {time}")]
    NonFinite {
        /// Which computation failed.
        stage: &'static str,
        /// The time at which it was detected.
        time: f64,
    },
    /// The symmetric eigen-solver did not converge within its iteration cap.
    #[error("the eigen-solver did not converge on S_N(0) within {max_iterations} iterations")]
    EigenNotConverged {
        /// The iteration cap.
        max_iterations: usize,
    },
    /// A guidance vector of the wrong length.
    #[error("guidance has {got} values, expected intervals × actuators = {expected}")]
    GuidanceLength {
        /// Values given.
        got: usize,
        /// Values expected.
        expected: usize,
    },
    /// The optimiser itself failed (not a non-convergence, which is a termination reason).
    #[error("optimiser failed: {message}")]
    Optimizer {
        /// The optimiser's message.
        message: String,
    },
}

impl Error {
    /// Shorthand for [`Error::InvalidField`].
    pub fn invalid(
        field: impl Into<String>,
        problem: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Error::InvalidField {
            field: field.into(),
            problem: problem.into(),
            allowed: allowed.into(),
        }
    }
}

/// An error as it crosses to the page: the field's path when one is to blame, what was
/// given and what is allowed, each in words, and the whole message.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorReport {
    /// Path of the field to blame (`actuators[1].half_width`), if any.
    pub path: Option<String>,
    /// What is wrong with what was given ("got 0", "unknown field").
    pub got: Option<String>,
    /// The allowed values, in words.
    pub allowed: Option<String>,
    /// The whole message, as [`enum@Error`]'s `Display` writes it.
    pub message: String,
}

impl Error {
    /// The same error with `prefix` before its field path (a scenario read from inside a
    /// file: `scenario.` + `modes`).
    pub fn under(self, prefix: &str) -> Error {
        match self {
            Error::InvalidField {
                field,
                problem,
                allowed,
            } => Error::InvalidField {
                field: format!("{prefix}{field}"),
                problem,
                allowed,
            },
            Error::UnknownField {
                field,
                allowed,
                suggestion,
            } => Error::UnknownField {
                field: format!("{prefix}{field}"),
                allowed,
                suggestion,
            },
            other => other,
        }
    }

    /// The error's parts (see [`ErrorReport`]).
    pub fn report(&self) -> ErrorReport {
        let (path, got, allowed) = match self {
            Error::InvalidField {
                field,
                problem,
                allowed,
            } => (
                Some(field.clone()),
                Some(problem.clone()),
                Some(allowed.clone()),
            ),
            Error::UnknownField {
                field,
                allowed,
                suggestion,
            } => (
                Some(field.clone()),
                Some(format!("unknown field{}", did_you_mean(suggestion))),
                Some(format!("the fields {allowed}")),
            ),
            Error::Json { message } => (None, Some(message.clone()), None),
            _ => (None, None, None),
        };
        ErrorReport {
            path,
            got,
            allowed,
            message: self.to_string(),
        }
    }
}

/// Result alias for this crate.
pub type Result<T> = std::result::Result<T, Error>;

/// `" (did you mean start?)"` for a suggested field, else nothing.
fn did_you_mean(suggestion: &Option<String>) -> String {
    suggestion
        .as_ref()
        .map(|s| format!(" (did you mean {s}?)"))
        .unwrap_or_default()
}
