//! Actuator motion ξ' = αξ + βp with piecewise-constant guidance, solved exactly (paper, eq. 16),
//! and the mobility cost
//!
//! ```text
//! J_m = Σ_i ∫_0^{t_f} (q_i ξ_i² + γ_i p_i²) dt + q_f,i (ξ_i(t_f) − ξ_f,i)²
//! ```
//!
//! integrated exactly. On interval k, with s the time since t_k,
//! ξ(t_k + s) = E(s) ξ_k + β p_k Φ(s), E(s) = e^{αs}, Φ(s) = (e^{αs} − 1)/α (= s when α = 0).

use crate::format::scenario::Scenario;

/// f1(x) = (eˣ − 1)/x, accurate near 0.
fn f1(x: f64) -> f64 {
    if x.abs() < 1e-5 {
        1.0 + x / 2.0 + x * x / 6.0
    } else {
        x.exp_m1() / x
    }
}

/// The three interval integrals of the motion, for x = αΔ:
/// ∫E² = Δ·f1(2x), ∫EΦ = Δ²·Σ_{k≥1} (2^k−1) x^{k−1}/(k+1)!, ∫Φ² = Δ³·Σ_{k≥2} (2^k−2) x^{k−2}/(k+1)!.
/// The series are used for |x| ≤ 1/2 (no cancellation); the closed forms otherwise.
fn interval_integrals(alpha: f64, delta: f64) -> (f64, f64, f64) {
    let x = alpha * delta;
    let iee = delta * f1(2.0 * x);
    if x.abs() <= 0.5 {
        let (mut ie_phi, mut iphi2) = (0.0, 0.0);
        let mut c = 0.5; // x^{k-1}/(k+1)! at k = 1
        for k in 1..40 {
            ie_phi += (2f64.powi(k) - 1.0) * c;
            c *= x / (k as f64 + 2.0);
        }
        let mut c = 1.0 / 6.0; // x^{k-2}/(k+1)! at k = 2
        for k in 2..40 {
            iphi2 += (2f64.powi(k) - 2.0) * c;
            c *= x / (k as f64 + 2.0);
        }
        (iee, delta * delta * ie_phi, delta.powi(3) * iphi2)
    } else {
        let phi = delta * f1(x);
        let ie_phi = (iee - phi) / alpha;
        let iphi2 = (iee - 2.0 * phi + delta) / (alpha * alpha);
        (iee, ie_phi, iphi2)
    }
}

/// Per-actuator constants of the exact motion on one interval.
#[derive(Debug, Clone)]
struct Axis {
    beta: f64,
    xi0: f64,
    q: f64,
    qf: f64,
    target: f64,
    gamma: f64,
    /// E(s_r), Φ(s_r) at the sub-step nodes s_r = r·h/2, r = 0..=2·n_sub.
    e_nodes: Vec<f64>,
    phi_nodes: Vec<f64>,
    iee: f64,
    ie_phi: f64,
    iphi2: f64,
}

/// Exact actuator motion and mobility cost on the guidance grid of a scenario.
///
/// Layouts: guidance `p[k·m + i]` (K rows of m); boundaries `xi[k·m + i]`, k = 0..=K;
/// nodes `xi[j·m + i]` at t = j·h/2, j = 0..=2M, M = K·n_sub RK4 steps of size h.
#[derive(Debug, Clone)]
pub struct Motion {
    m: usize,
    k: usize,
    n_sub: usize,
    delta: f64,
    axes: Vec<Axis>,
}

impl Motion {
    /// Precomputes the interval constants, for the boundaries and the mobility cost (sampled
    /// at one time step per interval; a sweep's tape uses [`Motion::with_steps_per_interval`]
    /// with its own step count).
    pub fn new(s: &Scenario) -> Motion {
        Motion::with_steps_per_interval(s, 1)
    }

