//! The two objectives of the paper as functions of the K·m guidance values:
//!
//! ```text
//! AP:  f(p) = a_IC² λ_max(S_N(0; p)) + J_m(p)        (Section IV, problem AP)
//! P1:  f(p) = Z0ᵀ S_N(0; p) Z0 + J_m(p)               (Section III-B, problem P1/P2)
//! ```
//!
//! The cost is one motion solve, one Riccati sweep and one eigen-decomposition; the gradient
//! adds one reverse sweep ([`crate::sweep::Sweep::reverse`]) and one reverse motion pass
//! ([`crate::model::motion::Motion::reverse`]), so it is the exact gradient of the computed cost.
//! Both models go through the one seam [`crate::sweep::Sweep`]; nothing here asks which.
//!
//! May use: [`crate::sweep`], [`crate::model`], [`crate::linalg`], [`crate::format`],
//! [`crate::error`].

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::linalg::spectrum::Spectrum;
use crate::model::motion::Motion;
pub use crate::model::Criterion;
use crate::sweep::dense::Path;
use crate::sweep::paper::Scheme;
use crate::sweep::plan::{self, TimeScheme};
use crate::sweep::Sweep;

/// One evaluation of the objective.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The value the optimiser sees (with the smoothed λ_max when smoothing is on).
    pub objective: f64,
    /// The exact total cost, PDE part + mobility part.
    pub total: f64,
    /// The PDE part: a_IC² λ_max or Z0ᵀ S_N(0) Z0.
    pub pde: f64,
    /// The mobility part J_m.
    pub mobility: f64,
    /// λ_max(S_N(0)).
    pub lambda_max: f64,
    /// λ₁ − λ₂ of S_N(0).
    pub eigen_gap: f64,
    /// Unit eigenvector of λ_max (the worst-case initial condition is a_IC times it).
    pub top_vector: Vec<f64>,
}

/// The smoothing a 2D AP run starts on, times λ_max(S_N(0)) at its start
/// ([`Objective::smoothed_for_start`]). At 10⁻¹ the first phase sees a smoother landscape
/// than at 10⁻² and ends nearer the crossing the continuation then follows: on the 2D preset
/// (n = 8, K = 50, v = (0.3, 0)), all phases on the objective itself, the best start took 33
/// evaluations instead of 86 to the first phase's end, and starts that had ended at a cost
/// 0.97 (x constant, x sine) or 0.564 (y sine 2) reached the best minimum, 0.5606.
pub const FIRST_SMOOTHING: f64 = 1e-1;

/// Steps per guidance interval of the coarse objective of the early smoothing phases
/// ([`Objective::coarse`]).
pub const COARSE_STEPS: usize = 2;

/// A reusable evaluator of one scenario's objective; holds every buffer it needs.
#[derive(Debug, Clone)]
pub struct Objective {
    criterion: Criterion,
    /// Smoothing μ of λ_max (0 = exact); see [`crate::linalg::spectrum`].
    pub smoothing: f64,
    aic2: f64,
    motion: Motion,
    /// The Riccati sweep, either model's.
    sweep: Sweep,
    n: usize,
    bounds: Vec<f64>,
    nodes: Vec<f64>,
    g_nodes: Vec<f64>,
    lbar: Vec<f64>,
    g_xi0: Vec<f64>,
    dim: usize,
    dimension: usize,
}

impl Objective {
    /// Builds the evaluator for a validated scenario, on the plan's time scheme and step
    /// ([`TimeScheme::for_scenario`]).
    pub fn new(s: &Scenario, criterion: Criterion) -> Result<Objective> {
        s.validate()?;
        plan::check_size(s)?;
        // The plan's scheme sweeps `s` by construction: no TimeScheme::check_for (whose
        // eigenbasis check would decompose A_N again).
        let (scheme, n_sub) = TimeScheme::for_scenario(s);
        Objective::build(s, criterion, Sweep::new(s, scheme, n_sub))
    }

