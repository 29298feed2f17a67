//! The linear operators of the dense sweeps, X ↦ X F for an N×N matrix X (row-major) and
//! F one of: diagonal, dense, a Kronecker sum F_x ⊗ I + I ⊗ F_y or a Kronecker product
//! F_x ⊗ F_y of n×n factors (the square's A_N = A_x ⊗ I + I ⊗ A_y and its exponential
//! exp(A_N t) = exp(A_x t) ⊗ exp(A_y t)). RK4 applies A_N ([`crate::sweep::dense`]), the
//! splitting E = exp(A_N h/2) ([`crate::sweep::dense::splitting`]).

use crate::format::scenario::Scenario;
use crate::linalg::vector::{axpy, dot4, fixed_size};
use crate::model::galerkin;

/// The n×n factors of a Kronecker operator and their transposes.
#[derive(Debug, Clone)]
pub(crate) struct Factors {
    n: usize,
    fx: Vec<f64>,
    fy: Vec<f64>,
    fxt: Vec<f64>,
    fyt: Vec<f64>,
}

impl Factors {
    fn new(n: usize, fx: Vec<f64>, fy: Vec<f64>) -> Factors {
        Factors {
            n,
            fxt: transpose(n, &fx),
            fyt: transpose(n, &fy),
            fx,
            fy,
        }
    }
}

/// A linear operator F, applied as X ↦ X F (or X Fᵀ).
#[derive(Debug, Clone)]
pub(crate) enum Operator {
    /// F diagonal: its entries.
    Diagonal(Vec<f64>),
    /// F dense (N×N) and Fᵀ.
    Dense { f: Vec<f64>, ft: Vec<f64> },
    /// F = F_x ⊗ I + I ⊗ F_y.
    KronSum(Factors),
    /// F = F_x ⊗ F_y.
    KronProduct(Factors),
}

/// The transpose of an n×n row-major matrix.
pub(crate) fn transpose(n: usize, a: &[f64]) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            t[c * n + r] = a[r * n + c];
        }
    }
    t
}

/// Whether `s` has no flow (A_N is then diagonal in the sine basis).
pub(crate) fn is_still(s: &Scenario) -> bool {
    s.advection == 0.0 && (s.dimension == 1 || s.advection_y == 0.0)
}

/// The diagonal of A_N without flow: −aπ²j² in 1D, −aπ²(j² + k²) on the square (index
/// (j − 1)·n + (k − 1)).
pub(crate) fn still_generator(s: &Scenario) -> Vec<f64> {
    let n = s.modes;
    let l = galerkin::eigenvalues(n, s.diffusivity);
    if s.dimension == 1 {
        l
    } else {
        (0..n * n).map(|r| l[r / n] + l[r % n]).collect()
    }
}

impl Operator {
    /// F dense, from its N×N row-major matrix.
    pub(crate) fn dense(f: Vec<f64>) -> Operator {
        let n = (f.len() as f64).sqrt().round() as usize;
        Operator::Dense {
            ft: transpose(n, &f),
            f,
        }
    }

    /// F = F_x ⊗ I + I ⊗ F_y from its n×n factors.
    pub(crate) fn kron_sum(n: usize, fx: Vec<f64>, fy: Vec<f64>) -> Operator {
        Operator::KronSum(Factors::new(n, fx, fy))
    }

    /// F = F_x ⊗ F_y from its n×n factors.
    pub(crate) fn kron_product(n: usize, fx: Vec<f64>, fy: Vec<f64>) -> Operator {
        Operator::KronProduct(Factors::new(n, fx, fy))
    }

    /// F² (F = exp(A_N t) gives exp(A_N 2t)); (F_x ⊗ F_y)² = F_x² ⊗ F_y². A Kronecker sum's
    /// square is no Kronecker operator, and is not asked for.
    pub(crate) fn squared(&self) -> Operator {
        let square = |f: &[f64]| {
            let n = (f.len() as f64).sqrt().round() as usize;
            let m = nalgebra::DMatrix::from_row_slice(n, n, f);
            let m2 = &m * &m;
            (0..n * n).map(|i| m2[(i / n, i % n)]).collect::<Vec<f64>>()
        };
        match self {
            Operator::Diagonal(f) => Operator::Diagonal(f.iter().map(|v| v * v).collect()),
            Operator::Dense { f, .. } => Operator::dense(square(f)),
            Operator::KronProduct(k) => Operator::kron_product(k.n, square(&k.fx), square(&k.fy)),
            Operator::KronSum(_) => unreachable!("the square of a Kronecker sum is not asked for"),
        }
    }

