//! The crossing step: sequential quadratic programming on the multiplicity of λ_max
//! (Overton 1992; Overton and Womersley 1995), for AP optima where the top eigenvalues of
//! S_N(0) cross and λ_max is not differentiable.
//!
//! At a guidance p, with the r eigenvalues λ_1 ≥ … ≥ λ_r of S_N(0) in the top cluster
//! ([`Crossing`]'s rule below) and U = [u_1 … u_r] their eigenvectors, the model of
//! f = a_IC² λ_max(S_N(0)) + J_m along a step d is
//!
//! ```text
//! m(d) = f(p) + a_IC² (λ_max(Λ + G[d]) − λ_1) + ∇J_mᵀ d + ½ dᵀ B d,
//! G[d]_ab = ∇(u_aᵀ S_N(0) u_b)ᵀ d,   Λ = diag(λ_1 … λ_r),
//! ```
//!
//! exact to first order (the eigenvalues of a perturbed cluster are those of `Uᵀ(S + S′[d])U`),
//! with B a limited-memory BFGS model of the Hessian of the Lagrangian
//! L(p, Y) = J_m + a_IC² Σ_ab Y_ab u_aᵀ S_N(0) u_b. Minimising m is Overton's subproblem
//! min t + ∇J_mᵀd + ½dᵀBd subject to `a_IC²(Λ + G[d]) ⪯ tI`; its dual is the small concave
//! programme of [`super::spectraplex`] in the multiplier Y (r × r, Y ⪰ 0, tr Y = 1), with
//! d = −B⁻¹(∇J_m + a_IC² Σ_ab Y_ab ∇(u_aᵀ S u_b)) at its solution. The step is taken with a
//! backtracking line search on the exact f (sufficient decrease against the model's
//! predicted decrease), and B is updated with s = the step and y = the change of the
//! Lagrangian's gradient at the same Y (the new eigenvectors rotated onto the old ones,
//! orthogonal Procrustes).
//!
//! Each iterate costs one forward sweep and r(r + 1)/2 reverse sweeps (one per entry of
//! Uᵀ S U); the run's evaluations count each sweep, the first reverse sweep after a forward one
//! with it (as one cost-and-gradient of L-BFGS counts one).
//!
//! The cluster: the eigenvalues within δ of λ_1, δ = 2‖∇λ_1‖·‖d‖ for the last step d (the most
//! a step of that length can close a gap by), at most [`MAX_MULTIPLICITY`]; a step the line
//! search rejects outright is retried once with one eigenvalue more.
//!
//! The model starts empty (steepest descent with the last step's length): curvature pairs
//! inherited from the run before, which saw λ_max's kinks, sent half the starts of the 2D
//! strong-flow preset to a worse minimum (0.62841 against 0.56864;
//! `cargo run --release --example crossing_vs_smoothing strong`).
//!
//! The run stops when the certificate's stationarity ([`super::eigenspace`]) is at most
//! [`STOP_STATIONARITY`] of its scale, when the model predicts no decrease beyond rounding or
//! the cost has not moved for two iterations while the stationarity has not fallen by a tenth
//! for three (unless the stationarity is above the
//! certificate's tolerance: the model is then dropped and the run goes on, at most
//! [`RESTARTS`] times), or at [`MAX_ITERATIONS`].

use std::collections::VecDeque;

use nalgebra::{DMatrix, DVector};

use super::eigenspace::{self, MAX_MULTIPLICITY};
use super::spectraplex::{self, pairs};
use super::{Progress, Termination};
use crate::error::Result;
use crate::objective::Objective;

/// The crossing run stops when the certificate's relative stationarity is at most this: a
/// tenth of what the certificate calls converged ([`eigenspace::STATIONARITY_TOLERANCE`]).
pub const STOP_STATIONARITY: f64 = 1e-7;
/// Iteration cap of a crossing run.
pub const MAX_ITERATIONS: usize = 200;
/// How many times a run may drop its Hessian model rather than stop unconverged.
pub const RESTARTS: usize = 2;
/// The line search's backtracking trials.
const TRIALS: usize = 30;
/// Armijo's constant against the model's predicted decrease.
const SUFFICIENT: f64 = 1e-4;

