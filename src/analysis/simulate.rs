//! The closed loop under a guidance: the actuators follow ξ(t) and the optimal feedback
//! (paper, eq. 5) acts on the Galerkin state,
//!
//! ```text
//! Z' = A_N Z + B_N(ξ(t)) u,   u = −R⁻¹ B_Nᵀ S_N(t) Z,   Z(0) = Z0,
//! J  = ∫_0^{t_f} (Zᵀ Q Z + uᵀ R u) dt + Z(t_f)ᵀ Q_f Z(t_f)   (= Z0ᵀ S_N(0) Z0 in exact arithmetic)
//! ```
//!
//! integrated by RK4 on the Riccati sweep's own grid; S at a step's midpoint comes from the
//! cubic Hermite interpolant of S and dS/dt at the step ends (fourth-order, like RK4).

use serde::Serialize;

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::linalg::vector::dot;
use crate::model::galerkin;
use crate::objective::{Criterion, Objective};
use crate::sweep::plan::TimeScheme;

/// The closed-loop time series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// Times t_j = j·h of the Riccati grid.
    pub times: Vec<f64>,
    /// ‖Z(t_j)‖ (= ‖z(·, t_j)‖ in L²(0, 1), the basis being orthonormal).
    pub norms: Vec<f64>,
    /// Z(t_j), N coefficients each.
    pub states: Vec<Vec<f64>>,
    /// u(t_j), m values each.
    pub controls: Vec<Vec<f64>>,
    /// ξ(t_j), m values each.
    pub positions: Vec<Vec<f64>>,
    /// The accumulated cost J of the closed loop.
    pub cost: f64,
    /// Z0ᵀ S_N(0) Z0 under the solver's own time scheme, which J must equal (to the closed
    /// loop's discretisation error).
    pub predicted_cost: f64,
    /// The x grid of `field`.
    pub grid: Vec<f64>,
    /// Times of the rows of `field` (the interval boundaries).
    pub field_times: Vec<f64>,
    /// z(x, t) on `grid` at each of `field_times` (1D).
    pub field: Vec<Vec<f64>>,
    /// 2D: z(x, y, t) on `grid` × `grid` at each of `field_times`, rows by y (first y = 0),
    /// each row by x. Absent in 1D.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub field_2d: Vec<Vec<Vec<f64>>>,
}

pub use crate::format::scenario::{MAX_GRID_POINTS, MAX_GRID_POINTS_2D};

/// The largest `grid_points` [`simulate`] takes for `s`: [`MAX_GRID_POINTS`] on the interval,
/// [`MAX_GRID_POINTS_2D`] per axis on the square.
pub fn max_grid_points(s: &Scenario) -> usize {
    if s.dimension == 2 {
        MAX_GRID_POINTS_2D
    } else {
        MAX_GRID_POINTS
    }
}

