//! Strang splitting of the general-A_N Riccati equation ([`crate::sweep::dense`]), the stiff case's
//! scheme: the linear part exactly by a precomputed exp(A_N h/2) (A_N is constant in time),
//! the rank-m quadratic part exactly in closed form, Richardson-extrapolated to fourth order.
//!
//! In reversed time τ, with E = exp(A_N h/2) and W = q ∫_0^{h/2} exp(A_Nᵀ s) exp(A_N s) ds, step
//! j goes from S_{j+1} to S_j through
//!
//! ```text
//! X   = Eᵀ S_{j+1} E + W                       (dS/dτ = AᵀS + SA + Q for h/2)
//! Z   = X − Y M⁻¹ Yᵀ,  Y = X B,  M = R/h + BᵀY   (dS/dτ = −S B R⁻¹ Bᵀ S for h, B at the midpoint)
//! S_j = Eᵀ Z E + W
//! ```
//!
//! (the quadratic flow is S(h)⁻¹ = S⁻¹ + hG, written by Woodbury so that it holds for singular
//! S too). Symmetric in time, so S_h has an error expansion in h², and (4 S_h − S_2h)/3 is
//! fourth order. In 2D E = E_x ⊗ E_y, so X ↦ EᵀXE costs O(N²·n) as the Kronecker kernel of
//! the RK4 path; in 1D with flow it is dense, O(N³) per step (not per stage).
//!
//! The adjoint, with L = ∂φ/∂S_j, T = Y M⁻¹, U = Tᵀ Z̄ T:
//!
//! ```text
//! Z̄ = E L Eᵀ
//! X̄ = Z̄ − (Z̄ T Bᵀ + B Tᵀ Z̄) + B U Bᵀ,    ∂φ/∂B += −2 X Z̄ T + 2 Y U
//! ∂φ/∂S_{j+1} = E X̄ Eᵀ
//! ```
//!
//! # Where it is used
//! [`crate::objective::Objective::new`] takes it where
//! [`crate::sweep::plan::TimeScheme::for_scenario`] finds it as accurate as RK4 at RK4's stability
//! bound with fewer steps (both errors by step halving under moving reference guidances); else
//! RK4 ([`crate::sweep::dense`]). It converges at fourth order to the RK4 reference, with a large
//! constant where the actuators move (B(ξ(t)) is frozen over each step): λ_max of a 1D
//! scenario with flow and long intervals (N = 6, K = 3, w = 0.08, `tests/two_d.rs`) changes by
//! 1.5e-5, 9e-7, 5.6e-8, 3.5e-9 from n = 8 → 16 → 32 → 64 → 128 steps per interval. With short
//! intervals it is cheaper than RK4 at the same accuracy: the 2D preset of issue 15 (n = 8,
//! K = 50) takes 6 steps per interval against RK4's 13 (docs/performance.md).
//!
//! W is computed by composite 8-point Gauss–Legendre quadrature with panels short enough that
//! ‖A_N‖·(panel) ≤ 1/2 (the integrand is entire; the quadrature error is then below 1e-16
//! relative); E_s at each node by nalgebra's matrix exponential (of the n×n factors in 2D).

use std::sync::OnceLock;

use nalgebra::DMatrix;

use super::operator::{is_still, still_generator, Operator};
use crate::format::scenario::Scenario;
use crate::linalg::vector::{dot4, phi1};
use crate::model::galerkin;

fn to_vec(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut v = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            v[r * n + c] = m[(r, c)];
        }
    }
    v
}

fn expm(a: &[f64], n: usize, t: f64) -> DMatrix<f64> {
    (DMatrix::from_row_slice(n, n, a) * t).exp()
}