    /// The objective on a given [`TimeScheme`] with `n_sub` steps per guidance interval (the
    /// splittings round an odd count up). A scheme that cannot sweep `s` is refused
    /// ([`TimeScheme::check_for`]: the paper's on a flow or the square, the Kronecker kernel in
    /// 1D, the eigenbasis where the flow has none).
    pub fn with_time_scheme(
        s: &Scenario,
        criterion: Criterion,
        scheme: TimeScheme,
        n_sub: usize,
    ) -> Result<Objective> {
        s.validate()?;
        plan::check_size(s)?;
        scheme.check_for(s)?;
        Objective::build(s, criterion, Sweep::new(s, scheme, n_sub))
    }

    /// The objective with `n_sub` RK4 steps per guidance interval instead of the plan's
    /// (for convergence studies): the paper's RK4, or for a flow or the square RK4 on the
    /// plan's kernel ([`plan::dense_path`]).
    pub fn with_steps_per_interval(
        s: &Scenario,
        criterion: Criterion,
        n_sub: usize,
    ) -> Result<Objective> {
        Objective::with_scheme(s, criterion, Scheme::Rk4, n_sub)
    }

    /// The objective with a given scheme of the paper's model and `n_sub` steps per guidance
    /// interval ([`plan::steps_per_interval`] gives the plan's). A 2D or advection scenario
    /// ignores `scheme` and takes RK4 on [`plan::dense_path`].
    pub fn with_scheme(
        s: &Scenario,
        criterion: Criterion,
        scheme: Scheme,
        n_sub: usize,
    ) -> Result<Objective> {
        let scheme = TimeScheme::with_scheme(s, scheme);
        Objective::with_time_scheme(s, criterion, scheme, n_sub)
    }

    /// [`Objective::with_time_scheme`] on RK4 with a given kernel of the dense sweep (the
    /// reference is [`Path::Dense`]).
    pub fn with_path(
        s: &Scenario,
        criterion: Criterion,
        path: Path,
        n_sub: usize,
    ) -> Result<Objective> {
        Objective::with_time_scheme(s, criterion, TimeScheme::Dense(path), n_sub)
    }

    /// [`Objective::with_time_scheme`] on the dense splitting.
    pub fn with_dense_splitting(
        s: &Scenario,
        criterion: Criterion,
        n_sub: usize,
    ) -> Result<Objective> {
        Objective::with_time_scheme(s, criterion, TimeScheme::DenseSplitting, n_sub)
    }

    fn build(s: &Scenario, criterion: Criterion, sweep: Sweep) -> Result<Objective> {
        let n = s.n_modes();
        if let Criterion::Known(z0) = &criterion {
            if z0.len() != n {
                return Err(Error::invalid(
                    "initial_condition.coefficients",
                    format!("got {} values", z0.len()),
                    if s.dimension == 1 {
                        format!("exactly modes = {n} values")
                    } else {
                        format!("exactly modes² = {n} values")
                    },
                ));
            }
        }
        let n_sub = sweep.steps_per_interval();
        let motion = Motion::with_steps_per_interval(&s.axis_scenario(), n_sub);
        let w = s.width();
        Ok(Objective {
            criterion,
            smoothing: 0.0,
            aic2: s.ic_norm_squared,
            bounds: vec![0.0; (s.intervals + 1) * w],
            nodes: vec![0.0; motion.node_count() * w],
            g_nodes: vec![0.0; motion.node_count() * w],
            lbar: vec![0.0; n * n],
            g_xi0: vec![0.0; w],
            motion,
            sweep,
            n,
            dim: s.intervals * w,
            dimension: s.dimension,
        })
    }

    /// Number of guidance values K·m.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Takes the actuators' starts ξ0 from `s` (a scenario that differs from this one's only
    /// in `actuators[i].start`).
    pub fn set_starts(&mut self, s: &Scenario) {
        for i in 0..s.m() {
            for (c, &x) in s.start_of(i).iter().enumerate() {
                self.motion.set_start(i * self.dimension + c, x);
            }
        }
    }

    /// The scenario's dimension, 1 or 2.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Whether a run on this objective is smoothed from its first iteration: 2D AP.
    fn smoothed_from_start(&self) -> bool {
        self.dimension == 2 && self.criterion == Criterion::WorstCase
    }

