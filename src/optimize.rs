//! Optimal guidance: L-BFGS with a More–Thuente (strong Wolfe) line search from argmin,
//! driven one iteration at a time, and a deterministic multistart.
//!
//! A [`Run`] minimises an [`Objective`] from one starting guidance; [`Run::step`] advances one
//! L-BFGS iteration, so a caller can report progress and abandon the run between steps.
//! A run stops by the paper's rule |f_{k+1} − f_k| ≤ tol·(1 + |f_k|) (tol = 10⁻⁶,
//! Section IV-A), by ‖∇f‖ ≤ gradient tolerance, by the iteration cap, or when the line search
//! can make no progress.
//!
//! # Nonconvexity
//! The problem has several local minima (at ξ0 = 0.5, p ≡ 0 is a stationary point by
//! symmetry), so [`solve`] runs from every start of [`default_starts`] and reports the best
//! and the distinct minima. λ_max is not differentiable where the two largest eigenvalues of
//! S_N(0) cross; when a run ends with a relative eigen-gap below [`GAP_TOLERANCE`], it is
//! continued on the smoothed maximum f_μ of [`crate::spectrum`] with μ = 10⁻², 10⁻³, 10⁻⁴
//! times λ_max, then polished on the exact λ_max; the better of the two end points (by the
//! exact cost) is kept.

use std::cell::{Cell, RefCell};
use std::f64::consts::PI;

use argmin::core::{CostFunction, Gradient, IterState, Problem, Solver, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use nalgebra::DVector;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::galerkin;
use crate::objective::{Criterion, Evaluation, Objective};
use crate::scenario::Scenario;

/// Relative eigen-gap (λ₁ − λ₂)/λ₁ below which a run is continued with smoothing.
pub const GAP_TOLERANCE: f64 = 1e-4;

/// Stopping rules of a run. The default tightens the paper's rule to 10⁻¹⁰: with 10⁻⁶ the
/// runs stop while the cost still moves in its fifth digit (mirrored starts then disagree by
/// 10⁻⁵); [`Options::paper`] keeps the paper's 10⁻⁶.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The paper's rule: stop when |f_{k+1} − f_k| ≤ cost_tolerance·(1 + |f_k|).
    pub cost_tolerance: f64,
    /// Stop when ‖∇f‖ ≤ gradient_tolerance.
    pub gradient_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Number of L-BFGS correction pairs.
    pub memory: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            cost_tolerance: 1e-10,
            gradient_tolerance: 1e-9,
            max_iterations: 1000,
            memory: 20,
        }
    }
}

impl Options {
    /// The paper's stopping rule, |f_{k+1} − f_k| ≤ 10⁻⁶ (1 + |f_k|).
    pub fn paper() -> Options {
        Options {
            cost_tolerance: 1e-6,
            ..Options::default()
        }
    }
}

/// Why a run stopped. Not converging is an outcome, not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The paper's relative cost-change rule.
    CostChange,
    /// The gradient norm fell below its tolerance.
    Gradient,
    /// The iteration cap was reached.
    MaxIterations,
    /// The line search could not decrease the cost (typical at a non-smooth point).
    LineSearch,
}

impl Termination {
    /// A short name for reports.
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::CostChange => "cost_change",
            Termination::Gradient => "gradient",
            Termination::MaxIterations => "max_iterations",
            Termination::LineSearch => "line_search",
        }
    }
}

/// Progress after one iteration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Progress {
    /// Iterations done.
    pub iteration: usize,
    /// Current value of the optimised objective.
    pub cost: f64,
    /// Current gradient norm.
    pub gradient_norm: f64,
    /// Objective evaluations (each with its gradient) so far.
    pub evaluations: usize,
    /// Set when the run has stopped.
    pub termination: Option<Termination>,
}

/// The last point evaluated: guidance, evaluation, gradient.
type Cached = (Vec<f64>, Evaluation, Vec<f64>);

/// The objective as argmin sees it; caches the last cost-and-gradient, since the line search
/// asks for the cost and then the gradient at the same point.
struct Wrapped {
    objective: RefCell<Objective>,
    cache: RefCell<Option<Cached>>,
    evaluations: Cell<usize>,
}

