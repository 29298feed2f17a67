//! The Riccati sweep and its discrete adjoint for a general (non-diagonal) A_N: advection,
//! and the square (`../shared/design/advection-2d.md`).
//!
//! ```text
//! −dS/dt = A_NᵀS + S A_N + Q − S B R⁻¹ Bᵀ S,   S(t_f) = Q_f,
//! A_N = D − vC (1D),   A_N = A_x ⊗ I + I ⊗ A_y,  A_x = D₁ − v_x C,  A_y = D₁ − v_y C (2D)
//! ```
//!
//! Discretisation: classical RK4 in reversed time, exactly as [`crate::sweep::paper`] (the same
//! M = K·n_sub steps, B at the nodes t = j·h/2, stage k = F(X) = AᵀX + XA + Q − Y R⁻¹ Yᵀ,
//! Y = X B), but on full N×N matrices and with the linear part X ↦ XA + (XA)ᵀ applied by one
//! of three kernels ([`Path`]), which all compute the same matrix:
//!
//! - [`Path::Diagonal`]: A_N diagonal (v = 0, so the 2D square without flow), O(N²) per stage;
//! - [`Path::Kronecker`]: 2D with flow, X(A_x ⊗ I + I ⊗ A_y) row by row as n×n products,
//!   O(N²·n) = O(N^2.5) per stage instead of O(N³);
//! - [`Path::Eigenbasis`]: with flow, where A_N = VΛV⁻¹ with real Λ and a well-conditioned V
//!   ([`crate::model::eigenbasis`]): the sweep runs on S̃ = VᵀSV, whose linear part is diagonal,
//!   O(N²) per stage; S, its derivative and B are taken to and from that basis at the ends;
//! - [`Path::Dense`]: the plain dense product, O(N³) per stage: the reference, and the 1D
//!   advection path where the eigenbasis is not used.
//!
//! The adjoint is the exact discrete adjoint of that RK4 (as in [`crate::sweep::paper::adjoint`]): with
//! ⟨X, Y⟩ = tr(XᵀY), G = B R⁻¹ Bᵀ and W = K̄ Y,
//!
//! ```text
//! F_X*(K̄) = A K̄ + K̄ Aᵀ − K̄ X G − G X K̄ = P + Pᵀ − Σ_i (W_i B_iᵀ + B_i W_iᵀ)/R_i,  P = K̄ Aᵀ
//! ∂φ/∂B_i  = −(2/R_i) X K̄ X B_i = −(2/R_i) X W_i          (per stage, at the stage's node)
//! k̄4 = h/6 L,  k̄3 = h/3 L + h X̄4,  k̄2 = h/3 L + h/2 X̄3,  k̄1 = h/6 L + h/2 X̄2,
//! ∂φ/∂S_{j+1} = L + X̄1 + X̄2 + X̄3 + X̄4
//! ```
//!
//! The stage inputs are not taped: the reverse step recomputes them from S_{j+1} (the same
//! operations, so the same numbers), which keeps the tape at N²·(M+1) numbers.
//!
//! The step count is set by RK4's stability as in [`crate::sweep::plan::rk4_steps_per_interval`],
//! with the linear part's bound 2‖A_N‖₂ ≤ 2(‖D‖ + (|v_x| + |v_y|)‖C‖₂) in place of
//! 2a(Nπ)², and the 2D input column's norm bound (the product of the two 1D bounds).
//!
//! # Size bound
//! [`crate::sweep::plan::check_size`] (part of [`crate::validate`]): the tape
//! N²·(M+1) ≤ [`crate::sweep::plan::MAX_TAPE_ENTRIES`], and the work of one sweep, N³·M on the
//! dense path or N²·n·M on the Kronecker path, ≤ [`MAX_DENSE_WORK`](crate::sweep::plan::MAX_DENSE_WORK).
//!
//! Holds the tape ([`DenseTape`]), its operators ([`operator`]) and the splitting
//! ([`splitting`]). May use: the sweeps' shared schedule, [`crate::model`], [`crate::linalg`],
//! [`crate::format`], [`crate::error`]; never the paper's model or the plan.

use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::linalg::vector::{dot4, MAX_FIXED_SIZE};
use crate::model::eigenbasis::Basis;
use crate::model::galerkin;