    /// The motion sampled for `n_sub` RK4 steps per interval (see [`crate::sweep::paper::Tape`]).
    pub fn with_steps_per_interval(s: &Scenario, n_sub: usize) -> Motion {
        let n_sub = n_sub.max(1);
        let delta = s.horizon / s.intervals as f64;
        let h2 = delta / (2 * n_sub) as f64;
        let axes = s
            .actuators
            .iter()
            .map(|a| {
                let nodes = 0..=2 * n_sub;
                let e_nodes = nodes
                    .clone()
                    .map(|r| (a.drift * r as f64 * h2).exp())
                    .collect();
                let phi_nodes = nodes
                    .map(|r| {
                        let t = r as f64 * h2;
                        t * f1(a.drift * t)
                    })
                    .collect();
                let (iee, ie_phi, iphi2) = interval_integrals(a.drift, delta);
                Axis {
                    beta: a.steering,
                    xi0: a.start,
                    q: a.position_weight,
                    qf: a.terminal_position_weight,
                    target: a.target,
                    gamma: a.guidance_weight,
                    e_nodes,
                    phi_nodes,
                    iee,
                    ie_phi,
                    iphi2,
                }
            })
            .collect();
        Motion {
            m: s.m(),
            k: s.intervals,
            n_sub,
            delta,
            axes,
        }
    }

    /// Moves actuator i's initial position ξ0.
    pub fn set_start(&mut self, i: usize, xi0: f64) {
        self.axes[i].xi0 = xi0;
    }

    /// Number of nodes 2M + 1 at which the Riccati sweep needs ξ.
    pub fn node_count(&self) -> usize {
        2 * self.k * self.n_sub + 1
    }

    /// Positions at the interval boundaries, (K+1)·m values.
    pub fn boundaries(&self, p: &[f64], xi: &mut [f64]) {
        let (m, last) = (self.m, 2 * self.n_sub);
        for (i, ax) in self.axes.iter().enumerate() {
            xi[i] = ax.xi0;
            for k in 0..self.k {
                xi[(k + 1) * m + i] =
                    ax.e_nodes[last] * xi[k * m + i] + ax.beta * p[k * m + i] * ax.phi_nodes[last];
            }
        }
    }

    /// Interval and offset of node j: interval min(j / 2n_sub, K − 1).
    fn locate(&self, j: usize) -> (usize, usize) {
        let k = (j / (2 * self.n_sub)).min(self.k - 1);
        (k, j - 2 * self.n_sub * k)
    }

    /// Positions at the sub-step nodes, from the guidance and the boundary positions.
    pub fn nodes(&self, p: &[f64], bounds: &[f64], xi: &mut [f64]) {
        let m = self.m;
        for j in 0..self.node_count() {
            let (k, r) = self.locate(j);
            for (i, ax) in self.axes.iter().enumerate() {
                xi[j * m + i] =
                    ax.e_nodes[r] * bounds[k * m + i] + ax.beta * p[k * m + i] * ax.phi_nodes[r];
            }
        }
    }

    /// The mobility cost J_m, integrated exactly.
    pub fn mobility_cost(&self, p: &[f64], bounds: &[f64]) -> f64 {
        let m = self.m;
        let mut total = 0.0;
        for (i, ax) in self.axes.iter().enumerate() {
            for k in 0..self.k {
                let (x, bp) = (bounds[k * m + i], ax.beta * p[k * m + i]);
                total += ax.q * (x * x * ax.iee + 2.0 * x * bp * ax.ie_phi + bp * bp * ax.iphi2)
                    + ax.gamma * p[k * m + i] * p[k * m + i] * self.delta;
            }
            let e = bounds[self.k * m + i] - ax.target;
            total += ax.qf * e * e;
        }
        total
    }

