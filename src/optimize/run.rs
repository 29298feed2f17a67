//! One L-BFGS run from one starting guidance, advanced one iteration at a time through argmin,
//! and the smoothing continuation that finishes a run whose eigen-gap vanished.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use argmin::core::{CostFunction, Gradient, IterState, Problem, Solver, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::DVector;

use super::crossing::{Crossing, Memory};
use super::eigenspace::STATIONARITY_TOLERANCE;
use super::{rows, Cost, Options, Problem as Which, Progress, Solution, Termination};
use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::objective::{Criterion, Evaluation, Objective};

/// The last point evaluated: guidance, evaluation, gradient.
type Cached = (Vec<f64>, Evaluation, Vec<f64>);

/// The objective as argmin sees it; caches the last cost-and-gradient, since the line search
/// asks for the cost and then the gradient at the same point.
struct Wrapped {
    objective: RefCell<Objective>,
    cache: RefCell<Option<Cached>>,
    evaluations: Cell<usize>,
    /// Evaluations the running iteration may still make ([`Options::line_search_evaluations`]).
    budget: Cell<usize>,
}

/// The evaluations one L-BFGS iteration of the polish (`polish`) may make
/// ([`Options::line_search_evaluations`]). The Moré–Thuente line search takes one to three
/// there; where the cost's decrease along the direction is below its rounding (a point
/// already stationary to about 1e-6 of the gradient's scale) it narrows its interval for 20
/// to 60 evaluations and fails (a drag of the paper example's ξ0 from 0.1 to 0.9 by 0.04:
/// 353.5 fine evaluations, 225.5 with the bound, 147 without the polish). Not for a run's
/// first iterations, whose unit step may be far off: bounded there, starts at ξ0 = 0.24
/// stopped where they began.
pub const LINE_SEARCH_EVALUATIONS: usize = 10;

impl Wrapped {
    fn eval(&self, p: &DVector<f64>) -> Result<(f64, Vec<f64>)> {
        if let Some((x, ev, g)) = self.cache.borrow().as_ref() {
            if x.as_slice() == p.as_slice() {
                return Ok((ev.objective, g.clone()));
            }
        }
        let left = self.budget.get();
        if left == 0 {
            return Err(Error::Optimizer {
                message: "the line search took its iteration's whole budget of evaluations".into(),
            });
        }
        self.budget.set(left - 1);
        let mut obj = self.objective.borrow_mut();
        let mut g = vec![0.0; obj.dim()];
        let ev = obj.evaluate_with_gradient(p.as_slice(), &mut g)?;
        self.evaluations.set(self.evaluations.get() + 1);
        let f = ev.objective;
        *self.cache.borrow_mut() = Some((p.as_slice().to_vec(), ev, g.clone()));
        Ok((f, g))
    }
}

/// The handle on the objective that argmin holds. The run keeps its own: argmin's L-BFGS
/// does not return the problem when its line search fails (it ends the state with the line
/// search's error and drops the problem), and the run still needs the objective and its
/// count of evaluations then.
struct Handle(Rc<Wrapped>);

impl CostFunction for Handle {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, p: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.0.eval(p)?.0)
    }
}

impl Gradient for Handle {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;
    fn gradient(&self, p: &Self::Param) -> std::result::Result<DVector<f64>, argmin::core::Error> {
        Ok(DVector::from_vec(self.0.eval(p)?.1))
    }
}

type Lbfgs =
    LBFGS<MoreThuenteLineSearch<DVector<f64>, DVector<f64>, f64>, DVector<f64>, DVector<f64>, f64>;
type LState = IterState<DVector<f64>, DVector<f64>, (), (), (), f64>;

/// The gradient argmin holds at its current point.
fn state_gradient(state: &LState) -> Option<Vec<f64>> {
    state.get_gradient().map(|g| g.as_slice().to_vec())
}

fn from_argmin(e: argmin::core::Error) -> Error {
    match e.downcast::<Error>() {
        Ok(e) => e,
        Err(e) => Error::Optimizer {
            message: e.to_string(),
        },
    }
}

/// The L-BFGS curvature pairs of a run, to start another run with ([`Run::with_memory`]).
#[derive(Clone)]
pub struct Curvature(Lbfgs, Memory);

