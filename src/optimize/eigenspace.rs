//! The top eigenspace of S_N(0) at an AP solution, and the first-order optimality measure that
//! fits a repeated λ_max.
//!
//! Where the r largest eigenvalues of S_N(0) coincide (to [`GAP_TOLERANCE`] relative, the
//! threshold at which the runs switch to smoothing), λ_max is not differentiable; its
//! subdifferential (Clarke, for the composite with the smooth map p ↦ S_N(0; p)) is
//!
//! ```text
//! ∂f(p) = { ∇J_m(p) + a_IC² Σ_ab Y_ab ∇_p (u_aᵀ S_N(0) u_b) : Y ⪰ 0, tr Y = 1 },
//! ```
//!
//! U = [u_1 … u_r] an orthonormal basis of the top eigenspace. A point is first-order optimal
//! when 0 ∈ ∂f(p); the measure reported is the smallest subgradient norm
//! min_Y ‖∇J_m + a_IC² Σ Y_ab ∇(u_aᵀ S u_b)‖ over the spectraplex {Y ⪰ 0, tr Y = 1},
//! found by projected gradient on the r×r matrix Y (r ≤ [`MAX_MULTIPLICITY`]). With r = 1 it is
//! the gradient norm. Each ∇(u_aᵀ S u_b) is one reverse sweep of the same forward sweep.
//!
//! The worst-case z0 is then any unit vector of the eigenspace (times a_IC): the solution's
//! `worst_case_ic` is the eigen-solver's first one (largest-magnitude entry positive), and
//! P1 "at the worst case" uses exactly that vector, as [`TopEigenspace::worst_case`] says.

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use super::GAP_TOLERANCE;
use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::linalg::spectrum::Spectrum;
use crate::objective::{Criterion, Objective};

/// The largest multiplicity examined (the eigenvalues beyond it are not counted).
pub const MAX_MULTIPLICITY: usize = 4;
/// Projected-gradient iterations of the optimality measure.
const ITERATIONS: usize = 4000;

/// The top eigenspace of S_N(0) at a solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TopEigenspace {
    /// r: the number of eigenvalues within [`GAP_TOLERANCE`]·λ_max of λ_max (at most
    /// [`MAX_MULTIPLICITY`]).
    pub multiplicity: usize,
    /// Those r eigenvalues, largest first.
    pub values: Vec<f64>,
    /// The smallest subgradient norm over the top eigenspace (module documentation).
    pub optimality: f64,
    /// The norm of the gradient taken with the first eigenvector alone (Y = e₁e₁ᵀ), which
    /// L-BFGS sees; far above `optimality` at a crossing.
    pub gradient_norm_first_vector: f64,
    /// Which unit vector of the eigenspace `worst_case_ic` is.
    pub worst_case: String,
}

/// Projects the eigenvalues of a symmetric matrix onto the unit simplex (the projection onto
/// the spectraplex in the Frobenius norm).
fn project_spectraplex(y: &DMatrix<f64>) -> DMatrix<f64> {
    let eig = SymmetricEigen::new(y.clone());
    let mut v: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    let mut sorted = v.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let (mut acc, mut theta) = (0.0, 0.0);
    for (k, &x) in sorted.iter().enumerate() {
        acc += x;
        let t = (acc - 1.0) / (k + 1) as f64;
        if x - t > 0.0 {
            theta = t;
        }
    }
    for x in &mut v {
        *x = (*x - theta).max(0.0);
    }
    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(v));
    &eig.eigenvectors * d * eig.eigenvectors.transpose()
}

