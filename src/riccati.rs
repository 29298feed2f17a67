//! The Riccati sweep (paper, eqs. 11–12), backward in time, recorded on a tape for the adjoint.
//!
//! ```text
//! −dS/dt = AᵀS + SA + Q − S B R⁻¹ Bᵀ S,   S(t_f) = Q_f
//! ```
//!
//! Discretisation: classical RK4 in reversed time τ = t_f − t with M = K·n_sub equal steps
//! h = t_f/M, B(ξ(t)) evaluated at the exact actuator positions at the step ends and midpoint.
//! With F(X, t) = AX + XA + Q − Y R⁻¹ Yᵀ, Y = X B(t) (A diagonal, so AX + XA is (λ_a+λ_b)X_ab,
//! and the quadratic term is a rank-m product), step j goes from S_{j+1} at t_{j+1} to S_j:
//!
//! ```text
//! X1 = S_{j+1}          k1 = F(X1, t_{j+1})
//! X2 = X1 + h/2 k1      k2 = F(X2, t_j + h/2)
//! X3 = X1 + h/2 k2      k3 = F(X3, t_j + h/2)
//! X4 = X1 + h k3        k4 = F(X4, t_j)
//! S_j = X1 + h/6 (k1 + 2k2 + 2k3 + k4)
//! ```
//!
//! Every stage input X and product Y is stored, so the reverse sweep in [`crate::adjoint`]
//! needs no recomputation. All buffers are allocated once per tape; the time loop allocates
//! nothing.

use crate::error::{Error, Result};
use crate::galerkin;
use crate::scenario::Scenario;

/// Fewest RK4 steps per guidance interval (the accuracy floor; see the convergence study).
pub const MIN_STEPS_PER_INTERVAL: usize = 5;
/// Largest h·ρ allowed for the stiffness bound ρ of [`stiffness`] (classical RK4 is
/// stable up to about 2.78 on the negative real axis).
pub const MAX_STIFF_STEP: f64 = 2.4;

/// Stiffness bound ρ of the Riccati right-hand side, split into its diffusion part
/// 2a(Nπ)² and its quadratic part 2‖S‖‖G‖, with ‖S(t)‖ ≤ w_f + w·t_f (the cost without
/// control bounds it) and ‖G‖ ≤ Σ_i b_i² max_ξ ‖B̂_i(ξ)‖² / R_i, B̂_i the unit-gain input
/// column. The maximum over ξ ∈ [0, 1] is taken on 16N + 64 equally spaced positions (so the
/// highest harmonic turns by at most π/16 between them and the sampled maximum is within
/// about 2 % of the true one) and enlarged by 10 %; it never exceeds min(2N, 1/(2w_i))
/// (|⟨φ_n, K_i⟩| ≤ √2, and Bessel's inequality).
pub fn stiffness(s: &Scenario) -> (f64, f64) {
    let n = s.modes as f64 * std::f64::consts::PI;
    let diffusion = 2.0 * s.diffusivity * n * n;
    let s_bound = s.terminal_weight + s.state_weight * s.horizon;
    let mut col = vec![0.0; s.modes];
    let g_bound: f64 = s
        .actuators
        .iter()
        .map(|a| {
            let mut max_norm2 = 0.0f64;
            let grid = 16 * s.modes + 64;
            for j in 0..=grid {
                let xi = j as f64 / grid as f64;
                galerkin::input_column(1.0, a.half_width, xi, &mut col, None);
                max_norm2 = max_norm2.max(col.iter().map(|c| c * c).sum());
            }
            let bound = (1.1 * max_norm2).min((2.0 * s.modes as f64).min(0.5 / a.half_width));
            a.gain * a.gain * bound / a.control_weight
        })
        .sum();
    (diffusion, 2.0 * s_bound * g_bound)
}

/// RK4 steps per guidance interval: at least [`MIN_STEPS_PER_INTERVAL`]
/// (accuracy, see the convergence study in the README), and enough that h·ρ ≤
/// [`MAX_STIFF_STEP`] for the stiffness bound ρ of [`stiffness`],
/// which keeps every step inside classical RK4's stability region.
pub fn steps_per_interval(s: &Scenario) -> usize {
    let interval = s.horizon / s.intervals as f64;
    let (d, q) = stiffness(s);
    let by_stability = (interval * (d + q) / MAX_STIFF_STEP).ceil();
    let by_stability = if by_stability.is_finite() && by_stability < 1e9 {
        by_stability as usize
    } else {
        usize::MAX / 4
    };
    by_stability.max(MIN_STEPS_PER_INTERVAL)
}

