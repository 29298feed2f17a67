//! Optimal guidance: L-BFGS with a More–Thuente (strong Wolfe) line search from argmin,
//! driven one iteration at a time, and a deterministic multistart.
//!
//! A [`Run`] minimises an [`Objective`](crate::objective::Objective) from one starting
//! guidance; [`Run::step`] advances one L-BFGS iteration, so a caller can report progress and
//! abandon the run between steps.
//! A run stops by the paper's rule |f_{k+1} − f_k| ≤ tol·(1 + |f_k|) (tol = 10⁻⁶,
//! Section IV-A), by ‖∇f‖ ≤ gradient tolerance, by the iteration cap, or when the line search
//! can make no progress.
//!
//! # Nonconvexity
//! The problem has several local minima (at ξ0 = 0.5, p ≡ 0 is a stationary point by
//! symmetry), so [`solve`] runs from every start of [`default_starts`] and reports the best
//! and the distinct minima. λ_max is not differentiable where the two largest eigenvalues of
//! S_N(0) cross; when a run ends with a relative eigen-gap below [`GAP_TOLERANCE`], it is
//! finished by the crossing step ([`crossing`], SQP on the multiplicity of λ_max, the default;
//! [`Options::crossing`]) or, as the baseline, continued on the smoothed maximum f_μ of
//! [`crate::linalg::spectrum`] with μ = 10⁻², 10⁻³, …, 10⁻⁶ times λ_max, then polished on the
//! exact λ_max, each phase starting from the linear prediction of the minimiser in μ with the
//! curvature pairs of the phase before ([`run::Smoothing`]); the better of the end points (by
//! the exact cost) is kept.
//!
//! In 2D the continuation is the main path of every AP run (the two largest eigenvalues cross
//! at the optimum as a rule): the run is smoothed from its first iteration, with
//! μ = 10⁻¹ λ_max at its start ([`crate::objective::FIRST_SMOOTHING`],
//! [`crate::objective::Objective::smoothed_for_start`]), then continued as above down to
//! μ = 10⁻⁶ λ_max; the crossing step replaces the last phase (the polish on the exact
//! λ_max), from its predicted start. (On a 2D scenario with flow,
//! n = 3, K = 4, plain L-BFGS first and the continuation after it reached 0.7638; smoothing
//! from the start 0.7581, in fewer iterations.) Every AP solution carries its certificate
//! ([`eigenspace::Certificate`]: the multiplicity, the dual matrix and the stationarity that
//! fits a repeated λ_max, and whether it is converged).
//!
//! # Modules
//! [`eigenspace`] (the certificate: the top eigenspace, the dual Y and the stationarity),
//! [`crossing`] (SQP on the multiplicity), [`spectraplex`] (the dual programme over Y),
//! [`run`] (one L-BFGS run through argmin, and the smoothing continuation), [`starts`] (the
//! documented start set), [`symmetry`] (the starts a symmetry of the scenario maps onto
//! earlier ones, whose runs a multistart derives), [`multistart`] (the stepped, shardable multistart, its merge and its
//! threads). The paper's experiment and one sweep point, which drive multistarts, are
//! [`crate::analysis::compare`](mod@crate::analysis::compare).
//!
//! May use: [`crate::objective`] and every layer below it.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::objective::Criterion;

pub mod crossing;
pub mod eigenspace;
pub mod multistart;
pub mod run;
pub mod spectraplex;
pub mod starts;
pub mod symmetry;

pub use multistart::{
    gather, merge, merge_shares, same_minimum, solve, Multistart, MultistartRun, RunSummary,
    StepReport, Trail, COST_TIE,
};
pub use run::{finish, solve_from, Curvature, Run};
pub use starts::{default_starts, starts_with_warm, Start, START_DISPLACEMENT};

/// Relative eigen-gap (λ₁ − λ₂)/λ₁ below which an AP run is continued with smoothing, and
/// below which [`Solution::gap_small`] holds: the one threshold at which λ_max's derivative is
/// treated as unreliable (the page warns at the same value).
pub const GAP_TOLERANCE: f64 = 1e-4;

/// The default [`Options::crossing_gap`]: a cold 1D AP run hands over to the crossing step
/// once (λ₁ − λ₂)/λ₁ < 10⁻², where L-BFGS on λ_max slows to a crawl (its curvature grows as
/// the gap closes). Against letting L-BFGS run on to its own stop, the evaluations of the
/// nine default starts, summed (`cargo run --release --example crossing_vs_smoothing paper
/// paper-0.24`, the column "crossing", with 0 and 10⁻² here): paper example 1323 → 1085 (and
/// "sine 2 −" converged instead of 1.5e-6), ξ0 = 0.24 (minimum at a crossing) 2144 → 760;
/// 3·10⁻³ and 3·10⁻² did about as well, 10⁻³ less on the paper example (1171).
pub const CROSSING_GAP: f64 = 1e-2;

