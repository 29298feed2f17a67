//! The paper's own solution method (Section IV), kept as a baseline for benchmarks.
//!
//! The gradient is assembled from one directional derivative per basis function ψ_n of the
//! guidance (eq. 24): for each of the K·m piecewise-constant directions e_n,
//!
//! ```text
//! [∇_p f]_n = a_IC² v_maxᵀ (D S_N(0) · e_n) v_max + [∇_p J_m]_n          (eqs. 19, 20, 22)
//! ```
//!
//! where D S_N(0)·e_n is the tangent-linear (forward-sensitivity) sweep of the same RK4
//! discretisation, the discrete counterpart of the Λ equation (21):
//!
//! ```text
//! dk = F_X(X)·dX + F_ξ(X)·dξ = (λ_a + λ_c) dX_ac − (dY R⁻¹ Yᵀ + Y R⁻¹ dYᵀ),
//! Y = X B,  dY = dX B + X B'(ξ) dξ,
//! ```
//!
//! so one gradient costs K·m sweeps instead of the adjoint's one. The iteration is the
//! paper's: fixed-step gradient descent p ← p − α ∇f, stopped by
//! |f_{k+1} − f_k| ≤ 10⁻⁶ (1 + |f_k|).
//!
//! Step size: the paper does not state its α. We take the largest α = α₀·2⁻ʲ, with
//! α₀ = 2/L̂ from a secant estimate L̂ = ‖∇f(p₀ + δd) − ∇f(p₀)‖/δ along the normalised steepest
//! descent direction d, for which the first [`STEP_PROBE_ITERATIONS`] iterations decrease
//! f monotonically (a step above 2/L diverges; this is the fastest fixed step that does not).
//! The probe's cost is reported separately from the descent's.

use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::linalg::vector::dot;
use crate::objective::{Criterion, Objective};
use crate::sweep::paper::{Scheme, Tape};

/// Iterations a candidate step size must decrease f monotonically to be accepted.
pub const STEP_PROBE_ITERATIONS: usize = 10;

/// The outcome of [`paper_descent`].
#[derive(Debug, Clone, PartialEq)]
pub struct PaperRun {
    /// Final total cost.
    pub cost: f64,
    /// Descent iterations.
    pub iterations: usize,
    /// Gradient evaluations (each K·m tangent sweeps).
    pub evaluations: usize,
    /// The fixed step size α used.
    pub step_size: f64,
    /// Gradient evaluations spent choosing α.
    pub probe_evaluations: usize,
    /// The final guidance.
    pub guidance: Vec<f64>,
    /// `"cost_change"` or `"max_iterations"` (or `"diverged"`).
    pub termination: String,
}

impl Tape {
    /// Tangent-linear sweep: d S_N(0) for node displacements `dxi[j·m + i]`, written to `ds0`.
    /// `buf` holds 6 N×N matrices and `dy` one N×m; the tape must have been swept with
    /// derivatives.
    pub fn tangent(&self, dxi: &[f64], buf: &mut [Vec<f64>; 6], dy: &mut [f64], ds0: &mut [f64]) {
        let (n, m, h) = (self.n, self.m, self.h);
        let (n2, nm) = (n * n, n * m);
        let [ds, dx, dk1, dk2, dk3, dk4] = buf;
        ds.fill(0.0);
        assert_eq!(self.scheme(), Scheme::Rk4, "the tangent sweep is RK4's");
        for j in (0..self.steps).rev() {
            let ys = &self.y[4 * j * nm..4 * (j + 1) * nm];
            let zs = &self.z[4 * j * nm..4 * (j + 1) * nm];
            let st = |k: usize| (&ys[k * nm..(k + 1) * nm], &zs[k * nm..(k + 1) * nm]);
            self.tangent_stage(st(0), ds, 2 * j + 2, dxi, dy, dk1);
            dx.iter_mut()
                .zip(ds.iter())
                .zip(dk1.iter())
                .for_each(|((o, a), k)| *o = a + 0.5 * h * k);
            self.tangent_stage(st(1), dx, 2 * j + 1, dxi, dy, dk2);
            dx.iter_mut()
                .zip(ds.iter())
                .zip(dk2.iter())
                .for_each(|((o, a), k)| *o = a + 0.5 * h * k);
            self.tangent_stage(st(2), dx, 2 * j + 1, dxi, dy, dk3);
            dx.iter_mut()
                .zip(ds.iter())
                .zip(dk3.iter())
                .for_each(|((o, a), k)| *o = a + h * k);
            self.tangent_stage(st(3), dx, 2 * j, dxi, dy, dk4);
            for idx in 0..n2 {
                ds[idx] += h / 6.0 * (dk1[idx] + 2.0 * (dk2[idx] + dk3[idx]) + dk4[idx]);
            }
        }
        ds0.copy_from_slice(ds);
    }

