//! The Riccati sweep (paper, eqs. 11–12), backward in time, recorded on a tape for the adjoint.
//!
//! ```text
//! −dS/dt = AᵀS + SA + Q − S B R⁻¹ Bᵀ S,   S(t_f) = Q_f
//! ```
//!
//! Two discretisations ([`Scheme`]), both in reversed time τ = t_f − t with M = K·n_sub equal
//! steps h = t_f/M and B(ξ(t)) evaluated at the exact actuator positions at the nodes
//! t = j·h/2:
//!
//! - [`Scheme::Rk4`], classical RK4 (below), whose step is bound by stability once the
//!   scenario is stiff;
//! - [`Scheme::Splitting`], Strang splitting with Richardson extrapolation
//!   ([`crate::sweep::paper::splitting`]), which integrates the stiff diffusion exactly and has no step bound.
//!
//! RK4: with F(X, t) = AX + XA + Q − Y R⁻¹ Yᵀ, Y = X B(t) (A diagonal, so AX + XA is
//! (λ_a+λ_b)X_ab, and the quadratic term is a rank-m product), step j goes from S_{j+1} at
//! t_{j+1} to S_j:
//!
//! ```text
//! X1 = S_{j+1}          k1 = F(X1, t_{j+1})
//! X2 = X1 + h/2 k1      k2 = F(X2, t_j + h/2)
//! X3 = X1 + h/2 k2      k3 = F(X3, t_j + h/2)
//! X4 = X1 + h k3        k4 = F(X4, t_j)
//! S_j = X1 + h/6 (k1 + 2k2 + 2k3 + k4)
//! ```
//!
//! Every matrix is symmetric and kept as its upper triangle ([`crate::linalg::packed`]); each stage is
//! one pass over that triangle which forms k, adds it to S_j, forms the next stage input and
//! accumulates its product Y = X B. The tape keeps what the reverse sweep in
//! [`crate::sweep::paper::adjoint`] needs and nothing else: Y and Z = X ∂B/∂ξ (N×m each) for every stage,
//! and S_j. All buffers are allocated once per tape; the time loop allocates nothing.
//!
//! Holds the tape ([`Tape`]), its adjoint ([`adjoint`]) and the splitting ([`splitting`]). May
//! use: the sweeps' shared schedule, [`crate::model`], [`crate::linalg`],
//! [`crate::format`], [`crate::error`]; never the dense model or the plan.

use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::linalg::packed;
use crate::linalg::vector::dot;
use crate::model::galerkin;

pub mod adjoint;
pub mod splitting;

use crate::sweep::schedule::{richardson, rk4_stage_step, rk4_weight};
use splitting::Strang;

/// How the Riccati equation is integrated in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Classical RK4; the step is bound by h·ρ ≤ [`MAX_STIFF_STEP`](crate::sweep::plan::MAX_STIFF_STEP) (stability).
    Rk4,
    /// Strang splitting (exact diagonal exponential, exact rank-m quadratic flow), Richardson
    /// extrapolated to fourth order; the step is set by accuracy alone.
    Splitting,
}

/// Recorded Riccati sweep: the model, the input matrices at every node, and every stage.
#[derive(Debug, Clone)]
pub struct Tape {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) steps: usize,
    n_sub: usize,
    pub(crate) h: f64,
    scheme: Scheme,
    pub(crate) lam: Vec<f64>,
    pub(crate) q: f64,
    pub(crate) qf: f64,
    pub(crate) rinv: Vec<f64>,
    /// Each actuator's input columns ([`galerkin::Footprint`]).
    footprints: Vec<galerkin::Footprint>,
    /// B at node j (t = j·h/2), column i: `b[j·nm + i·n + a]`.
    pub(crate) b: Vec<f64>,
    /// dB/dξ_i at node j, same layout (filled only when derivatives are requested).
    pub(crate) db: Vec<f64>,
    /// Whether the last [`Tape::set_positions`] filled `db` (and so the sweep records Z).
    pub(crate) derivative: bool,
    /// RK4: S_j at t_j = j·h, j = 0..=M, row-major (the splitting's sweeps do not record
    /// theirs; [`Tape::s_at`] makes them on demand).
    pub(crate) sp: Vec<f64>,
    /// S_N(0), row-major (for the splitting, the extrapolated value).
    s0: Vec<f64>,
    /// Splitting: the S_j of the step-h sweep, row-major, made on the first [`Tape::s_at`]
    /// after a sweep.
    full: OnceLock<Vec<f64>>,
    /// RK4: Y = X B of the four stages of step j, `y[(4j + st)·nm]`.
    pub(crate) y: Vec<f64>,
    /// RK4: Z = X ∂B/∂ξ, same layout (with derivatives only).
    pub(crate) z: Vec<f64>,
    /// RK4 scratch: two stage inputs and one k row.
    xs: [Vec<f64>; 2],
    krow: Vec<f64>,
    /// Splitting: the sweep at h and the one at 2h, combined as (4 S_h − S_2h)/3.
    pub(crate) strang: Vec<Strang>,
}

