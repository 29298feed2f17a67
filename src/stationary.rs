//! Stationary actuators (paper, Remark 3): what the team costs when it does not move.
//!
//! Parking means p ≡ 0 and α = 0, so ξ(t) = ξ0 and the mobility cost reduces to
//! Σ_i q_i ξ0,i² t_f + q_f,i (ξ0,i − ξ_f,i)² (zero for the paper's example). The best stationary
//! placement minimises a_IC² λ_max(S_N(0; ξ)) + that cost over ξ ∈ [0, 1]^m, here by
//! coordinate sweeps: a scan of [`SCAN_POINTS`] positions per actuator followed by a
//! golden-section refinement, repeated until a sweep no longer improves the cost.

use serde::Serialize;

use crate::error::Result;
use crate::objective::{Criterion, Objective};
use crate::scenario::Scenario;

/// Positions scanned per actuator and sweep.
pub const SCAN_POINTS: usize = 41;
/// Largest number of coordinate sweeps.
pub const MAX_SWEEPS: usize = 6;

/// The cost of a parked team.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parked {
    /// The positions.
    pub positions: Vec<f64>,
    /// Total cost (PDE part + parked mobility cost).
    pub total: f64,
    /// PDE part: a_IC² λ_max, or Z0ᵀ S_N(0) Z0 for P1.
    pub pde: f64,
    /// λ_max(S_N(0)).
    pub lambda_max: f64,
}

fn parked_scenario(s: &Scenario, positions: &[f64]) -> Scenario {
    let mut t = s.clone();
    for (a, &x) in t.actuators.iter_mut().zip(positions) {
        a.start = x;
        a.drift = 0.0;
    }
    t
}

/// Evaluates parked teams of one scenario at any positions.
pub struct Parking {
    scenario: Scenario,
    objective: Objective,
    zero: Vec<f64>,
}

impl Parking {
    /// Prepares the evaluator (drift set to 0 for every actuator).
    pub fn new(s: &Scenario, criterion: Criterion) -> Result<Parking> {
        let scenario = parked_scenario(s, &s.actuators.iter().map(|a| a.start).collect::<Vec<_>>());
        let objective = Objective::new(&scenario, criterion)?;
        let zero = vec![0.0; objective.dim()];
        Ok(Parking {
            scenario,
            objective,
            zero,
        })
    }

    /// The cost of parking at `positions`.
    pub fn cost(&mut self, positions: &[f64]) -> Result<Parked> {
        let sc = parked_scenario(&self.scenario, positions);
        // Only the starts changed: rebuild the (cheap) motion, keep the tape buffers.
        self.objective.set_starts(&sc);
        let ev = self.objective.evaluate(&self.zero)?;
        Ok(Parked {
            positions: positions.to_vec(),
            total: ev.total,
            pde: ev.pde,
            lambda_max: ev.lambda_max,
        })
    }
}

/// The cost of parking every actuator at its start (p ≡ 0, α = 0).
pub fn parked_at_start(s: &Scenario, criterion: Criterion) -> Result<Parked> {
    let starts: Vec<f64> = s.actuators.iter().map(|a| a.start).collect();
    Parking::new(s, criterion)?.cost(&starts)
}

/// The best stationary placement in [0, 1]^m, from the actuators' starts (clamped to [0, 1]).
pub fn best_placement(s: &Scenario, criterion: Criterion) -> Result<Parked> {
    let mut parking = Parking::new(s, criterion)?;
    let mut x: Vec<f64> = s
        .actuators
        .iter()
        .map(|a| a.start.clamp(0.0, 1.0))
        .collect();
    let mut best = parking.cost(&x)?;
    for _ in 0..MAX_SWEEPS {
        let before = best.total;
        for i in 0..x.len() {
            let mut f = |v: f64, x: &mut Vec<f64>| -> Result<f64> {
                x[i] = v;
                Ok(parking.cost(x)?.total)
            };
            let (mut arg, mut val) = (x[i], best.total);
            for j in 0..SCAN_POINTS {
                let v = j as f64 / (SCAN_POINTS - 1) as f64;
                let c = f(v, &mut x)?;
                if c < val {
                    (arg, val) = (v, c);
                }
            }
            // Golden-section search on the bracket around the best scanned point.
            let step = 1.0 / (SCAN_POINTS - 1) as f64;
            let (mut lo, mut hi) = ((arg - step).max(0.0), (arg + step).min(1.0));
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
            let (mut fc, mut fd) = (f(c, &mut x)?, f(d, &mut x)?);
            while hi - lo > 1e-9 {
                if fc < fd {
                    (hi, d, fd) = (d, c, fc);
                    c = hi - g * (hi - lo);
                    fc = f(c, &mut x)?;
                } else {
                    (lo, c, fc) = (c, d, fd);
                    d = lo + g * (hi - lo);
                    fd = f(d, &mut x)?;
                }
            }
            let mid = 0.5 * (lo + hi);
            let fm = f(mid, &mut x)?;
            if fm < val {
                (arg, val) = (mid, fm);
            }
            x[i] = arg;
            best = parking.cost(&x)?;
            debug_assert!(best.total <= val + 1e-12);
        }
        if before - best.total <= 1e-12 * (1.0 + best.total.abs()) {
            break;
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_single_placement_of_the_paper_example_is_central_and_beats_off_centre() {
        let s = Scenario::default();
        let best = best_placement(&s, Criterion::WorstCase).unwrap();
        let off = parked_at_start(
            &Scenario {
                actuators: vec![crate::scenario::Actuator {
                    start: 0.2,
                    ..Default::default()
                }],
                ..Scenario::default()
            },
            Criterion::WorstCase,
        )
        .unwrap();
        assert!(best.total <= off.total);
        // Symmetry: the best placement is symmetric about 1/2 (the minimiser or its mirror).
        let mirror = parked_at_start(
            &Scenario {
                actuators: vec![crate::scenario::Actuator {
                    start: 1.0 - best.positions[0],
                    ..Default::default()
                }],
                ..Scenario::default()
            },
            Criterion::WorstCase,
        )
        .unwrap();
        assert!((mirror.total - best.total).abs() < 1e-9 * best.total);
    }
}