/// One iterate: the exact cost, the top eigenvalues and vectors, the gradients.
#[derive(Clone)]
struct Point {
    p: Vec<f64>,
    f: f64,
    /// The cluster's eigenvalues (r of them) and the next one (if any).
    values: Vec<f64>,
    below: Option<f64>,
    vectors: Vec<Vec<f64>>,
    /// ∇J_m.
    mobility: Vec<f64>,
    /// ∇(u_aᵀ S u_b) per pair (a ≤ b), times a_IC².
    pair_gradients: Vec<Vec<f64>>,
}

impl Point {
    fn r(&self) -> usize {
        self.vectors.len()
    }
}

/// Limited-memory inverse-Hessian model (the two-loop recursion).
#[derive(Clone, Default)]
pub struct Memory {
    pairs: VecDeque<(Vec<f64>, Vec<f64>)>,
    capacity: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

impl Memory {
    /// An empty model keeping `capacity` pairs.
    pub fn new(capacity: usize) -> Memory {
        Memory {
            pairs: VecDeque::new(),
            capacity: capacity.max(1),
        }
    }

    /// Adds the pair (s, y) when its curvature sᵀy is positive enough; returns whether.
    pub fn push(&mut self, s: Vec<f64>, y: Vec<f64>) -> bool {
        let sy = dot(&s, &y);
        if sy.is_nan() || sy <= 1e-12 * norm(&s) * norm(&y) {
            return false;
        }
        if self.pairs.len() == self.capacity {
            self.pairs.pop_front();
        }
        self.pairs.push_back((s, y));
        true
    }

    /// Whether it holds no pair.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// H·v, H the inverse-Hessian model (`fallback`·I when it holds no pair).
    pub fn apply(&self, v: &[f64], fallback: f64) -> Vec<f64> {
        let mut q = v.to_vec();
        let mut alphas = Vec::with_capacity(self.pairs.len());
        for (s, y) in self.pairs.iter().rev() {
            let rho = 1.0 / dot(y, s);
            let a = rho * dot(s, &q);
            q.iter_mut().zip(y).for_each(|(qi, yi)| *qi -= a * yi);
            alphas.push((a, rho));
        }
        let gamma = match self.pairs.back() {
            Some((s, y)) => dot(s, y) / dot(y, y),
            None => fallback,
        };
        q.iter_mut().for_each(|x| *x *= gamma);
        for ((s, y), (a, rho)) in self.pairs.iter().zip(alphas.into_iter().rev()) {
            let b = rho * dot(y, &q);
            q.iter_mut().zip(s).for_each(|(qi, si)| *qi += (a - b) * si);
        }
        q
    }
}

/// The subproblem's solution at a point.
struct Step {
    d: Vec<f64>,
    y: DMatrix<f64>,
    /// f(p) − m(d) ≥ 0.
    predicted: f64,
    /// ∇L(p, Y) = ∇J_m + a_IC² Σ Y_ab ∇(u_aᵀ S u_b).
    lagrangian: Vec<f64>,
}

/// A crossing run from a guidance, advanced one iteration at a time ([`Crossing::step`]).
pub struct Crossing {
    objective: Objective,
    aic2: f64,
    point: Point,
    memory: Memory,
    /// The fallback scale of the inverse Hessian while `memory` is empty.
    scale: f64,
    /// The length of the last accepted step (for the cluster rule) and the trust length.
    last_step: f64,
    trust: f64,
    iterations: usize,
    evaluations: usize,
    small_changes: usize,
    /// Iterations in a row that did not lower the relative stationarity by a tenth.
    stalled: usize,
    restarts: usize,
    termination: Option<Termination>,
    /// The certificate's relative stationarity at the current point.
    relative: f64,
    /// The iteration cap ([`MAX_ITERATIONS`] unless [`Crossing::limit`] lowers it).
    cap: usize,
}

impl Crossing {
    /// Starts a crossing run at `p` on `objective` (its smoothing is set to 0), keeping
    /// `memory` curvature pairs, with the length of the last step of the run before it (the
    /// first step's length and the first cluster's δ; 0 for none).
    pub fn new(
        objective: Objective,
        p: &[f64],
        memory: usize,
        last_step: f64,
        aic2: f64,
    ) -> Result<Crossing> {
        Crossing::with_model(objective, p, Memory::new(memory), last_step, aic2)
    }