    /// dk = F_X(dX) + F_G(dG) for one stage, from the stage's Y = X B and Z = X B' (`yz`).
    fn tangent_stage(
        &self,
        yz: (&[f64], &[f64]),
        dx: &[f64],
        node: usize,
        dxi: &[f64],
        dy: &mut [f64],
        out: &mut [f64],
    ) {
        let (y, z) = yz;
        let (n, m) = (self.n, self.m);
        let nm = n * m;
        let b = &self.b[node * nm..(node + 1) * nm];
        for i in 0..m {
            let d = dxi[node * m + i];
            for a in 0..n {
                dy[i * n + a] =
                    dot(&dx[a * n..(a + 1) * n], &b[i * n..(i + 1) * n]) + d * z[i * n + a];
            }
        }
        for a in 0..n {
            for c in a..n {
                let mut v = (self.lam[a] + self.lam[c]) * dx[a * n + c];
                for i in 0..m {
                    v -= (dy[i * n + a] * y[i * n + c] + y[i * n + a] * dy[i * n + c])
                        * self.rinv[i];
                }
                out[a * n + c] = v;
                out[c * n + a] = v;
            }
        }
    }
}

/// The AP cost and its gradient assembled the paper's way (K·m directional derivatives).
pub fn paper_gradient(
    s: &Scenario,
    obj: &mut Objective,
    p: &[f64],
    grad: &mut [f64],
) -> Result<f64> {
    let (n, m) = (s.modes, s.m());
    // The mobility gradient is analytic (eq. 18) in the paper too: take it from a full
    // evaluation with the PDE part switched off below.
    let ev = obj.evaluate_with_gradient(p, grad)?; // fills the tape with derivatives at p
    let mut zero_nodes = vec![0.0; obj.motion().node_count() * m];
    let bounds = obj.boundaries().to_vec();
    obj.motion().reverse(p, &bounds, &zero_nodes, 1.0, grad); // grad = ∇J_m only
    let mut nodes0 = vec![0.0; zero_nodes.len()];
    obj.motion().nodes(p, &bounds, &mut nodes0);
    let tape = obj
        .sweep()
        .paper_tape()
        .expect("the paper method runs on the paper model");
    let mut buf: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; n * n]);
    let mut dy = vec![0.0; n * m];
    let mut ds0 = vec![0.0; n * n];
    let mut bounds1 = bounds.clone();
    let mut pe = p.to_vec();
    let v = &ev.top_vector;
    for dir in 0..p.len() {
        // ξ is affine in p, so nodes(p + e) − nodes(p) is the exact tangent D_pξ·e.
        pe[dir] += 1.0;
        obj.motion().boundaries(&pe, &mut bounds1);
        obj.motion().nodes(&pe, &bounds1, &mut zero_nodes);
        pe[dir] -= 1.0;
        zero_nodes
            .iter_mut()
            .zip(&nodes0)
            .for_each(|(d, x)| *d -= x);
        tape.tangent(&zero_nodes, &mut buf, &mut dy, &mut ds0);
        let mut vsv = 0.0;
        for a in 0..n {
            vsv += v[a] * dot(&ds0[a * n..(a + 1) * n], v);
        }
        grad[dir] += s.ic_norm_squared * vsv;
    }
    Ok(ev.total)
}