impl Tape {
    /// Allocates an RK4 tape with a given number of steps per guidance interval (for
    /// convergence studies; [`crate::sweep::plan`] chooses the scheme and the step).
    pub fn with_steps_per_interval(s: &Scenario, n_sub: usize) -> Tape {
        Tape::with_scheme(s, Scheme::Rk4, n_sub)
    }

    /// Allocates a tape for `scheme` with `n_sub` steps per guidance interval (the splitting
    /// needs an even count, for its half-resolution sweep; an odd one is raised by one).
    pub fn with_scheme(s: &Scenario, scheme: Scheme, n_sub: usize) -> Tape {
        let n = s.modes;
        let m = s.m();
        let n_sub = match scheme {
            Scheme::Rk4 => n_sub.max(1),
            Scheme::Splitting => n_sub.max(2).next_multiple_of(2),
        };
        let steps = n_sub * s.intervals;
        let nodes = 2 * steps + 1;
        // RK4's adjoint reads S_j (whole rows: at N = 14 they vectorise better than triangle
        // rows); the splitting's does not (its S_j are made on demand).
        let per_step = if scheme == Scheme::Rk4 { n * n } else { 0 };
        let h = s.horizon / steps as f64;
        let lam = galerkin::eigenvalues(n, s.diffusivity);
        let rinv: Vec<f64> = s.actuators.iter().map(|a| 1.0 / a.control_weight).collect();
        let rk4_stages = if scheme == Scheme::Rk4 { 4 * steps } else { 0 };
        let strang = match scheme {
            Scheme::Rk4 => Vec::new(),
            Scheme::Splitting => vec![
                Strang::new(&lam, s.state_weight, steps, h, 2, m),
                Strang::new(&lam, s.state_weight, steps / 2, 2.0 * h, 4, m),
            ],
        };
        Tape {
            n,
            m,
            steps,
            n_sub,
            h,
            scheme,
            lam,
            q: s.state_weight,
            qf: s.terminal_weight,
            rinv,
            footprints: s
                .actuators
                .iter()
                .map(|a| galerkin::Footprint::new(a.gain, a.half_width, n))
                .collect(),
            b: vec![0.0; nodes * n * m],
            db: vec![0.0; nodes * n * m],
            derivative: false,
            sp: vec![0.0; (steps + 1) * per_step],
            s0: vec![0.0; n * n],
            full: OnceLock::new(),
            y: vec![0.0; rk4_stages * n * m],
            z: vec![0.0; rk4_stages * n * m],
            xs: [vec![0.0; n * n], vec![0.0; n * n]],
            krow: vec![0.0; n],
            strang,
        }
    }

    /// The time discretisation.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Number of steps M.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Steps per guidance interval (the motion must be sampled at the same nodes).
    pub fn steps_per_interval(&self) -> usize {
        self.n_sub
    }

    /// Step size h.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// S at t_j = j·h (row-major N×N). For the splitting, the sweep at step h (S_N(0) itself
    /// is [`Tape::s0`], the extrapolated value).
    pub fn s_at(&self, j: usize) -> &[f64] {
        let n = self.n;
        let (n2, np) = (n * n, packed::len(n));
        if self.scheme == Scheme::Rk4 {
            return &self.sp[j * n2..(j + 1) * n2];
        }
        // The optimiser's sweeps do not record S_j; the first call after a sweep runs the step-h
        // sweep again, on a copy, with its trajectory (the same arithmetic, so the same S_j).
        let full = self.full.get_or_init(|| {
            let mut sp = vec![0.0; (self.steps + 1) * np];
            let mut fine = self.strang[0].clone();
            fine.sweep(
                n,
                self.qf,
                &self.rinv,
                &self.b,
                &self.db,
                false,
                Some(&mut sp),
            )
            .expect("the sweep succeeded once");
            let mut f = vec![0.0; (self.steps + 1) * n2];
            for (dst, src) in f.chunks_exact_mut(n2).zip(sp.chunks_exact(np)) {
                packed::unpack(n, src, dst);
            }
            f
        });
        &full[j * n2..(j + 1) * n2]
    }