    /// [`Crossing::new`] with the Hessian model `model` to start from (the curvature pairs of
    /// the L-BFGS run that handed over, which it records itself: [`crate::optimize::Curvature`]).
    pub fn with_model(
        mut objective: Objective,
        p: &[f64],
        model: Memory,
        last_step: f64,
        aic2: f64,
    ) -> Result<Crossing> {
        objective.smoothing = 0.0;
        let mut run = Crossing {
            objective,
            aic2,
            point: Point {
                p: Vec::new(),
                f: f64::NAN,
                values: Vec::new(),
                below: None,
                vectors: Vec::new(),
                mobility: Vec::new(),
                pair_gradients: Vec::new(),
            },
            memory: model,
            scale: 1.0,
            last_step,
            trust: f64::INFINITY,
            iterations: 0,
            evaluations: 0,
            small_changes: 0,
            stalled: 0,
            restarts: 0,
            termination: None,
            relative: f64::INFINITY,
            cap: MAX_ITERATIONS,
        };
        run.point = run.evaluate_point(p, None)?;
        if run.memory.is_empty() {
            // Steepest descent with a step of the last one's length, or a thousandth of the
            // gradient's scale.
            let g = run.point.mobility.iter().zip(&run.point.pair_gradients[0]);
            let g: Vec<f64> = g.map(|(a, b)| a + b).collect();
            let gn = norm(&g).max(f64::MIN_POSITIVE);
            run.scale = if last_step > 0.0 {
                last_step / gn
            } else {
                1e-3 / gn
            };
        }
        run.check_stationarity();
        Ok(run)
    }

    /// Caps the run at `iterations` (at most [`MAX_ITERATIONS`]): what is left of a caller's
    /// [`crate::optimize::Options::max_iterations`] after the run that handed over. At 0 the
    /// run stops where it starts.
    pub fn limit(mut self, iterations: usize) -> Crossing {
        self.cap = iterations.min(MAX_ITERATIONS);
        if self.cap == 0 && self.termination.is_none() {
            self.termination = Some(Termination::MaxIterations);
        }
        self
    }

    /// The cluster size for a point with the (descending) eigenvalues `values`.
    fn cluster(&self, values: &[f64], gradient_top: f64) -> usize {
        let top = values[0];
        let delta = (2.0 * gradient_top * self.last_step)
            .max(1e-12 * top.abs())
            .min(1e-2 * top.abs());
        values
            .iter()
            .take(MAX_MULTIPLICITY)
            .take_while(|&&v| top - v <= delta)
            .count()
            .max(1)
    }

    /// Evaluates at `p` with gradients for the cluster (its size from `force` when given).
    fn evaluate_point(&mut self, p: &[f64], force: Option<usize>) -> Result<Point> {
        let (ev, spec) = self.objective.evaluate_spectrum(p, true)?;
        self.evaluations += 1;
        let mobility = self.objective.mobility_gradient(p);
        let u0 = spec.vectors[0].clone();
        let h00: Vec<f64> = self
            .objective
            .bilinear_gradient(p, &u0, &u0)
            .into_iter()
            .map(|x| x * self.aic2)
            .collect();
        let r = match force {
            Some(r) => r.min(spec.values.len()),
            None => self.cluster(&spec.values, norm(&h00) / self.aic2.max(f64::MIN_POSITIVE)),
        };
        let vectors: Vec<Vec<f64>> = spec.vectors[..r].to_vec();
        let mut pair_gradients = Vec::with_capacity(r * (r + 1) / 2);
        for (a, b) in pairs(r) {
            if (a, b) == (0, 0) {
                pair_gradients.push(h00.clone());
                continue;
            }
            let g = self
                .objective
                .bilinear_gradient(p, &vectors[a], &vectors[b]);
            self.evaluations += 1;
            pair_gradients.push(g.into_iter().map(|x| x * self.aic2).collect());
        }
        Ok(Point {
            p: p.to_vec(),
            f: ev.total,
            values: spec.values[..r].to_vec(),
            below: spec.values.get(r).copied(),
            vectors,
            mobility,
            pair_gradients,
        })
    }