/// Fixed-step gradient descent with the paper's gradient and stopping rule, from `start`.
pub fn paper_descent(s: &Scenario, start: &[f64], max_iterations: usize) -> Result<PaperRun> {
    // RK4 (the tangent sweep above is RK4's), with today's stability-bound step.
    let mut obj = Objective::with_steps_per_interval(
        s,
        Criterion::WorstCase,
        crate::sweep::plan::rk4_steps_per_interval(s),
    )?;
    let dim = obj.dim();
    let mut g0 = vec![0.0; dim];
    let f0 = paper_gradient(s, &mut obj, start, &mut g0)?;
    let mut probe_evaluations = 1;
    let gnorm = dot(&g0, &g0).sqrt();
    // secant estimate of the curvature along −g
    let delta = 1e-4 * (1.0 + dot(start, start).sqrt());
    let p1: Vec<f64> = start
        .iter()
        .zip(&g0)
        .map(|(x, g)| x - delta * g / gnorm)
        .collect();
    let mut g1 = vec![0.0; dim];
    paper_gradient(s, &mut obj, &p1, &mut g1)?;
    probe_evaluations += 1;
    let l_hat = (g1
        .iter()
        .zip(&g0)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>())
    .sqrt()
        / delta;
    let mut alpha = 2.0 / l_hat.max(1e-12);
    'probe: for _ in 0..30 {
        let mut p = start.to_vec();
        let (mut f, mut g) = (f0, g0.clone());
        for _ in 0..STEP_PROBE_ITERATIONS {
            p.iter_mut().zip(&g).for_each(|(x, gi)| *x -= alpha * gi);
            let fnew = paper_gradient(s, &mut obj, &p, &mut g);
            probe_evaluations += 1;
            match fnew {
                Ok(v) if v < f => f = v,
                _ => {
                    alpha *= 0.5;
                    continue 'probe;
                }
            }
        }
        break;
    }
    let mut p = start.to_vec();
    let (mut f, mut g) = (f0, g0);
    let mut iterations = 0;
    let mut evaluations = 0;
    let mut termination = "max_iterations".to_string();
    while iterations < max_iterations {
        p.iter_mut().zip(&g).for_each(|(x, gi)| *x -= alpha * gi);
        let fnew = paper_gradient(s, &mut obj, &p, &mut g)?;
        evaluations += 1;
        iterations += 1;
        if !fnew.is_finite() || fnew > 1e3 * (1.0 + f0.abs()) {
            termination = "diverged".into();
            f = fnew;
            break;
        }
        let done = (fnew - f).abs() <= 1e-6 * (1.0 + f.abs());
        f = fnew;
        if done {
            termination = "cost_change".into();
            break;
        }
    }
    Ok(PaperRun {
        cost: f,
        iterations,
        evaluations,
        step_size: alpha,
        probe_evaluations,
        guidance: p,
        termination,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::format::scenario::Actuator;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn directional_derivatives_equal_the_adjoint_gradient() {
        let s = Scenario {
            modes: 6,
            intervals: 8,
            actuators: vec![
                Actuator {
                    start: 0.3,
                    drift: 0.4,
                    position_weight: 0.3,
                    ..Actuator::default()
                },
                Actuator {
                    start: 0.7,
                    half_width: 0.08,
                    ..Actuator::default()
                },
            ],
            ..Scenario::default()
        };
        let mut obj = Objective::with_steps_per_interval(
            &s,
            Criterion::WorstCase,
            crate::sweep::plan::rk4_steps_per_interval(&s),
        )
        .unwrap();
        let p: Vec<f64> = (0..obj.dim()).map(|i| 0.3 * (i as f64).sin()).collect();
        let mut ga = vec![0.0; p.len()];
        obj.evaluate_with_gradient(&p, &mut ga).unwrap();
        let mut gp = vec![0.0; p.len()];
        paper_gradient(&s, &mut obj, &p, &mut gp).unwrap();
        let scale = ga.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (a, b) in ga.iter().zip(&gp) {
            assert!((a - b).abs() <= 1e-10 * scale, "{a} vs {b}");
        }
    }
}