    /// S_N(0), row-major.
    pub fn s0(&self) -> &[f64] {
        &self.s0
    }

    /// B at node j (t = j·h/2), the m columns one after the other, at a node the scheme uses
    /// ([`Tape::uses_node`]; others are not filled).
    pub fn b_at(&self, node: usize) -> &[f64] {
        debug_assert!(self.uses_node(node), "node {node} is not filled");
        let nm = self.n * self.m;
        &self.b[node * nm..(node + 1) * nm]
    }

    /// Whether the sweep reads B at node j: RK4 at every node (step ends and midpoints), the
    /// splitting at the midpoints of its two sweeps' steps only (odd nodes, and nodes 4k + 2),
    /// 3 of every 4.
    pub fn uses_node(&self, node: usize) -> bool {
        node_used(self.scheme, node)
    }

    /// Fills B (and dB/dξ if `derivative`) at every node the scheme uses from the positions
    /// `xi_nodes[j·m + i]`.
    pub fn set_positions(&mut self, xi_nodes: &[f64], derivative: bool) {
        /// Columns made side by side ([`galerkin::Footprint::columns`]).
        const LANES: usize = 4;
        let (n, m) = (self.n, self.m);
        self.derivative = derivative;
        let scheme = self.scheme;
        let nodes = (0..2 * self.steps + 1).filter(|&j| node_used(scheme, j));
        let (b, db) = (&mut self.b[..], &mut self.db[..]);
        for (i, footprint) in self.footprints.iter().enumerate() {
            let mut batch = [0; LANES];
            let mut len = 0;
            for j in nodes.clone() {
                batch[len] = j;
                len += 1;
                if len == LANES {
                    let xi = batch.map(|j| xi_nodes[j * m + i]);
                    let at = batch.map(|j| (j * m + i) * n);
                    footprint.columns(xi, b, derivative.then_some(&mut *db), at);
                    len = 0;
                }
            }
            for &j in &batch[..len] {
                let o = (j * m + i) * n;
                let dcol = derivative.then(|| &mut db[o..o + n]);
                footprint.column(xi_nodes[j * m + i], &mut b[o..o + n], dcol);
            }
        }
    }