pub mod operator;
pub mod splitting;

use crate::sweep::schedule::{
    richardson, rk4_stage_step, rk4_weight, RICHARDSON_WEIGHTS, RK4_NODE_OFFSET,
};
use operator::{is_still, still_generator, Operator};
use splitting::Split;

/// How the linear part X ↦ X A_N is applied (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// A_N diagonal (no advection).
    Diagonal,
    /// 2D: A_N = A_x ⊗ I + I ⊗ A_y applied by its factors.
    Kronecker,
    /// The dense product (the reference).
    Dense,
    /// The sweep in the eigenbasis of A_N (flow, real eigenvalues, cond(V) bounded).
    Eigenbasis,
}

impl Path {
    /// The fastest path in the sine basis: diagonal without advection, Kronecker in 2D with
    /// advection, dense in 1D with advection.
    pub fn sine_basis(s: &Scenario) -> Path {
        if is_still(s) {
            Path::Diagonal
        } else if s.dimension == 2 {
            Path::Kronecker
        } else {
            Path::Dense
        }
    }
}

/// The linear part X ↦ X A_N of the Riccati right-hand side on `path`: A_N's eigenvalues in
/// its eigenbasis, its diagonal without flow, the dense A_N with a flow in 1D, and
/// A_x ⊗ I + I ⊗ A_y by its factors on the square.
fn linear_part(s: &Scenario, path: Path, basis: Option<&Basis>) -> Operator {
    let n = s.modes;
    match path {
        Path::Eigenbasis => Operator::Diagonal(basis.expect("the eigenbasis").lam.clone()),
        Path::Diagonal => Operator::Diagonal(still_generator(s)),
        Path::Dense => Operator::dense(galerkin::system_matrix(s)),
        Path::Kronecker => {
            assert_eq!(s.dimension, 2, "the Kronecker path is 2D");
            Operator::kron_sum(
                n,
                galerkin::system_matrix_1d(n, s.diffusivity, s.advection),
                galerkin::system_matrix_1d(n, s.diffusivity, s.advection_y),
            )
        }
    }
}

/// The tape of one RK4 sweep with a general A_N: B (and ∂B/∂ξ) at every node, S_j at every
/// step, the reverse sweep. Positions and gradients are per axis: node j, actuator i, axis c
/// at `[j·m·d + i·d + c]`.
#[derive(Debug, Clone)]
pub struct DenseTape {
    path: Path,
    /// N = n^d.
    pub(crate) n: usize,
    modes: usize,
    dim: usize,
    m: usize,
    steps: usize,
    n_sub: usize,
    h: f64,
    lin: Operator,
    q: f64,
    qf: f64,
    rinv: Vec<f64>,
    gains: Vec<f64>,
    widths: Vec<f64>,
    /// B at node j, column i: `b[j·N·m + i·N + a]`.
    b: Vec<f64>,
    /// ∂B_i/∂ξ_{i,c} at node j: `db[((j·m + i)·d + c)·N + a]`.
    db: Vec<f64>,
    derivative: bool,
    /// S_j, j = 0..=M, full row-major.
    s: Vec<f64>,
    xs: [Vec<f64>; 4],
    ks: [Vec<f64>; 4],
    ys: [Vec<f64>; 4],
    mbuf: Vec<f64>,
    scratch: Vec<f64>,
    /// The splitting's two sweeps (at h and 2h; empty for RK4), [`crate::sweep::dense::splitting`].
    split: Vec<Split>,
    /// The splitting's extrapolated S_N(0).
    s0x: Vec<f64>,
    /// [`Path::Eigenbasis`]: the basis; the sweep then runs on S̃ = VᵀSV with B̃ = V⁻¹B.
    basis: Option<Basis>,
    /// [`Path::Eigenbasis`]: q·VᵀV and q_f·VᵀV (empty otherwise: the weights are q·I, q_f·I).
    qm: Vec<f64>,
    qfm: Vec<f64>,
    /// [`Path::Eigenbasis`]: B̃ = V⁻¹B at every node (`b` keeps B, for the closed loop).
    bt: Vec<f64>,
    /// [`Path::Eigenbasis`]: S_N(0) back in the sine basis.
    s0b: Vec<f64>,
    /// [`Path::Eigenbasis`]: every S_j back in the sine basis, made on the first s_at.
    full: OnceLock<Vec<f64>>,
    /// [`Path::Eigenbasis`]: the sine-basis linear part, for [`DenseTape::riccati_rhs`].
    lin_sine: Option<Operator>,
}