    /// The coarse objective the early smoothing phases of a 2D AP run take
    /// ([`crate::optimize::run::Continuation`]): the splitting at [`COARSE_STEPS`] steps per
    /// interval, with this objective's smoothing; `None` unless this one is a 2D AP objective
    /// on the splitting at more steps than that. The early phases only have to bring a run
    /// near the crossing that the later phases resolve, at a smoothing (10⁻¹ to 10⁻³ λ_max)
    /// far above the coarse step's error in λ_max (about (6/2)⁴ times the chosen step's on
    /// the 2D preset, ~3e-6 relative), and a coarse sweep costs a third of the fine one's.
    pub fn coarse(&self, s: &Scenario) -> Result<Option<Objective>> {
        let splitting = self.sweep.scheme() == TimeScheme::DenseSplitting
            && self.sweep.steps_per_interval() > COARSE_STEPS;
        if !(splitting && self.smoothed_from_start()) {
            return Ok(None);
        }
        let mut coarse = Objective::with_time_scheme(
            s,
            self.criterion.clone(),
            TimeScheme::DenseSplitting,
            COARSE_STEPS,
        )?;
        coarse.smoothing = self.smoothing;
        Ok(Some(coarse))
    }

    /// The objective a 2D AP run starts on: smoothed from its first iteration, with
    /// μ = [`FIRST_SMOOTHING`] λ_max(S_N(0)) at the start `p` (the top eigenvalues cross as a rule in 2D, so
    /// the smoothing continuation is the main path there; [`crate::optimize::run::finish`]
    /// continues it to μ = 0). Unchanged otherwise (1D, P1, or a smoothing already set).
    pub fn smoothed_for_start(mut self, p: &[f64]) -> Result<Objective> {
        if self.smoothed_from_start() && self.smoothing == 0.0 {
            let top = self.evaluate(p)?.lambda_max;
            self.smoothing = FIRST_SMOOTHING * top.abs();
        }
        Ok(self)
    }

    /// The Riccati sweep of the last evaluation.
    pub fn sweep(&self) -> &Sweep {
        &self.sweep
    }

    /// The time scheme and steps per guidance interval this objective sweeps on.
    pub fn time_scheme(&self) -> (TimeScheme, usize) {
        (self.sweep.scheme(), self.sweep.steps_per_interval())
    }

    /// S_N(0) of the last evaluation (row-major N×N).
    pub fn s0(&self) -> &[f64] {
        self.sweep.s0()
    }

    /// N, the number of Galerkin coefficients (n^d).
    pub fn n_modes(&self) -> usize {
        self.n
    }

    /// The criterion.
    pub fn criterion(&self) -> &Criterion {
        &self.criterion
    }

    /// The motion model.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// Positions at the interval boundaries of the last evaluation, (K+1)·m values.
    pub fn boundaries(&self) -> &[f64] {
        &self.bounds
    }

    /// ∂f/∂ξ0, one value per actuator and axis (actuator-major), from the last gradient evaluation (checked against
    /// central differences in tests/numerics.rs).
    pub fn gradient_start(&self) -> &[f64] {
        &self.g_xi0
    }