    /// Runs the backward sweep from S(t_f) = Q_f, using the input matrices set by
    /// [`Tape::set_positions`]. Fails with [`Error::NonFinite`] if S stops being finite.
    pub fn sweep(&mut self) -> Result<()> {
        self.full = OnceLock::new();
        match self.scheme {
            Scheme::Rk4 => {
                self.sweep_rk4()?;
                let n2 = self.n * self.n;
                self.s0.copy_from_slice(&self.sp[..n2]);
            }
            Scheme::Splitting => {
                let [fine, coarse] = &mut self.strang[..] else {
                    unreachable!("two splitting sweeps")
                };
                let (b, db) = (&self.b[..], &self.db[..]);
                let d = self.derivative;
                fine.sweep(self.n, self.qf, &self.rinv, b, db, d, None)?;
                coarse.sweep(self.n, self.qf, &self.rinv, b, db, d, None)?;
                let (f, c) = (fine.s_end(), coarse.s_end());
                let ex = &mut self.xs[0];
                richardson(f, c, ex);
                packed::unpack(self.n, ex, &mut self.s0);
            }
        }
        if self.s0.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "Riccati sweep",
                time: 0.0,
            });
        }
        Ok(())
    }

    fn sweep_rk4(&mut self) -> Result<()> {
        let (n, m, h) = (self.n, self.m, self.h);
        let (nm, np) = (n * m, n * n);
        let steps = self.steps;
        let derivative = self.derivative;
        {
            let last = &mut self.sp[steps * np..];
            last.fill(0.0);
            for a in 0..n {
                last[a * n + a] = self.qf;
            }
            // Y, Z of the first stage of the last step: S_M = q_f I.
            let node = 2 * steps;
            let o = 4 * (steps - 1) * nm;
            for idx in 0..nm {
                self.y[o + idx] = self.qf * self.b[node * nm + idx];
                self.z[o + idx] = if derivative {
                    self.qf * self.db[node * nm + idx]
                } else {
                    0.0
                };
            }
        }
        let [xa, xb] = &mut self.xs;
        let krow = &mut self.krow;
        let model = PackedModel {
            n,
            m,
            lam: &self.lam,
            q: self.q,
            rinv: &self.rinv,
        };
        for j in (0..steps).rev() {
            let (s_lo, s_hi) = self.sp.split_at_mut((j + 1) * np);
            let x1 = &s_hi[..np];
            let acc = &mut s_lo[j * np..];
            let (y_lo, y_hi) = self.y.split_at_mut(4 * j * nm);
            let (z_lo, z_hi) = self.z.split_at_mut(4 * j * nm);
            let (y1, rest) = y_hi.split_at_mut(nm);
            let (y2, rest) = rest.split_at_mut(nm);
            let (y3, rest) = rest.split_at_mut(nm);
            let y4 = &mut rest[..nm];
            let (_, rest) = z_hi.split_at_mut(nm);
            let (z2, rest) = rest.split_at_mut(nm);
            let (z3, rest) = rest.split_at_mut(nm);
            let z4 = &mut rest[..nm];
            let node_b = |node: usize| &self.b[node * nm..(node + 1) * nm];
            let node_db = |node: usize| {
                if derivative {
                    Some(&self.db[node * nm..(node + 1) * nm])
                } else {
                    None
                }
            };
            let (b_mid, b_start) = (node_b(2 * j + 1), node_b(2 * j));
            let (db_mid, db_start) = (node_db(2 * j + 1), node_db(2 * j));
            // Stage 1: S_j = X1 + h/6 k1, X2 = X1 + h/2 k1.
            model.stage(
                x1,
                y1,
                x1,
                acc,
                true,
                rk4_weight(0, h),
                Next::Stage(xa, rk4_stage_step(1, h)),
                b_mid,
                db_mid,
                y2,
                z2,
                krow,
            );
            model.stage(
                xa,
                y2,
                x1,
                acc,
                false,
                rk4_weight(1, h),
                Next::Stage(xb, rk4_stage_step(2, h)),
                b_mid,
                db_mid,
                y3,
                z3,
                krow,
            );
            model.stage(
                xb,
                y3,
                x1,
                acc,
                false,
                rk4_weight(2, h),
                Next::Stage(xa, rk4_stage_step(3, h)),
                b_start,
                db_start,
                y4,
                z4,
                krow,
            );
            // Stage 4 completes S_j and starts the next step's first stage (node 2j).
            let (y_next, z_next) = if j > 0 {
                let o = 4 * (j - 1) * nm;
                (&mut y_lo[o..o + nm], &mut z_lo[o..o + nm])
            } else {
                (&mut [][..], &mut [][..])
            };
            model.stage(
                xa,
                y4,
                x1,
                acc,
                false,
                rk4_weight(3, h),
                Next::Final,
                b_start,
                db_start,
                y_next,
                z_next,
                krow,
            );
            let trace: f64 = (0..n).map(|a| acc[a * n + a]).sum();
            if !trace.is_finite() {
                return Err(Error::NonFinite {
                    stage: "Riccati sweep",
                    time: j as f64 * h,
                });
            }
        }
        Ok(())
    }
}

/// [`Tape::uses_node`] for a scheme.
fn node_used(scheme: Scheme, node: usize) -> bool {
    scheme == Scheme::Rk4 || node % 2 == 1 || node % 4 == 2
}

/// What an RK4 stage pass writes besides its share of S_j.
enum Next<'a> {
    /// The next stage input X' = X1 + c·k.
    Stage(&'a mut [f64], f64),
    /// Nothing: this is stage 4, and S_j itself is the next step's first stage input.
    Final,
}

/// The RK4 right-hand side on packed matrices.
struct PackedModel<'a> {
    n: usize,
    m: usize,
    lam: &'a [f64],
    q: f64,
    rinv: &'a [f64],
}

