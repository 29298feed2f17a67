//! The certificate of an AP solution: the top eigenspace of S_N(0), the multiplier Y and the
//! first-order optimality measure that fits a repeated λ_max.
//!
//! Where the r largest eigenvalues of S_N(0) coincide (to [`GAP_TOLERANCE`] relative),
//! λ_max is not differentiable; its subdifferential (Clarke, for the composite with the smooth
//! map p ↦ S_N(0; p)) is
//!
//! ```text
//! ∂f(p) = { ∇J_m(p) + a_IC² Σ_ab Y_ab ∇_p (u_aᵀ S_N(0) u_b) : Y ⪰ 0, tr Y = 1 },
//! ```
//!
//! U = [u_1 … u_r] an orthonormal basis of the top eigenspace. A point is first-order optimal
//! when 0 ∈ ∂f(p); the certificate's stationarity is the smallest subgradient norm
//! min_Y ‖∇J_m + a_IC² Σ Y_ab ∇(u_aᵀ S u_b)‖ over the spectraplex {Y ⪰ 0, tr Y = 1}, its
//! minimiser the dual matrix Y ([`super::spectraplex`], solved exactly on the face it lies on).
//! With r = 1 it is the gradient norm. Each ∇(u_aᵀ S u_b) is one reverse sweep of the same
//! forward sweep.
//!
//! Its scale, against which the certificate calls a point converged
//! ([`STATIONARITY_TOLERANCE`]): for r ≥ 2 the norm of the gradient taken with the first
//! eigenvector alone (Y = e₁e₁ᵀ, what a smooth method sees); for r = 1, where that is the
//! measure itself, the larger of the norms of its two parts, ∇J_m and a_IC² ∇λ_1, which
//! balance at an optimum. (At a saddle where both vanish, e.g. a start on a nodal line of the
//! worst-case mode, the relative measure is of order 1: stationary, but not called converged.)
//! The eigenvalues are `spread` = λ_1 − λ_r apart: the subgradient is one of the
//! ε-subdifferential with ε = a_IC²·spread.
//!
//! The worst-case z0 is then any unit vector of the eigenspace (times a_IC): the solution's
//! `worst_case_ic` is the eigen-solver's first one (largest-magnitude entry positive), and
//! P1 "at the worst case" uses exactly that vector, as [`Certificate::worst_case`] says.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::spectraplex::{self, pairs};
use super::GAP_TOLERANCE;
use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::linalg::spectrum::Spectrum;
use crate::objective::{Criterion, Objective};

/// The largest multiplicity examined (the eigenvalues beyond it are not counted).
pub const MAX_MULTIPLICITY: usize = 4;
/// The certificate calls a point converged when its stationarity is at most this times its
/// scale.
pub const STATIONARITY_TOLERANCE: f64 = 1e-6;

/// The certificate of optimality of an AP solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// r: the number of eigenvalues within [`GAP_TOLERANCE`]·λ_max of λ_max (at most
    /// [`MAX_MULTIPLICITY`]).
    pub multiplicity: usize,
    /// Those r eigenvalues, largest first.
    pub values: Vec<f64>,
    /// λ_1 − λ_r.
    pub spread: f64,
    /// The multiplier Y (r rows of r values; symmetric, positive semidefinite, trace 1) that
    /// gives the smallest subgradient.
    pub dual: Vec<Vec<f64>>,
    /// The smallest subgradient norm ‖∇J_m + a_IC² Σ Y_ab ∇(u_aᵀ S u_b)‖ (absolute, in cost
    /// per unit of guidance).
    #[serde(alias = "optimality")]
    pub stationarity: f64,
    /// Its scale (module documentation).
    pub scale: f64,
    /// stationarity / scale.
    pub relative: f64,
    /// Whether `relative` ≤ [`STATIONARITY_TOLERANCE`].
    pub converged: bool,
    /// The norm of the gradient taken with the first eigenvector alone (Y = e₁e₁ᵀ), which
    /// L-BFGS sees; far above `stationarity` at a crossing.
    pub gradient_norm_first_vector: f64,
    /// Which unit vector of the eigenspace `worst_case_ic` is.
    pub worst_case: String,
}