/// One L-BFGS run from one starting guidance, advanced by [`Run::step`].
pub struct Run {
    problem: Problem<Handle>,
    wrapped: Rc<Wrapped>,
    solver: Lbfgs,
    state: Option<LState>,
    options: Options,
    iteration: usize,
    /// Iterations in a row whose cost change met the tolerance.
    small_changes: usize,
    current: Vec<f64>,
    cost: f64,
    gradient_norm: f64,
    termination: Option<Termination>,
    /// The length of the last step (a [`Crossing`] that takes over sizes its first step and
    /// cluster by it).
    last_step: f64,
    /// The run's own record of its curvature pairs (steps and gradient changes in the
    /// guidance), which a [`Crossing`] that takes over starts its model with; argmin keeps
    /// its own to itself.
    pairs: Memory,
    /// Whether the run started without curvature pairs (only such a run hands over to the
    /// crossing step; a warm one's model already knows the kink's neighbourhood).
    cold: bool,
}

impl Run {
    /// The objective being minimised.
    pub fn objective(&self) -> std::cell::Ref<'_, Objective> {
        self.wrapped().objective.borrow()
    }

    /// Starts a run at `start` (K·m guidance values); evaluates the objective once.
    pub fn new(objective: Objective, start: &[f64], options: Options) -> Result<Run> {
        Run::with_memory(objective, start, options, None)
    }

    /// [`Run::new`] that keeps the L-BFGS curvature pairs of `memory` (a [`Curvature`] taken
    /// from an earlier run, e.g. on the scenario before a small edit), so a warm re-solve
    /// starts with the previous optimum's Hessian model instead of the identity.
    pub fn with_memory(
        objective: Objective,
        start: &[f64],
        options: Options,
        memory: Option<Curvature>,
    ) -> Result<Run> {
        if start.len() != objective.dim() {
            return Err(Error::GuidanceLength {
                got: start.len(),
                expected: objective.dim(),
            });
        }
        let wrapped = Rc::new(Wrapped {
            objective: RefCell::new(objective),
            cache: RefCell::new(None),
            evaluations: Cell::new(0),
            budget: Cell::new(usize::MAX),
        });
        let linesearch = MoreThuenteLineSearch::new()
            .with_c(1e-4, 0.9)
            .map_err(from_argmin)?;
        let cold = memory.is_none();
        let pairs = match &memory {
            Some(Curvature(_, pairs)) => pairs.clone(),
            None => Memory::new(options.memory),
        };
        let mut solver: Lbfgs = match memory {
            Some(Curvature(solver, _)) => solver,
            None => LBFGS::new(linesearch, options.memory.max(1))
                .with_tolerance_grad(0.0)
                .map_err(from_argmin)?
                .with_tolerance_cost(0.0)
                .map_err(from_argmin)?,
        };
        let mut problem = Problem::new(Handle(Rc::clone(&wrapped)));
        let state = LState::new().param(DVector::from_column_slice(start));
        let (mut state, _) = solver.init(&mut problem, state).map_err(from_argmin)?;
        state.update();
        let cost = state.get_cost();
        let gradient_norm = state.get_gradient().map(|g| g.norm()).unwrap_or(f64::NAN);
        let mut run = Run {
            pairs,
            cold,
            last_step: 0.0,
            problem,
            wrapped,
            solver,
            state: Some(state),
            options,
            iteration: 0,
            small_changes: 0,
            current: start.to_vec(),
            cost,
            gradient_norm,
            termination: None,
        };
        if gradient_norm <= options.gradient_tolerance {
            run.termination = Some(Termination::Gradient);
        } else if options.max_iterations == 0 {
            run.termination = Some(Termination::MaxIterations);
        }
        Ok(run)
    }

    fn wrapped(&self) -> &Wrapped {
        &self.wrapped
    }

    /// Objective evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.wrapped().evaluations.get()
    }

    /// The current guidance.
    pub fn guidance(&self) -> &[f64] {
        &self.current
    }

    /// The progress so far.
    pub fn progress(&self) -> Progress {
        Progress {
            iteration: self.iteration,
            cost: self.cost,
            gradient_norm: self.gradient_norm,
            evaluations: self.evaluations(),
            termination: self.termination,
        }
    }

    /// Whether the run has stopped.
    pub fn is_done(&self) -> bool {
        self.termination.is_some()
    }

    /// Advances one L-BFGS iteration (does nothing once the run has stopped).
    pub fn step(&mut self) -> Result<Progress> {
        if self.termination.is_some() {
            return Ok(self.progress());
        }
        let state = self
            .state
            .take()
            .expect("state is present until the run stops");
        let before = state_gradient(&state);
        self.wrapped
            .budget
            .set(self.options.line_search_evaluations.max(1));
        let (mut state, _) = self
            .solver
            .next_iter(&mut self.problem, state)
            .map_err(from_argmin)?;
        self.wrapped.budget.set(usize::MAX);
        self.iteration += 1;
        if state.terminated() || state.get_param().is_none() {
            self.termination = Some(Termination::LineSearch);
            return Ok(self.progress());
        }
        state.increment_iter();
        state.update();
        let new_cost = state.get_cost();
        if new_cost.is_nan() || new_cost > self.cost {
            // The line search returned no decrease: keep the last good point.
            self.termination = Some(Termination::LineSearch);
            return Ok(self.progress());
        }
        let change = (new_cost - self.cost).abs();
        let tol = self.options.cost_tolerance * (1.0 + self.cost.abs());
        let next = state
            .get_param()
            .map(|p| p.as_slice().to_vec())
            .unwrap_or_default();
        if next.len() == self.current.len() {
            self.last_step = next
                .iter()
                .zip(&self.current)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
        }
        let after = state_gradient(&state);
        if let (Some(g0), Some(g1)) = (before, after) {
            if next.len() == self.current.len() {
                let s = next.iter().zip(&self.current).map(|(a, b)| a - b).collect();
                let y = g1.iter().zip(&g0).map(|(a, b)| a - b).collect();
                self.pairs.push(s, y);
            }
        }
        self.current = next;
        self.gradient_norm = state.get_gradient().map(|g| g.norm()).unwrap_or(f64::NAN);
        self.cost = new_cost;
        self.small_changes = if change <= tol {
            self.small_changes + 1
        } else {
            0
        };
        self.state = Some(state);
        self.termination = if self.gradient_norm <= self.options.gradient_tolerance {
            Some(Termination::Gradient)
        } else if self.at_crossing() {
            Some(Termination::Crossing)
        } else if self.small_changes >= self.options.cost_iterations.max(1) {
            Some(Termination::CostChange)
        } else if self.iteration >= self.options.max_iterations {
            Some(Termination::MaxIterations)
        } else {
            None
        };
        Ok(self.progress())
    }

    /// Whether the run's current point is where the crossing step should take over
    /// ([`Options::crossing_gap`]): a 1D AP run on the exact λ_max whose relative eigen-gap
    /// is below that gap.
    fn at_crossing(&self) -> bool {
        if !self.cold || !self.options.crossing || self.options.crossing_gap <= 0.0 {
            return false;
        }
        let objective = self.wrapped.objective.borrow();
        if objective.smoothing != 0.0
            || objective.dimension() != 1
            || *objective.criterion() != Criterion::WorstCase
        {
            return false;
        }
        let cache = self.wrapped.cache.borrow();
        let Some((x, ev, _)) = cache.as_ref() else {
            return false;
        };
        let here = self.state.as_ref().and_then(|s| s.get_param());
        here.is_some_and(|q| q.as_slice() == x.as_slice())
            && ev.eigen_gap < self.options.crossing_gap * ev.lambda_max.abs()
    }

    /// Steps until the run stops.
    pub fn run_to_end(&mut self) -> Result<Progress> {
        while self.termination.is_none() {
            self.step()?;
        }
        Ok(self.progress())
    }

    /// The length of the run's last step (0 before the first).
    pub fn last_step(&self) -> f64 {
        self.last_step
    }

    /// The run's curvature pairs so far.
    pub fn curvature(&self) -> Curvature {
        Curvature(self.solver.clone(), self.pairs.clone())
    }

    /// Gives back the objective (for re-use) and the final guidance.
    pub fn into_parts(self) -> (Objective, Vec<f64>, usize, usize, Option<Termination>) {
        let evaluations = self.evaluations();
        // argmin's handle goes first (with the solver's state), leaving the run's the only one.
        drop(self.problem);
        drop(self.solver);
        let objective = match Rc::try_unwrap(self.wrapped) {
            Ok(wrapped) => wrapped.objective.into_inner(),
            Err(shared) => shared.objective.borrow().clone(),
        };
        (
            objective,
            self.current,
            self.iteration,
            evaluations,
            self.termination,
        )
    }
}