/// E = exp(A_N t) and W = q ∫_0^t exp(A_Nᵀ s) exp(A_N s) ds for the scenario.
pub(crate) fn exponentials(s: &Scenario, t: f64) -> (Operator, Vec<f64>) {
    let n = s.modes;
    let nn = s.n_modes();
    let q = s.state_weight;
    if is_still(s) {
        let lam = still_generator(s);
        let mut w = vec![0.0; nn * nn];
        for (r, &lv) in lam.iter().enumerate() {
            // q ∫ e^{2λs} ds = q t (e^{2λt} − 1)/(2λt)
            w[r * nn + r] = q * t * phi1(2.0 * lv * t);
        }
        return (
            Operator::Diagonal(lam.iter().map(|l| (l * t).exp()).collect()),
            w,
        );
    }
    // Gauss–Legendre nodes and weights on [−1, 1], 8 points.
    const GL: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_887_3),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
        (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    ];
    let nodes: Vec<(f64, f64)> = GL.iter().flat_map(|&(x, w)| [(-x, w), (x, w)]).collect();
    let (ax, ay) = if s.dimension == 2 {
        (
            galerkin::system_matrix_1d(n, s.diffusivity, s.advection),
            galerkin::system_matrix_1d(n, s.diffusivity, s.advection_y),
        )
    } else {
        (galerkin::system_matrix(s), Vec::new())
    };
    let norm = |a: &[f64]| a.iter().map(|v| v * v).sum::<f64>().sqrt();
    let a_norm = norm(&ax) + norm(&ay);
    let panels = ((a_norm * t) / 0.5).ceil().max(1.0) as usize;
    let ph = t / panels as f64;
    let mut w = vec![0.0; nn * nn];
    for p in 0..panels {
        for &(x, wt) in &nodes {
            let sp = ph * (p as f64 + 0.5 * (x + 1.0));
            let weight = q * 0.5 * ph * wt;
            if s.dimension == 2 {
                let (exs, eys) = (expm(&ax, n, sp), expm(&ay, n, sp));
                let px = to_vec(&(exs.transpose() * &exs));
                let py = to_vec(&(eys.transpose() * &eys));
                for j in 0..n {
                    for k in 0..n {
                        for l in 0..n {
                            for m in 0..n {
                                w[(j * n + k) * nn + l * n + m] +=
                                    weight * px[j * n + l] * py[k * n + m];
                            }
                        }
                    }
                }
            } else {
                let es = expm(&ax, nn, sp);
                let pm = to_vec(&(es.transpose() * &es));
                for (wv, pv) in w.iter_mut().zip(&pm) {
                    *wv += weight * pv;
                }
            }
        }
    }
    let e = if s.dimension == 2 {
        Operator::kron_product(n, to_vec(&expm(&ax, n, t)), to_vec(&expm(&ay, n, t)))
    } else {
        Operator::dense(to_vec(&expm(&ax, nn, t)))
    };
    (e, w)
}

/// One Strang sweep of `steps` steps of size h; its step j takes B at node stride·(2j + 1)
/// of the fine grid.
///
/// The linear half steps that meet between two steps are taken as one: X_{j−1} = E₂ᵀ Z_j E₂ + W₂
/// with E₂ = E², W₂ = EᵀWE + W (the flow for h), which is Eᵀ S_j E + W with S_j = Eᵀ Z_j E + W,
/// so a step costs one conjugation instead of two (and its reverse one). S_j itself is only
/// made for [`Split::s_all`] (the closed loop's); S_0 always.
#[derive(Debug, Clone)]
pub(crate) struct Split {
    n: usize,
    m: usize,
    steps: usize,
    h: f64,
    stride: usize,
    exp: Operator,
    w: Vec<f64>,
    /// E² and EᵀWE + W: the linear flow over a whole step.
    exp2: Operator,
    w2: Vec<f64>,
    /// X of the last step, Eᵀ (q_f I) E + W: it does not depend on B.
    x_last: Vec<f64>,
    qf: f64,
    r: Vec<f64>,
    /// S_0.
    s0: Vec<f64>,
    /// S_j, j = 0..=steps, made from Z on the first [`Split::s_all`] after a sweep.
    s: OnceLock<Vec<f64>>,
    /// X of every step (the quadratic flow's input).
    x: Vec<f64>,
    /// Y = X B and M⁻¹ of every step.
    y: Vec<f64>,
    kinv: Vec<f64>,
    tmp: Vec<f64>,
    /// Z of every step (the quadratic flow's output).
    z: Vec<f64>,
}

