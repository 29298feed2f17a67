//! The two objectives of the paper as functions of the K·m guidance values:
//!
//! ```text
//! AP:  f(p) = a_IC² λ_max(S_N(0; p)) + J_m(p)        (Section IV, problem AP)
//! P1:  f(p) = Z0ᵀ S_N(0; p) Z0 + J_m(p)               (Section III-B, problem P1/P2)
//! ```
//!
//! The cost is one motion solve, one Riccati sweep and one eigen-decomposition; the gradient
//! adds one reverse sweep ([`crate::adjoint`]) and one reverse motion pass
//! ([`crate::motion::Motion::reverse`]), so it is the exact gradient of the computed cost.

use crate::adjoint::AdjointWork;
use crate::dense::{self, DenseTape};
use crate::error::{Error, Result};
use crate::motion::Motion;
use crate::riccati::{self, Scheme, Tape};
use crate::scenario::Scenario;
use crate::spectrum::Spectrum;

/// The bound on the size of the sweep an objective of `s` runs: [`riccati::check_size`] for
/// the paper's model, [`dense::check_size`] for 2D or advection. Part of [`crate::validate`];
/// every objective checks it too.
pub fn check_size(s: &Scenario) -> Result<()> {
    if s.is_extended() {
        dense::check_size(s)
    } else {
        riccati::check_size(s)
    }
}

/// How an objective integrates the Riccati equation in time, with its steps per guidance
/// interval ([`TimeScheme::for_scenario`]): the one place that choice is made, for
/// [`Objective::new`] and for the step halving of the error estimate ([`crate::accuracy`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeScheme {
    /// The paper's model (1D, no flow): [`crate::riccati`] with this scheme.
    Paper(Scheme),
    /// 2D or flow: RK4 on this kernel of [`crate::dense`].
    Dense(dense::Path),
    /// 2D or flow: the Strang splitting of [`crate::dense_splitting`].
    DenseSplitting,
}

impl TimeScheme {
    /// The guidances the error estimate of [`TimeScheme::for_scenario`] sweeps: the moving
    /// reference guidance of [`riccati::reference_guidances`] with the sign of each axis
    /// flipped (2 in 1D, 4 in 2D), less those that a symmetry of the scenario
    /// ([`crate::symmetry::of`]) maps an earlier one onto, whose λ_max is the earlier one's
    /// (on the 2D preset, the mirror in y leaves 2 of the 4).
    pub fn reference_images(s: &Scenario) -> Vec<Vec<f64>> {
        let [_, moving] = riccati::reference_guidances(s);
        let d = s.dimension;
        let symmetries = crate::symmetry::of(s, &Criterion::WorstCase);
        let mut images: Vec<Vec<f64>> = Vec::with_capacity(1 << d);
        for flips in 0..1usize << d {
            let mut p = moving.clone();
            for (j, v) in p.iter_mut().enumerate() {
                if flips >> (j % d) & 1 == 1 {
                    *v = -*v;
                }
            }
            let known = images
                .iter()
                .any(|q| symmetries.iter().any(|sym| sym.guidance(s, q) == p));
            if !known {
                images.push(p);
            }
        }
        images
    }