impl DenseTape {
    /// A tape for the scenario on `path` with `n_sub` steps per guidance interval.
    pub fn new(s: &Scenario, path: Path, n_sub: usize) -> DenseTape {
        let n = s.n_modes();
        let m = s.m();
        let n_sub = n_sub.max(1);
        let steps = n_sub * s.intervals;
        let nodes = 2 * steps + 1;
        let nn = n * n;
        let basis = if path == Path::Eigenbasis {
            Some(
                Basis::for_scenario(s)
                    .expect("Path::Eigenbasis needs a basis (Path::for_scenario)"),
            )
        } else {
            None
        };
        let (qm, qfm, bt, s0b, lin_sine) = match &basis {
            Some(b) => (
                b.gram(s.state_weight),
                b.gram(s.terminal_weight),
                vec![0.0; nodes * n * m],
                vec![0.0; nn],
                Some(linear_part(s, Path::sine_basis(s), None)),
            ),
            None => Default::default(),
        };
        DenseTape {
            path,
            n,
            modes: s.modes,
            dim: s.dimension,
            m,
            steps,
            n_sub,
            h: s.horizon / steps as f64,
            lin: linear_part(s, path, basis.as_ref()),
            q: s.state_weight,
            qf: s.terminal_weight,
            rinv: s.actuators.iter().map(|a| 1.0 / a.control_weight).collect(),
            gains: s.actuators.iter().map(|a| a.gain).collect(),
            widths: s.actuators.iter().map(|a| a.half_width).collect(),
            b: vec![0.0; nodes * n * m],
            db: vec![0.0; nodes * n * m * s.dimension],
            derivative: false,
            s: vec![0.0; (steps + 1) * nn],
            xs: std::array::from_fn(|_| vec![0.0; nn]),
            ks: std::array::from_fn(|_| vec![0.0; nn]),
            ys: std::array::from_fn(|_| vec![0.0; n * m]),
            mbuf: vec![0.0; nn],
            scratch: vec![0.0; 4 * s.modes],
            split: Vec::new(),
            s0x: Vec::new(),
            basis,
            qm,
            qfm,
            bt,
            s0b,
            full: OnceLock::new(),
            lin_sine,
        }
    }

    /// A tape for the Strang splitting of [`crate::sweep::dense::splitting`] with `n_sub` steps per
    /// guidance interval (raised to an even count), extrapolated from the sweeps at h and 2h.
    /// B is evaluated on the same nodes as RK4's (the splitting reads the step midpoints);
    /// [`DenseTape::s_at`] gives the sweep at h.
    pub fn splitting(s: &Scenario, n_sub: usize) -> DenseTape {
        let n_sub = n_sub.max(2).next_multiple_of(2);
        let mut t = DenseTape::new(s, Path::sine_basis(s), n_sub);
        let (steps, h) = (t.steps, t.h);
        t.s = Vec::new();
        t.split = vec![
            Split::new(s, steps, h, 1),
            Split::new(s, steps / 2, 2.0 * h, 2),
        ];
        t.s0x = vec![0.0; t.n * t.n];
        t
    }

    /// Whether this tape is the splitting's.
    pub fn is_splitting(&self) -> bool {
        !self.split.is_empty()
    }