impl PackedModel<'_> {
    /// One stage in one pass over the rows (whole rows: the X' row is done when its Y' entry
    /// is taken), for stage input X with Y = X B:
    ///
    /// ```text
    /// k_ac = (λ_a + λ_c) X_ac + q δ_ac − Σ_i Y_ai Y_ci / R_i
    /// acc  = X1 + w k   (first stage)   or   acc += w k
    /// X'   = X1 + c k   (Next::Stage)   or   X' = acc (Next::Final)
    /// Y'   = X' B',  Z' = X' ∂B'/∂ξ     (row by row; skipped if y_next is empty)
    /// ```
    #[allow(clippy::too_many_arguments)]
    fn stage(
        &self,
        x: &[f64],
        y: &[f64],
        x1: &[f64],
        acc: &mut [f64],
        first: bool,
        w: f64,
        mut next: Next,
        b_next: &[f64],
        db_next: Option<&[f64]>,
        y_next: &mut [f64],
        z_next: &mut [f64],
        krow: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let accumulate = !y_next.is_empty();
        for a in 0..n {
            let o = a * n;
            let k = &mut krow[..n];
            let la = self.lam[a];
            for ((kc, &xc), &lc) in k.iter_mut().zip(&x[o..o + n]).zip(self.lam) {
                *kc = (la + lc) * xc;
            }
            for i in 0..m {
                let yi = &y[i * n..(i + 1) * n];
                let wa = yi[a] * self.rinv[i];
                for (kc, &yc) in k.iter_mut().zip(yi) {
                    *kc -= wa * yc;
                }
            }
            k[a] += self.q;
            let x1r = &x1[o..o + n];
            let accr = &mut acc[o..o + n];
            if first {
                for ((s, &x1c), &kc) in accr.iter_mut().zip(x1r).zip(k.iter()) {
                    *s = x1c + w * kc;
                }
            } else {
                for (s, &kc) in accr.iter_mut().zip(k.iter()) {
                    *s += w * kc;
                }
            }
            let row: &[f64] = match &mut next {
                Next::Stage(xn, c) => {
                    let xr = &mut xn[o..o + n];
                    for ((xo, &x1c), &kc) in xr.iter_mut().zip(x1r).zip(k.iter()) {
                        *xo = x1c + *c * kc;
                    }
                    xr
                }
                Next::Final => accr,
            };
            if accumulate {
                for i in 0..m {
                    y_next[i * n + a] = dot(row, &b_next[i * n..(i + 1) * n]);
                    if let Some(db) = db_next {
                        z_next[i * n + a] = dot(row, &db[i * n..(i + 1) * n]);
                    }
                }
            }
        }
    }
}

/// The pieces of the Riccati right-hand side that do not change along the sweep (full
/// row-major matrices; the closed-loop simulation uses it on the recorded S_j).
pub(crate) struct Model<'a> {
    pub n: usize,
    pub m: usize,
    pub lam: &'a [f64],
    pub q: f64,
    pub rinv: &'a [f64],
}