impl Wrapped {
    fn eval(&self, p: &DVector<f64>) -> Result<(f64, Vec<f64>)> {
        if let Some((x, ev, g)) = self.cache.borrow().as_ref() {
            if x.as_slice() == p.as_slice() {
                return Ok((ev.objective, g.clone()));
            }
        }
        let mut obj = self.objective.borrow_mut();
        let mut g = vec![0.0; obj.dim()];
        let ev = obj.evaluate_with_gradient(p.as_slice(), &mut g)?;
        self.evaluations.set(self.evaluations.get() + 1);
        let f = ev.objective;
        *self.cache.borrow_mut() = Some((p.as_slice().to_vec(), ev, g.clone()));
        Ok((f, g))
    }
}

impl CostFunction for Wrapped {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, p: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.eval(p)?.0)
    }
}

impl Gradient for Wrapped {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;
    fn gradient(&self, p: &Self::Param) -> std::result::Result<DVector<f64>, argmin::core::Error> {
        Ok(DVector::from_vec(self.eval(p)?.1))
    }
}

type Lbfgs =
    LBFGS<MoreThuenteLineSearch<DVector<f64>, DVector<f64>, f64>, DVector<f64>, DVector<f64>, f64>;
type LState = IterState<DVector<f64>, DVector<f64>, (), (), (), f64>;

fn from_argmin(e: argmin::core::Error) -> Error {
    match e.downcast::<Error>() {
        Ok(e) => e,
        Err(e) => Error::Optimizer {
            message: e.to_string(),
        },
    }
}

/// One L-BFGS run from one starting guidance, advanced by [`Run::step`].
pub struct Run {
    problem: Problem<Wrapped>,
    solver: Lbfgs,
    state: Option<LState>,
    options: Options,
    iteration: usize,
    current: Vec<f64>,
    cost: f64,
    gradient_norm: f64,
    termination: Option<Termination>,
}

impl Run {
    /// The objective being minimised.
    pub fn objective(&self) -> std::cell::Ref<'_, Objective> {
        self.wrapped().objective.borrow()
    }

    /// Starts a run at `start` (K·m guidance values); evaluates the objective once.
    pub fn new(objective: Objective, start: &[f64], options: Options) -> Result<Run> {
        if start.len() != objective.dim() {
            return Err(Error::GuidanceLength {
                got: start.len(),
                expected: objective.dim(),
            });
        }
        let wrapped = Wrapped {
            objective: RefCell::new(objective),
            cache: RefCell::new(None),
            evaluations: Cell::new(0),
        };
        let linesearch = MoreThuenteLineSearch::new()
            .with_c(1e-4, 0.9)
            .map_err(from_argmin)?;
        let mut solver: Lbfgs = LBFGS::new(linesearch, options.memory.max(1))
            .with_tolerance_grad(0.0)
            .map_err(from_argmin)?
            .with_tolerance_cost(0.0)
            .map_err(from_argmin)?;
        let mut problem = Problem::new(wrapped);
        let state = LState::new().param(DVector::from_column_slice(start));
        let (mut state, _) = solver.init(&mut problem, state).map_err(from_argmin)?;
        state.update();
        let cost = state.get_cost();
        let gradient_norm = state.get_gradient().map(|g| g.norm()).unwrap_or(f64::NAN);
        let mut run = Run {
            problem,
            solver,
            state: Some(state),
            options,
            iteration: 0,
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
        self.problem
            .problem
            .as_ref()
            .expect("the problem is always returned by the solver")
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
            termination: self.termination.clone(),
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
        let (mut state, _) = self
            .solver
            .next_iter(&mut self.problem, state)
            .map_err(from_argmin)?;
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
        self.current = state
            .get_param()
            .map(|p| p.as_slice().to_vec())
            .unwrap_or_default();
        self.gradient_norm = state.get_gradient().map(|g| g.norm()).unwrap_or(f64::NAN);
        self.cost = new_cost;
        self.termination = if self.gradient_norm <= self.options.gradient_tolerance {
            Some(Termination::Gradient)
        } else if change <= tol {
            Some(Termination::CostChange)
        } else if self.iteration >= self.options.max_iterations {
            Some(Termination::MaxIterations)
        } else {
            None
        };
        self.state = Some(state);
        Ok(self.progress())
    }

    /// Steps until the run stops.
    pub fn run_to_end(&mut self) -> Result<Progress> {
        while self.termination.is_none() {
            self.step()?;
        }
        Ok(self.progress())
    }

    /// Gives back the objective (for re-use) and the final guidance.
    pub fn into_parts(self) -> (Objective, Vec<f64>, usize, usize, Option<Termination>) {
        let evaluations = self.evaluations();
        let wrapped = self
            .problem
            .problem
            .expect("the problem is always returned by the solver");
        (
            wrapped.objective.into_inner(),
            self.current,
            self.iteration,
            evaluations,
            self.termination,
        )
    }
}