/// Evaluates the exact cost of `guidance` and packages it as a [`Solution`]; the caller fills
/// in the run statistics (iterations, evaluations, termination, start).
pub(super) fn describe(
    s: &Scenario,
    objective: &mut Objective,
    guidance: &[f64],
) -> Result<Solution> {
    let saved = objective.smoothing;
    objective.smoothing = 0.0;
    // AP's certificate reuses the one forward sweep (kept for its reverse sweeps).
    let evaluated = if *objective.criterion() == Criterion::WorstCase {
        objective
            .evaluate_spectrum(guidance, true)
            .map(|(ev, spec)| {
                let c = super::eigenspace::certificate_after(s, objective, guidance, &spec);
                (ev, Some(c))
            })
    } else {
        objective.evaluate(guidance).map(|ev| (ev, None))
    };
    objective.smoothing = saved;
    let (ev, certificate) = evaluated?;
    let a = s.ic_norm_squared.sqrt();
    let worst_case_ic: Vec<f64> = ev.top_vector.iter().map(|v| a * v).collect();
    let worst_case_profile = super::profile_of(s, &worst_case_ic);
    Ok(Solution {
        worst_case_profile,
        certificate,
        crossing: false,
        problem: Which::of(objective.criterion()),
        start: String::new(),
        guidance: rows(guidance, s.width()),
        trajectory: rows(objective.boundaries(), s.width()),
        cost: Cost {
            total: ev.total,
            pde: ev.pde,
            mobility: ev.mobility,
        },
        lambda_max: ev.lambda_max,
        eigen_gap: ev.eigen_gap,
        worst_case_ic,
        iterations: 0,
        evaluations: 1,
        termination: Termination::Gradient,
        smoothed: false,
        image_of: None,
    })
}