    /// out = X F (or X Fᵀ when `transposed`), X N×N row-major (N = `nn`).
    pub(crate) fn right_mul(&self, x: &[f64], nn: usize, transposed: bool, out: &mut [f64]) {
        match self {
            Operator::Diagonal(l) => {
                for (orow, xrow) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
                    for ((o, &xv), &lv) in orow.iter_mut().zip(xrow).zip(l) {
                        *o = xv * lv;
                    }
                }
            }
            Operator::Dense { f, ft } => {
                // (X F)_rc = X_r· · F_·c = X_r· · (Fᵀ)_c·
                let rows = if transposed { f } else { ft };
                for (orow, xrow) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
                    for (o, frow) in orow.iter_mut().zip(rows.chunks_exact(nn)) {
                        *o = dot4(xrow, frow);
                    }
                }
            }
            Operator::KronSum(k) => {
                // Row r of X as an n×n matrix X_r: (X (F_x ⊗ I + I ⊗ F_y))_r = F_xᵀ X_r + X_r F_y.
                let n = k.n;
                let (fx, fy) = if transposed {
                    (&k.fxt, &k.fyt)
                } else {
                    (&k.fx, &k.fy)
                };
                fixed_size!(n, kron_sum_rows(x, fx, fy, out));
                for (o, xr) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
                    o.fill(0.0);
                    for j in 0..n {
                        let xj = &xr[j * n..(j + 1) * n];
                        for l in 0..n {
                            let a = fx[j * n + l];
                            if a != 0.0 {
                                for (ov, &xv) in o[l * n..(l + 1) * n].iter_mut().zip(xj) {
                                    *ov += a * xv;
                                }
                            }
                        }
                    }
                    for l in 0..n {
                        for k in 0..n {
                            let xv = xr[l * n + k];
                            let orow = &mut o[l * n..(l + 1) * n];
                            for (ov, &fv) in orow.iter_mut().zip(&fy[k * n..(k + 1) * n]) {
                                *ov += xv * fv;
                            }
                        }
                    }
                }
            }
            Operator::KronProduct(k) => {
                // Row r as an n×n matrix X_r: (X (F_x ⊗ F_y))_r = F_xᵀ X_r F_y.
                let n = k.n;
                let (fx, fy) = if transposed {
                    (&k.fxt, &k.fyt)
                } else {
                    (&k.fx, &k.fy)
                };
                fixed_size!(n, kron_product_rows(x, fx, fy, out));
                let mut tmp = vec![0.0; n * n];
                for (o, xr) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
                    // tmp = X_r E_y
                    for l in 0..n {
                        let trow = &mut tmp[l * n..(l + 1) * n];
                        trow.fill(0.0);
                        for k in 0..n {
                            let xv = xr[l * n + k];
                            for (t, &f) in trow.iter_mut().zip(&fy[k * n..(k + 1) * n]) {
                                *t += xv * f;
                            }
                        }
                    }
                    // o = E_xᵀ tmp: o[l][q] = Σ_j E_x[j][l] tmp[j][q]
                    o.fill(0.0);
                    for j in 0..n {
                        for l in 0..n {
                            let a = fx[j * n + l];
                            if a != 0.0 {
                                for (ov, &tv) in o[l * n..(l + 1) * n]
                                    .iter_mut()
                                    .zip(&tmp[j * n..(j + 1) * n])
                                {
                                    *ov += a * tv;
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// out = Fᵀ X F + W (the splitting's linear flow, F = E) from symmetric X; `tmp` N×N scratch.
    pub(crate) fn flow(&self, w: &[f64], x: &[f64], nn: usize, tmp: &mut [f64], out: &mut [f64]) {
        self.conjugate(x, nn, false, tmp, out);
        for (o, wv) in out.iter_mut().zip(w) {
            *o += wv;
        }
    }

    /// out = Fᵀ X F (or F X Fᵀ when `adjoint`) for symmetric X; `tmp` N×N scratch.
    pub(crate) fn conjugate(
        &self,
        x: &[f64],
        nn: usize,
        adjoint: bool,
        tmp: &mut [f64],
        out: &mut [f64],
    ) {
        // X F, then (X F)ᵀ F = Fᵀ X F; adjoint: X Fᵀ, then (X Fᵀ)ᵀ Fᵀ = F X Fᵀ.
        self.right_mul(x, nn, adjoint, tmp);
        for r in 0..nn {
            for c in r + 1..nn {
                tmp.swap(r * nn + c, c * nn + r);
            }
        }
        self.right_mul(tmp, nn, adjoint, out);
    }
}

/// `out` = A_xᵀ X_r + X_r A_y for each row r of `x` (X_r its n×n matrix, row-major): the
/// Kronecker kernel of [`Operator::right_mul`] with n fixed at compile time, so that each output
/// row is summed in registers (n ≤ [`crate::format::scenario::MAX_MODES_2D`]). The sums run in the
/// same order as the general loop's, so the results are the same.
fn kron_sum_rows<const N: usize>(x: &[f64], fx: &[f64], fy: &[f64], out: &mut [f64]) {
    let nn = N * N;
    for (o, xr) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
        for (l, orow) in o.chunks_exact_mut(N).enumerate() {
            let mut acc = [0.0f64; N];
            for (j, xj) in xr.chunks_exact(N).enumerate() {
                axpy(&mut acc, fx[j * N + l], xj);
            }
            for (k, fr) in fy.chunks_exact(N).enumerate() {
                axpy(&mut acc, xr[l * N + k], fr);
            }
            orow.copy_from_slice(&acc);
        }
    }
}

/// `out` = F_xᵀ X_r F_y for each row r of `x` (X_r its n×n matrix, row-major): the Kronecker
/// kernel of [`Operator::right_mul`] with n fixed at compile time, so that each output row is summed
/// in registers (n ≤ [`crate::format::scenario::MAX_MODES_2D`]). The sums run in the same order as the
/// general loop's, so the results are the same.
fn kron_product_rows<const N: usize>(x: &[f64], fx: &[f64], fy: &[f64], out: &mut [f64]) {
    let nn = N * N;
    let mut t = [[0.0f64; N]; N];
    for (o, xr) in out.chunks_exact_mut(nn).zip(x.chunks_exact(nn)) {
        // t = X_r E_y
        for (tl, xl) in t.iter_mut().zip(xr.chunks_exact(N)) {
            let mut acc = [0.0f64; N];
            for (&xv, fr) in xl.iter().zip(fy.chunks_exact(N)) {
                axpy(&mut acc, xv, fr);
            }
            *tl = acc;
        }
        // o = E_xᵀ t: o[l][q] = Σ_j E_x[j][l] t[j][q]
        for (l, orow) in o.chunks_exact_mut(N).enumerate() {
            let mut acc = [0.0f64; N];
            for (j, tj) in t.iter().enumerate() {
                axpy(&mut acc, fx[j * N + l], tj);
            }
            orow.copy_from_slice(&acc);
        }
    }
}