/// The measure alone: the dual Y, the stationarity, its scale and the first-vector gradient.
#[derive(Debug, Clone)]
pub struct Measure {
    /// Y.
    pub dual: DMatrix<f64>,
    /// The smallest subgradient norm.
    pub stationarity: f64,
    /// Its scale.
    pub scale: f64,
    /// stationarity / scale (0 when both vanish).
    pub relative: f64,
    /// ‖∇J_m + a_IC² ∇(u_1ᵀ S u_1)‖.
    pub first: f64,
}

/// The measure from ∇J_m (`mobility`) and a_IC² ∇(u_aᵀ S u_b) for the pairs a ≤ b of an r × r
/// cluster in [`pairs`] order (`pair_gradients`).
pub fn certify(mobility: &[f64], pair_gradients: &[Vec<f64>], r: usize) -> Measure {
    let mut vectors: Vec<&[f64]> = vec![mobility];
    vectors.extend(pair_gradients.iter().map(|v| v.as_slice()));
    let q = vectors.len();
    let gram = DMatrix::from_fn(q, q, |i, j| {
        vectors[i]
            .iter()
            .zip(vectors[j])
            .map(|(a, b)| a * b)
            .sum::<f64>()
    });
    let y = spectraplex::maximise(&gram, &DMatrix::zeros(r, r));
    let combine = |y: &DMatrix<f64>| -> f64 {
        let k = spectraplex::coefficients(y);
        let mut c = vec![0.0; mobility.len()];
        for (kj, v) in k.iter().zip(&vectors) {
            c.iter_mut()
                .zip(v.iter())
                .for_each(|(ci, vi)| *ci += kj * vi);
        }
        c.iter().map(|x| x * x).sum::<f64>().sqrt()
    };
    let stationarity = combine(&y);
    let mut e1 = DMatrix::zeros(r, r);
    e1[(0, 0)] = 1.0;
    let first = combine(&e1);
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let scale = if r >= 2 {
        first
    } else {
        norm(mobility).max(pair_gradients.first().map_or(0.0, |g| norm(g)))
    };
    let relative = if scale > 0.0 {
        stationarity / scale
    } else if stationarity == 0.0 {
        0.0
    } else {
        f64::INFINITY
    };
    Measure {
        dual: y,
        stationarity,
        scale,
        relative,
        first,
    }
}

/// The smallest ‖g0 + Σ_ab Y_ab h_ab‖ over Y ⪰ 0, tr Y = 1 (`h[a][b]` symmetric in a, b), and the
/// norm at Y = e₁e₁ᵀ.
pub fn min_subgradient(g0: &[f64], h: &[Vec<Vec<f64>>]) -> (f64, f64) {
    let r = h.len();
    let pg: Vec<Vec<f64>> = pairs(r).into_iter().map(|(a, b)| h[a][b].clone()).collect();
    let m = certify(g0, &pg, r);
    (m.stationarity.min(m.first), m.first)
}

/// The certificate of an AP solution at guidance `p` (`None` for P1).
pub fn report(s: &Scenario, objective: &mut Objective, p: &[f64]) -> Result<Option<Certificate>> {
    if *objective.criterion() != Criterion::WorstCase {
        return Ok(None);
    }
    let saved = objective.smoothing;
    objective.smoothing = 0.0;
    let result = report_at(s, objective, p);
    objective.smoothing = saved;
    result.map(Some)
}

fn report_at(s: &Scenario, objective: &mut Objective, p: &[f64]) -> Result<Certificate> {
    let (_, spec) = objective.evaluate_spectrum(p, true)?;
    Ok(certificate_after(s, objective, p, &spec))
}

