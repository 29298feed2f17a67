//! The native multistart: one share per core, each on its own thread, merged.

use super::merge::{merge, Multistart};
use super::stepping::MultistartRun;
use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::objective::Criterion;
use crate::optimize::{Options, Start};

/// The number of shares [`solve`] runs at once: one per core natively, one in wasm.
pub fn shares(starts: usize) -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    #[cfg(target_arch = "wasm32")]
    let cores = 1;
    cores.min(starts).max(1)
}

/// Runs every start of [`crate::optimize::default_starts`], then `extra` (e.g. a warm start from a
/// previous optimum), in one share per core (one in wasm), each on its own thread, and merges them.
pub fn solve(
    s: &Scenario,
    criterion: Criterion,
    extra: &[Start],
    options: Options,
) -> Result<Multistart> {
    let mut starts = crate::optimize::default_starts(s);
    starts.extend_from_slice(extra);
    let w = shares(starts.len());
    let share = |first: usize| -> Result<Multistart> {
        let mut run = MultistartRun::new(s, criterion.clone(), starts.clone(), first, w, options)?;
        run.run_to_end()?;
        Ok(run.into_result().expect("done"))
    };
    if w == 1 {
        return share(0);
    }
    let parts: Vec<Result<Multistart>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..w)
            .map(|first| {
                let share = &share;
                scope.spawn(move || share(first))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a solver thread panicked"))
            .collect()
    });
    merge(parts.into_iter().collect::<Result<Vec<_>>>()?)
}