/// Cost split of a solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cost {
    /// PDE part + mobility part.
    pub total: f64,
    /// a_IC² λ_max (AP) or Z0ᵀ S_N(0) Z0 (P1).
    pub pde: f64,
    /// J_m.
    pub mobility: f64,
}

/// An optimal (locally) guidance and everything reported about it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// `"AP"` or `"P1"`.
    pub problem: &'static str,
    /// Label of the start it was reached from.
    pub start: String,
    /// The guidance p, K rows of m values (row k is interval k).
    pub guidance: Vec<Vec<f64>>,
    /// The positions ξ at the K + 1 interval boundaries, rows of m values.
    pub trajectory: Vec<Vec<f64>>,
    /// The cost split (exact, never smoothed).
    pub cost: Cost,
    /// λ_max(S_N(0)).
    pub lambda_max: f64,
    /// λ₁ − λ₂ of S_N(0); the λ_max derivative is unreliable when this is small.
    pub eigen_gap: f64,
    /// The worst-case initial condition a_IC·v: its N mode coefficients.
    pub worst_case_ic: Vec<f64>,
    /// Its profile z0(x) at [`PROFILE_POINTS`] equally spaced x in [0, 1].
    pub worst_case_profile: Vec<f64>,
    /// L-BFGS iterations (all phases).
    pub iterations: usize,
    /// Cost-and-gradient evaluations (all phases).
    pub evaluations: usize,
    /// Why the last phase stopped.
    pub termination: Termination,
    /// Whether the smoothed-λ_max continuation produced this point.
    pub smoothed: bool,
}

impl Solution {
    /// The guidance as one flat vector (interval-major).
    pub fn flat_guidance(&self) -> Vec<f64> {
        self.guidance.iter().flatten().copied().collect()
    }
}

fn rows(flat: &[f64], m: usize) -> Vec<Vec<f64>> {
    flat.chunks(m).map(|c| c.to_vec()).collect()
}

/// Points of the worst-case profile stored in a [`Solution`].
pub const PROFILE_POINTS: usize = 101;

/// The criterion a scenario asks for.
pub fn criterion_for(s: &Scenario, known_ic: bool) -> Result<Criterion> {
    if !known_ic {
        return Ok(Criterion::WorstCase);
    }
    s.initial_coefficients()
        .map(Criterion::Known)
        .ok_or_else(|| {
            Error::invalid(
                "initial_condition",
                "is missing",
                "coefficients or samples, required for P1",
            )
        })
}

/// Evaluates the exact cost of `guidance` and packages it as a [`Solution`]; the caller fills
/// in the run statistics (iterations, evaluations, termination, start).
fn describe(s: &Scenario, objective: &mut Objective, guidance: &[f64]) -> Result<Solution> {
    let saved = objective.smoothing;
    objective.smoothing = 0.0;
    let ev = objective.evaluate(guidance);
    objective.smoothing = saved;
    let ev = ev?;
    let a = s.ic_norm_squared.sqrt();
    let worst_case_ic: Vec<f64> = ev.top_vector.iter().map(|v| a * v).collect();
    let xs: Vec<f64> = (0..PROFILE_POINTS)
        .map(|j| j as f64 / (PROFILE_POINTS - 1) as f64)
        .collect();
    Ok(Solution {
        worst_case_profile: galerkin::field(&worst_case_ic, &xs),
        problem: match objective.criterion() {
            Criterion::WorstCase => "AP",
            Criterion::Known(_) => "P1",
        },
        start: String::new(),
        guidance: rows(guidance, s.m()),
        trajectory: rows(objective.boundaries(), s.m()),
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
    })
}

