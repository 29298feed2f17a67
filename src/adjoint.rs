//! Discrete adjoint (reverse sweep) of the RK4 Riccati sweep in [`crate::riccati`].
//!
//! Given L₀ = ∂φ/∂S_0 for a terminal functional φ(S_0) (λ_max, its smoothing, or Z0ᵀS_0Z0),
//! this returns ∂φ/∂ξ_i at every node at which B(ξ) was evaluated: the exact derivative of
//! the computed S_0, not of the continuous equation (cf. paper, eqs. 19–21).
//!
//! With ⟨X, Y⟩ = tr(XᵀY), the RK4 stage map k = F(X, G), G = B R⁻¹ Bᵀ, has the adjoints
//!
//! ```text
//! F_X*(K̄) = A K̄ + K̄ A − K̄ X G − G X K̄           (for symmetric K̄)
//! F_G*(K̄) = −X K̄ X   ⇒   ∂/∂ξ_i = −(2/R_i) (X B'_i)ᵀ K̄ (X B_i) = −(2/R_i) (X B'_i)·(K̄ Y_i)
//! ```
//!
//! and one step is reversed as: k̄4 = k̄1 = h/6 L, k̄2 = k̄3 = h/3 L, X̄1 = L, then stage 4,
//! 3, 2, 1 in turn, each adding F_X*(k̄) to X̄1 and to the k̄ of the stage it was built from.

use crate::riccati::{dot, Tape};

/// Scratch buffers for the reverse sweep (allocated once, reused across evaluations).
#[derive(Debug, Clone)]
pub struct AdjointWork {
    l: Vec<f64>,
    kb: [Vec<f64>; 4],
    xb: Vec<f64>,
    w: Vec<f64>,
    xdb: Vec<f64>,
}

impl AdjointWork {
    /// Buffers for N modes and m actuators.
    pub fn new(n: usize, m: usize) -> Self {
        let n2 = n * n;
        AdjointWork {
            l: vec![0.0; n2],
            kb: [vec![0.0; n2], vec![0.0; n2], vec![0.0; n2], vec![0.0; n2]],
            xb: vec![0.0; n2],
            w: vec![0.0; n * m],
            xdb: vec![0.0; n],
        }
    }
}

impl Tape {
    /// Reverse sweep: from `l0` = ∂φ/∂S_0 (symmetric, row-major), writes ∂φ/∂ξ at node j,
    /// actuator i into `g_nodes[j·m + i]` (overwriting it). The tape must have been swept
    /// after [`Tape::set_positions`] with `derivative = true`.
    pub fn reverse(&self, l0: &[f64], work: &mut AdjointWork, g_nodes: &mut [f64]) {
        let (n, m, h) = (self.n, self.m, self.h);
        let (n2, nm) = (n * n, n * m);
        g_nodes.fill(0.0);
        work.l.copy_from_slice(l0);
        let AdjointWork { l, kb, xb, w, xdb } = work;
        for j in 0..self.steps {
            let x1 = &self.s[(j + 1) * n2..(j + 2) * n2];
            let xs = &self.x[3 * j * n2..3 * (j + 1) * n2];
            let (x2, x3, x4) = (&xs[..n2], &xs[n2..2 * n2], &xs[2 * n2..]);
            let ys = &self.y[4 * j * nm..4 * (j + 1) * nm];
            let [kb1, kb2, kb3, kb4] = kb;
            for idx in 0..n2 {
                let v = l[idx];
                kb1[idx] = v * h / 6.0;
                kb2[idx] = v * h / 3.0;
                kb3[idx] = v * h / 3.0;
                kb4[idx] = v * h / 6.0;
            }
            // l now accumulates X̄1 (it starts as L_j, the direct term S_j = X1 + ...).
            self.stage_adjoint(x4, 2 * j, &ys[3 * nm..], kb4, w, xdb, xb, g_nodes);
            add_scaled(l, 1.0, xb);
            add_scaled(kb3, h, xb);
            self.stage_adjoint(x3, 2 * j + 1, &ys[2 * nm..3 * nm], kb3, w, xdb, xb, g_nodes);
            add_scaled(l, 1.0, xb);
            add_scaled(kb2, 0.5 * h, xb);
            self.stage_adjoint(x2, 2 * j + 1, &ys[nm..2 * nm], kb2, w, xdb, xb, g_nodes);
            add_scaled(l, 1.0, xb);
            add_scaled(kb1, 0.5 * h, xb);
            self.stage_adjoint(x1, 2 * j + 2, &ys[..nm], kb1, w, xdb, xb, g_nodes);
            add_scaled(l, 1.0, xb);
        }
    }

    /// One stage: writes F_X*(k̄) into `out` and adds ∂/∂ξ at `node` into `g_nodes`.
    #[allow(clippy::too_many_arguments)]
    fn stage_adjoint(
        &self,
        x: &[f64],
        node: usize,
        y: &[f64],
        kbar: &[f64],
        w: &mut [f64],
        xdb: &mut [f64],
        out: &mut [f64],
        g_nodes: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let nm = n * m;
        let b = &self.b[node * nm..(node + 1) * nm];
        let db = &self.db[node * nm..(node + 1) * nm];
        // W = K̄ Y  (N×m)
        for i in 0..m {
            let yi = &y[i * n..(i + 1) * n];
            for a in 0..n {
                w[i * n + a] = dot(&kbar[a * n..(a + 1) * n], yi);
            }
        }
        // out = (λ_a + λ_b) K̄_ab − Σ_i (W_ai B_bi + B_ai W_bi)/R_i
        for a in 0..n {
            let ka = &kbar[a * n..(a + 1) * n];
            let oa = &mut out[a * n..(a + 1) * n];
            let la = self.lam[a];
            for ((o, &k), &lc) in oa.iter_mut().zip(ka).zip(&self.lam) {
                *o = (la + lc) * k;
            }
            for i in 0..m {
                let (wa, ba) = (w[i * n + a] * self.rinv[i], b[i * n + a] * self.rinv[i]);
                let (bi, wi) = (&b[i * n..(i + 1) * n], &w[i * n..(i + 1) * n]);
                for ((o, &bc), &wc) in oa.iter_mut().zip(bi).zip(wi) {
                    *o -= wa * bc + ba * wc;
                }
            }
        }
        // ∂/∂ξ_i = −(2/R_i) (X B'_i)·W_i
        for i in 0..m {
            let dbi = &db[i * n..(i + 1) * n];
            if dbi.iter().all(|&v| v == 0.0) {
                continue;
            }
            for a in 0..n {
                xdb[a] = dot(&x[a * n..(a + 1) * n], dbi);
            }
            g_nodes[node * m + i] -= 2.0 * self.rinv[i] * dot(xdb, &w[i * n..(i + 1) * n]);
        }
    }
}

fn add_scaled(target: &mut [f64], c: f64, x: &[f64]) {
    for (t, &v) in target.iter_mut().zip(x) {
        *t += c * v;
    }
}