/// The certificate at `p` right after `objective.evaluate_spectrum(p, true)` gave `spec` on
/// the exact λ_max (the reverse sweeps reuse that forward sweep).
pub fn certificate_after(
    s: &Scenario,
    objective: &mut Objective,
    p: &[f64],
    spec: &Spectrum,
) -> Certificate {
    let top = spec.max();
    let r = spec
        .values
        .iter()
        .take(MAX_MULTIPLICITY)
        .take_while(|&&v| top - v <= GAP_TOLERANCE * top.abs())
        .count()
        .max(1);
    let aic2 = s.ic_norm_squared;
    let mobility = objective.mobility_gradient(p);
    let pair_gradients: Vec<Vec<f64>> = pairs(r)
        .into_iter()
        .map(|(a, b)| {
            objective
                .bilinear_gradient(p, &spec.vectors[a], &spec.vectors[b])
                .into_iter()
                .map(|x| aic2 * x)
                .collect()
        })
        .collect();
    let m = certify(&mobility, &pair_gradients, r);
    Certificate {
        multiplicity: r,
        values: spec.values[..r].to_vec(),
        spread: spec.values[0] - spec.values[r - 1],
        dual: (0..r)
            .map(|a| (0..r).map(|b| m.dual[(a, b)]).collect())
            .collect(),
        stationarity: m.stationarity,
        scale: m.scale,
        relative: m.relative,
        converged: m.relative <= STATIONARITY_TOLERANCE,
        gradient_norm_first_vector: m.first,
        worst_case: format!(
            "a_IC times the eigen-solver's first unit eigenvector of the top eigenspace \
             (dimension {r}; largest-magnitude entry positive){}",
            if r > 1 {
                "; every unit vector of that eigenspace is a worst case"
            } else {
                ""
            }
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_smallest_subgradient_of_two_crossing_slopes_is_their_balance() {
        // f = max(g + e1, g − e1) in the direction that matters: the subgradients are
        // g0 + y11 (e1) + y22 (−e1) (+ off-diagonal terms that vanish here), so with
        // g0 = (0, 0.3) the minimum norm is 0.3 at y11 = y22 = 1/2, and 1.044 at Y = e1e1ᵀ.
        let g0 = vec![0.0, 0.3];
        let h = vec![
            vec![vec![1.0, 0.0], vec![0.0, 0.0]],
            vec![vec![0.0, 0.0], vec![-1.0, 0.0]],
        ];
        let (best, first) = min_subgradient(&g0, &h);
        assert!((best - 0.3).abs() < 1e-6, "{best}");
        assert!((first - (1.0f64 + 0.09).sqrt()).abs() < 1e-12);
    }

    /// Against an independent minimisation: for r = 2 the spectraplex is the disc
    /// Y = [[a, b], [b, 1 − a]], (a − ½)² + b² ≤ ¼, scanned on a grid of spacing 1/1000.
    /// The norm is convex in Y, so the scan's minimum is within (its Lipschitz constant)·δ of
    /// the true one, and the projected gradient may not end above it.
    #[test]
    fn the_smallest_subgradient_matches_a_scan_of_the_spectraplex() {
        let mut seed = 0x5eed_u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut interior = 0;
        for case in 0..6 {
            let dim = 5;
            let mut v = || (0..dim).map(|_| rand()).collect::<Vec<f64>>();
            let g0 = v();
            let (h00, h11, h01) = (v(), v(), v());
            let h = vec![
                vec![h00.clone(), h01.clone()],
                vec![h01.clone(), h11.clone()],
            ];
            let (best, first) = min_subgradient(&g0, &h);
            let norm_at = |a: f64, b: f64| -> f64 {
                (0..dim)
                    .map(|i| g0[i] + a * h00[i] + (1.0 - a) * h11[i] + 2.0 * b * h01[i])
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
            };
            let steps = 1000;
            let (mut scan, mut at) = (f64::INFINITY, (0.0, 0.0));
            for i in 0..=steps {
                let a = i as f64 / steps as f64;
                let r = (a * (1.0 - a)).max(0.0).sqrt();
                let nb = (r * steps as f64).ceil() as usize;
                for j in 0..=2 * nb {
                    let b = if nb == 0 {
                        0.0
                    } else {
                        r * (j as f64 / nb as f64 - 1.0)
                    };
                    let c = norm_at(a, b);
                    if c < scan {
                        (scan, at) = (c, (a, b));
                    }
                }
            }
            let lip: f64 = [&h00, &h11, &h01]
                .iter()
                .map(|x| x.iter().map(|v| v * v).sum::<f64>().sqrt())
                .sum::<f64>()
                * 2.0;
            assert!(
                best <= scan * (1.0 + 1e-9) && scan <= best + lip / steps as f64,
                "case {case}: projected gradient {best}, scan {scan} at {at:?}"
            );
            assert!((first - norm_at(1.0, 0.0)).abs() <= 1e-12 * first);
            if at.1.abs() > 1e-2 {
                interior += 1;
            }
        }
        // The cases exercise the off-diagonal entry (a minimiser with b ≠ 0).
        assert!(interior >= 2, "{interior} of 6 minimisers use Y₁₂");
    }
}