impl Model<'_> {
    /// Y = X B and F(X) = (λ_a + λ_b) X_ab + q δ_ab − Σ_i Y_ai Y_bi / R_i, for symmetric X.
    pub fn rhs(&self, x: &[f64], b: &[f64], y: &mut [f64], f: &mut [f64]) {
        let n = self.n;
        for i in 0..self.m {
            let bi = &b[i * n..(i + 1) * n];
            let yi = &mut y[i * n..(i + 1) * n];
            for a in 0..n {
                yi[a] = dot(&x[a * n..(a + 1) * n], bi);
            }
        }
        // Row by row, so that the inner loops vectorise: F_a· = (λ_a + λ_·) X_a· − Σ_i (Y_ai/R_i) Y_i·.
        for a in 0..n {
            let xa = &x[a * n..(a + 1) * n];
            let fa = &mut f[a * n..(a + 1) * n];
            let la = self.lam[a];
            for ((fc, &xc), &lc) in fa.iter_mut().zip(xa).zip(self.lam) {
                *fc = (la + lc) * xc;
            }
            for i in 0..self.m {
                let w = y[i * n + a] * self.rinv[i];
                for (fc, &yc) in fa.iter_mut().zip(&y[i * n..(i + 1) * n]) {
                    *fc -= w * yc;
                }
            }
            fa[a] += self.q;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::format::scenario::{Actuator, Scenario};
    use crate::sweep::plan::{rk4_steps_per_interval, TimeScheme};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The tape the plan chooses for `s`.
    fn planned(s: &Scenario) -> Tape {
        match TimeScheme::for_scenario(s) {
            (TimeScheme::Paper(scheme), n_sub) => Tape::with_scheme(s, scheme, n_sub),
            other => panic!("the paper model's plan, got {other:?}"),
        }
    }

    /// A parked actuator (positions fixed), N = 1: the scalar Riccati equation
    /// −ṡ = 2λs + q − g s², g = B²/R, s(T) = q_f, has the closed form
    /// s(t) = s₊ + (s₋ − s₊)... written here through the roots r± of g s² − 2λ s − q = 0.
    fn scalar_closed_form(lam: f64, q: f64, g: f64, qf: f64, t: f64) -> f64 {
        // ds/dτ = q + 2λ s − g s², τ = T − t. Roots of −g s² + 2λ s + q: s1 > 0 > s2.
        let disc = (lam * lam + g * q).sqrt();
        let s1 = (lam + disc) / g;
        let s2 = (lam - disc) / g;
        // (s − s1)/(s − s2) = C e^{−g (s1 − s2) τ}
        let c = (qf - s1) / (qf - s2);
        let e = c * (-g * (s1 - s2) * t).exp();
        (s1 - e * s2) / (1.0 - e)
    }

    #[test]
    fn scalar_riccati_matches_its_closed_form() {
        let s = Scenario {
            modes: 1,
            diffusivity: 0.05,
            intervals: 60,
            state_weight: 2.0,
            terminal_weight: 0.3,
            actuators: vec![Actuator {
                start: 0.4,
                half_width: 0.1,
                control_weight: 0.2,
                gain: 1.5,
                ..Actuator::default()
            }],
            ..Scenario::default()
        };
        // RK4 along the sweep; both schemes at t = 0 (the splitting's S_j in between are its
        // second-order step-h sweep, S_N(0) the fourth-order extrapolation).
        let rk4 = Tape::with_steps_per_interval(&s, rk4_steps_per_interval(&s));
        for mut tape in [rk4, planned(&s)] {
            let xi = vec![0.4; 2 * tape.steps() + 1];
            tape.set_positions(&xi, false);
            tape.sweep().unwrap();
            let b = tape.b_at(1)[0];
            let g = b * b / 0.2;
            let lam = tape.lam[0];
            let along = if tape.scheme() == Scheme::Rk4 {
                vec![0, tape.steps() / 2, tape.steps()]
            } else {
                vec![]
            };
            for j in along {
                let tau = s.horizon - j as f64 * tape.step_size();
                let exact = scalar_closed_form(lam, 2.0, g, 0.3, tau);
                let got = tape.s_at(j)[0];
                assert!(
                    (got - exact).abs() < 1e-10 * exact,
                    "j={j}: {got} vs {exact}"
                );
            }
            let exact = scalar_closed_form(lam, 2.0, g, 0.3, s.horizon);
            let got = tape.s0()[0];
            let scheme = tape.scheme();
            // the splitting's step is chosen for SPLITTING_TOLERANCE
            let tol = if scheme == Scheme::Rk4 {
                1e-10
            } else {
                crate::sweep::plan::SPLITTING_TOLERANCE
            };
            assert!(
                (got - exact).abs() < tol * exact,
                "{scheme:?} S(0): {got} vs {exact}"
            );
        }
    }

    #[test]
    fn without_actuation_each_mode_decays_freely() {
        // B = 0 (footprint outside the domain): S is diagonal with
        // S_nn(t) = q (1 − e^{2λτ})/(−2λ) + q_f e^{2λτ}, τ = T − t.
        let s = Scenario {
            modes: 6,
            diffusivity: 0.03,
            actuators: vec![Actuator {
                start: 1.5,
                ..Actuator::default()
            }],
            ..Scenario::default()
        };
        let mut tape = planned(&s);
        tape.set_positions(&vec![1.5; 2 * tape.steps() + 1], false);
        tape.sweep().unwrap();
        let s0 = tape.s0();
        for n in 0..6 {
            let lam = tape.lam[n];
            let e = (2.0 * lam * s.horizon).exp();
            let exact = (1.0 - e) / (-2.0 * lam) + e;
            assert!((s0[n * 6 + n] - exact).abs() < 1e-11, "mode {}", n + 1);
            for c in 0..6 {
                if c != n {
                    assert_eq!(s0[n * 6 + c], 0.0);
                }
            }
        }
    }
}
