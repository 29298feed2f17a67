//! The multistart: every start's run, stepped one L-BFGS iteration at a time and shardable
//! (starts `first`, `first + stride`, …), so that a thread, a Web Worker or a caller's loop
//! drives its share; [`merge`](fn@merge) puts the shares' results back together. [`solve`] runs one
//! share per core and merges them; the browser's workers do the same through the binding.
//!
//! [`merge`](mod@merge) (results, minima, merging shares), [`progress`] (a step's report), [`trail`]
//! (following a drag), [`coarse`] (a followed re-solve's coarse phase), [`stepping`] (the
//! stepping machine, with the shares by symmetry orbit), [`threads`] (one share per core).
//!
//! May use: the rest of [`crate::optimize`] and every layer below it.

pub mod coarse;
pub mod merge;
pub mod progress;
pub mod stepping;
pub mod threads;
pub mod trail;

pub use coarse::{coarse_in_time, COARSE_TIME_FACTOR, COARSE_TOLERANCE};
pub use merge::{gather, merge, merge_shares, same_minimum, Multistart, RunSummary, COST_TIE};
pub use progress::StepReport;
pub use stepping::MultistartRun;
pub use threads::{shares, solve};
pub use trail::{parameters, Trail, IMAGE_REACH, MAX_EXTRAPOLATION, TRAIL_ARCHIVE, TRAIL_HISTORY};

#[cfg(test)]
mod tests;