/// The stationarity, relative to the certificate's scale, that the polish (`polish`) takes a run to:
/// half the certificate's [`STATIONARITY_TOLERANCE`], so that it says converged with a margin.
pub const POLISH_STATIONARITY: f64 = 0.5 * STATIONARITY_TOLERANCE;

/// The polish's iteration cap (from where the cost-change rule stops a run it takes 5 to 20).
pub const POLISH_ITERATIONS: usize = 60;

/// Polishes a stopped run's AP solution `sol` where λ_max is simple and its certificate says
/// it is not converged: L-BFGS goes on from it on the exact λ_max, with the run's curvature
/// pairs, until the gradient is at most [`POLISH_STATIONARITY`] of the certificate's scale.
/// The cost-change rule stops a run at about 6e-5 of it (on the paper example 1.56e-6 of
/// 2.40e-2); the polish takes the paper example's best start 15 more evaluations to 5.2e-8.
/// Returns `sol` itself where it needs none, where the run stopped at its iteration cap, and
/// where the polish found no lower cost.
fn polish(
    s: &Scenario,
    mut objective: Objective,
    sol: Solution,
    memory: Option<Curvature>,
    options: Options,
) -> Result<Solution> {
    let Some(certificate) = sol.certificate.as_ref() else {
        return Ok(sol);
    };
    // A run stopped by its iteration cap stopped where the caller asked; one whose gradient
    // is already within the absolute rule is at a stationary point whose scale is itself
    // near zero (the parked start at the paper example's centre, a saddle of the symmetry:
    // relative stationarity ~1 of a scale ~1e-17), which no polish improves.
    let capped = sol.termination == Termination::MaxIterations;
    let stationary = certificate.stationarity <= options.gradient_tolerance;
    if !options.polish
        || capped
        || stationary
        || certificate.converged
        || certificate.multiplicity != 1
        || sol.gap_small()
    {
        return Ok(sol);
    }
    let options = Options {
        gradient_tolerance: POLISH_STATIONARITY * certificate.scale,
        cost_tolerance: 0.0,
        max_iterations: POLISH_ITERATIONS,
        line_search_evaluations: LINE_SEARCH_EVALUATIONS,
        crossing_gap: 0.0,
        ..options
    };
    objective.smoothing = 0.0;
    let mut run = Run::with_memory(objective, &sol.flat_guidance(), options, memory)?;
    run.run_to_end()?;
    if run.progress().cost > sol.cost.total {
        return Ok(sol);
    }
    let (mut objective, p, iterations, evaluations, termination) = run.into_parts();
    let mut polished = describe(s, &mut objective, &p)?;
    if polished.cost.total > sol.cost.total {
        return Ok(sol);
    }
    polished.iterations = sol.iterations + iterations;
    polished.evaluations = sol.evaluations + evaluations;
    polished.termination = termination.unwrap_or(Termination::MaxIterations);
    Ok(polished)
}

