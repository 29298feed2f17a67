//! Discrete adjoint (reverse sweep) of the Riccati sweep in [`crate::sweep::paper`].
//!
//! Given L₀ = ∂φ/∂S_0 for a terminal functional φ(S_0) (λ_max, its smoothing, or Z0ᵀS_0Z0),
//! this returns ∂φ/∂ξ_i at every node at which B(ξ) was evaluated: the exact derivative of
//! the computed S_0, not of the continuous equation (cf. paper, eqs. 19–21). The splitting
//! scheme's adjoint is in [`crate::sweep::paper::splitting`]; this module holds RK4's and the dispatch.
//!
//! With ⟨X, Y⟩ = tr(XᵀY), the RK4 stage map k = F(X, G), G = B R⁻¹ Bᵀ, has the adjoints
//!
//! ```text
//! F_X*(K̄) = A K̄ + K̄ A − K̄ X G − G X K̄           (for symmetric K̄)
//! F_G*(K̄) = −X K̄ X   ⇒   ∂/∂ξ_i = −(2/R_i) (X B'_i)ᵀ K̄ (X B_i) = −(2/R_i) Z_i·(K̄ Y_i)
//! ```
//!
//! (Z = X B', Y = X B, both on the tape), and one step is reversed as, with L = ∂φ/∂S_j:
//!
//! ```text
//! k̄4 = h/6 L               X̄4 = F_X4*(k̄4)
//! k̄3 = h/3 L + h X̄4        X̄3 = F_X3*(k̄3)
//! k̄2 = h/3 L + h/2 X̄3      X̄2 = F_X2*(k̄2)
//! k̄1 = h/6 L + h/2 X̄2      X̄1 = F_X1*(k̄1)
//! ∂φ/∂S_{j+1} = L + X̄4 + X̄3 + X̄2 + X̄1
//! ```
//!
//! Each stage is one pass over the rows: it forms X̄, adds it to ∂φ/∂S_{j+1}, forms the next
//! k̄ and, once its row is done, that row of the next W = k̄ Y.

use crate::linalg::packed;
use crate::linalg::vector::dot;
use crate::sweep::paper::{Scheme, Tape};
use crate::sweep::schedule::RICHARDSON_WEIGHTS;

/// Scratch buffers for the reverse sweep (allocated once, reused across evaluations).
#[derive(Debug, Clone)]
pub struct AdjointWork {
    l: Vec<f64>,
    l_next: Vec<f64>,
    kb: Vec<f64>,
    kb_next: Vec<f64>,
    w: Vec<f64>,
    w_next: Vec<f64>,
    row: Vec<f64>,
    /// The splitting's factored L₀ = Σ_k σ_k u_k u_kᵀ (`u[k·N..]`), and a copy that a
    /// reverse sweep runs on.
    u: Vec<f64>,
    u_run: Vec<f64>,
    sigma: Vec<f64>,
    sigma_run: Vec<f64>,
}

/// Eigenvalues of L₀ below this fraction of its largest in magnitude are dropped from its
/// factored form (their share of the gradient is at the rounding level).
const FACTOR_DROP: f64 = 1e-15;

/// Factors a symmetric row-major `l0` as Σ_k σ_k u_k u_kᵀ over its eigenpairs, dropping those
/// below [`FACTOR_DROP`]; `false` (and nothing written) if more than `max_rank` remain.
fn factor(n: usize, l0: &[f64], max_rank: usize, u: &mut Vec<f64>, sigma: &mut Vec<f64>) -> bool {
    let eig = nalgebra::SymmetricEigen::new(nalgebra::DMatrix::from_row_slice(n, n, l0));
    let top = eig.eigenvalues.iter().fold(0.0f64, |t, v| t.max(v.abs()));
    let keep: Vec<usize> = (0..n)
        .filter(|&k| eig.eigenvalues[k].abs() > FACTOR_DROP * top)
        .collect();
    if keep.len() > max_rank {
        return false;
    }
    u.clear();
    sigma.clear();
    for &k in &keep {
        u.extend(eig.eigenvectors.column(k).iter());
        sigma.push(eig.eigenvalues[k]);
    }
    true
}