    /// The kernel of the linear part.
    pub fn path(&self) -> Path {
        self.path
    }
    /// Number of steps M.
    pub fn steps(&self) -> usize {
        self.steps
    }
    /// Steps per guidance interval.
    pub fn steps_per_interval(&self) -> usize {
        self.n_sub
    }
    /// Step size h.
    pub fn step_size(&self) -> f64 {
        self.h
    }
    /// S at t_j = j·h (row-major N×N; for the splitting, its sweep at h).
    pub fn s_at(&self, j: usize) -> &[f64] {
        let nn = self.n * self.n;
        let s = match (self.split.first(), &self.basis) {
            (Some(fine), _) => fine.s_all(),
            (None, Some(b)) => self.full.get_or_init(|| {
                let mut f = vec![0.0; self.s.len()];
                for (dst, src) in f.chunks_exact_mut(nn).zip(self.s.chunks_exact(nn)) {
                    b.from_basis(src, dst);
                }
                f
            }),
            (None, None) => &self.s,
        };
        &s[j * nn..(j + 1) * nn]
    }
    /// S_N(0) (for the splitting, the extrapolated (4 S_h − S_2h)/3).
    pub fn s0(&self) -> &[f64] {
        if !self.split.is_empty() {
            &self.s0x
        } else if self.basis.is_some() {
            &self.s0b
        } else {
            self.s_at(0)
        }
    }
    /// B at node j, the m columns one after the other.
    pub fn b_at(&self, node: usize) -> &[f64] {
        let nm = self.n * self.m;
        &self.b[node * nm..(node + 1) * nm]
    }

    /// The Riccati right-hand side F(X) = A_NᵀX + X A_N + Q − X B R⁻¹ Bᵀ X for symmetric X
    /// and the m columns `b` (for the closed loop's interpolant).
    pub fn riccati_rhs(&self, x: &[f64], b: &[f64], out: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let mut y = vec![0.0; n * m];
        let mut mbuf = vec![0.0; n * n];
        let lin = self.lin_sine.as_ref().unwrap_or(&self.lin);
        Self::rhs(
            lin,
            n,
            m,
            self.q,
            &[],
            &self.rinv,
            x,
            b,
            &mut y,
            out,
            &mut mbuf,
        );
    }

    /// Fills B (and ∂B/∂ξ per axis if `derivative`) from the positions `xi[j·m·d + i·d + c]`.
    pub fn set_positions(&mut self, xi: &[f64], derivative: bool) {
        let (n, m, d) = (self.n, self.m, self.dim);
        self.derivative = derivative;
        for j in 0..2 * self.steps + 1 {
            for i in 0..m {
                let o = (j * m + i) * n;
                let col = &mut self.b[o..o + n];
                let p = &xi[(j * m + i) * d..(j * m + i + 1) * d];
                let od = (j * m + i) * d * n;
                if d == 1 {
                    let dcol = derivative.then(|| &mut self.db[od..od + n]);
                    galerkin::input_column(self.gains[i], self.widths[i], p[0], col, dcol);
                } else {
                    let dcol = derivative.then(|| self.db[od..od + 2 * n].split_at_mut(n));
                    galerkin::input_column_2d(
                        self.gains[i],
                        self.widths[i],
                        [p[0], p[1]],
                        &mut self.scratch,
                        col,
                        dcol,
                    );
                }
            }
        }
        debug_assert_eq!(self.scratch.len(), 4 * self.modes);
        if let Some(basis) = &self.basis {
            self.full = OnceLock::new();
            for (bt, b) in self.bt.chunks_exact_mut(n).zip(self.b.chunks_exact(n)) {
                basis.to_basis(b, bt);
            }
            if derivative {
                let mut col = vec![0.0; n];
                for db in self.db.chunks_exact_mut(n) {
                    basis.to_basis(db, &mut col);
                    db.copy_from_slice(&col);
                }
            }
        }
    }

    /// k = F(X) = XA + (XA)ᵀ + qI − Y R⁻¹ Yᵀ with Y = X B (written into `y`).
    #[allow(clippy::too_many_arguments)]
    fn rhs(
        lin: &Operator,
        n: usize,
        m: usize,
        q: f64,
        qm: &[f64],
        rinv: &[f64],
        x: &[f64],
        b: &[f64],
        y: &mut [f64],
        k: &mut [f64],
        mbuf: &mut [f64],
    ) {
        for i in 0..m {
            let bi = &b[i * n..(i + 1) * n];
            for a in 0..n {
                y[i * n + a] = dot4(&x[a * n..(a + 1) * n], bi);
            }
        }
        lin.right_mul(x, n, false, mbuf);
        for a in 0..n {
            for c in 0..n {
                k[a * n + c] = mbuf[a * n + c] + mbuf[c * n + a];
            }
            for i in 0..m {
                let w = y[i * n + a] * rinv[i];
                let yi = &y[i * n..(i + 1) * n];
                for (kc, &yc) in k[a * n..(a + 1) * n].iter_mut().zip(yi) {
                    *kc -= w * yc;
                }
            }
            if qm.is_empty() {
                k[a * n + a] += q;
            } else {
                for (kc, &qc) in k[a * n..(a + 1) * n]
                    .iter_mut()
                    .zip(&qm[a * n..(a + 1) * n])
                {
                    *kc += qc;
                }
            }
        }
    }