/// Minimises from one start, with the smoothing continuation when the eigen-gap vanishes.
pub fn solve_from(
    s: &Scenario,
    criterion: Criterion,
    start: &[f64],
    options: Options,
) -> Result<Solution> {
    let objective = Objective::new(s, criterion)?;
    let (first, coarse) = first_objective(s, &objective, start)?;
    let mut run = Run::new(first, start, options)?;
    run.run_to_end()?;
    finish(s, run, coarse.then_some(objective), options)
}

/// The objective a run from `start` takes first, and whether it is the coarse objective of
/// `objective` ([`Objective::coarse`]), which the run's [`Continuation`] then leaves for
/// `objective`: that where it has one, else a copy of `objective`, smoothed for the start
/// ([`Objective::smoothed_for_start`]).
pub fn first_objective(
    s: &Scenario,
    objective: &Objective,
    start: &[f64],
) -> Result<(Objective, bool)> {
    match objective.coarse(s)? {
        Some(coarse) => Ok((coarse.smoothed_for_start(start)?, true)),
        None => Ok((objective.clone().smoothed_for_start(start)?, false)),
    }
}

/// The smoothing levels of the continuation, times λ_max at the end of the first phase.
///
/// Each phase starts where the phase before it ended, with that phase's L-BFGS curvature
/// pairs; from the third on, it starts at the linear prediction from the two before it
/// ([`predict`]), and the last (μ = 0) at the prediction of the minimiser on the exact λ_max.
/// The smoothed minimiser p(μ) is smooth in μ with p(μ) = p* + μ d + O(μ²) at a nondegenerate
/// crossing, so the prediction's error falls as μ² and the small-μ phases, where the smoothed
/// objective is stiffest, take a few iterations instead of tens. (On the 2D preset, n = 8,
/// K = 50, v = (0.3, 0), from its best start: the phases from 10⁻⁴ to 0 take 23 evaluations,
/// where 10⁻⁴ and 0 took 65 without prediction or carried curvature, and the end cost is
/// 6e-9 relative lower.)
const CONTINUATION: [f64; 6] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 0.0];

/// The first phase of [`CONTINUATION`] on the objective itself when the run and the phases
/// before this one were on its coarse objective ([`Objective::coarse`]; the run's smoothing
/// is 10⁻¹ λ_max, the two phases before this one 10⁻² and 10⁻³). On the 2D preset from its
/// best start: 100 coarse and 22 fine evaluations instead of 120 fine ones, about half the
/// time, to the same minimum.
const FINE_FROM: usize = 2;

/// With [`Options::crossing`] (2D), the phase of [`CONTINUATION`] that the crossing run
/// ([`Crossing`]) replaces, from the phase's predicted start: the last one, on the exact λ_max
/// (from phase 2, 3 or 4 the three 2D presets took as many evaluations or more:
/// `cargo run --release --example crossing_vs_smoothing still strong cross`).
const CROSSING_FROM: usize = 5;