impl Split {
    pub(crate) fn new(s: &Scenario, steps: usize, h: f64, stride: usize) -> Split {
        let n = s.n_modes();
        let m = s.m();
        let (exp, w) = exponentials(s, 0.5 * h);
        let exp2 = exp.squared();
        let mut tmp = vec![0.0; n * n];
        let mut w2 = vec![0.0; n * n];
        exp.flow(&w, &w, n, &mut tmp, &mut w2);
        let mut terminal = vec![0.0; n * n];
        for a in 0..n {
            terminal[a * n + a] = s.terminal_weight;
        }
        let mut x_last = vec![0.0; n * n];
        exp.flow(&w, &terminal, n, &mut tmp, &mut x_last);
        Split {
            n,
            m,
            steps,
            h,
            stride,
            exp,
            w,
            exp2,
            w2,
            x_last,
            qf: s.terminal_weight,
            r: s.actuators.iter().map(|a| a.control_weight).collect(),
            s0: vec![0.0; n * n],
            s: OnceLock::new(),
            x: vec![0.0; steps * n * n],
            y: vec![0.0; steps * n * m],
            kinv: vec![0.0; steps * m * m],
            tmp,
            z: vec![0.0; steps * n * n],
        }
    }

    /// S_N(0) of this sweep.
    pub(crate) fn s0(&self) -> &[f64] {
        &self.s0
    }

    /// S_j at every step, j = 0..=steps (row-major N×N each), from the last sweep.
    pub(crate) fn s_all(&self) -> &[f64] {
        self.s.get_or_init(|| {
            let nn = self.n * self.n;
            let mut s = vec![0.0; (self.steps + 1) * nn];
            let mut tmp = vec![0.0; nn];
            for (sj, zj) in s.chunks_exact_mut(nn).zip(self.z.chunks_exact(nn)) {
                self.exp.flow(&self.w, zj, self.n, &mut tmp, sj);
            }
            for a in 0..self.n {
                s[self.steps * nn + a * self.n + a] = self.qf;
            }
            s
        })
    }

    /// The sweep from S(t_f) = q_f I with B at the fine nodes (`b[node·N·m + i·N + a]`).
    pub(crate) fn sweep(&mut self, b_all: &[f64]) -> bool {
        let (n, m) = (self.n, self.m);
        let (nn, nm) = (n * n, n * m);
        self.s = OnceLock::new();
        for j in (0..self.steps).rev() {
            let node = self.stride * (2 * j + 1);
            let b = &b_all[node * nm..(node + 1) * nm];
            let x = &mut self.x[j * nn..(j + 1) * nn];
            // X_j = Eᵀ S_{j+1} E + W: from S_M = q_f I precomputed, else, merged, E₂ᵀ Z_{j+1} E₂ + W₂.
            if j + 1 == self.steps {
                x.copy_from_slice(&self.x_last);
            } else {
                let z = &self.z[(j + 1) * nn..(j + 2) * nn];
                self.exp2.flow(&self.w2, z, n, &mut self.tmp, x);
            }
            if !x[0].is_finite() {
                return false;
            }
            let y = &mut self.y[j * nm..(j + 1) * nm];
            for i in 0..m {
                for a in 0..n {
                    y[i * n + a] = dot4(&x[a * n..(a + 1) * n], &b[i * n..(i + 1) * n]);
                }
            }
            let mut mm = DMatrix::from_fn(m, m, |i, k| {
                dot4(&b[i * n..(i + 1) * n], &y[k * n..(k + 1) * n])
            });
            for i in 0..m {
                mm[(i, i)] += self.r[i] / self.h;
            }
            let Some(kinv) = mm.try_inverse() else {
                return false;
            };
            let kv = &mut self.kinv[j * m * m..(j + 1) * m * m];
            for i in 0..m {
                for k in 0..m {
                    kv[i * m + k] = kinv[(i, k)];
                }
            }
            // Z = X − Y K Yᵀ
            let z = &mut self.z[j * nn..(j + 1) * nn];
            z.copy_from_slice(x);
            for a in 0..n {
                for i in 0..m {
                    let mut t = 0.0;
                    for k in 0..m {
                        t += y[k * n + a] * kv[k * m + i];
                    }
                    let zr = &mut z[a * n..(a + 1) * n];
                    for (zv, &yc) in zr.iter_mut().zip(&y[i * n..(i + 1) * n]) {
                        *zv -= t * yc;
                    }
                }
            }
        }
        // S_0 = Eᵀ Z_0 E + W
        self.exp
            .flow(&self.w, &self.z[..nn], n, &mut self.tmp, &mut self.s0);
        self.s0.iter().all(|v| v.is_finite())
    }