    /// Reverse sweep of the motion: given ∂f/∂ξ at the nodes (`g_nodes`), adds the mobility
    /// cost's own derivatives (weighted by `mobility_weight`, 0 or 1) and returns ∂f/∂p in
    /// `g_p` and ∂f/∂ξ0 in the return value.
    ///
    /// ```text
    /// p̄_k = ∂J/∂p_k + β Φ(Δ) ξ̄_{k+1} + Σ_{nodes r of k} ḡ_r β Φ(s_r)
    /// ξ̄_k = ∂J/∂ξ_k + E(Δ) ξ̄_{k+1} + Σ_{nodes r of k} ḡ_r E(s_r)
    /// ```
    pub fn reverse(
        &self,
        p: &[f64],
        bounds: &[f64],
        g_nodes: &[f64],
        mobility_weight: f64,
        g_p: &mut [f64],
    ) -> Vec<f64> {
        let (m, last) = (self.m, 2 * self.n_sub);
        let mut g_xi0 = vec![0.0; m];
        for (i, ax) in self.axes.iter().enumerate() {
            let mut xbar = mobility_weight * 2.0 * ax.qf * (bounds[self.k * m + i] - ax.target);
            for k in (0..self.k).rev() {
                let (x, pk) = (bounds[k * m + i], p[k * m + i]);
                let bp = ax.beta * pk;
                let mut pbar = mobility_weight
                    * (ax.q * (2.0 * x * ax.beta * ax.ie_phi + 2.0 * bp * ax.beta * ax.iphi2)
                        + 2.0 * ax.gamma * pk * self.delta);
                let mut nbar = mobility_weight * ax.q * (2.0 * x * ax.iee + 2.0 * bp * ax.ie_phi);
                pbar += ax.beta * ax.phi_nodes[last] * xbar;
                nbar += ax.e_nodes[last] * xbar;
                let r_end = if k == self.k - 1 { last } else { last - 1 };
                let j0 = k * last;
                for r in 0..=r_end {
                    let g = g_nodes[(j0 + r) * m + i];
                    pbar += g * ax.beta * ax.phi_nodes[r];
                    nbar += g * ax.e_nodes[r];
                }
                g_p[k * m + i] = pbar;
                xbar = nbar;
            }
            g_xi0[i] = xbar;
        }
        g_xi0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::format::scenario::Actuator;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn interval_integrals_agree_across_the_series_switch() {
        for &a in &[0.0, 1e-9, 1e-3, 0.3, -0.3, 0.49, 0.51, 2.0, -7.0] {
            let d = 1.0;
            let (iee, iep, ipp) = interval_integrals(a, d);
            // Simpson reference
            let n = 20000;
            let h = d / n as f64;
            let e = |s: f64| (a * s).exp();
            let phi = |s: f64| s * f1(a * s);
            let mut r = [0.0; 3];
            for j in 0..=n {
                let s = j as f64 * h;
                let w = if j == 0 || j == n {
                    1.0
                } else if j % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                r[0] += w * e(s) * e(s);
                r[1] += w * e(s) * phi(s);
                r[2] += w * phi(s) * phi(s);
            }
            for (x, y) in [iee, iep, ipp].iter().zip(r.iter().map(|v| v * h / 3.0)) {
                assert!(
                    (x - y).abs() < 1e-11 * (1.0 + y.abs()),
                    "alpha={a}: {x} vs {y}"
                );
            }
        }
    }

    #[test]
    fn motion_matches_the_exact_solution_for_constant_guidance() {
        let s = Scenario {
            intervals: 4,
            actuators: vec![Actuator {
                drift: -0.7,
                steering: 2.0,
                start: 0.3,
                ..Actuator::default()
            }],
            ..Scenario::default()
        };
        let mo = Motion::new(&s);
        let p = vec![0.25; 4];
        let mut b = vec![0.0; 5];
        mo.boundaries(&p, &mut b);
        let mut nodes = vec![0.0; mo.node_count()];
        mo.nodes(&p, &b, &mut nodes);
        // ξ(t) = e^{αt} ξ0 + βp (e^{αt} − 1)/α
        let exact = |t: f64| (-0.7 * t).exp() * 0.3 + 2.0 * 0.25 * ((-0.7 * t).exp() - 1.0) / -0.7;
        let nn = mo.node_count();
        for (j, x) in nodes.iter().enumerate() {
            let t = j as f64 / (nn - 1) as f64;
            assert!((x - exact(t)).abs() < 1e-14, "node {j}");
        }
    }
}
