//! The multistart: every start's run, stepped one L-BFGS iteration at a time and shardable
//! (starts `first`, `first + stride`, …), so that a thread, a Web Worker or a caller's loop
//! drives its share; [`merge`] puts the shares' results back together. [`solve`] runs one
//! share per core and merges them; the browser's workers do the same through the binding.

use serde::{Deserialize, Serialize};

use super::run::{finish, Run};
use super::{Options, Solution, Start};
use crate::error::{Error, Result};
use crate::motion::Motion;
use crate::objective::{Criterion, Objective};
use crate::scenario::Scenario;

/// One start's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The start's label.
    pub start: String,
    /// Its final (exact) cost.
    pub cost: f64,
    /// Its L-BFGS iterations (all phases).
    pub iterations: usize,
}

/// The outcome of a multistart (or of one share of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Multistart {
    /// The lowest-cost solution.
    pub best: Solution,
    /// The distinct minima found, lowest cost first (the best is the first).
    pub minima: Vec<Solution>,
    /// Per start, in start order.
    pub runs: Vec<RunSummary>,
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

/// The distinct minima of `candidates` (given in start order, each tagged with a value
/// carried along): sorted by cost, equal costs in start order, each kept unless it is the
/// [`same_minimum`] as one kept before it.
fn distinct<T>(mut candidates: Vec<(T, Solution)>) -> Vec<(T, Solution)> {
    candidates.sort_by(|a, b| a.1.cost.total.total_cmp(&b.1.cost.total));
    let mut kept: Vec<(T, Solution)> = Vec::new();
    for c in candidates {
        if !kept.iter().any(|k| same_minimum(&k.1, &c.1)) {
            kept.push(c);
        }
    }
    kept
}

fn none_run() -> Error {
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
        })
        .collect();
    let minima: Vec<Solution> = distinct(solutions.into_iter().map(|s| ((), s)).collect())
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let best = minima.first().cloned().ok_or_else(none_run)?;
    Ok(Multistart { best, minima, runs })
}

/// Merges the results of the W shares of one multistart, share w having run starts w, w + W, …
/// ([`MultistartRun::new`] with `first` = w, `stride` = W): runs back in start order, the
/// minima of all shares told apart again. Returns the merged result and the share its best
/// came from. It equals [`gather`] over every start's solution (the minima could differ only if
/// a share dropped a solution as the same minimum as one that another share's lower minimum
/// then absorbed, which would need minima closer than the tolerances of [`same_minimum`]).
pub fn merge_shares(parts: Vec<Multistart>) -> Result<(Multistart, usize)> {
    let stride = parts.len();
    let longest = parts.iter().map(|p| p.runs.len()).max().unwrap_or(0);
    let mut runs = Vec::new();
    for k in 0..longest {
        for p in &parts {
            if let Some(r) = p.runs.get(k) {
                runs.push(r.clone());
            }
        }
    }
    // Start order of each minimum: its share's run of the same label (labels are unique
    // within a multistart), numbered in the whole list.
    let mut candidates = Vec::new();
    for (w, p) in parts.into_iter().enumerate() {
        for m in p.minima {
            let k = p.runs.iter().position(|r| r.start == m.start).unwrap_or(0);
            candidates.push(((w + k * stride, w), m));
        }
    }
    candidates.sort_by_key(|c| c.0 .0);
    let kept = distinct(candidates);
    let share = kept.first().map(|k| k.0 .1).ok_or_else(none_run)?;
    let minima: Vec<Solution> = kept.into_iter().map(|(_, s)| s).collect();
    Ok((
        Multistart {
            best: minima[0].clone(),
            minima,
            runs,
        },
        share,
    ))
}

/// [`merge_shares`] without the share of the best.
pub fn merge(parts: Vec<Multistart>) -> Result<Multistart> {
    Ok(merge_shares(parts)?.0)
}

/// What one step of a [`MultistartRun`] reports (scalars only; the current trajectory is
/// [`MultistartRun::trajectory`]).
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

/// A multistart over one share of a start list, advanced one L-BFGS iteration at a time.
pub struct MultistartRun {
    scenario: Scenario,
    proto: Objective,
    motion: Motion,
    starts: Vec<Start>,
    first: usize,
    stride: usize,
    options: Options,
    /// The running (or next) start, an index in `starts`.
    current: usize,
    run: Option<Run>,
    solutions: Vec<Solution>,
    result: Option<Multistart>,
}