    /// The scheme and its steps per interval for `s`.
    ///
    /// The paper's model: [`Scheme::for_scenario`] with [`riccati::steps_per_interval`].
    /// 2D or flow: RK4 on [`dense::Path::for_scenario`] at its stability bound
    /// ([`dense::steps_per_interval`]), unless that bound is above the accuracy floor
    /// [`riccati::MIN_STEPS_PER_INTERVAL`], RK4 at twice its steps still fits the size bound
    /// ([`dense::fits`]), and the splitting is as accurate with fewer steps.
    /// Both errors are estimated by step halving (both schemes are fourth order, so the error
    /// at n is 16/15 of the change from n to 2n) of λ_max(S_N(0)) under the moving reference
    /// guidance of [`riccati::reference_guidances`] and its mirror images (the sign of each
    /// axis flipped, so that mirror images of a scenario get the same steps; those of them a
    /// symmetry of the scenario maps onto each other once: [`TimeScheme::reference_images`]),
    /// the largest of them: RK4's at its bound, the splitting's at 2 steps,
    /// carried to n steps as (2/n)⁴. The splitting takes the fewest even steps whose error is
    /// at most RK4's, if that is fewer than RK4's (a splitting step, one conjugation by exp(A_N h)
    /// and a rank-m update, and half of one more for the extrapolation's sweep at 2h, costs less
    /// than an RK4 step's four stages).
    pub fn for_scenario(s: &Scenario) -> (TimeScheme, usize) {
        if !s.is_extended() {
            let scheme = Scheme::for_scenario(s);
            return (
                TimeScheme::Paper(scheme),
                riccati::steps_per_interval(s, scheme),
            );
        }
        let path = dense::Path::for_scenario(s);
        let rk4 = dense::steps_per_interval(s);
        let rk4_scheme = (TimeScheme::Dense(path), rk4);
        // The estimate sweeps RK4 at twice its steps: never beyond what check_size admits.
        if rk4 <= riccati::MIN_STEPS_PER_INTERVAL || !dense::fits(s, 2 * rk4) {
            return rk4_scheme;
        }
        let images = TimeScheme::reference_images(s);
        // The largest step-halving error over the images, or None if a sweep fails.
        let error = |scheme: TimeScheme, n_sub: usize| -> Option<f64> {
            let mut coarse =
                Objective::with_time_scheme(s, Criterion::WorstCase, scheme, n_sub).ok()?;
            let mut fine =
                Objective::with_time_scheme(s, Criterion::WorstCase, scheme, 2 * n_sub).ok()?;
            let mut worst = 0.0f64;
            for p in &images {
                let (a, b) = (
                    coarse.evaluate(p).ok()?.lambda_max,
                    fine.evaluate(p).ok()?.lambda_max,
                );
                worst = worst.max((a - b).abs() / b.abs() * 16.0 / 15.0);
            }
            worst.is_finite().then_some(worst)
        };
        let (Some(e_rk4), Some(e_split)) = (
            error(TimeScheme::Dense(path), rk4),
            error(TimeScheme::DenseSplitting, 2),
        ) else {
            return rk4_scheme;
        };
        if e_rk4 <= 0.0 {
            return rk4_scheme;
        }
        // e_split·(2/n)⁴ ≤ e_rk4, n even.
        let n = 2.0 * (e_split / e_rk4).powf(0.25);
        let split = (n.ceil() as usize).max(2).next_multiple_of(2);
        if split < rk4 {
            (TimeScheme::DenseSplitting, split)
        } else {
            rk4_scheme
        }
    }
}

/// Which PDE cost the objective uses.
#[derive(Debug, Clone, PartialEq)]
pub enum Criterion {
    /// The worst case over initial conditions of norm a_IC: a_IC² λ_max(S_N(0)).
    WorstCase,
    /// A known initial condition with these N mode coefficients: Z0ᵀ S_N(0) Z0.
    Known(Vec<f64>),
}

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
    /// Smoothing μ of λ_max (0 = exact); see [`crate::spectrum`].
    pub smoothing: f64,
    aic2: f64,
    motion: Motion,
    /// The paper's sweep (1D, no advection).
    tape: Option<Tape>,
    /// The sweep for advection and 2D ([`crate::dense`]).
    dense: Option<DenseTape>,
    n: usize,
    work: AdjointWork,
    bounds: Vec<f64>,
    nodes: Vec<f64>,
    g_nodes: Vec<f64>,
    lbar: Vec<f64>,
    g_xi0: Vec<f64>,
    dim: usize,
    dimension: usize,
}

impl Objective {
    /// Builds the evaluator for a validated scenario.
    /// The time scheme and its step are [`TimeScheme::for_scenario`]'s.
    pub fn new(s: &Scenario, criterion: Criterion) -> Result<Objective> {
        s.validate()?;
        check_size(s)?;
        let (scheme, n_sub) = TimeScheme::for_scenario(s);
        Objective::with_time_scheme(s, criterion, scheme, n_sub)
    }

    /// The objective on a given [`TimeScheme`] with `n_sub` steps per guidance interval.
    pub fn with_time_scheme(
        s: &Scenario,
        criterion: Criterion,
        scheme: TimeScheme,
        n_sub: usize,
    ) -> Result<Objective> {
        match scheme {
            TimeScheme::Paper(scheme) => Objective::with_scheme(s, criterion, scheme, n_sub),
            TimeScheme::Dense(path) => Objective::with_path(s, criterion, path, n_sub),
            TimeScheme::DenseSplitting => Objective::with_dense_splitting(s, criterion, n_sub),
        }
    }

    /// The objective with `n_sub` RK4 steps per guidance interval instead of the automatic
    /// choice (for convergence studies).
    pub fn with_steps_per_interval(
        s: &Scenario,
        criterion: Criterion,
        n_sub: usize,
    ) -> Result<Objective> {
        Objective::with_scheme(s, criterion, Scheme::Rk4, n_sub)
    }

    /// The objective with a given time scheme and `n_sub` steps per guidance interval (the
    /// splitting rounds an odd count up; [`riccati::steps_per_interval`] gives the default).
    /// A 2D or advection scenario ignores `scheme` and uses [`dense::Path::for_scenario`].
    pub fn with_scheme(
        s: &Scenario,
        criterion: Criterion,
        scheme: Scheme,
        n_sub: usize,
    ) -> Result<Objective> {
        if s.is_extended() {
            return Objective::with_path(s, criterion, dense::Path::for_scenario(s), n_sub);
        }
        Objective::build(
            s,
            criterion,
            Some(Tape::with_scheme(s, scheme, n_sub)),
            None,
        )
    }