    /// Reverse sweep from `l0` = ∂φ/∂S_0, adding ∂φ/∂B at the fine nodes to `bbar`.
    pub(crate) fn reverse(&mut self, l0: &[f64], b_all: &[f64], bbar: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        let (nn, nm) = (n * n, n * m);
        let mut zb = vec![0.0; nn];
        let mut xb = vec![0.0; nn];
        let mut t = vec![0.0; nm];
        let mut zt = vec![0.0; nm];
        let mut u = vec![0.0; m * m];
        for j in 0..self.steps {
            let node = self.stride * (2 * j + 1);
            let b = &b_all[node * nm..(node + 1) * nm];
            let (x, y) = (&self.x[j * nn..(j + 1) * nn], &self.y[j * nm..(j + 1) * nm]);
            let kv = &self.kinv[j * m * m..(j + 1) * m * m];
            // Z̄_0 = E L_0 Eᵀ; then, merged, Z̄_j = E₂ X̄_{j−1} E₂ᵀ (= E L_j Eᵀ, L_j = E X̄_{j−1} Eᵀ).
            if j == 0 {
                self.exp.conjugate(l0, n, true, &mut self.tmp, &mut zb);
            } else {
                self.exp2.conjugate(&xb, n, true, &mut self.tmp, &mut zb);
            }
            // T = Y K (column i: Σ_k Y_k K_ki), Z̄T, U = Tᵀ Z̄ T
            for i in 0..m {
                for a in 0..n {
                    t[i * n + a] = (0..m).map(|k| y[k * n + a] * kv[k * m + i]).sum();
                }
            }
            for i in 0..m {
                for a in 0..n {
                    zt[i * n + a] = dot4(&zb[a * n..(a + 1) * n], &t[i * n..(i + 1) * n]);
                }
            }
            for i in 0..m {
                for k in 0..m {
                    u[i * m + k] = dot4(&t[i * n..(i + 1) * n], &zt[k * n..(k + 1) * n]);
                }
            }
            // X̄ = Z̄ − (Z̄T Bᵀ + B (Z̄T)ᵀ) + B U Bᵀ, row by row: row a is Z̄_a − Σ_i (Z̄T)_ia B_i
            // − Σ_i B_ia (Z̄T)_i + Σ_k β_k B_k with β_k = Σ_i B_ia U_ik.
            for a in 0..n {
                let row = &mut xb[a * n..(a + 1) * n];
                row.copy_from_slice(&zb[a * n..(a + 1) * n]);
                for i in 0..m {
                    let (bi, zti) = (&b[i * n..(i + 1) * n], &zt[i * n..(i + 1) * n]);
                    let (p, q) = (zt[i * n + a], b[i * n + a]);
                    let beta: f64 = (0..m).map(|k| b[k * n + a] * u[k * m + i]).sum();
                    for ((v, &bc), &zc) in row.iter_mut().zip(bi).zip(zti) {
                        *v += (beta - p) * bc - q * zc;
                    }
                }
            }
            // ∂φ/∂B_i += −2 X (Z̄T)_i + 2 Σ_k Y_k U_ki
            for i in 0..m {
                let bb = &mut bbar[node * nm + i * n..node * nm + (i + 1) * n];
                for (a, v) in bb.iter_mut().enumerate() {
                    let mut g = -2.0 * dot4(&x[a * n..(a + 1) * n], &zt[i * n..(i + 1) * n]);
                    for k in 0..m {
                        g += 2.0 * y[k * n + a] * u[k * m + i];
                    }
                    *v += g;
                }
            }
        }
    }
}