impl AdjointWork {
    /// Buffers for N modes and m actuators.
    pub fn new(n: usize, m: usize) -> Self {
        // RK4 uses whole rows (N²), the splitting the first N(N+1)/2 entries.
        let np = n * n;
        AdjointWork {
            l: vec![0.0; np],
            l_next: vec![0.0; np],
            kb: vec![0.0; np],
            kb_next: vec![0.0; np],
            w: vec![0.0; n * m],
            w_next: vec![0.0; n * m],
            row: vec![0.0; n],
            u: Vec::with_capacity(n * n),
            u_run: Vec::with_capacity(n * n),
            sigma: Vec::with_capacity(n),
            sigma_run: Vec::with_capacity(n),
        }
    }
}

/// How a stage pass forms the next k̄ from L (the step's ∂φ/∂S_j), X̄ and the running
/// ∂φ/∂S_{j+1}: k̄' = α L + β X̄ + γ L'.
struct NextBar {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

impl Tape {
    /// Reverse sweep: from `l0` = ∂φ/∂S_0 (symmetric, row-major), writes ∂φ/∂ξ at node j,
    /// actuator i into `g_nodes[j·m + i]` (overwriting it). The tape must have been swept
    /// after [`Tape::set_positions`] with `derivative = true`.
    pub fn reverse(&mut self, l0: &[f64], work: &mut AdjointWork, g_nodes: &mut [f64]) {
        g_nodes.fill(0.0);
        match self.scheme() {
            Scheme::Rk4 => {
                work.l.copy_from_slice(l0);
                self.reverse_rk4(work, g_nodes)
            }
            Scheme::Splitting => {
                let n = self.n;
                let np = packed::len(n);
                let (b, db) = (&self.b[..], &self.db[..]);
                // A factored reverse costs O(N m (m + r)) a step against O(N² m): it wins
                // while the rank r is below about N/2 (λ_max: r = 1; P1: r = 1).
                if factor(n, l0, n / 2, &mut work.u, &mut work.sigma) {
                    for (sweep, weight) in RICHARDSON_WEIGHTS.into_iter().enumerate() {
                        work.u_run.clone_from(&work.u);
                        work.sigma_run.clear();
                        work.sigma_run.extend(work.sigma.iter().map(|s| weight * s));
                        self.strang[sweep].reverse_factored(
                            n,
                            b,
                            db,
                            &mut work.u_run,
                            &work.sigma_run,
                            g_nodes,
                        );
                    }
                    return;
                }
                packed::pack(n, l0, &mut work.l);
                // S_0 = (4 S_h − S_2h)/3
                for (sweep, weight) in RICHARDSON_WEIGHTS.into_iter().enumerate() {
                    for (o, &v) in work.kb[..np].iter_mut().zip(&work.l[..np]) {
                        *o = weight * v;
                    }
                    self.strang[sweep].reverse(n, b, db, &work.kb[..np], g_nodes);
                }
            }
        }
    }

    fn reverse_rk4(&self, work: &mut AdjointWork, g_nodes: &mut [f64]) {
        let (n, m, h) = (self.n, self.m, self.h);
        let nm = n * m;
        let AdjointWork {
            l,
            l_next,
            kb,
            kb_next,
            w,
            w_next,
            row,
            ..
        } = work;
        let steps = self.steps;
        // k̄4 and W4 of step 0.
        for (k, &v) in kb.iter_mut().zip(l.iter()) {
            *k = h / 6.0 * v;
        }
        for i in 0..m {
            let y4 = &self.y[3 * nm + i * n..3 * nm + (i + 1) * n];
            for a in 0..n {
                w[i * n + a] = dot(&kb[a * n..(a + 1) * n], y4);
            }
        }
        for j in 0..steps {
            let ys = &self.y[4 * j * nm..4 * (j + 1) * nm];
            let zs = &self.z[4 * j * nm..4 * (j + 1) * nm];
            let stage = |st: usize| (&ys[st * nm..(st + 1) * nm], &zs[st * nm..(st + 1) * nm]);
            // (stage, node, next stage's Y, how k̄' is formed)
            let y_after = if j + 1 < steps {
                Some(&self.y[(4 * (j + 1) + 3) * nm..(4 * (j + 1) + 4) * nm])
            } else {
                None
            };
            let plan: [(usize, usize, Option<&[f64]>, NextBar); 4] = [
                (
                    3,
                    2 * j,
                    Some(stage(2).0),
                    NextBar {
                        alpha: h / 3.0,
                        beta: h,
                        gamma: 0.0,
                    },
                ),
                (
                    2,
                    2 * j + 1,
                    Some(stage(1).0),
                    NextBar {
                        alpha: h / 3.0,
                        beta: 0.5 * h,
                        gamma: 0.0,
                    },
                ),
                (
                    1,
                    2 * j + 1,
                    Some(stage(0).0),
                    NextBar {
                        alpha: h / 6.0,
                        beta: 0.5 * h,
                        gamma: 0.0,
                    },
                ),
                (
                    0,
                    2 * j + 2,
                    y_after,
                    NextBar {
                        alpha: 0.0,
                        beta: 0.0,
                        gamma: h / 6.0,
                    },
                ),
            ];
            for (idx, (st, node, y_next, next)) in plan.into_iter().enumerate() {
                let (_, z) = stage(st);
                self.stage_adjoint(
                    node,
                    z,
                    kb,
                    w,
                    l,
                    l_next,
                    idx == 0,
                    &next,
                    y_next,
                    kb_next,
                    w_next,
                    row,
                    g_nodes,
                );
                std::mem::swap(kb, kb_next);
                std::mem::swap(w, w_next);
            }
            std::mem::swap(l, l_next);
        }
    }