/// Stopping rules of a run. The default tightens the paper's rule to 10⁻¹⁰: with 10⁻⁶ the
/// runs stop while the cost still moves in its fifth digit (mirrored starts then disagree by
/// 10⁻⁵); [`Options::paper`] keeps the paper's 10⁻⁶.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The paper's rule: stop when |f_{k+1} − f_k| ≤ cost_tolerance·(1 + |f_k|)...
    pub cost_tolerance: f64,
    /// ... in this many iterations in a row (the paper: 1). Near a crossing of λ₁ and λ₂ a
    /// line search can return a tiny step along a badly scaled direction while the cost is
    /// still 10⁻⁸ above the minimum; the next step then moves again.
    pub cost_iterations: usize,
    /// Stop when ‖∇f‖ ≤ gradient_tolerance.
    pub gradient_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Number of L-BFGS correction pairs.
    pub memory: usize,
    /// Whether a multistart derives the run of a start that is the image of an earlier one
    /// under a symmetry of the scenario from that run, instead of running it
    /// ([`symmetry`]); `false` runs every start (the baseline).
    pub symmetry: bool,
    /// Whether an AP run whose top eigenvalues meet is finished by the crossing step
    /// ([`crossing`], SQP on the multiplicity) rather than by the smoothing continuation
    /// ([`run::Smoothing`], the baseline).
    pub crossing: bool,
    /// The evaluations one L-BFGS iteration may make before it fails (the run then keeps its
    /// last point and stops, [`Termination::LineSearch`]); unbounded by default, bounded in
    /// the polish of a run ([`run::LINE_SEARCH_EVALUATIONS`]).
    pub line_search_evaluations: usize,
    /// Whether a run that stops where λ_max is simple, with a certificate that says not
    /// converged, is polished until it says converged ([`run`]'s `polish`); off in
    /// [`Options::paper`], which is the paper's rule alone.
    pub polish: bool,
    /// With [`Options::crossing`], the relative eigen-gap (λ₁ − λ₂)/λ₁ of S_N(0) below which
    /// a 1D AP run on the exact λ_max stops ([`Termination::Crossing`]) and the crossing step
    /// takes over; 0 lets L-BFGS run on to its own stop (the baseline).
    pub crossing_gap: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            cost_tolerance: 1e-10,
            cost_iterations: 2,
            gradient_tolerance: 1e-9,
            max_iterations: 1000,
            memory: 20,
            symmetry: true,
            crossing: true,
            line_search_evaluations: usize::MAX,
            polish: true,
            crossing_gap: CROSSING_GAP,
        }
    }
}

/// The cost-change tolerances a caller may ask for ([`Options::with_stopping`]): from near
/// rounding to the paper's rule and a hundred times looser.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-15, 1e-4);

/// The largest iteration cap a caller may ask for ([`Options::with_stopping`]).
pub const MAX_ITERATIONS_LIMIT: usize = 100_000;

impl Options {
    /// The default options with the caller's stopping rule: `tolerance` the relative cost
    /// change below which a run stops ([`Options::cost_tolerance`], default 1e-10), and
    /// `max_iterations` its iteration cap (default 1000). Out-of-range values are refused,
    /// naming the field (`tolerance`, `max_iterations`) and the allowed range.
    pub fn with_stopping(
        tolerance: Option<f64>,
        max_iterations: Option<usize>,
    ) -> crate::error::Result<Options> {
        let mut o = Options::default();
        if let Some(t) = tolerance {
            let (lo, hi) = TOLERANCE_RANGE;
            if !(t.is_finite() && (lo..=hi).contains(&t)) {
                return Err(crate::error::Error::invalid(
                    "tolerance",
                    format!("got {t:e}"),
                    format!("a relative cost change in [{lo:e}, {hi:e}]"),
                ));
            }
            o.cost_tolerance = t;
        }
        if let Some(n) = max_iterations {
            if !(1..=MAX_ITERATIONS_LIMIT).contains(&n) {
                return Err(crate::error::Error::invalid(
                    "max_iterations",
                    format!("got {n}"),
                    format!("a whole number in [1, {MAX_ITERATIONS_LIMIT}]"),
                ));
            }
            o.max_iterations = n;
        }
        Ok(o)
    }

    /// The paper's stopping rule, |f_{k+1} − f_k| ≤ 10⁻⁶ (1 + |f_k|), without the polish or
    /// the handover to the crossing step ([`Options::crossing_gap`]).
    pub fn paper() -> Options {
        Options {
            cost_tolerance: 1e-6,
            cost_iterations: 1,
            polish: false,
            crossing_gap: 0.0,
            ..Options::default()
        }
    }
}

