//! The eigenbasis of A_N with advection: the fast path of [`crate::sweep::dense`] for v ≠ 0.
//!
//! With A_N V = V Λ (Λ diagonal, real) the Riccati equation for S̃ = Vᵀ S V reads
//!
//! ```text
//! −dS̃/dt = Λ S̃ + S̃ Λ + Q̃ − S̃ B̃ R⁻¹ B̃ᵀ S̃,   S̃(t_f) = Q̃_f,
//! Q̃ = q VᵀV,  Q̃_f = q_f VᵀV,  B̃ = V⁻¹ B,   S = V⁻ᵀ S̃ V⁻¹,
//! ```
//!
//! so its linear part costs O(N²) per RK4 stage instead of O(N³) (1D) or O(N^2.5) (2D, the
//! Kronecker path), and RK4 is invariant under the change of variables: in exact arithmetic
//! the sweep in the eigenbasis gives the very S_j of the sweep in the sine basis. In floating
//! point the difference grows with the condition number of V, so the basis is used only where
//! every eigenvalue is real and cond(V) ≤ [`MAX_CONDITION`]; elsewhere (strong advection: the
//! sine-Galerkin A_N then has complex pairs) [`crate::sweep::dense`] keeps its sine-basis kernels.
//!
//! 1D: A_N = D − vC is an n×n real matrix; its eigenvectors come from the real Schur form
//! A = U T Uᵀ (T upper triangular when the eigenvalues are real) by back substitution,
//! V = U V_T, each column of unit length. 2D: A_N = A_x ⊗ I + I ⊗ A_y, so V = V_x ⊗ V_y,
//! V⁻¹ = V_x⁻¹ ⊗ V_y⁻¹ and λ_(j,k) = λ_x,j + λ_y,k (index j·n + k, as in the design note), and
//! cond(V) = cond(V_x)·cond(V_y).

use nalgebra::DMatrix;

use crate::format::scenario::Scenario;
use crate::model::galerkin;

/// Largest condition number ‖V‖₂‖V⁻¹‖₂ for which the eigenbasis is used (the rounding of a
/// sweep there stays within about 1e-12 relative of the sine-basis sweep; tests/two_d.rs
/// holds the eigenbasis path to the dense reference at 1e-10).
pub const MAX_CONDITION: f64 = 1e3;

/// Relative size of an imaginary part, or of a gap between two eigenvalues, below which the
/// Schur form is taken as real and distinct.
const REAL_TOLERANCE: f64 = 1e-12;

/// A_N = V Λ V⁻¹: Λ, V and V⁻¹ (N×N row-major) and cond₂(V).
#[derive(Debug, Clone)]
pub struct Basis {
    /// The eigenvalues λ (all real, negative).
    pub lam: Vec<f64>,
    /// The eigenvectors, column by column (row-major N×N).
    pub v: Vec<f64>,
    /// V⁻¹ (row-major N×N).
    pub vinv: Vec<f64>,
    /// cond₂(V).
    pub condition: f64,
}

impl Basis {
    /// The eigenbasis of the scenario's A_N, or `None` where it is not used: no advection
    /// (A_N is already diagonal), a complex eigenvalue, two eigenvalues that coincide, or
    /// cond(V) > [`MAX_CONDITION`].
    pub fn for_scenario(s: &Scenario) -> Option<Basis> {
        if s.advection == 0.0 && (s.dimension == 1 || s.advection_y == 0.0) {
            return None;
        }
        let n = s.modes;
        let x = basis_1d(n, s.diffusivity, s.advection)?;
        let b = if s.dimension == 1 {
            x
        } else {
            let y = basis_1d(n, s.diffusivity, s.advection_y)?;
            Basis {
                lam: (0..n * n).map(|r| x.lam[r / n] + y.lam[r % n]).collect(),
                v: kron(n, &x.v, &y.v),
                vinv: kron(n, &x.vinv, &y.vinv),
                condition: x.condition * y.condition,
            }
        };
        (b.condition <= MAX_CONDITION).then_some(b)
    }