/// The smallest ‖g0 + Σ_ab Y_ab h_ab‖ over Y ⪰ 0, tr Y = 1 (`h[a][b]` symmetric in a, b), and the
/// norm at Y = e₁e₁ᵀ.
pub fn min_subgradient(g0: &[f64], h: &[Vec<Vec<f64>>]) -> (f64, f64) {
    let r = h.len();
    let combine = |y: &DMatrix<f64>| -> Vec<f64> {
        let mut c = g0.to_vec();
        for a in 0..r {
            for b in 0..r {
                for (ci, hi) in c.iter_mut().zip(&h[a][b]) {
                    *ci += y[(a, b)] * hi;
                }
            }
        }
        c
    };
    let norm = |c: &[f64]| c.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut y = DMatrix::zeros(r, r);
    y[(0, 0)] = 1.0;
    let first = norm(&combine(&y));
    let lip: f64 = 2.0
        * h.iter()
            .flatten()
            .map(|v| v.iter().map(|x| x * x).sum::<f64>())
            .sum::<f64>();
    if r == 1 || lip == 0.0 {
        return (first, first);
    }
    y = DMatrix::identity(r, r) / r as f64;
    let mut best = first;
    for _ in 0..ITERATIONS {
        let c = combine(&y);
        best = best.min(norm(&c));
        let grad = DMatrix::from_fn(r, r, |a, b| {
            2.0 * c.iter().zip(&h[a][b]).map(|(x, z)| x * z).sum::<f64>()
        });
        y = project_spectraplex(&(&y - grad / lip));
    }
    best = best.min(norm(&combine(&y)));
    (best, first)
}

/// The top eigenspace of an AP solution of a 2D or advection scenario at guidance `p` (`None`
/// for P1 and for the paper's 1D model).
pub fn report(s: &Scenario, objective: &mut Objective, p: &[f64]) -> Result<Option<TopEigenspace>> {
    if !s.is_extended() || *objective.criterion() != Criterion::WorstCase {
        return Ok(None);
    }
    let saved = objective.smoothing;
    objective.smoothing = 0.0;
    let result = report_at(s, objective, p);
    objective.smoothing = saved;
    result.map(Some)
}

#[allow(clippy::needless_range_loop)] // a, b index the r×r tables and the eigenvectors
fn report_at(s: &Scenario, objective: &mut Objective, p: &[f64]) -> Result<TopEigenspace> {
    objective.evaluate(p)?;
    let n = objective.n_modes();
    let spec = Spectrum::new(objective.s0(), n)?;
    let top = spec.max();
    let r = spec
        .values
        .iter()
        .take(MAX_MULTIPLICITY)
        .take_while(|&&v| top - v <= GAP_TOLERANCE * top.abs())
        .count()
        .max(1);
    let aic2 = s.ic_norm_squared;
    // L0 = 0 (the mobility gradient), then a_IC² sym(u_a u_bᵀ) for a ≤ b.
    let mut l0s = vec![vec![0.0; n * n]];
    let mut index = vec![vec![0usize; r]; r];
    for a in 0..r {
        for b in a..r {
            let (ua, ub) = (&spec.vectors[a], &spec.vectors[b]);
            let mut l = vec![0.0; n * n];
            for i in 0..n {
                for j in 0..n {
                    l[i * n + j] = 0.5 * aic2 * (ua[i] * ub[j] + ub[i] * ua[j]);
                }
            }
            index[a][b] = l0s.len();
            index[b][a] = l0s.len();
            l0s.push(l);
        }
    }
    let grads = objective.linear_gradients(p, &l0s)?;
    let g0 = &grads[0];
    let h: Vec<Vec<Vec<f64>>> = (0..r)
        .map(|a| {
            (0..r)
                .map(|b| {
                    grads[index[a][b]]
                        .iter()
                        .zip(g0)
                        .map(|(x, y)| x - y)
                        .collect()
                })
                .collect()
        })
        .collect();
    let (optimality, first) = min_subgradient(g0, &h);
    Ok(TopEigenspace {
        multiplicity: r,
        values: spec.values[..r].to_vec(),
        optimality,
        gradient_norm_first_vector: first,
        worst_case: format!(
            "a_IC times the eigen-solver's first unit eigenvector of the top eigenspace \
             (dimension {r}; largest-magnitude entry positive){}",
            if r > 1 {
                "; every unit vector of that eigenspace is a worst case"
            } else {
                ""
            }
        ),
    })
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