impl MultistartRun {
    /// Prepares the share of `starts` made of starts `first`, `first + stride`, … (every start
    /// with `first` = 0, `stride` = 1); nothing is evaluated yet. Fails when the share is empty.
    pub fn new(
        s: &Scenario,
        criterion: Criterion,
        starts: Vec<Start>,
        first: usize,
        stride: usize,
        options: Options,
    ) -> Result<MultistartRun> {
        let stride = stride.max(1);
        let starts: Vec<Start> = starts.into_iter().skip(first).step_by(stride).collect();
        if starts.is_empty() {
            return Err(Error::Optimizer {
                message: "this share of the starts is empty".into(),
            });
        }
        Ok(MultistartRun {
            proto: Objective::new(s, criterion)?,
            motion: Motion::new(&s.axis_scenario()),
            scenario: s.clone(),
            starts,
            first,
            stride,
            options,
            current: 0,
            run: None,
            solutions: Vec::new(),
            result: None,
        })
    }

    /// One step: starts the next run (one evaluation) or advances the running one by one
    /// L-BFGS iteration, finishing it when it stops. Returns whether the share is done.
    pub fn step(&mut self) -> Result<bool> {
        if self.result.is_some() {
            return Ok(true);
        }
        match &mut self.run {
            None => {
                let start = &self.starts[self.current].guidance;
                let objective = self.proto.clone().smoothed_for_start(start)?;
                self.run = Some(Run::new(objective, start, self.options)?);
            }
            Some(run) => {
                run.step()?;
            }
        }
        if self.run.as_ref().is_some_and(|r| r.is_done()) {
            let run = self.run.take().expect("checked above");
            let mut sol = finish(&self.scenario, run, self.options)?;
            sol.start = self.starts[self.current].label.clone();
            self.solutions.push(sol);
            self.current += 1;
            if self.current == self.starts.len() {
                self.result = Some(gather(self.solutions.clone())?);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Steps until the share is done.
    pub fn run_to_end(&mut self) -> Result<&Multistart> {
        while !self.step()? {}
        Ok(self.result.as_ref().expect("done"))
    }

    /// The result once done.
    pub fn result(&self) -> Option<&Multistart> {
        self.result.as_ref()
    }

    /// The result once done, by value.
    pub fn into_result(self) -> Option<Multistart> {
        self.result
    }

    /// The progress after the last step.
    pub fn report(&self) -> StepReport<'_> {
        let (index, label, iteration, cost) = match &self.run {
            Some(run) => {
                let p = run.progress();
                (
                    self.current,
                    self.starts[self.current].label.as_str(),
                    p.iteration,
                    p.cost,
                )
            }
            None => {
                let i = self.solutions.len().saturating_sub(1);
                match self.solutions.get(i) {
                    Some(s) => (i, s.start.as_str(), s.iterations, s.cost.total),
                    None => (0, self.starts[0].label.as_str(), 0, f64::NAN),
                }
            }
        };
        StepReport {
            run: self.first + index * self.stride,
            label,
            iteration,
            cost,
            best_cost: self.solutions.iter().map(|s| s.cost.total).reduce(f64::min),
            finished: self.solutions.len(),
            starts: self.starts.len(),
            done: self.result.is_some(),
        }
    }

    /// The actuators' positions ξ at the K + 1 interval boundaries (rows of m values) under the
    /// guidance the report describes.
    pub fn trajectory(&self) -> Vec<Vec<f64>> {
        let flat;
        let guidance: &[f64] = match &self.run {
            Some(run) => run.guidance(),
            None => match self.solutions.last() {
                Some(s) => {
                    flat = s.flat_guidance();
                    &flat
                }
                None => &self.starts[0].guidance,
            },
        };
        let m = self.scenario.width();
        let mut bounds = vec![0.0; (self.scenario.intervals + 1) * m];
        self.motion.boundaries(guidance, &mut bounds);
        bounds.chunks(m).map(|c| c.to_vec()).collect()
    }
}

/// The number of shares [`solve`] runs at once: one per core natively, one in wasm.
fn shares(starts: usize) -> usize {
    #[cfg(not(target_arch = "wasm32"))]
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    #[cfg(target_arch = "wasm32")]
    let cores = 1;
    cores.min(starts).max(1)
}

/// Runs every start of [`super::default_starts`], then `extra` (e.g. a warm start from a
/// previous optimum), in one share per core (one in wasm), each on its own thread, and merges them.
pub fn solve(
    s: &Scenario,
    criterion: Criterion,
    extra: &[Start],
    options: Options,
) -> Result<Multistart> {
    let mut starts = super::default_starts(s);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::{default_starts, starts_with_warm};
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Two actuators on a short horizon: quick, and several distinct minima.
    fn small() -> Scenario {
        Scenario::from_json(
            r#"{"intervals": 8, "modes": 6, "actuators": [{"start": 0.3}, {"start": 0.6}]}"#,
        )
        .unwrap()
    }

    fn one_call(s: &Scenario, starts: Vec<Start>) -> Multistart {
        let mut run =
            MultistartRun::new(s, Criterion::WorstCase, starts, 0, 1, Options::default()).unwrap();
        run.run_to_end().unwrap().clone()
    }

    #[test]
    fn shares_merged_equal_the_one_call_multistart() {
        let s = small();
        // A warm start first, as the page's workers get it.
        let warm = vec![0.1; s.intervals * s.m()];
        let starts = starts_with_warm(&s, Some(warm), true);
        assert_eq!(starts.len(), default_starts(&s).len() + 1);
        let whole = one_call(&s, starts.clone());
        assert!(whole.minima.len() > 1, "the check needs several minima");
        for w in [2, 3] {
            let parts: Vec<Multistart> = (0..w)
                .map(|first| {
                    let mut run = MultistartRun::new(
                        &s,
                        Criterion::WorstCase,
                        starts.clone(),
                        first,
                        w,
                        Options::default(),
                    )
                    .unwrap();
                    let mut steps = 0;
                    while !run.step().unwrap() {
                        steps += 1;
                        let r = run.report();
                        assert_eq!(
                            r.run % w,
                            first,
                            "report numbers the start in the whole list"
                        );
                        assert!(!r.done);
                    }
                    assert!(steps > 0);
                    run.into_result().unwrap()
                })
                .collect();
            let best_costs: Vec<f64> = parts.iter().map(|p| p.best.cost.total).collect();
            let (merged, share) = merge_shares(parts).unwrap();
            assert!(
                (merged.best.cost.total - whole.best.cost.total).abs()
                    <= 1e-12 * whole.best.cost.total,
                "W = {w}: {} vs {}",
                merged.best.cost.total,
                whole.best.cost.total
            );
            assert_eq!(best_costs[share], merged.best.cost.total, "W = {w}");
            assert_eq!(merged.minima.len(), whole.minima.len(), "W = {w}");
            assert_eq!(merged.runs, whole.runs, "W = {w}: runs in start order");
            assert_eq!(merged, whole, "W = {w}");
        }
    }

    #[test]
    fn solve_equals_the_one_call_multistart_with_extra_starts_last() {
        let s = small();
        let extra = Start {
            label: "extra".into(),
            guidance: vec![-0.2; s.intervals * s.m()],
        };
        let mut starts = default_starts(&s);
        starts.push(extra.clone());
        let whole = one_call(&s, starts);
        let threaded = solve(&s, Criterion::WorstCase, &[extra], Options::default()).unwrap();
        assert_eq!(threaded, whole);
        assert_eq!(threaded.runs.last().unwrap().start, "extra");
    }

    #[test]
    fn a_finished_share_reports_its_last_start_numbered_in_the_whole_list() {
        let s = small();
        let starts = default_starts(&s);
        let mut run =
            MultistartRun::new(&s, Criterion::WorstCase, starts, 1, 3, Options::default()).unwrap();
        let result = run.run_to_end().unwrap().clone();
        let r = run.report();
        assert!(r.done);
        assert_eq!(r.finished, 3);
        // starts 1, 4, 7 of the nine: the last is number 7, "sine 3 +"
        assert_eq!(r.run, 7);
        assert_eq!(r.label, "sine 3 +");
        let last = result.runs.last().unwrap();
        assert_eq!(
            (r.label, r.cost, r.iteration),
            (last.start.as_str(), last.cost, last.iterations)
        );
        // the positions drawn are that start's own optimum
        let own = crate::optimize::solve_from(
            &s,
            Criterion::WorstCase,
            &default_starts(&s)[7].guidance,
            Options::default(),
        )
        .unwrap();
        assert_eq!(run.trajectory(), own.trajectory);
    }

    #[test]
    fn an_empty_share_is_refused() {
        let s = small();
        let one = starts_with_warm(&s, Some(vec![0.0; s.intervals * s.m()]), false);
        assert_eq!(one.len(), 1);
        assert!(
            MultistartRun::new(&s, Criterion::WorstCase, one, 1, 2, Options::default()).is_err()
        );
    }
}
