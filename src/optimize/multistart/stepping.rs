//! The stepping machine: one share of a start list, advanced one L-BFGS iteration at a time
//! (the shares of a start's symmetry orbit derived, not run).

use super::coarse::{coarse_in_time, COARSE_TOLERANCE};
use super::merge::{gather, Multistart};
use super::progress::StepReport;
use super::trail::{parameters, Trail, TRAIL_ARCHIVE, TRAIL_HISTORY};
use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::model::motion::Motion;
use crate::objective::{Criterion, Objective};
use crate::optimize::run::{
    describe, first_objective, Continuation, Curvature, Finishing, Run, LINE_SEARCH_EVALUATIONS,
};
use crate::optimize::symmetry::{self, Symmetry};
use crate::optimize::{Options, Solution, Start};

/// The start being run: its L-BFGS run (and whether it is on the prototype's coarse
/// objective, [`first_objective`]), then (where needed) its smoothing continuation, with the
/// curvature pairs of the run.
pub(super) enum Running {
    /// A followed re-solve's first phase, on the objective coarse in time
    /// ([`coarse_in_time`]); then `Main` on the objective itself.
    Coarse(Box<Run>),
    Main(Box<Run>, bool),
    Continuing(Box<Continuation>, Box<Curvature>),
}

impl Running {
    pub(super) fn progress(&self) -> crate::optimize::Progress {
        match self {
            Running::Coarse(run) | Running::Main(run, _) => run.progress(),
            Running::Continuing(c, _) => c.progress(),
        }
    }

    pub(super) fn guidance(&self) -> &[f64] {
        match self {
            Running::Coarse(run) | Running::Main(run, _) => run.guidance(),
            Running::Continuing(c, _) => c.guidance(),
        }
    }
}

/// The options of a followed re-solve's runs in its time-coarse and fine phases (the paper's
/// model on the splitting, [`coarse_in_time`]; [`MultistartRun::following_run`]): a line
/// search bounded as the polish's ([`LINE_SEARCH_EVALUATIONS`]). Such a re-solve starts at
/// (the prediction of) an optimum with that optimum's curvature pairs, so its steps are short
/// and right; where the start is already stationary to rounding, an unbounded Moré–Thuente
/// search narrows its interval for tens of evaluations before it fails. Not for a re-solve
/// without a coarse phase (2D), whose run is on the smoothed λ_max, where it was never seen to
/// matter: natively, 15 followed re-solves of the cross-flow preset (actuator 1 moved by 0.02
/// each) take the same 3485 evaluations with the bound and without it, and the page's drag
/// bench spread as widely between repeats as between the two.
fn following(options: Options) -> Options {
    Options {
        line_search_evaluations: LINE_SEARCH_EVALUATIONS,
        ..options
    }
}

/// A multistart over one share of a start list, advanced one L-BFGS iteration at a time.
pub struct MultistartRun {
    pub(super) scenario: Scenario,
    pub(super) proto: Objective,
    pub(super) motion: Motion,
    /// This share's starts, in start order.
    pub(super) starts: Vec<Start>,
    /// Their positions in the whole list.
    pub(super) index: Vec<usize>,
    /// For each, the earlier start of this share whose run it is the image of, and the map.
    pub(super) image: Vec<Option<(usize, Symmetry)>>,
    pub(super) options: Options,
    /// The running (or next) start, an index in `starts`.
    pub(super) current: usize,
    pub(super) run: Option<Running>,
    pub(super) solutions: Vec<Solution>,
    pub(super) result: Option<Multistart>,
    /// The trail followed by the first start (set by [`MultistartRun::follow`]).
    pub(super) followed: Option<Trail>,
    /// The curvature pairs of the lowest-cost finished run, and its cost.
    pub(super) best_curvature: Option<(f64, Curvature)>,
    /// Iterations and evaluations of a followed re-solve's coarse phase (the first start's),
    /// counted in its solution ([`MultistartRun::coarse_phase`]).
    pub(super) coarse_counts: (usize, usize),
}