    /// The four stages of step j from S_{j+1}: X_st, Y_st, k_st.
    fn stages(&mut self, j: usize) {
        let (n, m, h) = (self.n, self.m, self.h);
        let nn = n * n;
        let nm = n * m;
        self.xs[0].copy_from_slice(&self.s[(j + 1) * nn..(j + 2) * nn]);
        #[allow(clippy::needless_range_loop)] // st indexes four parallel arrays
        for st in 0..4 {
            if st > 0 {
                let c = rk4_stage_step(st, h);
                let (lo, hi) = self.xs.split_at_mut(st);
                for ((xo, &x1), &kp) in hi[0].iter_mut().zip(&lo[0]).zip(&self.ks[st - 1]) {
                    *xo = x1 + c * kp;
                }
            }
            let node = 2 * j + RK4_NODE_OFFSET[st];
            let b = if self.basis.is_some() {
                &self.bt
            } else {
                &self.b
            };
            Self::rhs(
                &self.lin,
                n,
                m,
                self.q,
                &self.qm,
                &self.rinv,
                &self.xs[st],
                &b[node * nm..(node + 1) * nm],
                &mut self.ys[st],
                &mut self.ks[st],
                &mut self.mbuf,
            );
        }
    }

    /// Runs the backward sweep from S(t_f) = q_f I. Fails with [`Error::NonFinite`] if S
    /// stops being finite.
    pub fn sweep(&mut self) -> Result<()> {
        if !self.split.is_empty() {
            for sp in &mut self.split {
                if !sp.sweep(&self.b) {
                    return Err(Error::NonFinite {
                        stage: "Riccati sweep",
                        time: 0.0,
                    });
                }
            }
            let (f, c) = (self.split[0].s0(), self.split[1].s0());
            richardson(f, c, &mut self.s0x);
            return Ok(());
        }
        let (n, h) = (self.n, self.h);
        let nn = n * n;
        let last = &mut self.s[self.steps * nn..];
        if self.qfm.is_empty() {
            last.fill(0.0);
            for a in 0..n {
                last[a * n + a] = self.qf;
            }
        } else {
            last.copy_from_slice(&self.qfm);
        }
        self.full = OnceLock::new();
        for j in (0..self.steps).rev() {
            self.stages(j);
            let sj = &mut self.s[j * nn..(j + 1) * nn];
            let [k1, k2, k3, k4] = &self.ks;
            for (r, sv) in sj.iter_mut().enumerate() {
                *sv =
                    self.xs[0][r] + rk4_weight(0, h) * (k1[r] + 2.0 * k2[r] + 2.0 * k3[r] + k4[r]);
            }
            let trace: f64 = (0..n).map(|a| sj[a * n + a]).sum();
            if !trace.is_finite() {
                return Err(Error::NonFinite {
                    stage: "Riccati sweep",
                    time: j as f64 * h,
                });
            }
        }
        if let Some(b) = &self.basis {
            b.from_basis(&self.s[..nn], &mut self.s0b);
        }
        Ok(())
    }