    fn forward(&mut self, p: &[f64], derivative: bool) -> Result<(Evaluation, Spectrum, Vec<f64>)> {
        if p.len() != self.dim {
            return Err(Error::GuidanceLength {
                got: p.len(),
                expected: self.dim,
            });
        }
        if p.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "guidance",
                time: 0.0,
            });
        }
        self.motion.boundaries(p, &mut self.bounds);
        self.motion.nodes(p, &self.bounds, &mut self.nodes);
        if self.nodes.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "actuator motion",
                time: 0.0,
            });
        }
        self.sweep.set_positions(&self.nodes, derivative);
        self.sweep.sweep()?;
        let n = self.n;
        let spec = Spectrum::new(self.s0(), n)?;
        let mobility = self.motion.mobility_cost(p, &self.bounds);
        let (objective_pde, pde, weights) = match &self.criterion {
            Criterion::WorstCase => {
                let (f, w) = spec.smoothed_max(self.smoothing);
                (self.aic2 * f, self.aic2 * spec.max(), w)
            }
            Criterion::Known(z0) => {
                let s0 = self.s0();
                let mut v = 0.0;
                for a in 0..n {
                    for c in 0..n {
                        v += z0[a] * s0[a * n + c] * z0[c];
                    }
                }
                (v, v, Vec::new())
            }
        };
        let ev = Evaluation {
            objective: objective_pde + mobility,
            total: pde + mobility,
            pde,
            mobility,
            lambda_max: spec.max(),
            eigen_gap: spec.gap(),
            top_vector: spec.vectors[0].clone(),
        };
        if !ev.objective.is_finite() {
            return Err(Error::NonFinite {
                stage: "cost",
                time: 0.0,
            });
        }
        Ok((ev, spec, weights))
    }

    /// For each symmetric matrix L of `l0s` (N×N), the gradient of ⟨L, S_N(0)⟩ + J_m at `p`: one
    /// forward sweep and one reverse sweep per matrix (for the optimality measure of
    /// [`crate::optimize::eigenspace`]).
    pub fn linear_gradients(&mut self, p: &[f64], l0s: &[Vec<f64>]) -> Result<Vec<Vec<f64>>> {
        self.forward(p, true)?;
        let mut out = Vec::with_capacity(l0s.len());
        for l0 in l0s {
            self.lbar.copy_from_slice(l0);
            self.sweep.reverse(&self.lbar, &mut self.g_nodes);
            let mut g = vec![0.0; self.dim];
            self.motion
                .reverse(p, &self.bounds, &self.g_nodes, 1.0, &mut g);
            out.push(g);
        }
        Ok(out)
    }

    /// The cost at `p` with the spectrum of S_N(0) (for the crossing step of
    /// [`crate::optimize::crossing`]); with `derivative`, the sweep keeps what the reverse
    /// sweeps of [`Objective::bilinear_gradient`] at `p` need.
    pub fn evaluate_spectrum(
        &mut self,
        p: &[f64],
        derivative: bool,
    ) -> Result<(Evaluation, Spectrum)> {
        let (ev, spec, _) = self.forward(p, derivative)?;
        Ok((ev, spec))
    }

    /// ∇J_m at `p` (no sweep: the motion's reverse pass with no PDE part), after an
    /// evaluation at `p`.
    pub fn mobility_gradient(&mut self, p: &[f64]) -> Vec<f64> {
        self.g_nodes.fill(0.0);
        let mut g = vec![0.0; self.dim];
        self.motion
            .reverse(p, &self.bounds, &self.g_nodes, 1.0, &mut g);
        g
    }

    /// ∇_p (uᵀ S_N(0) v) at `p` (u, v of N values; the terminal weight sym(u vᵀ)), one reverse
    /// sweep, after [`Objective::evaluate_spectrum`] at `p` with `derivative` (checked against
    /// central differences in this module's tests).
    pub fn bilinear_gradient(&mut self, p: &[f64], u: &[f64], v: &[f64]) -> Vec<f64> {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                self.lbar[i * n + j] = 0.5 * (u[i] * v[j] + v[i] * u[j]);
            }
        }
        self.sweep.reverse(&self.lbar, &mut self.g_nodes);
        let mut g = vec![0.0; self.dim];
        self.motion
            .reverse(p, &self.bounds, &self.g_nodes, 0.0, &mut g);
        g
    }

    /// The cost at guidance `p` (K rows of m·d values, actuator-major).
    pub fn evaluate(&mut self, p: &[f64]) -> Result<Evaluation> {
        Ok(self.forward(p, false)?.0)
    }

    /// The cost and its exact gradient, written into `grad` (K·m·d values).
    pub fn evaluate_with_gradient(&mut self, p: &[f64], grad: &mut [f64]) -> Result<Evaluation> {
        let (ev, spec, weights) = self.forward(p, true)?;
        let n = self.n;
        match &self.criterion {
            Criterion::WorstCase => spec.gradient(&weights, self.aic2, &mut self.lbar),
            Criterion::Known(z0) => {
                for a in 0..n {
                    for c in 0..n {
                        self.lbar[a * n + c] = z0[a] * z0[c];
                    }
                }
            }
        }
        self.sweep.reverse(&self.lbar, &mut self.g_nodes);
        self.g_xi0 = self
            .motion
            .reverse(p, &self.bounds, &self.g_nodes, 1.0, grad);
        if grad.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "gradient",
                time: 0.0,
            });
        }
        Ok(ev)
    }
}