/// Minimises from one start, with the smoothing continuation when the eigen-gap vanishes.
pub fn solve_from(
    s: &Scenario,
    criterion: Criterion,
    start: &[f64],
    options: Options,
) -> Result<Solution> {
    solve_from_objective(s, Objective::new(s, criterion)?, start, options)
}

fn solve_from_objective(
    s: &Scenario,
    objective: Objective,
    start: &[f64],
    options: Options,
) -> Result<Solution> {
    let mut run = Run::new(objective, start, options)?;
    run.run_to_end()?;
    finish(s, run, options)
}

/// Turns a stopped run into a [`Solution`]; for AP, continues it on the smoothed λ_max when
/// the relative eigen-gap is below [`GAP_TOLERANCE`] (see the module documentation).
pub fn finish(s: &Scenario, run: Run, options: Options) -> Result<Solution> {
    let (mut objective, p, iterations, evaluations, termination) = run.into_parts();
    let mut best = describe(s, &mut objective, &p)?;
    best.iterations = iterations;
    best.evaluations = evaluations;
    best.termination = termination.unwrap_or(Termination::MaxIterations);
    let worst_case = matches!(objective.criterion(), Criterion::WorstCase);
    if worst_case && best.eigen_gap < GAP_TOLERANCE * best.lambda_max.abs() {
        let (mut its, mut evs) = (iterations, evaluations);
        let mut p = p;
        let mut last = Termination::MaxIterations;
        for mu in [1e-2, 1e-3, 1e-4, 0.0] {
            objective.smoothing = mu * best.lambda_max.abs();
            let mut run = Run::new(objective, &p, options)?;
            run.run_to_end()?;
            let (o, q, i, e, t) = run.into_parts();
            objective = o;
            p = q;
            its += i;
            evs += e;
            last = t.unwrap_or(Termination::MaxIterations);
        }
        objective.smoothing = 0.0;
        let mut candidate = describe(s, &mut objective, &p)?;
        if candidate.cost.total < best.cost.total {
            candidate.smoothed = true;
            candidate.termination = last;
            best = candidate;
        }
        best.iterations = its;
        best.evaluations = evs;
    }
    Ok(best)
}

/// A named starting guidance.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// E.g. `"sine 2 −"`.
    pub label: String,
    /// K·m values.
    pub guidance: Vec<f64>,
}

/// Displacement scale of the default starts, as a fraction of the domain.
pub const START_DISPLACEMENT: f64 = 0.2;

/// The documented multistart set. Each start prescribes a displacement d(t) for every
/// actuator and sets p = d'(t)/β at the interval midpoints (p = 0 where β = 0); actuator i's
/// displacement is multiplied by (−1)^i so that a team starts spreading out:
///
/// - `parked`: d ≡ 0;
/// - `constant ±`: d = ±D t/t_f;
/// - `sine k ±`, k = 1, 2, 3: d = ±D sin(kπ t/t_f),
///
/// with D = [`START_DISPLACEMENT`]. The set is closed under d → −d, which mirrors a start
/// about the actuator's position, so mirrored scenarios get mirrored starts.
pub fn default_starts(s: &Scenario) -> Vec<Start> {
    let (k, m, t) = (s.intervals, s.m(), s.horizon);
    let d = START_DISPLACEMENT;
    let make = |label: String, rate: &dyn Fn(f64) -> f64| -> Start {
        let mut g = vec![0.0; k * m];
        for row in 0..k {
            let tm = (row as f64 + 0.5) * t / k as f64;
            for (i, a) in s.actuators.iter().enumerate() {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                g[row * m + i] = if a.steering.abs() > 1e-12 {
                    sign * rate(tm) / a.steering
                } else {
                    0.0
                };
            }
        }
        Start { label, guidance: g }
    };
    let mut starts = vec![make("parked".into(), &|_| 0.0)];
    for (sign, name) in [(1.0, "+"), (-1.0, "−")] {
        starts.push(make(format!("constant {name}"), &|_| sign * d / t));
    }
    for freq in 1..=3 {
        for (sign, name) in [(1.0, "+"), (-1.0, "−")] {
            let w = freq as f64 * PI / t;
            starts.push(make(format!("sine {freq} {name}"), &move |x| {
                sign * d * w * (w * x).cos()
            }));
        }
    }
    starts
}