    /// One stage in one pass: with W = k̄ Y (given),
    ///
    /// ```text
    /// X̄_ac = (λ_a + λ_c) k̄_ac − Σ_i (W_ai B_ci + B_ai W_ci)/R_i
    /// L'   = L + X̄ (first stage of the step) or L' += X̄
    /// k̄'   = α L + β X̄ + γ L',   W' = k̄' Y'   (W' skipped without Y')
    /// ∂φ/∂ξ_i at the node −= (2/R_i) Z_i·W_i
    /// ```
    #[allow(clippy::too_many_arguments)]
    fn stage_adjoint(
        &self,
        node: usize,
        z: &[f64],
        kb: &[f64],
        w: &[f64],
        l: &[f64],
        l_next: &mut [f64],
        first: bool,
        next: &NextBar,
        y_next: Option<&[f64]>,
        kb_next: &mut [f64],
        w_next: &mut [f64],
        row: &mut [f64],
        g_nodes: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let nm = n * m;
        let b = &self.b[node * nm..(node + 1) * nm];
        for i in 0..m {
            let zi = &z[i * n..(i + 1) * n];
            g_nodes[node * m + i] -= 2.0 * self.rinv[i] * dot(zi, &w[i * n..(i + 1) * n]);
        }
        for a in 0..n {
            let o = a * n;
            let xb = &mut row[..n];
            let la = self.lam[a];
            for ((x, &k), &lc) in xb.iter_mut().zip(&kb[o..o + n]).zip(&self.lam) {
                *x = (la + lc) * k;
            }
            for i in 0..m {
                let r = self.rinv[i];
                let (wa, ba) = (w[i * n + a] * r, b[i * n + a] * r);
                let (bi, wi) = (&b[i * n..(i + 1) * n], &w[i * n..(i + 1) * n]);
                for ((x, &bc), &wc) in xb.iter_mut().zip(bi).zip(wi) {
                    *x -= wa * bc + ba * wc;
                }
            }
            let lr = &l[o..o + n];
            let lnr = &mut l_next[o..o + n];
            if first {
                for ((ln, &lv), &x) in lnr.iter_mut().zip(lr).zip(xb.iter()) {
                    *ln = lv + x;
                }
            } else {
                for (ln, &x) in lnr.iter_mut().zip(xb.iter()) {
                    *ln += x;
                }
            }
            let kr = &mut kb_next[o..o + n];
            if next.gamma != 0.0 {
                for (k, &ln) in kr.iter_mut().zip(lnr.iter()) {
                    *k = next.gamma * ln;
                }
            } else {
                for ((k, &lv), &x) in kr.iter_mut().zip(lr).zip(xb.iter()) {
                    *k = next.alpha * lv + next.beta * x;
                }
            }
            if let Some(yn) = y_next {
                for i in 0..m {
                    w_next[i * n + a] = dot(kr, &yn[i * n..(i + 1) * n]);
                }
            }
        }
    }
}