    /// The subproblem's step at the current point.
    fn subproblem(&self) -> Step {
        let pt = &self.point;
        let r = pt.r();
        let mut basis: Vec<&Vec<f64>> = vec![&pt.mobility];
        basis.extend(pt.pair_gradients.iter());
        let w: Vec<Vec<f64>> = basis
            .iter()
            .map(|v| self.memory.apply(v, self.scale))
            .collect();
        let q = basis.len();
        let gram = DMatrix::from_fn(q, q, |i, j| {
            0.5 * (dot(basis[i], &w[j]) + dot(basis[j], &w[i]))
        });
        let top = pt.values[0];
        let c = DMatrix::from_fn(r, r, |a, b| {
            if a == b {
                self.aic2 * (pt.values[a] - top)
            } else {
                0.0
            }
        });
        let y = spectraplex::maximise(&gram, &c);
        let k = spectraplex::coefficients(&y);
        let mut d = vec![0.0; pt.p.len()];
        let mut lagrangian = vec![0.0; pt.p.len()];
        for (kj, (v, wj)) in k.iter().zip(basis.iter().zip(&w)) {
            for i in 0..d.len() {
                d[i] -= kj * wj[i];
                lagrangian[i] += kj * v[i];
            }
        }
        // The model's value from the Gram matrix: ∇J_mᵀd = −(Mk)_0, a_IC² G[d]_ab = −(Mk)_ab.
        let mk = &gram * DVector::from_vec(k.clone());
        let mut g = DMatrix::from_fn(r, r, |a, b| {
            if a == b {
                self.aic2 * (pt.values[a] - top)
            } else {
                0.0
            }
        });
        for (j, (a, b)) in pairs(r).into_iter().enumerate() {
            g[(a, b)] -= mk[1 + j];
            if a != b {
                g[(b, a)] -= mk[1 + j];
            }
        }
        let model_top = nalgebra::SymmetricEigen::new(g).eigenvalues.max();
        let quadratic = DVector::from_vec(k).dot(&mk);
        let predicted = -(model_top - mk[0] + 0.5 * quadratic);
        Step {
            d,
            y,
            predicted,
            lagrangian,
        }
    }

    /// ∇L(p, Y′) at the current point for a multiplier `y` given in the basis of `old`'s
    /// eigenvectors, rotated onto the current ones (orthogonal Procrustes).
    fn lagrangian_at(&self, old: &[Vec<f64>], y: &DMatrix<f64>) -> Vec<f64> {
        let pt = &self.point;
        let (r_new, r_old) = (pt.r(), old.len());
        let cross = DMatrix::from_fn(r_new, r_old, |i, j| dot(&pt.vectors[i], &old[j]));
        let svd = cross.svd(true, true);
        let q = svd.u.expect("u requested") * svd.v_t.expect("v requested");
        let rotated = &q * y * q.transpose();
        let k = spectraplex::coefficients(&rotated);
        let mut g = pt.mobility.clone();
        for (kj, v) in k[1..].iter().zip(&pt.pair_gradients) {
            g.iter_mut().zip(v).for_each(|(gi, vi)| *gi += kj * vi);
        }
        g
    }

    /// The certificate's measure at the current point, relative to its scale.
    fn check_stationarity(&mut self) {
        let pt = &self.point;
        let c = eigenspace::certify(&pt.mobility, &pt.pair_gradients, pt.r());
        self.relative = c.relative;
    }

    /// Drops the Hessian model when the run would stop unconverged on a vanishing predicted
    /// or actual decrease (a stale model, typically pairs from far away), at most
    /// [`RESTARTS`] times; returns whether it did.
    fn restart(&mut self) -> bool {
        if self.relative <= eigenspace::STATIONARITY_TOLERANCE
            || self.restarts >= RESTARTS
            || self.memory.is_empty()
        {
            return false;
        }
        self.restarts += 1;
        self.memory = Memory::new(self.memory.capacity);
        let g = self
            .point
            .mobility
            .iter()
            .zip(&self.point.pair_gradients[0]);
        let gn = norm(&g.map(|(a, b)| a + b).collect::<Vec<_>>()).max(f64::MIN_POSITIVE);
        self.scale = self.last_step.max(f64::MIN_POSITIVE) / gn;
        self.small_changes = 0;
        self.trust = f64::INFINITY;
        true
    }