/// The start of the phase at smoothing `mu` from the end points `before` (at `mu_before`)
/// and `last` (at `mu_last`) of the two phases before it: p(μ) extrapolated linearly.
fn predict(before: &[f64], mu_before: f64, last: &[f64], mu_last: f64, mu: f64) -> Vec<f64> {
    let r = (mu_last - mu) / (mu_before - mu_last);
    last.iter()
        .zip(before)
        .map(|(l, b)| l + (l - b) * r)
        .collect()
}

/// The smoothing continuation of a stopped run, advanced one L-BFGS iteration at a time
/// ([`Smoothing::step`]), so that a caller keeps reporting progress and can abandon it
/// between steps. The baseline of the crossing step ([`Options::crossing`] = false).
pub struct Smoothing {
    scenario: Scenario,
    options: Options,
    /// The first phase's end point, described.
    first: Solution,
    /// The phase running (an index in [`CONTINUATION`]) and its run (taken out only while
    /// the next phase is set up).
    phase: usize,
    run: Option<Run>,
    /// The end point of the phase before the running one (none while the first runs).
    before: Option<Vec<f64>>,
    /// The objective the phases from [`FINE_FROM`] on take, while the earlier ones run on
    /// its coarse objective.
    fine: Option<Objective>,
    /// Iterations and evaluations of the phases before the running one.
    iterations: usize,
    evaluations: usize,
    /// The crossing run that replaces the phases from [`CROSSING_FROM`] on
    /// ([`Options::crossing`]).
    crossing: Option<Crossing>,
}

/// How a stopped AP run is finished where λ_max's top eigenvalues meet: by the crossing step
/// ([`Crossing`], the default) or by the smoothing continuation ([`Smoothing`]), advanced one
/// iteration at a time ([`Continuation::step`]).
pub enum Continuation {
    /// The crossing step from the first phase's end point.
    Crossing(Box<Finish>),
    /// The smoothing continuation.
    Smoothing(Box<Smoothing>),
}

/// A [`Crossing`] run and what it finishes.
pub struct Finish {
    scenario: Scenario,
    options: Options,
    first: Solution,
    run: Option<Crossing>,
    iterations: usize,
    evaluations: usize,
}

/// What [`Continuation::start`] gives: the solution, or the continuation that will give it.
pub enum Finishing {
    /// No continuation is needed.
    Done(Box<Solution>),
    /// The continuation to step.
    Continue(Box<Continuation>),
}

impl Continuation {
    /// Describes a stopped run; for AP, finishes it where the relative eigen-gap is below
    /// [`GAP_TOLERANCE`](super::GAP_TOLERANCE), and always in 2D (see the module
    /// documentation): by the crossing step, or with [`Options::crossing`] off by the
    /// smoothing continuation (whose first phase's run is then set up, one evaluation).
    /// `fine` is the objective to finish on when the run was on its coarse objective
    /// ([`Objective::coarse`]; the run's end is described on `fine`; the smoothing phases
    /// before the one at 10⁻⁴ λ_max stay on the coarse one), else `None`.
    pub fn start(
        s: &Scenario,
        run: Run,
        mut fine: Option<Objective>,
        options: Options,
    ) -> Result<Finishing> {
        let memory = run.curvature();
        let last_step = run.last_step();
        let (mut objective, p, iterations, evaluations, termination) = run.into_parts();
        let mut first = describe(s, fine.as_mut().unwrap_or(&mut objective), &p)?;
        first.iterations = iterations;
        first.evaluations = evaluations;
        first.termination = termination.unwrap_or(Termination::MaxIterations);
        // In 2D the top eigenvalues of S_N(0) cross at the optimum as a rule: the
        // continuation is the main path there, not only after a small gap.
        let crossed = first.termination == Termination::Crossing;
        if !(crossed || first.gap_small() || (first.problem == Which::AP && s.dimension == 2)) {
            let objective = fine.unwrap_or(objective);
            return Ok(Finishing::Done(Box::new(polish(
                s,
                objective,
                first,
                Some(memory),
                options,
            )?)));
        }
        if options.crossing && s.dimension == 1 {
            let objective = fine.unwrap_or(objective);
            // The crossing's model starts from the run's own record of its curvature pairs.
            let pairs = memory.1;
            let run = Crossing::with_model(objective, &p, pairs, last_step, s.ic_norm_squared)?
                .limit(options.max_iterations.saturating_sub(iterations));
            return Ok(Finishing::Continue(Box::new(Continuation::Crossing(
                Box::new(Finish {
                    scenario: s.clone(),
                    options,
                    first,
                    run: Some(run),
                    iterations,
                    evaluations,
                }),
            ))));
        }
        objective.smoothing = CONTINUATION[0] * first.lambda_max.abs();
        let run = Run::with_memory(objective, &p, options, Some(memory))?;
        Ok(Finishing::Continue(Box::new(Continuation::Smoothing(
            Box::new(Smoothing {
                scenario: s.clone(),
                options,
                first,
                phase: 0,
                run: Some(run),
                before: None,
                fine,
                iterations,
                evaluations,
                crossing: None,
            }),
        ))))
    }