/// Simulates the closed loop from `z0` (N = n^d coefficients) under `guidance` (K·m·d
/// values); the field is sampled at `grid_points` values per axis (2..=[`max_grid_points`])
/// at every interval boundary.
///
/// RK4 on the steps of the sweep of [`TimeScheme::for_closed_loop`] (a stable step), with S at
/// a step's midpoint from the cubic Hermite interpolant of S and dS/dt = −F(S) at the step
/// ends. `predicted_cost` is Z0ᵀ S_N(0) Z0 under the plan's own scheme.
pub fn simulate(
    s: &Scenario,
    guidance: &[f64],
    z0: &[f64],
    grid_points: usize,
) -> Result<Simulation> {
    let n = s.n_modes();
    let (m, w) = (s.m(), s.width());
    if z0.len() != n || z0.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "initial_condition",
            format!("got {} values", z0.len()),
            format!("{n} finite coefficients"),
        ));
    }
    let max_grid = max_grid_points(s);
    if !(2..=max_grid).contains(&grid_points) {
        return Err(Error::invalid(
            "grid_points",
            format!("got {grid_points}"),
            format!("a whole number in [2, {max_grid}]"),
        ));
    }
    let criterion = Criterion::Known(z0.to_vec());
    let mut objective = Objective::new(s, criterion.clone())?;
    let predicted_cost = objective.evaluate(guidance)?.pde;
    let (scheme, n_sub) = TimeScheme::for_closed_loop(s);
    if objective.time_scheme() != (scheme, n_sub) {
        objective = Objective::with_time_scheme(s, criterion, scheme, n_sub)?;
        objective.evaluate(guidance)?;
    }
    let sweep = objective.sweep();
    let (steps, h) = (sweep.steps(), sweep.step_size());
    let n2 = n * n;
    let a = sweep.generator(s);
    let rinv: Vec<f64> = s.actuators.iter().map(|a| 1.0 / a.control_weight).collect();
    let (q, qf) = (s.state_weight, s.terminal_weight);
    // dS/dt = −F(S, t) at every step end.
    let mut sdot = vec![0.0; (steps + 1) * n2];
    let mut y = vec![0.0; n * m];
    for j in 0..=steps {
        let f = &mut sdot[j * n2..(j + 1) * n2];
        sweep.riccati_rhs(sweep.s_at(j), sweep.b_at(2 * j), &mut y, f);
        f.iter_mut().for_each(|v| *v = -*v);
    }
    let n_sub = steps / s.intervals;
    let mut nodes = vec![0.0; (2 * steps + 1) * w];
    objective
        .motion()
        .nodes(guidance, objective.boundaries(), &mut nodes);
    // Right-hand side of (Z, J): Z' = A_N Z + B u, u = −R⁻¹ Bᵀ S Z, J' = Zᵀ Q Z + uᵀ R u,
    // with `sz` a scratch buffer for S Z.
    let rhs = |z: &[f64],
               smat: &[f64],
               b: &[f64],
               dz: &mut [f64],
               u: &mut [f64],
               sz: &mut [f64]|
     -> f64 {
        for (r, v) in sz.iter_mut().enumerate() {
            *v = dot(&smat[r * n..(r + 1) * n], z);
        }
        let sz = &*sz;
        let mut running = q * dot(z, z);
        for i in 0..m {
            u[i] = -rinv[i] * dot(&b[i * n..(i + 1) * n], sz);
            running += u[i] * u[i] / rinv[i];
        }
        for r in 0..n {
            let mut v = a.row_times(r, z);
            for i in 0..m {
                v += b[i * n + r] * u[i];
            }
            dz[r] = v;
        }
        running
    };
    let grid: Vec<f64> = (0..grid_points)
        .map(|j| j as f64 / (grid_points - 1) as f64)
        .collect();
    let mut out = Simulation {
        times: Vec::with_capacity(steps + 1),
        norms: Vec::with_capacity(steps + 1),
        states: Vec::with_capacity(steps + 1),
        controls: Vec::with_capacity(steps + 1),
        positions: Vec::with_capacity(steps + 1),
        cost: 0.0,
        predicted_cost,
        grid,
        field_times: Vec::with_capacity(s.intervals + 1),
        field: Vec::new(),
        field_2d: Vec::new(),
    };
    // 1D: the sines of the field's grid (2D draws its own, per axis)
    let table = galerkin::SineTable::new(if s.dimension == 2 { 0 } else { n }, &out.grid);
    let record = |j: usize, z: &[f64], u: &[f64], out: &mut Simulation| {
        let position = &nodes[2 * j * w..(2 * j + 1) * w];
        out.record(
            s,
            j as f64 * h,
            z,
            u,
            position,
            (j % n_sub == 0).then_some(&table),
        );
    };
    let mut z = z0.to_vec();
    let mut cost = 0.0;
    let mut k = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut zt = vec![0.0; n];
    let (mut u, mut scratch) = (vec![0.0; m], vec![0.0; m]);
    let mut sz = vec![0.0; n];
    let mut s_mid = vec![0.0; n2];
    for j in 0..steps {
        let (s0, s1) = (sweep.s_at(j), sweep.s_at(j + 1));
        hermite_midpoint(s0, s1, &sdot[j * n2..(j + 2) * n2], h, &mut s_mid);
        let (b0, bm, b1) = (
            sweep.b_at(2 * j),
            sweep.b_at(2 * j + 1),
            sweep.b_at(2 * j + 2),
        );
        let c1 = rhs(&z, s0, b0, &mut k[0], &mut u, &mut sz);
        record(j, &z, &u, &mut out);
        let mut c = [c1, 0.0, 0.0, 0.0];
        for st in 1..4 {
            let frac = if st == 3 { h } else { 0.5 * h };
            for r in 0..n {
                zt[r] = z[r] + frac * k[st - 1][r];
            }
            let (smat, b) = if st == 3 { (s1, b1) } else { (&s_mid[..], bm) };
            let (_, rest) = k.split_at_mut(st);
            c[st] = rhs(&zt, smat, b, &mut rest[0], &mut scratch, &mut sz);
        }
        for r in 0..n {
            z[r] += h / 6.0 * (k[0][r] + 2.0 * (k[1][r] + k[2][r]) + k[3][r]);
        }
        cost += h / 6.0 * (c[0] + 2.0 * (c[1] + c[2]) + c[3]);
        if !cost.is_finite() || z.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "closed-loop simulation",
                time: (j + 1) as f64 * h,
            });
        }
    }
    rhs(
        &z,
        sweep.s_at(steps),
        sweep.b_at(2 * steps),
        &mut k[0],
        &mut u,
        &mut sz,
    );
    record(steps, &z, &u, &mut out);
    cost += qf * dot(&z, &z);
    out.cost = cost;
    Ok(out)
}