impl MultistartRun {
    /// Prepares share `first` of `stride` shares of `starts` (every start with `first` = 0,
    /// `stride` = 1); nothing is evaluated yet. Fails when the share is empty.
    ///
    /// When the scenario has symmetries ([`symmetry`], and [`Options::symmetry`] is set), a
    /// start that a symmetry maps an earlier start onto is not run: its solution is that
    /// start's mapped (one evaluation). The shares are then made of whole orbits (the starts
    /// run, each with its images: orbits `first`, `first + stride`, …), if there are at
    /// least `stride` of them; otherwise, and without symmetries, share w runs starts w,
    /// w + W, … .
    pub fn new(
        s: &Scenario,
        criterion: Criterion,
        starts: Vec<Start>,
        first: usize,
        stride: usize,
        options: Options,
    ) -> Result<MultistartRun> {
        let stride = stride.max(1);
        let symmetries = if options.symmetry {
            symmetry::of(s, &criterion)
        } else {
            Vec::new()
        };
        let orbits = symmetry::orbits(s, &symmetries, &starts);
        let runs: Vec<usize> = (0..starts.len()).filter(|&j| orbits[j].is_none()).collect();
        let by_orbits = !symmetries.is_empty() && runs.len() >= stride;
        let index: Vec<usize> = if !by_orbits {
            (first..starts.len()).step_by(stride).collect()
        } else {
            let mine: Vec<usize> = runs.iter().copied().skip(first).step_by(stride).collect();
            let root = |j: usize| orbits[j].as_ref().map_or(j, |(r, _)| *r);
            (0..starts.len())
                .filter(|&j| mine.contains(&root(j)))
                .collect()
        };
        let image = index
            .iter()
            .map(|&j| {
                let (r, sym) = orbits[j].clone().filter(|_| by_orbits)?;
                let local = index.iter().position(|&k| k == r)?;
                Some((local, sym))
            })
            .collect();
        let starts: Vec<Start> = index.iter().map(|&j| starts[j].clone()).collect();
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
            index,
            image,
            options,
            current: 0,
            run: None,
            solutions: Vec::new(),
            result: None,
            followed: None,
            best_curvature: None,
            coarse_counts: (0, 0),
        })
    }

    /// Makes the first start follow `trail` (see [`Trail`]) when it is the trail's own best
    /// guidance, bit for bit (the caller's warm start is the shown optimum), and nothing has
    /// been evaluated yet. Returns whether the trail is followed.
    pub fn follow(&mut self, trail: Trail) -> bool {
        let fits = self.index[0] == 0
            && self.solutions.is_empty()
            && self.run.is_none()
            && self.starts[0].guidance == trail.guidance;
        if fits {
            self.followed = Some(trail);
        }
        fits
    }

    /// The iterations and evaluations of a followed re-solve's phase on the objective coarse
    /// in time ([`coarse_in_time`]), which its solution's counts include; (0, 0) otherwise.
    pub fn coarse_phase(&self) -> (usize, usize) {
        self.coarse_counts
    }

    /// The trail of a finished share (its best, and the curvature that found it), for the
    /// next re-solve to [`follow`](MultistartRun::follow).
    pub fn trail(&self) -> Option<Trail> {
        let best = &self.result.as_ref()?.best;
        let (_, curvature) = self.best_curvature.as_ref()?;
        let history = self.followed.as_ref().map_or_else(Vec::new, |t| {
            std::iter::once((t.guidance.clone(), t.at.clone()))
                .chain(t.history.iter().cloned())
                .take(TRAIL_HISTORY)
                .collect()
        });
        let guidance = best.flat_guidance();
        let archive = std::iter::once((self.scenario.clone(), guidance.clone()))
            .chain(self.followed.iter().flat_map(|t| t.archive.iter().cloned()))
            .take(TRAIL_ARCHIVE)
            .collect();
        Some(Trail {
            guidance,
            at: parameters(&self.scenario),
            history,
            curvature: curvature.clone(),
            archive,
        })
    }

    /// The first run of a share that follows a trail: from the lower-cost of the last optimum
    /// and the trail's prediction, with the trail's curvature pairs; on the objective coarse in
    /// time where the scenario has one ([`coarse_in_time`]), else on the objective a run takes
    /// first ([`first_objective`]).
    pub(super) fn following_run(&self, trail: &Trail) -> Result<Running> {
        let mut start = trail.guidance.clone();
        let coarse = coarse_in_time(&self.scenario, &self.proto)?;
        let (mut objective, smoothed) = match coarse {
            Some(c) => (c, None),
            None => {
                let (o, c) = first_objective(&self.scenario, &self.proto, &start)?;
                (o, Some(c))
            }
        };
        let others: Vec<Vec<f64>> = trail
            .predict(&parameters(&self.scenario))
            .into_iter()
            .chain(trail.image_start(&self.scenario, self.proto.criterion()))
            .collect();
        if !others.is_empty() {
            let mut lowest = objective.evaluate(&start)?.objective;
            for p in others {
                let cost = objective.evaluate(&p)?.objective;
                if cost < lowest {
                    (start, lowest) = (p, cost);
                }
            }
        }
        let curvature = Some(trail.curvature.clone());
        Ok(match smoothed {
            None => {
                let options = Options {
                    cost_tolerance: COARSE_TOLERANCE,
                    ..following(self.options)
                };
                Running::Coarse(Box::new(Run::with_memory(
                    objective, &start, options, curvature,
                )?))
            }
            Some(coarse) => Running::Main(
                Box::new(Run::with_memory(
                    objective,
                    &start,
                    self.options,
                    curvature,
                )?),
                coarse,
            ),
        })
    }

    /// The solution of the current start, the image of an earlier one's under `sym` (evaluated
    /// on the prototype objective, which only ever lends out copies of its settings).
    pub(super) fn image_of(&mut self, r: usize, sym: &Symmetry) -> Result<Solution> {
        let g = sym.guidance(&self.scenario, &self.solutions[r].flat_guidance());
        let mut sol = describe(&self.scenario, &mut self.proto, &g)?;
        let of = &self.solutions[r];
        // The objective is invariant: the evaluated cost agrees with `of`'s to round-off,
        // and taking `of`'s keeps a pair of images tied, the start run first.
        sol.cost = of.cost.clone();
        sol.lambda_max = of.lambda_max;
        sol.eigen_gap = of.eigen_gap;
        sol.termination = of.termination;
        sol.smoothed = of.smoothed;
        sol.image_of = Some(of.start.clone());
        Ok(sol)
    }

    /// Records the current start's solution; returns whether the share is done.
    pub(super) fn finished(&mut self, mut sol: Solution) -> Result<bool> {
        sol.start = self.starts[self.current].label.clone();
        self.solutions.push(sol);
        self.current += 1;
        if self.current == self.starts.len() {
            let mut result = gather(self.solutions.clone())?;
            if self.index.iter().enumerate().any(|(k, &j)| k != j) {
                result.order = self.index.clone();
            }
            self.result = Some(result);
            return Ok(true);
        }
        Ok(false)
    }

    /// One step: starts the next run (one evaluation) or advances the running one by one
    /// L-BFGS iteration; when it stops, describes it and, where it needs the smoothing
    /// continuation, starts that, whose phases then advance one iteration a step too
    /// ([`Continuation`]); or, for a start that is the image of an earlier one, maps that
    /// one's solution (one evaluation). Returns whether the share is done.
    pub fn step(&mut self) -> Result<bool> {
        if self.result.is_some() {
            return Ok(true);
        }
        if self.run.is_none() {
            if let Some((r, sym)) = self.image[self.current].clone() {
                let sol = self.image_of(r, &sym)?;
                return self.finished(sol);
            }
        }
        match &mut self.run {
            None => {
                self.run = Some(match (&self.followed, self.current) {
                    (Some(trail), 0) => self.following_run(trail)?,
                    _ => {
                        let start = &self.starts[self.current].guidance;
                        let (objective, coarse) =
                            first_objective(&self.scenario, &self.proto, start)?;
                        Running::Main(Box::new(Run::new(objective, start, self.options)?), coarse)
                    }
                });
            }
            Some(Running::Coarse(run)) => {
                if !run.is_done() {
                    run.step()?;
                    return Ok(false);
                }
                let p = run.progress();
                self.coarse_counts = (p.iteration, p.evaluations);
                let fine = Run::with_memory(
                    self.proto.clone(),
                    run.guidance(),
                    following(self.options),
                    Some(run.curvature()),
                )?;
                self.run = Some(Running::Main(Box::new(fine), false));
                return Ok(false);
            }
            Some(Running::Main(run, _)) => {
                run.step()?;
            }
            Some(Running::Continuing(c, _)) => {
                let Some(sol) = c.step()? else {
                    return Ok(false);
                };
                let Some(Running::Continuing(_, curvature)) = self.run.take() else {
                    unreachable!("matched above")
                };
                return self.record(sol, *curvature);
            }
        }
        if let Some(Running::Main(run, coarse)) = self
            .run
            .take_if(|r| matches!(r, Running::Main(run, _) if run.is_done()))
        {
            let curvature = run.curvature();
            let fine = coarse.then(|| self.proto.clone());
            match Continuation::start(&self.scenario, *run, fine, self.options)? {
                Finishing::Done(sol) => return self.record(*sol, curvature),
                Finishing::Continue(c) => {
                    self.run = Some(Running::Continuing(c, Box::new(curvature)))
                }
            }
        }
        Ok(false)
    }

    /// Records a start's solution, keeping the curvature pairs of the lowest-cost run.
    pub(super) fn record(&mut self, mut sol: Solution, curvature: Curvature) -> Result<bool> {
        if self.current == 0 {
            sol.iterations += self.coarse_counts.0;
            sol.evaluations += self.coarse_counts.1;
        }
        if self
            .best_curvature
            .as_ref()
            .is_none_or(|(c, _)| sol.cost.total < *c)
        {
            self.best_curvature = Some((sol.cost.total, curvature));
        }
        self.finished(sol)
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
                    // counted on from a followed re-solve's coarse phase
                    p.iteration
                        + if self.current == 0 {
                            self.coarse_counts.0
                        } else {
                            0
                        },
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
            run: self.index.get(index).copied().unwrap_or(0),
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