/// Total RK4 steps of the Riccati sweep, K · [`steps_per_interval`].
pub fn time_steps(s: &Scenario) -> usize {
    steps_per_interval(s).saturating_mul(s.intervals)
}

/// Recorded Riccati sweep: the model, the input matrices at every node, and every stage.
#[derive(Debug, Clone)]
pub struct Tape {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) steps: usize,
    pub(crate) h: f64,
    pub(crate) lam: Vec<f64>,
    pub(crate) q: f64,
    pub(crate) qf: f64,
    pub(crate) rinv: Vec<f64>,
    gains: Vec<f64>,
    widths: Vec<f64>,
    /// B at node j (t = j·h/2), column i: `b[j·nm + i·n + a]`.
    pub(crate) b: Vec<f64>,
    /// dB/dξ_i at node j, same layout (filled only when derivatives are requested).
    pub(crate) db: Vec<f64>,
    /// S_j at t_j = j·h, j = 0..=M.
    pub(crate) s: Vec<f64>,
    /// Stage inputs X2, X3, X4 of step j: `x[(3j + st)·n²]`.
    pub(crate) x: Vec<f64>,
    /// Products Y = X B for the four stages of step j: `y[(4j + st)·nm]`.
    pub(crate) y: Vec<f64>,
    k: [Vec<f64>; 4],
}

impl Tape {
    /// Allocates a tape for the scenario.
    pub fn new(s: &Scenario) -> Tape {
        Tape::with_steps_per_interval(s, steps_per_interval(s))
    }

    /// Allocates a tape with a given number of RK4 steps per guidance interval (for
    /// convergence studies; [`Tape::new`] uses [`steps_per_interval`]).
    pub fn with_steps_per_interval(s: &Scenario, n_sub: usize) -> Tape {
        let n = s.modes;
        let m = s.m();
        let steps = n_sub.max(1) * s.intervals;
        let nodes = 2 * steps + 1;
        let n2 = n * n;
        Tape {
            n,
            m,
            steps,
            h: s.horizon / steps as f64,
            lam: galerkin::eigenvalues(n, s.diffusivity),
            q: s.state_weight,
            qf: s.terminal_weight,
            rinv: s.actuators.iter().map(|a| 1.0 / a.control_weight).collect(),
            gains: s.actuators.iter().map(|a| a.gain).collect(),
            widths: s.actuators.iter().map(|a| a.half_width).collect(),
            b: vec![0.0; nodes * n * m],
            db: vec![0.0; nodes * n * m],
            s: vec![0.0; (steps + 1) * n2],
            x: vec![0.0; 3 * steps * n2],
            y: vec![0.0; 4 * steps * n * m],
            k: [vec![0.0; n2], vec![0.0; n2], vec![0.0; n2], vec![0.0; n2]],
        }
    }

    /// Number of RK4 steps M.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Step size h.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// S at t_j = j·h (row-major N×N).
    pub fn s_at(&self, j: usize) -> &[f64] {
        let n2 = self.n * self.n;
        &self.s[j * n2..(j + 1) * n2]
    }

    /// S_N(0).
    pub fn s0(&self) -> &[f64] {
        self.s_at(0)
    }

    /// B at node j (t = j·h/2), the m columns one after the other.
    pub fn b_at(&self, node: usize) -> &[f64] {
        let nm = self.n * self.m;
        &self.b[node * nm..(node + 1) * nm]
    }

    /// Fills B (and dB/dξ if `derivative`) at every node from the positions `xi_nodes[j·m + i]`.
    pub fn set_positions(&mut self, xi_nodes: &[f64], derivative: bool) {
        let (n, m) = (self.n, self.m);
        for j in 0..2 * self.steps + 1 {
            for i in 0..m {
                let o = (j * m + i) * n;
                let col = &mut self.b[o..o + n];
                if derivative {
                    galerkin::input_column(
                        self.gains[i],
                        self.widths[i],
                        xi_nodes[j * m + i],
                        col,
                        Some(&mut self.db[o..o + n]),
                    );
                } else {
                    galerkin::input_column(
                        self.gains[i],
                        self.widths[i],
                        xi_nodes[j * m + i],
                        col,
                        None,
                    );
                }
            }
        }
    }