    /// N.
    pub fn size(&self) -> usize {
        self.lam.len()
    }

    /// q·VᵀV (the state weight q·I in the eigenbasis), row-major.
    pub fn gram(&self, q: f64) -> Vec<f64> {
        let n = self.size();
        let mut g = vec![0.0; n * n];
        for a in 0..n {
            for c in a..n {
                let dot: f64 = (0..n).map(|r| self.v[r * n + a] * self.v[r * n + c]).sum();
                g[a * n + c] = q * dot;
                g[c * n + a] = q * dot;
            }
        }
        g
    }

    /// out = V⁻¹ x for a column x of length N.
    pub fn to_basis(&self, x: &[f64], out: &mut [f64]) {
        let n = self.size();
        for (o, row) in out.iter_mut().zip(self.vinv.chunks_exact(n)) {
            *o = crate::linalg::vector::dot(row, x);
        }
    }

    /// V⁻ᵀ X̃ V⁻¹ for a symmetric X̃ (S back in the sine basis), row-major.
    pub fn from_basis(&self, xt: &[f64], out: &mut [f64]) {
        let n = self.size();
        let vi = DMatrix::from_row_slice(n, n, &self.vinv);
        let x = DMatrix::from_row_slice(n, n, xt);
        let r = vi.transpose() * x * &vi;
        copy_row_major(&r, out);
    }

    /// V⁻¹ L V⁻ᵀ for a symmetric L (a derivative with respect to S, taken to S̃).
    pub fn seed_to_basis(&self, l: &[f64], out: &mut [f64]) {
        let n = self.size();
        let vi = DMatrix::from_row_slice(n, n, &self.vinv);
        let x = DMatrix::from_row_slice(n, n, l);
        let r = &vi * x * vi.transpose();
        copy_row_major(&r, out);
    }
}

fn copy_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for r in 0..n {
        for c in 0..n {
            // symmetric in exact arithmetic: keep it symmetric to the last bit
            out[r * n + c] = 0.5 * (m[(r, c)] + m[(c, r)]);
        }
    }
}

/// A ⊗ B for n×n A, B (index (j, k) ↦ j·n + k), row-major n²×n².
fn kron(n: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
    let nn = n * n;
    let mut out = vec![0.0; nn * nn];
    for j in 0..n {
        for k in 0..n {
            let row = j * n + k;
            for l in 0..n {
                let ajl = a[j * n + l];
                for p in 0..n {
                    out[row * nn + l * n + p] = ajl * b[k * n + p];
                }
            }
        }
    }
    out
}