    /// The running phase's progress, its iterations and evaluations counted from the start of
    /// the whole run.
    pub fn progress(&self) -> Progress {
        match self {
            Continuation::Crossing(f) => {
                let p = f.running().progress();
                Progress {
                    iteration: f.iterations + p.iteration,
                    evaluations: f.evaluations + p.evaluations,
                    ..p
                }
            }
            Continuation::Smoothing(c) => c.progress(),
        }
    }

    /// The running guidance.
    pub fn guidance(&self) -> &[f64] {
        match self {
            Continuation::Crossing(f) => f.running().guidance(),
            Continuation::Smoothing(c) => c.guidance(),
        }
    }

    /// Advances by one iteration; gives the solution when done.
    pub fn step(&mut self) -> Result<Option<Solution>> {
        match self {
            Continuation::Crossing(f) => f.step(),
            Continuation::Smoothing(c) => c.step(),
        }
    }

    /// Steps until the continuation gives its solution.
    pub fn run_to_end(mut self) -> Result<Solution> {
        loop {
            if let Some(solution) = self.step()? {
                return Ok(solution);
            }
        }
    }
}

impl Finish {
    fn running(&self) -> &Crossing {
        self.run
            .as_ref()
            .expect("the crossing runs until it gives its solution")
    }

    /// One iteration of the crossing run; when it stops, the better (by the exact cost) of
    /// its end point and the first phase's.
    fn step(&mut self) -> Result<Option<Solution>> {
        let run = self
            .run
            .as_mut()
            .expect("running until it gives its solution");
        if !run.is_done() {
            run.step()?;
            if !run.is_done() {
                return Ok(None);
            }
        }
        let run = self.run.take().expect("checked above");
        let counts = (self.iterations, self.evaluations);
        crossing_outcome(
            &self.scenario,
            &self.first,
            run,
            counts,
            false,
            self.options,
        )
        .map(Some)
    }
}

/// The end of a finished crossing run `run` that followed `first` (the run's end described
/// on the exact λ_max): the better by the exact cost of the two, flagged `crossing` (and
/// `smoothed`, after the smoothing continuation's phases) where the crossing's, with the
/// iterations and evaluations counted on from `before`.
fn crossing_outcome(
    scenario: &Scenario,
    first: &Solution,
    run: Crossing,
    before: (usize, usize),
    smoothed: bool,
    options: Options,
) -> Result<Solution> {
    let (mut objective, p, i, e, t) = run.into_parts();
    let mut best = first.clone();
    let mut candidate = describe(scenario, &mut objective, &p)?;
    if candidate.cost.total <= best.cost.total {
        candidate.crossing = true;
        candidate.smoothed = smoothed;
        candidate.termination = t.unwrap_or(Termination::MaxIterations);
        best = candidate;
    }
    best.iterations = before.0 + i;
    best.evaluations = before.1 + e;
    // A crossing run that ended where λ_max is simple again, short of the certificate's
    // tolerance (its model of the kink is no use there), is finished by L-BFGS.
    polish(scenario, objective, best, None, options)
}

