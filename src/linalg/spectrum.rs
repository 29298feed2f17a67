//! The worst-case functional of S_N(0): λ_max, its eigenvector and gap (paper, eq. 22), and a
//! smoothed maximum for where the top eigenvalues cross.
//!
//! The smoothed maximum is the log-sum-exp spectral function
//!
//! ```text
//! f_μ(S) = λ₁ + μ log Σ_i exp((λ_i − λ₁)/μ),   λ₁ ≤ f_μ ≤ λ₁ + μ log N,
//! ∂f_μ/∂S = Σ_i w_i v_i v_iᵀ,   w = softmax(λ/μ),
//! ```
//!
//! which is smooth even where λ₁ is repeated; μ = 0 gives λ_max and ∂λ_max/∂S = v₁v₁ᵀ.

use nalgebra::{DMatrix, SymmetricEigen};

use crate::error::{Error, Result};

/// Iteration cap of the symmetric eigen-solver.
pub const EIGEN_MAX_ITERATIONS: usize = 10_000;

/// Eigen-decomposition of a symmetric matrix, eigenvalues in decreasing order.
#[derive(Debug, Clone)]
pub struct Spectrum {
    /// Eigenvalues, largest first.
    pub values: Vec<f64>,
    /// Unit eigenvectors, `vectors[i]` for `values[i]`; the top one has a non-negative
    /// largest-magnitude entry so that the sign is reproducible.
    pub vectors: Vec<Vec<f64>>,
}

impl Spectrum {
    /// Decomposes the symmetric N×N row-major matrix `s`.
    pub fn new(s: &[f64], n: usize) -> Result<Spectrum> {
        if s.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "Riccati sweep",
                time: 0.0,
            });
        }
        let mat = DMatrix::from_row_slice(n, n, s);
        let eig = SymmetricEigen::try_new(mat, f64::EPSILON, EIGEN_MAX_ITERATIONS).ok_or(
            Error::EigenNotConverged {
                max_iterations: EIGEN_MAX_ITERATIONS,
            },
        )?;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
        let vectors = order
            .iter()
            .map(|&i| {
                let mut v: Vec<f64> = eig.eigenvectors.column(i).iter().copied().collect();
                let big = v
                    .iter()
                    .copied()
                    .fold(0.0f64, |acc, x| if x.abs() > acc.abs() { x } else { acc });
                if big < 0.0 {
                    v.iter_mut().for_each(|x| *x = -*x);
                }
                v
            })
            .collect();
        Ok(Spectrum { values, vectors })
    }

    /// λ_max.
    pub fn max(&self) -> f64 {
        self.values[0]
    }

    /// λ₁ − λ₂ (infinite when N = 1).
    pub fn gap(&self) -> f64 {
        if self.values.len() > 1 {
            self.values[0] - self.values[1]
        } else {
            f64::INFINITY
        }
    }

    /// f_μ(S) and its weights w_i (μ = 0: λ_max with w = e₁).
    pub fn smoothed_max(&self, mu: f64) -> (f64, Vec<f64>) {
        let top = self.values[0];
        if mu <= 0.0 {
            let mut w = vec![0.0; self.values.len()];
            w[0] = 1.0;
            return (top, w);
        }
        let e: Vec<f64> = self
            .values
            .iter()
            .map(|&l| ((l - top) / mu).exp())
            .collect();
        let sum: f64 = e.iter().sum();
        (top + mu * sum.ln(), e.iter().map(|v| v / sum).collect())
    }

    /// ∂f_μ/∂S = Σ_i w_i v_i v_iᵀ, written into `out` (row-major N×N), scaled by `scale`.
    pub fn gradient(&self, weights: &[f64], scale: f64, out: &mut [f64]) {
        let n = self.values.len();
        out.fill(0.0);
        for (w, v) in weights.iter().zip(&self.vectors) {
            if *w < 1e-300 {
                continue;
            }
            for a in 0..n {
                for c in 0..n {
                    out[a * n + c] += scale * w * v[a] * v[c];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn eigenvalues_come_sorted_with_the_gap() {
        let s = [2.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 5.0];
        let sp = Spectrum::new(&s, 3).unwrap();
        assert!((sp.values[0] - 5.0).abs() < 1e-14);
        assert!((sp.values[1] - 3.0).abs() < 1e-14);
        assert!((sp.gap() - 2.0).abs() < 1e-14);
        assert!((sp.vectors[0][2] - 1.0).abs() < 1e-14);
    }

    #[test]
    fn smoothed_max_bounds_lambda_max_and_converges_to_it() {
        let s = [1.0, 0.0, 0.0, 1.0];
        let sp = Spectrum::new(&s, 2).unwrap();
        let (f, w) = sp.smoothed_max(0.1);
        assert!((f - (1.0 + 0.1 * 2f64.ln())).abs() < 1e-14);
        assert!((w[0] - 0.5).abs() < 1e-14);
        assert_eq!(sp.smoothed_max(0.0).0, 1.0);
    }

    #[test]
    fn non_finite_matrix_is_an_error_not_a_hang() {
        assert!(Spectrum::new(&[f64::NAN, 0.0, 0.0, 1.0], 2).is_err());
    }
}