    /// Advances one iteration.
    pub fn step(&mut self) -> Result<Progress> {
        if self.termination.is_some() {
            return Ok(self.progress());
        }
        if self.relative <= STOP_STATIONARITY {
            self.termination = Some(Termination::Gradient);
            return Ok(self.progress());
        }
        let mut grown = false;
        loop {
            let step = self.subproblem();
            let f0 = self.point.f;
            if step.predicted.is_nan() || step.predicted <= 1e-15 * (1.0 + f0.abs()) {
                if self.restart() {
                    continue;
                }
                self.termination = Some(Termination::CostChange);
                return Ok(self.progress());
            }
            let dn = norm(&step.d);
            let mut alpha = (self.trust / dn).min(1.0);
            let mut accepted = None;
            for trial in 0..TRIALS {
                let p: Vec<f64> = self
                    .point
                    .p
                    .iter()
                    .zip(&step.d)
                    .map(|(x, d)| x + alpha * d)
                    .collect();
                let ev = if trial == 0 {
                    // The first trial is usually taken: sweep with what its gradients need.
                    self.objective.evaluate_spectrum(&p, true).map(|e| e.0)
                } else {
                    self.objective.evaluate(&p)
                };
                self.evaluations += 1;
                if let Ok(ev) = ev {
                    // Below the cost's resolution the model's decrease cannot be checked on
                    // f: a step that does not raise f beyond rounding is taken, and the
                    // stationarity decides when to stop.
                    let resolution = 8.0 * f64::EPSILON * (1.0 + f0.abs());
                    let unresolved = step.predicted <= 1e3 * resolution;
                    if ev.total <= f0 - SUFFICIENT * alpha * step.predicted
                        || (unresolved && ev.total <= f0 + resolution)
                    {
                        accepted = Some((p, ev.total, trial == 0));
                        break;
                    }
                }
                alpha *= 0.5;
            }
            let Some((p, f, swept)) = accepted else {
                // Rejected outright: one eigenvalue more in the cluster, once.
                if !grown && self.point.r() < MAX_MULTIPLICITY && self.point.below.is_some() {
                    grown = true;
                    let r = self.point.r() + 1;
                    let p = self.point.p.clone();
                    self.point = self.evaluate_point(&p, Some(r))?;
                    continue;
                }
                self.termination = Some(Termination::LineSearch);
                return Ok(self.progress());
            };
            let old = self.point.vectors.clone();
            let s: Vec<f64> = step.d.iter().map(|d| alpha * d).collect();
            self.last_step = norm(&s);
            self.point = self.evaluate_point(&p, None)?;
            // evaluate_point swept again; the first trial's forward sweep is the same one.
            if swept {
                self.evaluations -= 1;
            }
            let g_new = self.lagrangian_at(&old, &step.y);
            let y: Vec<f64> = g_new
                .iter()
                .zip(&step.lagrangian)
                .map(|(a, b)| a - b)
                .collect();
            self.memory.push(s, y);
            self.trust = if alpha == 1.0 {
                f64::INFINITY
            } else {
                2.0 * self.last_step
            };
            self.iterations += 1;
            let change = (f0 - f).abs();
            self.small_changes = if change <= 1e-14 * (1.0 + f.abs()) {
                self.small_changes + 1
            } else {
                0
            };
            let before = self.relative;
            self.check_stationarity();
            self.stalled = if self.relative < 0.9 * before {
                0
            } else {
                self.stalled + 1
            };
            self.termination = if self.relative <= STOP_STATIONARITY {
                Some(Termination::Gradient)
            } else if self.small_changes >= 2 && self.stalled >= 3 && !self.restart() {
                Some(Termination::CostChange)
            } else if self.iterations >= self.cap {
                Some(Termination::MaxIterations)
            } else {
                None
            };
            return Ok(self.progress());
        }
    }

    /// The progress so far.
    pub fn progress(&self) -> Progress {
        Progress {
            iteration: self.iterations,
            cost: self.point.f,
            gradient_norm: self.relative,
            evaluations: self.evaluations,
            termination: self.termination,
        }
    }

    /// Whether the run has stopped.
    pub fn is_done(&self) -> bool {
        self.termination.is_some()
    }

    /// The current guidance.
    pub fn guidance(&self) -> &[f64] {
        &self.point.p
    }

    /// Steps until the run stops.
    pub fn run_to_end(&mut self) -> Result<Progress> {
        while self.termination.is_none() {
            self.step()?;
        }
        Ok(self.progress())
    }

    /// Gives back the objective, the guidance, iterations, evaluations and termination.
    pub fn into_parts(self) -> (Objective, Vec<f64>, usize, usize, Option<Termination>) {
        (
            self.objective,
            self.point.p,
            self.iterations,
            self.evaluations,
            self.termination,
        )
    }
}