    /// A 2D or advection objective on a given kernel of [`crate::dense`] (the reference is
    /// [`dense::Path::Dense`]) with `n_sub` RK4 steps per guidance interval.
    pub fn with_path(
        s: &Scenario,
        criterion: Criterion,
        path: dense::Path,
        n_sub: usize,
    ) -> Result<Objective> {
        if path == dense::Path::Kronecker && s.dimension != 2 {
            return Err(Error::invalid(
                "dimension",
                "got 1 for the Kronecker path",
                "2 (the Kronecker path is the square's)",
            ));
        }
        if path == dense::Path::Eigenbasis && crate::eigenbasis::Basis::for_scenario(s).is_none() {
            return Err(Error::invalid(
                "advection",
                "a flow whose A_N has no real, well-conditioned eigenbasis",
                "a flow for which eigenbasis::Basis::for_scenario gives a basis (else the sine-basis paths)",
            ));
        }
        Objective::build(s, criterion, None, Some(DenseTape::new(s, path, n_sub)))
    }

    /// A 2D or advection objective on the splitting of [`crate::dense_splitting`] with `n_sub`
    /// steps per guidance interval.
    pub fn with_dense_splitting(
        s: &Scenario,
        criterion: Criterion,
        n_sub: usize,
    ) -> Result<Objective> {
        Objective::build(s, criterion, None, Some(DenseTape::splitting(s, n_sub)))
    }

    fn build(
        s: &Scenario,
        criterion: Criterion,
        tape: Option<Tape>,
        dense: Option<DenseTape>,
    ) -> Result<Objective> {
        s.validate()?;
        check_size(s)?;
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
        let n_sub = match (&tape, &dense) {
            (Some(t), _) => t.steps_per_interval(),
            (_, Some(d)) => d.steps_per_interval(),
            _ => unreachable!("one sweep"),
        };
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
            work: AdjointWork::new(if tape.is_some() { n } else { 1 }, s.m()),
            motion,
            tape,
            dense,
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
        let splitting = self
            .dense
            .as_ref()
            .is_some_and(|d| d.is_splitting() && d.steps_per_interval() > COARSE_STEPS);
        if !(splitting && self.smoothed_from_start()) {
            return Ok(None);
        }
        let mut coarse = Objective::with_dense_splitting(s, self.criterion.clone(), COARSE_STEPS)?;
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

    /// The sweep of a 2D or advection scenario (`None` for the paper's 1D model).
    pub fn dense_tape(&self) -> Option<&DenseTape> {
        self.dense.as_ref()
    }

    /// S_N(0) of the last evaluation (row-major N×N).
    pub fn s0(&self) -> &[f64] {
        match (&self.tape, &self.dense) {
            (Some(t), _) => t.s0(),
            (_, Some(d)) => d.s0(),
            _ => unreachable!("one sweep"),
        }
    }

    /// N, the number of Galerkin coefficients (n^d).
    pub fn n_modes(&self) -> usize {
        self.n
    }

    /// The criterion.
    pub fn criterion(&self) -> &Criterion {
        &self.criterion
    }

    /// The tape of the last evaluation (S at every step, B at every node). Panics for a 2D
    /// or advection scenario, whose tape is [`Objective::dense_tape`].
    pub fn tape(&self) -> &Tape {
        self.tape
            .as_ref()
            .expect("the paper's tape: 1D without advection (see dense_tape)")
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
        if let Some(tape) = &mut self.tape {
            tape.set_positions(&self.nodes, derivative);
            tape.sweep()?;
        }
        if let Some(d) = &mut self.dense {
            d.set_positions(&self.nodes, derivative);
            d.sweep()?;
        }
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
            if let Some(tape) = &mut self.tape {
                tape.reverse(&self.lbar, &mut self.work, &mut self.g_nodes);
            }
            if let Some(d) = &mut self.dense {
                d.reverse(&self.lbar, &mut self.g_nodes);
            }
            let mut g = vec![0.0; self.dim];
            self.motion
                .reverse(p, &self.bounds, &self.g_nodes, 1.0, &mut g);
            out.push(g);
        }
        Ok(out)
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
        if let Some(tape) = &mut self.tape {
            tape.reverse(&self.lbar, &mut self.work, &mut self.g_nodes);
        }
        if let Some(d) = &mut self.dense {
            d.reverse(&self.lbar, &mut self.g_nodes);
        }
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