impl Smoothing {
    /// The running phase's progress, its iterations and evaluations counted from the start of
    /// the whole run.
    pub fn progress(&self) -> Progress {
        let p = match &self.crossing {
            Some(c) => c.progress(),
            None => self.running().progress(),
        };
        Progress {
            iteration: self.iterations + p.iteration,
            evaluations: self.evaluations + p.evaluations,
            ..p
        }
    }

    /// The running phase's guidance.
    pub fn guidance(&self) -> &[f64] {
        match &self.crossing {
            Some(c) => c.guidance(),
            None => self.running().guidance(),
        }
    }

    fn running(&self) -> &Run {
        self.run.as_ref().expect("a phase is running between steps")
    }

    /// Advances the running phase by one iteration, or starts the next phase (one evaluation)
    /// when it has stopped; after the last phase, returns the better (by the exact cost) of
    /// the first phase's end point and the continuation's.
    pub fn step(&mut self) -> Result<Option<Solution>> {
        if let Some(c) = self.crossing.as_mut() {
            if !c.is_done() {
                c.step()?;
                if !c.is_done() {
                    return Ok(None);
                }
            }
            let c = self.crossing.take().expect("checked above");
            let counts = (self.iterations, self.evaluations);
            return crossing_outcome(&self.scenario, &self.first, c, counts, true, self.options)
                .map(Some);
        }
        let run = self.run.as_mut().expect("a phase is running between steps");
        if !run.is_done() {
            run.step()?;
            return Ok(None);
        }
        let run = self.run.take().expect("checked above");
        let memory = run.curvature();
        let (mut objective, p, i, e, t) = run.into_parts();
        self.iterations += i;
        self.evaluations += e;
        self.phase += 1;
        if let Some(&mu) = CONTINUATION.get(self.phase) {
            let scale = self.first.lambda_max.abs();
            let start = match &self.before {
                Some(before) => predict(
                    before,
                    CONTINUATION[self.phase - 2] * scale,
                    &p,
                    CONTINUATION[self.phase - 1] * scale,
                    mu * scale,
                ),
                None => p.clone(),
            };
            self.before = Some(p);
            if self.phase == FINE_FROM {
                if let Some(fine) = self.fine.take() {
                    objective = fine;
                }
            }
            if self.options.crossing && self.phase >= CROSSING_FROM {
                let objective = self.fine.take().unwrap_or(objective);
                let last = self.before.as_ref().map_or(0.0, |b| {
                    b.iter()
                        .zip(&start)
                        .map(|(x, y)| (x - y) * (x - y))
                        .sum::<f64>()
                        .sqrt()
                });
                self.crossing = Some(Crossing::new(
                    objective,
                    &start,
                    self.options.memory,
                    last,
                    self.scenario.ic_norm_squared,
                )?);
                return Ok(None);
            }
            objective.smoothing = mu * scale;
            self.run = Some(Run::with_memory(
                objective,
                &start,
                self.options,
                Some(memory),
            )?);
            return Ok(None);
        }
        objective.smoothing = 0.0;
        let mut best = self.first.clone();
        let mut candidate = describe(&self.scenario, &mut objective, &p)?;
        if candidate.cost.total < best.cost.total {
            candidate.smoothed = true;
            candidate.termination = t.unwrap_or(Termination::MaxIterations);
            best = candidate;
        }
        best.iterations = self.iterations;
        best.evaluations = self.evaluations;
        Ok(Some(best))
    }

    /// Steps until the continuation gives its solution.
    pub fn run_to_end(mut self) -> Result<Solution> {
        loop {
            if let Some(solution) = self.step()? {
                return Ok(solution);
            }
        }
    }
}

/// Turns a stopped run into a [`Solution`]; for AP, continues it on the smoothed λ_max when
/// the relative eigen-gap is below [`GAP_TOLERANCE`](super::GAP_TOLERANCE) (see the module
/// documentation), running the [`Continuation`] to its end; `fine` as in
/// [`Continuation::start`].
pub fn finish(
    s: &Scenario,
    run: Run,
    fine: Option<Objective>,
    options: Options,
) -> Result<Solution> {
    match Continuation::start(s, run, fine, options)? {
        Finishing::Done(solution) => Ok(*solution),
        Finishing::Continue(c) => c.run_to_end(),
    }
}
