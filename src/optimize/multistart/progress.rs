//! What one step of a multistart reports to its caller.

use serde::Serialize;

/// What one step of a [`MultistartRun`](crate::optimize::MultistartRun) reports (scalars only; the current trajectory is
/// [`MultistartRun::trajectory`](crate::optimize::MultistartRun::trajectory)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport<'a> {
    /// The start the next fields describe, numbered in the whole list (`first + stride·j`):
    /// the running one, else the one that finished last (its final values).
    pub run: usize,
    /// Its label.
    pub label: &'a str,
    /// Its iterations so far.
    pub iteration: usize,
    /// Its cost so far.
    pub cost: f64,
    /// The lowest final cost of this share's finished starts.
    pub best_cost: Option<f64>,
    /// Starts of this share finished.
    pub finished: usize,
    /// Starts in this share.
    pub starts: usize,
    /// Whether every start of this share has finished.
    pub done: bool,
}
