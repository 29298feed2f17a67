//! The coarse phase of a followed re-solve: the objective coarse in time it starts on.

use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::objective::Objective;

/// Steps per interval of [`coarse_in_time`]'s objective: the splitting's own over this.
pub const COARSE_TIME_FACTOR: usize = 4;

/// The cost tolerance of a followed re-solve's coarse phase (its stopping rule's, relative):
/// about the coarse objective's own time error, which the fine phase then removes.
pub const COARSE_TOLERANCE: f64 = 1e-8;

/// The objective a followed re-solve of the paper's model starts on: the splitting at
/// 1/[`COARSE_TIME_FACTOR`] of its steps per interval (at least 2), when the scenario's
/// default objective (`objective`'s, [`crate::sweep::plan::TimeScheme::for_scenario`]) is the
/// splitting. Its evaluations cost about a quarter, and its optimum is within its time error
/// (about 3·10⁻⁷ relative at 2 steps on the paper example) of the fine one's, where the fine
/// phase takes over with its curvature pairs. A drag's large steps (ξ0 by 0.03 – 0.05, where a
/// re-solve takes 30 – 300 evaluations) then take 1.3 – 6.5 times less time (mostly 2 – 3,
/// `STEP=0.05 cargo run --release --example warm_trace`); a step of 0.01 about as long.
/// `None` for 2D and advection, RK4, and splittings of fewer than 8 steps.
pub fn coarse_in_time(s: &Scenario, objective: &Objective) -> Result<Option<Objective>> {
    let (scheme, n_sub) = crate::sweep::plan::TimeScheme::for_scenario(s);
    let splitting = crate::sweep::plan::TimeScheme::Paper(crate::sweep::paper::Scheme::Splitting);
    if scheme != splitting || n_sub < 2 * COARSE_TIME_FACTOR {
        return Ok(None);
    }
    let coarse = n_sub / COARSE_TIME_FACTOR;
    let mut o = Objective::with_time_scheme(s, objective.criterion().clone(), scheme, coarse)?;
    o.smoothing = objective.smoothing;
    Ok(Some(o))
}