    /// Reverse sweep: from `l0` = ∂φ/∂S_0 (symmetric, row-major N×N), writes ∂φ/∂ξ at node j,
    /// actuator i, axis c into `g_nodes[j·m·d + i·d + c]`. Needs a sweep after
    /// [`DenseTape::set_positions`] with `derivative = true`.
    pub fn reverse(&mut self, l0: &[f64], g_nodes: &mut [f64]) {
        let (n, m, h) = (self.n, self.m, self.h);
        let (nn, nm) = (n * n, n * m);
        let nodes = 2 * self.steps + 1;
        let mut bbar = vec![0.0; nodes * nm];
        if !self.split.is_empty() {
            for (weight, sp) in RICHARDSON_WEIGHTS.into_iter().zip(&mut self.split) {
                let lw: Vec<f64> = l0.iter().map(|v| weight * v).collect();
                sp.reverse(&lw, &self.b, &mut bbar);
            }
            self.contract(&bbar, g_nodes);
            return;
        }
        let mut l = l0.to_vec();
        if let Some(basis) = &self.basis {
            basis.seed_to_basis(l0, &mut l);
        }
        let mut l_next = vec![0.0; nn];
        let mut kb = vec![0.0; nn];
        let mut xbar = vec![0.0; nn];
        let mut w = vec![0.0; nm];
        let mut p = vec![0.0; nn];
        for j in 0..self.steps {
            self.stages(j);
            l_next.copy_from_slice(&l);
            // (stage, coefficient of L, coefficient of the previous X̄)
            for (st, cl, cx) in [
                (3, rk4_weight(3, h), 0.0),
                (2, rk4_weight(2, h), rk4_stage_step(3, h)),
                (1, rk4_weight(1, h), rk4_stage_step(2, h)),
                (0, rk4_weight(0, h), rk4_stage_step(1, h)),
            ] {
                for ((k, &lv), &xv) in kb.iter_mut().zip(&l).zip(&xbar) {
                    *k = cl * lv + cx * xv;
                }
                let node = 2 * j + RK4_NODE_OFFSET[st];
                let b = if self.basis.is_some() {
                    &self.bt
                } else {
                    &self.b
                };
                let b = &b[node * nm..(node + 1) * nm];
                let (x, y) = (&self.xs[st], &self.ys[st]);
                // W_i = K̄ Y_i
                for i in 0..m {
                    let yi = &y[i * n..(i + 1) * n];
                    for a in 0..n {
                        w[i * n + a] = dot4(&kb[a * n..(a + 1) * n], yi);
                    }
                }
                // ∂φ/∂B_i += −(2/R_i) X W_i
                for i in 0..m {
                    let wi = &w[i * n..(i + 1) * n];
                    let bb = &mut bbar[node * nm + i * n..node * nm + (i + 1) * n];
                    for (a, v) in bb.iter_mut().enumerate() {
                        *v -= 2.0 * self.rinv[i] * dot4(&x[a * n..(a + 1) * n], wi);
                    }
                }
                // X̄ = P + Pᵀ − Σ_i (W_i B_iᵀ + B_i W_iᵀ)/R_i, P = K̄ Aᵀ
                self.lin.right_mul(&kb, n, true, &mut p);
                for a in 0..n {
                    for c in 0..n {
                        xbar[a * n + c] = p[a * n + c] + p[c * n + a];
                    }
                    // Row a: − Σ_i (W_ai B_i· + B_ai W_i·)/R_i, vectorised along the row.
                    let xr = &mut xbar[a * n..(a + 1) * n];
                    for i in 0..m {
                        let (wa, ba) = (w[i * n + a] * self.rinv[i], b[i * n + a] * self.rinv[i]);
                        let (bi, wi) = (&b[i * n..(i + 1) * n], &w[i * n..(i + 1) * n]);
                        for ((x, &bc), &wc) in xr.iter_mut().zip(bi).zip(wi) {
                            *x -= wa * bc + ba * wc;
                        }
                    }
                }
                for (ln, &xv) in l_next.iter_mut().zip(&xbar) {
                    *ln += xv;
                }
            }
            std::mem::swap(&mut l, &mut l_next);
            xbar.fill(0.0);
        }
        self.contract(&bbar, g_nodes);
    }

    /// ∂φ/∂ξ_{i,c} = ∂φ/∂B_i · ∂B_i/∂ξ_{i,c} at every node.
    fn contract(&self, bbar: &[f64], g_nodes: &mut [f64]) {
        let (n, m, d) = (self.n, self.m, self.dim);
        let nm = n * m;
        for node in 0..2 * self.steps + 1 {
            for i in 0..m {
                let bb = &bbar[node * nm + i * n..node * nm + (i + 1) * n];
                for c in 0..d {
                    let o = ((node * m + i) * d + c) * n;
                    g_nodes[(node * m + i) * d + c] = dot4(bb, &self.db[o..o + n]);
                }
            }
        }
    }
}

const _: () = assert!(
    crate::format::scenario::MAX_MODES_2D <= MAX_FIXED_SIZE,
    "fixed_size! covers every per-axis mode count of 2D"
);
