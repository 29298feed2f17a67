//! A multistart's result: every start's outcome, the distinct minima, and the merge of the
//! shares that threads or Web Workers ran.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::optimize::Solution;

/// One start's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The start's label.
    pub start: String,
    /// Its final (exact) cost.
    pub cost: f64,
    /// Its L-BFGS iterations (all phases).
    pub iterations: usize,
    /// The start whose run this one is the image of ([`Solution::image_of`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_of: Option<String>,
}

/// The outcome of a multistart (or of one share of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multistart {
    /// The lowest-cost solution (of those that tie, the first start's).
    pub best: Solution,
    /// The distinct minima found, lowest cost first (the best is the first; costs that tie
    /// within [`COST_TIE`] in start order).
    pub minima: Vec<Solution>,
    /// Per start, in start order.
    pub runs: Vec<RunSummary>,
    /// One share's: the position of each of its runs in the whole start list, for
    /// [`merge_shares`] (empty for a whole multistart, whose runs are in start order).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub order: Vec<usize>,
}

/// Two solutions are the same minimum when their costs agree to 10⁻⁶ relative and their
/// trajectories to 10⁻³.
pub fn same_minimum(a: &Solution, b: &Solution) -> bool {
    let dc = (a.cost.total - b.cost.total).abs() <= 1e-6 * (1.0 + a.cost.total.abs());
    let dx = a
        .trajectory
        .iter()
        .flatten()
        .zip(b.trajectory.iter().flatten())
        .all(|(x, y)| (x - y).abs() <= 1e-3);
    dc && dx
}

/// Costs within this relative distance of each other tie: which of them ranks first is then
/// the start order's choice, not rounding's. The runs that end at one minimum from different
/// starts agree in cost to about 10⁻¹⁴ relative, but which of them is lowest is an accident of
/// rounding that moves between builds (native and wasm evaluate `exp` differently), and what
/// depends on the best's guidance to first order — its worst-case initial condition, hence
/// V(P1) at AP's worst case — moves with it (by 10⁻⁸ on the paper's example).
pub const COST_TIE: f64 = 1e-10;

/// The distinct minima of `candidates` (given in start order, each tagged with a value
/// carried along): by cost, costs that tie ([`COST_TIE`] of the lowest of them) in start
/// order, each kept unless it is the [`same_minimum`] as one kept before it.
pub(super) fn distinct<T>(candidates: Vec<(T, Solution)>) -> Vec<(T, Solution)> {
    let mut ranked: Vec<(usize, (T, Solution))> = candidates.into_iter().enumerate().collect();
    ranked.sort_by(|a, b| a.1 .1.cost.total.total_cmp(&b.1 .1.cost.total));
    // Each tie: the lowest cost left and every cost within COST_TIE of it, in start order.
    let mut head = 0;
    while head < ranked.len() {
        let low = ranked[head].1 .1.cost.total;
        let bound = low + COST_TIE * low.abs();
        // At least the lowest itself (a NaN cost ties with nothing).
        let end = head
            + ranked[head..]
                .partition_point(|c| c.1 .1.cost.total <= bound)
                .max(1);
        ranked[head..end].sort_by_key(|c| c.0);
        head = end;
    }
    let mut kept: Vec<(T, Solution)> = Vec::new();
    for (_, c) in ranked {
        if !kept.iter().any(|k| same_minimum(&k.1, &c.1)) {
            kept.push(c);
        }
    }
    kept
}

pub(super) fn none_run() -> Error {
    Error::Optimizer {
        message: "no start was run".into(),
    }
}

/// Collects per-start solutions (in start order) into a [`Multistart`].
pub fn gather(solutions: Vec<Solution>) -> Result<Multistart> {
    let runs = solutions
        .iter()
        .map(|s| RunSummary {
            start: s.start.clone(),
            cost: s.cost.total,
            iterations: s.iterations,
            image_of: s.image_of.clone(),
        })
        .collect();
    let minima: Vec<Solution> = distinct(solutions.into_iter().map(|s| ((), s)).collect())
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let best = minima.first().cloned().ok_or_else(none_run)?;
    Ok(Multistart {
        best,
        minima,
        runs,
        order: Vec::new(),
    })
}

/// Merges the results of the W shares of one multistart ([`MultistartRun::new`](crate::optimize::MultistartRun::new) with
/// `first` = w, `stride` = W; each share's `order` says which starts it ran, and a share
/// without one ran starts w, w + W, …): runs back in start order, the minima of all shares
/// told apart again. Returns the merged result and the share its best
/// came from. It equals [`gather`] over every start's solution (the minima could differ only if
/// a share dropped a solution as the same minimum as one that another share's lower minimum
/// then absorbed, which would need minima closer than the tolerances of [`same_minimum`]).
pub fn merge_shares(parts: Vec<Multistart>) -> Result<(Multistart, usize)> {
    let stride = parts.len();
    let mut runs = Vec::new();
    // Start order of each minimum: its share's run of the same label (labels are unique
    // within a multistart), numbered in the whole list.
    let mut candidates = Vec::new();
    for (w, p) in parts.into_iter().enumerate() {
        let order: Vec<usize> = if p.order.len() == p.runs.len() {
            p.order.clone()
        } else {
            (0..p.runs.len()).map(|k| w + k * stride).collect()
        };
        for m in p.minima {
            let k = p.runs.iter().position(|r| r.start == m.start).unwrap_or(0);
            candidates.push(((order[k], w), m));
        }
        runs.extend(order.into_iter().zip(p.runs));
    }
    runs.sort_by_key(|r| r.0);
    let runs = runs.into_iter().map(|r| r.1).collect();
    candidates.sort_by_key(|c| c.0 .0);
    let kept = distinct(candidates);
    let share = kept.first().map(|k| k.0 .1).ok_or_else(none_run)?;
    let minima: Vec<Solution> = kept.into_iter().map(|(_, s)| s).collect();
    Ok((
        Multistart {
            best: minima[0].clone(),
            minima,
            runs,
            order: Vec::new(),
        },
        share,
    ))
}

/// [`merge_shares`] without the share of the best.
pub fn merge(parts: Vec<Multistart>) -> Result<Multistart> {
    Ok(merge_shares(parts)?.0)
}