/// The outcome of a multistart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Multistart {
    /// The lowest-cost solution.
    pub best: Solution,
    /// The distinct minima found, lowest cost first (the best is the first).
    pub minima: Vec<Solution>,
    /// Per start, in start order: (label, final cost, iterations).
    pub runs: Vec<(String, f64, usize)>,
}

/// Two solutions are the same minimum when their costs agree to 10⁻⁶ relative and their
/// trajectories to 10⁻³.
fn same_minimum(a: &Solution, b: &Solution) -> bool {
    let dc = (a.cost.total - b.cost.total).abs() <= 1e-6 * (1.0 + a.cost.total.abs());
    let dx = a
        .trajectory
        .iter()
        .flatten()
        .zip(b.trajectory.iter().flatten())
        .all(|(x, y)| (x - y).abs() <= 1e-3);
    dc && dx
}

/// Collects per-start solutions into a [`Multistart`].
pub fn gather(solutions: Vec<Solution>) -> Result<Multistart> {
    let runs = solutions
        .iter()
        .map(|s| (s.start.clone(), s.cost.total, s.iterations))
        .collect();
    let mut sorted = solutions;
    sorted.sort_by(|a, b| a.cost.total.total_cmp(&b.cost.total));
    let mut minima: Vec<Solution> = Vec::new();
    for s in sorted {
        if !minima.iter().any(|m| same_minimum(m, &s)) {
            minima.push(s);
        }
    }
    let best = minima.first().cloned().ok_or_else(|| Error::Optimizer {
        message: "no start was run".into(),
    })?;
    Ok(Multistart { best, minima, runs })
}

/// Runs every start (in parallel natively, one thread per core), and gathers the minima.
/// Extra starts (e.g. a warm start from a previous optimum) run beside the default set.
pub fn solve(
    s: &Scenario,
    criterion: Criterion,
    extra: &[Start],
    options: Options,
) -> Result<Multistart> {
    let proto = Objective::new(s, criterion)?;
    let mut starts = default_starts(s);
    starts.extend_from_slice(extra);
    let solutions = run_starts(s, &proto, &starts, options)?;
    gather(solutions)
}

fn run_one(s: &Scenario, proto: &Objective, start: &Start, options: Options) -> Result<Solution> {
    let mut sol = solve_from_objective(s, proto.clone(), &start.guidance, options)?;
    sol.start = start.label.clone();
    Ok(sol)
}

#[cfg(not(target_arch = "wasm32"))]
fn run_starts(
    s: &Scenario,
    proto: &Objective,
    starts: &[Start],
    options: Options,
) -> Result<Vec<Solution>> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(starts.len())
        .max(1);
    // A shared counter hands out starts as threads free up (runs differ in length).
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut slots: Vec<Option<Result<Solution>>> = vec![None; starts.len()];
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= starts.len() {
                            break done;
                        }
                        done.push((i, run_one(s, proto, &starts[i], options)));
                    }
                })
            })
            .collect();
        for h in handles {
            for (i, r) in h.join().expect("a solver thread panicked") {
                slots[i] = Some(r);
            }
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every start ran"))
        .collect()
}

#[cfg(target_arch = "wasm32")]
fn run_starts(
    s: &Scenario,
    proto: &Objective,
    starts: &[Start],
    options: Options,
) -> Result<Vec<Solution>> {
    starts
        .iter()
        .map(|st| run_one(s, proto, st, options))
        .collect()
}

/// The paper's experiment (Section IV-A): solve AP, then P1 at AP's worst-case initial
/// condition a_IC·v, started from AP's optimum and from the default starts. Returns
/// (AP, P1); V(P1) ≤ V(AP) holds because P1 starts at AP's guidance, where its cost equals
/// V(AP), and only descends.
pub fn compare(s: &Scenario, options: Options) -> Result<(Multistart, Multistart)> {
    let ap = solve(s, Criterion::WorstCase, &[], options)?;
    let warm = Start {
        label: "AP optimum".into(),
        guidance: ap.best.flat_guidance(),
    };
    let p1 = solve(
        s,
        Criterion::Known(ap.best.worst_case_ic.clone()),
        &[warm],
        options,
    )?;
    Ok((ap, p1))
}