    /// Runs the backward sweep from S(t_f) = Q_f, using the input matrices set by
    /// [`Tape::set_positions`]. Fails with [`Error::NonFinite`] if S stops being finite.
    pub fn sweep(&mut self) -> Result<()> {
        let (n, m, h) = (self.n, self.m, self.h);
        let (n2, nm) = (n * n, n * m);
        let steps = self.steps;
        {
            let last = &mut self.s[steps * n2..];
            last.fill(0.0);
            for a in 0..n {
                last[a * n + a] = self.qf;
            }
        }
        let [k1, k2, k3, k4] = &mut self.k;
        for j in (0..steps).rev() {
            let (s_lo, s_hi) = self.s.split_at_mut((j + 1) * n2);
            let x1 = &s_hi[..n2];
            let s_out = &mut s_lo[j * n2..];
            let xs = &mut self.x[3 * j * n2..3 * (j + 1) * n2];
            let ys = &mut self.y[4 * j * nm..4 * (j + 1) * nm];
            let (x2, rest) = xs.split_at_mut(n2);
            let (x3, x4) = rest.split_at_mut(n2);
            let (y1, rest) = ys.split_at_mut(nm);
            let (y2, rest) = rest.split_at_mut(nm);
            let (y3, y4) = rest.split_at_mut(nm);
            let b_end = &self.b[(2 * j + 2) * nm..(2 * j + 3) * nm];
            let b_mid = &self.b[(2 * j + 1) * nm..(2 * j + 2) * nm];
            let b_start = &self.b[2 * j * nm..(2 * j + 1) * nm];
            let model = Model {
                n,
                m,
                lam: &self.lam,
                q: self.q,
                rinv: &self.rinv,
            };
            model.rhs(x1, b_end, y1, k1);
            axpy_into(x2, x1, 0.5 * h, k1);
            model.rhs(x2, b_mid, y2, k2);
            axpy_into(x3, x1, 0.5 * h, k2);
            model.rhs(x3, b_mid, y3, k3);
            axpy_into(x4, x1, h, k3);
            model.rhs(x4, b_start, y4, k4);
            let c = h / 6.0;
            let mut trace = 0.0;
            for idx in 0..n2 {
                s_out[idx] = x1[idx] + c * (k1[idx] + 2.0 * (k2[idx] + k3[idx]) + k4[idx]);
            }
            for a in 0..n {
                trace += s_out[a * n + a];
            }
            if !trace.is_finite() {
                return Err(Error::NonFinite {
                    stage: "Riccati sweep",
                    time: j as f64 * h,
                });
            }
        }
        if self.s0().iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "Riccati sweep",
                time: 0.0,
            });
        }
        Ok(())
    }
}

/// out = x + c·k
fn axpy_into(out: &mut [f64], x: &[f64], c: f64, k: &[f64]) {
    for ((o, &a), &b) in out.iter_mut().zip(x).zip(k) {
        *o = a + c * b;
    }
}

/// The pieces of the Riccati right-hand side that do not change along the sweep.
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

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::scenario::{Actuator, Scenario};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
        let mut tape = Tape::new(&s);
        let xi = vec![0.4; 2 * tape.steps() + 1];
        tape.set_positions(&xi, false);
        tape.sweep().unwrap();
        let b = tape.b_at(0)[0];
        let g = b * b / 0.2;
        let lam = tape.lam[0];
        for j in [0, tape.steps() / 2, tape.steps()] {
            let tau = s.horizon - j as f64 * tape.step_size();
            let exact = scalar_closed_form(lam, 2.0, g, 0.3, tau);
            let got = tape.s_at(j)[0];
            assert!(
                (got - exact).abs() < 1e-10 * exact,
                "j={j}: {got} vs {exact}"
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
        let mut tape = Tape::new(&s);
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

    #[test]
    fn paper_example_time_step_is_set_by_accuracy_not_stability() {
        let s = Scenario::default();
        assert_eq!(steps_per_interval(&s), MIN_STEPS_PER_INTERVAL);
        let stiff = Scenario {
            diffusivity: 1.0,
            modes: 32,
            ..Scenario::default()
        };
        let h = stiff.horizon / (time_steps(&stiff) as f64);
        let (d, q) = stiffness(&stiff);
        assert!(d > q && h * (d + q) <= MAX_STIFF_STEP + 1e-12);
    }
}