impl Simulation {
    /// Appends the state at time `t`: ‖Z‖, Z, u, the positions, and (when a `snapshot` is
    /// asked for) z on the grid, whose sines are `snapshot` (on the grid × grid in 2D).
    fn record(
        &mut self,
        s: &Scenario,
        t: f64,
        z: &[f64],
        u: &[f64],
        position: &[f64],
        snapshot: Option<&galerkin::SineTable>,
    ) {
        self.times.push(t);
        self.norms.push(dot(z, z).sqrt());
        self.states.push(z.to_vec());
        self.controls.push(u.to_vec());
        self.positions.push(position.to_vec());
        if let Some(table) = snapshot {
            self.field_times.push(t);
            if s.dimension == 2 {
                self.field_2d
                    .push(galerkin::field_2d(z, s.modes, &self.grid, &self.grid));
            } else {
                self.field.push(galerkin::field_on(z, table));
            }
        }
    }
}

/// S at the midpoint of a step of length `h` from the cubic Hermite interpolant of S and Ṡ at
/// its ends (`sdot` holds Ṡ at the start, then at the end).
fn hermite_midpoint(s0: &[f64], s1: &[f64], sdot: &[f64], h: f64, out: &mut [f64]) {
    let (d0, d1) = sdot.split_at(out.len());
    for (idx, o) in out.iter_mut().enumerate() {
        *o = 0.5 * (s0[idx] + s1[idx]) + h / 8.0 * (d0[idx] - d1[idx]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::optimize::default_starts;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn closed_loop_cost_equals_the_riccati_prediction() {
        let s = Scenario::default();
        let p = default_starts(&s)[5].guidance.clone();
        let z0: Vec<f64> = (0..s.modes).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let sim = simulate(&s, &p, &z0, 51).unwrap();
        let rel = (sim.cost - sim.predicted_cost).abs() / sim.predicted_cost;
        assert!(
            rel < 1e-6,
            "{} vs {} ({rel:e})",
            sim.cost,
            sim.predicted_cost
        );
        assert_eq!(sim.field.len(), s.intervals + 1);
        assert!(sim.norms[0] > *sim.norms.last().unwrap());
    }

    /// The page's fewest points ([`crate::format::schema::SAMPLING`]) is the closed loop's
    /// least grid: one fewer is refused.
    #[test]
    fn the_fewest_sampling_points_are_the_least_grid_the_closed_loop_takes() {
        let fewest = crate::format::schema::SAMPLING.fewest_points;
        let s = Scenario::default();
        let (p, z0) = (vec![0.0; s.intervals], vec![1.0; s.modes]);
        assert!(simulate(&s, &p, &z0, fewest).is_ok());
        let e = simulate(&s, &p, &z0, fewest - 1).unwrap_err().to_string();
        assert!(e.starts_with("grid_points"), "{e}");
    }
}