/// Why a run stopped. Not converging is an outcome, not an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    /// The top eigenvalues of S_N(0) met ([`Options::crossing_gap`]): the run stopped for the
    /// crossing step to take over.
    Crossing,
}

impl Termination {
    /// A short name for reports.
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::CostChange => "cost_change",
            Termination::Gradient => "gradient",
            Termination::MaxIterations => "max_iterations",
            Termination::LineSearch => "line_search",
            Termination::Crossing => "crossing",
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

/// Cost split of a solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// PDE part + mobility part.
    pub total: f64,
    /// a_IC² λ_max (AP) or Z0ᵀ S_N(0) Z0 (P1).
    pub pde: f64,
    /// J_m.
    pub mobility: f64,
}

/// Which problem a solution solves; serialised as `"AP"` or `"P1"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Problem {
    /// The initial condition is unknown except for its norm: minimise the worst case,
    /// a_IC² λ_max(S_N(0)) + J_m.
    AP,
    /// The initial condition Z0 is known: minimise Z0ᵀ S_N(0) Z0 + J_m.
    P1,
}

impl Problem {
    /// The problem a criterion defines.
    pub fn of(criterion: &Criterion) -> Problem {
        match criterion {
            Criterion::WorstCase => Problem::AP,
            Criterion::Known(_) => Problem::P1,
        }
    }
}

/// An optimal (locally) guidance and everything reported about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// AP or P1.
    pub problem: Problem,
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
    /// Its profile z0(x) at [`PROFILE_POINTS`] equally spaced x in [0, 1]; in 2D z0(x, y)
    /// on the [`PROFILE_POINTS_2D`]² grid of [0, 1]², row by row from y = 0 (each row from
    /// x = 0), flattened.
    pub worst_case_profile: Vec<f64>,
    /// L-BFGS iterations (all phases).
    pub iterations: usize,
    /// Cost-and-gradient evaluations (all phases).
    pub evaluations: usize,
    /// Why the last phase stopped.
    pub termination: Termination,
    /// Whether the smoothed-λ_max continuation produced this point.
    pub smoothed: bool,
    /// The start whose solution this one is the image of under a symmetry of the scenario
    /// ([`symmetry`]): its guidance mapped, its cost that start's (then `iterations` is 0 and
    /// `evaluations` 1). Absent for a start that was run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image_of: Option<String>,
    /// Whether the crossing step ([`crossing`]: SQP on the multiplicity of λ_max) produced
    /// this point.
    #[serde(default)]
    pub crossing: bool,
    /// AP: the certificate of optimality ([`eigenspace`]): the top eigenspace of S_N(0), its
    /// multiplicity, the multiplier Y and the stationarity measure that fits them, and whether
    /// that measure calls the point converged. Absent for P1.
    #[serde(
        default,
        alias = "top_eigenspace",
        skip_serializing_if = "Option::is_none"
    )]
    pub certificate: Option<eigenspace::Certificate>,
}

impl Solution {
    /// The guidance as one flat vector (interval-major).
    pub fn flat_guidance(&self) -> Vec<f64> {
        self.guidance.iter().flatten().copied().collect()
    }

    /// Whether this is an AP solution whose relative eigen-gap (λ₁ − λ₂)/|λ₁| is below
    /// [`GAP_TOLERANCE`], where λ_max is barely differentiable and the worst-case z0 may switch
    /// between two shapes under a small edit (P1 does not use λ_max, so it never is).
    pub fn gap_small(&self) -> bool {
        self.problem == Problem::AP && self.eigen_gap < GAP_TOLERANCE * self.lambda_max.abs()
    }
}

fn rows(flat: &[f64], m: usize) -> Vec<Vec<f64>> {
    flat.chunks(m).map(|c| c.to_vec()).collect()
}

/// Points of the worst-case profile stored in a [`Solution`].
pub const PROFILE_POINTS: usize = 101;
/// Points per axis of the 2D worst-case profile stored in a [`Solution`].
pub const PROFILE_POINTS_2D: usize = 21;

/// The field of N coefficients on the profile grid of a [`Solution`] (see
/// [`Solution::worst_case_profile`]).
pub fn profile_of(s: &Scenario, coefficients: &[f64]) -> Vec<f64> {
    let grid = |k: usize| -> Vec<f64> { (0..k).map(|j| j as f64 / (k - 1) as f64).collect() };
    if s.dimension == 2 {
        let g = grid(PROFILE_POINTS_2D);
        crate::model::galerkin::field_2d(coefficients, s.modes, &g, &g)
            .into_iter()
            .flatten()
            .collect()
    } else {
        crate::model::galerkin::field(coefficients, &grid(PROFILE_POINTS))
    }
}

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