/// The eigenbasis of the 1D A_N = D − vC on n modes, if its eigenvalues are real and distinct.
fn basis_1d(n: usize, diffusivity: f64, v: f64) -> Option<Basis> {
    let a = DMatrix::from_row_slice(n, n, &galerkin::system_matrix_1d(n, diffusivity, v));
    let scale = a.norm().max(f64::MIN_POSITIVE);
    let (u, t) = a.schur().unpack();
    // Real Schur form: T is upper triangular exactly when no 2×2 block (complex pair) is left.
    for k in 0..n.saturating_sub(1) {
        if t[(k + 1, k)].abs() > REAL_TOLERANCE * scale {
            return None;
        }
    }
    // Eigenvectors of T by back substitution: (T − t_kk I) x = 0 with x_k = 1, x_i = 0 for i > k.
    let mut vt = DMatrix::<f64>::zeros(n, n);
    for k in 0..n {
        vt[(k, k)] = 1.0;
        for i in (0..k).rev() {
            let gap = t[(i, i)] - t[(k, k)];
            if gap.abs() <= REAL_TOLERANCE * scale {
                return None;
            }
            let s: f64 = (i + 1..=k).map(|j| t[(i, j)] * vt[(j, k)]).sum();
            vt[(i, k)] = -s / gap;
        }
    }
    let mut vm = u * vt;
    for mut col in vm.column_iter_mut() {
        let norm = col.norm();
        col /= norm;
    }
    let vinv = vm.clone().try_inverse()?;
    let condition = vm.clone().singular_values().max() * vinv.clone().singular_values().max();
    if !condition.is_finite() {
        return None;
    }
    let row_major = |m: &DMatrix<f64>| -> Vec<f64> {
        let mut out = vec![0.0; n * n];
        for r in 0..n {
            for c in 0..n {
                out[r * n + c] = m[(r, c)];
            }
        }
        out
    };
    Some(Basis {
        lam: (0..n).map(|k| t[(k, k)]).collect(),
        v: row_major(&vm),
        vinv: row_major(&vinv),
        condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn scenario(json: &str) -> Scenario {
        Scenario::from_json(json).unwrap()
    }

    #[test]
    fn the_basis_diagonalises_a_n_in_1d_and_2d() {
        for json in [
            r#"{"modes": 10, "diffusivity": 0.1, "advection": 0.4}"#,
            r#"{"dimension": 2, "modes": 5, "diffusivity": 0.1, "advection": [0.3, -0.2]}"#,
        ] {
            let s = scenario(json);
            let b = Basis::for_scenario(&s).expect("mild flow: real and well conditioned");
            let n = b.size();
            assert_eq!(n, s.n_modes());
            let a = DMatrix::from_row_slice(n, n, &galerkin::system_matrix(&s));
            let v = DMatrix::from_row_slice(n, n, &b.v);
            let vinv = DMatrix::from_row_slice(n, n, &b.vinv);
            let lam = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(b.lam.clone()));
            let residual = (&a * &v - &v * lam).norm() / a.norm();
            assert!(residual < 1e-13, "{json}: ‖AV − VΛ‖/‖A‖ = {residual:e}");
            let ident = (&vinv * &v - DMatrix::identity(n, n)).norm();
            assert!(ident < 1e-12, "{json}: ‖V⁻¹V − I‖ = {ident:e}");
            assert!(b.lam.iter().all(|&l| l < 0.0));
            assert!(b.condition >= 1.0 && b.condition <= MAX_CONDITION);
        }
    }

    #[test]
    fn no_basis_without_flow_nor_where_the_eigenvalues_are_complex() {
        assert!(Basis::for_scenario(&scenario("{}")).is_none());
        assert!(Basis::for_scenario(&scenario(r#"{"dimension": 2, "modes": 4}"#)).is_none());
        // Strong flow: the sine-Galerkin A_N has complex pairs.
        // The default diffusivity 0.01 with v = 0.3 (Péclet number 30; the 2D preset's flow):
        // the sine-Galerkin A_N has complex pairs.
        let strong = scenario(r#"{"modes": 8, "advection": 0.3}"#);
        let a = DMatrix::from_row_slice(8, 8, &galerkin::system_matrix(&strong));
        assert!(a.complex_eigenvalues().iter().any(|z| z.im.abs() > 0.1));
        assert!(Basis::for_scenario(&strong).is_none());
    }

    #[test]
    fn back_and_forth_is_the_identity_on_symmetric_matrices() {
        let b = Basis::for_scenario(&scenario(
            r#"{"modes": 6, "diffusivity": 0.1, "advection": 0.5}"#,
        ))
        .unwrap();
        let n = b.size();
        let x: Vec<f64> = (0..n * n)
            .map(|r| {
                let (i, j) = (r / n, r % n);
                1.0 / (1.0 + i as f64 + j as f64)
            })
            .collect();
        // S̃ = Vᵀ S V, then V⁻ᵀ S̃ V⁻¹ = S.
        let v = DMatrix::from_row_slice(n, n, &b.v);
        let st = v.transpose() * DMatrix::from_row_slice(n, n, &x) * &v;
        let mut st_rm = vec![0.0; n * n];
        copy_row_major(&st, &mut st_rm);
        let mut back = vec![0.0; n * n];
        b.from_basis(&st_rm, &mut back);
        for (p, q) in back.iter().zip(&x) {
            assert!((p - q).abs() < 1e-13, "{p} vs {q}");
        }
    }
}
