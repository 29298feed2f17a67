//! Stationary actuators (paper, Remark 3): what the team costs when it does not move.
//!
//! Parking means p ≡ 0 and α = 0, so ξ(t) = ξ0 and the mobility cost reduces to
//! Σ_i q_i ξ0,i² t_f + q_f,i (ξ0,i − ξ_f,i)² (zero for the paper's example). The best stationary
//! placement minimises a_IC² λ_max(S_N(0; ξ)) + that cost over ξ ∈ [0, 1]^m, here by
//! coordinate sweeps: a scan of [`SCAN_POINTS`] positions per actuator followed by a
//! golden-section refinement, repeated until a sweep no longer improves the cost.
//!
//! In 2D the positions are the m·2 coordinates (actuator-major: ξ_1x, ξ_1y, ξ_2x, …) and the
//! search is over [0, 1]^(2m): the same coordinate sweeps, one coordinate at a time, so the
//! scan of an x coordinate crosses the square at the actuator's current y.

use serde::Serialize;

use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::objective::{Criterion, Objective};

/// Positions scanned per actuator and sweep.
pub const SCAN_POINTS: usize = 41;
/// Largest number of coordinate sweeps.
pub const MAX_SWEEPS: usize = 6;

/// The cost of a parked team.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Parked {
    /// The positions (m·d values, actuator-major).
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
    let d = s.dimension;
    for (i, x) in positions.chunks_exact(d).enumerate() {
        t.set_start(i, x);
    }
    for a in t.actuators.iter_mut().chain(t.actuators_y.iter_mut()) {
        a.drift = 0.0;
    }
    t
}

/// Every actuator's start, m·d values (actuator-major).
fn starts(s: &Scenario) -> Vec<f64> {
    (0..s.m()).flat_map(|i| s.start_of(i)).collect()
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
        let scenario = parked_scenario(s, &starts(s));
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
    Parking::new(s, criterion)?.cost(&starts(s))
}

/// The best stationary placement in [0, 1]^m, from the actuators' starts (clamped to [0, 1]):
/// [`PlacementSearch`] run to the end.
pub fn best_placement(s: &Scenario, criterion: Criterion) -> Result<Parked> {
    let mut search = PlacementSearch::new(s, criterion)?;
    while !search.step()? {}
    Ok(search.best().clone())
}

/// Where a [`PlacementSearch`] is in its coordinate sweep over actuator `i`.
enum Phase {
    /// Scanning position `j` of [`SCAN_POINTS`]; (`arg`, `val`) is the best so far.
    Scan { j: usize, arg: f64, val: f64 },
    /// Golden-section search on [lo, hi] with inner points c < d; `fc` once c is evaluated,
    /// and the search proper once d is too.
    Golden {
        lo: f64,
        hi: f64,
        c: f64,
        d: f64,
        fc: Option<f64>,
        fd: Option<f64>,
        arg: f64,
        val: f64,
    },
    /// The midpoint of the final bracket, against the best point so far (`arg`, `val`).
    Mid { mid: f64, arg: f64, val: f64 },
    /// Actuator `i` moves to `arg` and the team is evaluated there.
    Commit { arg: f64 },
}

/// The best stationary placement as a search that can be driven one cost evaluation at a
/// time (so that a browser worker can slice it and cancel it between two evaluations).
///
/// Coordinate sweeps minimise J(ξ) = a_IC² λ_max(S_N(0; ξ)) + parked mobility cost (or the
/// P1 cost) over ξ ∈ [0, 1]^m: for each actuator in turn, a scan of [`SCAN_POINTS`]
/// equally spaced positions, then a golden-section search to 1e-9 on the bracket around the
/// best scanned one, keeping the best point seen; at most [`MAX_SWEEPS`] sweeps, stopping when
/// a sweep improves J by no more than 1e-12 (1 + |J|). A sweep costs about
/// (SCAN_POINTS + 40) · m evaluations, each one Riccati sweep.
pub struct PlacementSearch {
    parking: Parking,
    /// d: coordinate i of `x` is actuator i / d's axis i % d.
    dimension: usize,
    x: Vec<f64>,
    best: Parked,
    before: f64,
    sweep: usize,
    i: usize,
    phase: Phase,
    evaluations: usize,
    done: bool,
}

impl PlacementSearch {
    /// Starts from the actuators' starts (clamped to [0, 1]), evaluating the team there.
    pub fn new(s: &Scenario, criterion: Criterion) -> Result<PlacementSearch> {
        let mut parking = Parking::new(s, criterion)?;
        let x: Vec<f64> = starts(s).iter().map(|v| v.clamp(0.0, 1.0)).collect();
        let best = parking.cost(&x)?;
        Ok(PlacementSearch {
            phase: Phase::Scan {
                j: 0,
                arg: x[0],
                val: best.total,
            },
            before: best.total,
            dimension: s.dimension,
            parking,
            x,
            best,
            sweep: 0,
            i: 0,
            evaluations: 1,
            done: false,
        })
    }

    /// The best placement found so far (the answer once [`step`](Self::step) has returned
    /// true).
    pub fn best(&self) -> &Parked {
        &self.best
    }

    /// Cost evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The sweep under way (0-based), the actuator it is moving and which of its coordinates
    /// (0: x, 1: y in 2D; always 0 in 1D).
    pub fn position(&self) -> (usize, usize, usize) {
        (self.sweep, self.i / self.dimension, self.i % self.dimension)
    }

    /// The cost with actuator `i` at `v` and the others where they are.
    fn at(&mut self, v: f64) -> Result<f64> {
        self.x[self.i] = v;
        self.evaluations += 1;
        Ok(self.parking.cost(&self.x)?.total)
    }

    /// Does one cost evaluation; true when the search has finished (then a no-op).
    pub fn step(&mut self) -> Result<bool> {
        if self.done {
            return Ok(true);
        }
        let step = 1.0 / (SCAN_POINTS - 1) as f64;
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        self.phase = match self.phase {
            Phase::Scan {
                j,
                mut arg,
                mut val,
            } => {
                let v = j as f64 / (SCAN_POINTS - 1) as f64;
                let c = self.at(v)?;
                if c < val {
                    (arg, val) = (v, c);
                }
                if j + 1 < SCAN_POINTS {
                    Phase::Scan { j: j + 1, arg, val }
                } else {
                    let (lo, hi) = ((arg - step).max(0.0), (arg + step).min(1.0));
                    Phase::Golden {
                        lo,
                        hi,
                        c: hi - golden * (hi - lo),
                        d: lo + golden * (hi - lo),
                        fc: None,
                        fd: None,
                        arg,
                        val,
                    }
                }
            }
            Phase::Golden {
                mut lo,
                mut hi,
                mut c,
                mut d,
                fc,
                fd,
                arg,
                val,
            } => {
                let (fc, fd) = match (fc, fd) {
                    (None, _) => (Some(self.at(c)?), None),
                    (Some(fc), None) => (Some(fc), Some(self.at(d)?)),
                    (Some(mut fc), Some(mut fd)) => {
                        if fc < fd {
                            (hi, d, fd) = (d, c, fc);
                            c = hi - golden * (hi - lo);
                            fc = self.at(c)?;
                        } else {
                            (lo, c, fc) = (c, d, fd);
                            d = lo + golden * (hi - lo);
                            fd = self.at(d)?;
                        }
                        (Some(fc), Some(fd))
                    }
                };
                if fd.is_some() && hi - lo <= 1e-9 {
                    Phase::Mid {
                        mid: 0.5 * (lo + hi),
                        arg,
                        val,
                    }
                } else {
                    Phase::Golden {
                        lo,
                        hi,
                        c,
                        d,
                        fc,
                        fd,
                        arg,
                        val,
                    }
                }
            }
            Phase::Mid { mid, arg, val } => {
                let fm = self.at(mid)?;
                Phase::Commit {
                    arg: if fm < val { mid } else { arg },
                }
            }
            Phase::Commit { arg } => {
                self.x[self.i] = arg;
                self.evaluations += 1;
                self.best = self.parking.cost(&self.x)?;
                self.i += 1;
                if self.i == self.x.len() {
                    self.i = 0;
                    self.sweep += 1;
                    let tol = 1e-12 * (1.0 + self.best.total.abs());
                    if self.before - self.best.total <= tol || self.sweep == MAX_SWEEPS {
                        self.done = true;
                        return Ok(true);
                    }
                    self.before = self.best.total;
                }
                Phase::Scan {
                    j: 0,
                    arg: self.x[self.i],
                    val: self.best.total,
                }
            }
        };
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn team(starts: &[f64]) -> Scenario {
        Scenario {
            actuators: starts
                .iter()
                .map(|&x| crate::format::scenario::Actuator {
                    start: x,
                    ..Default::default()
                })
                .collect(),
            ..Scenario::default()
        }
    }

    #[test]
    fn each_step_is_one_evaluation_and_a_finished_search_stays_put() {
        let mut search = PlacementSearch::new(&team(&[0.1, 0.7]), Criterion::WorstCase).unwrap();
        assert_eq!(search.evaluations(), 1);
        let mut steps = 0;
        while !search.step().unwrap() {
            steps += 1;
            assert_eq!(search.evaluations(), 1 + steps);
        }
        let (best, evaluations) = (search.best().clone(), search.evaluations());
        assert!(search.step().unwrap());
        assert_eq!((search.best(), search.evaluations()), (&best, evaluations));
    }

    #[test]
    fn a_search_over_the_square_reports_the_actuator_and_the_axis_it_moves() {
        let s = Scenario::from_json(
            r#"{"dimension": 2, "modes": 2, "intervals": 2,
                "actuators": [{"start": [0.3, 0.6]}, {"start": [0.7, 0.2]}]}"#,
        )
        .unwrap();
        let mut search = PlacementSearch::new(&s, Criterion::WorstCase).unwrap();
        let mut seen = vec![search.position()];
        while seen.len() < 4 && !search.step().unwrap() {
            let (sweep, actuator, axis) = search.position();
            if seen.last() != Some(&(sweep, actuator, axis)) {
                seen.push((sweep, actuator, axis));
            }
        }
        // Actuator-major: actuator 0's x, its y, then actuator 1's x and y.
        assert_eq!(seen, [(0, 0, 0), (0, 0, 1), (0, 1, 0), (0, 1, 1)]);
        assert_eq!(search.best().positions.len(), 4);
    }

    #[test]
    fn two_actuators_placed_no_worse_than_the_best_of_a_grid() {
        let s = team(&[0.1, 0.7]);
        let best = best_placement(&s, Criterion::WorstCase).unwrap();
        let mut parking = Parking::new(&s, Criterion::WorstCase).unwrap();
        let mut grid_best = f64::INFINITY;
        for i in 0..=20 {
            for j in 0..=20 {
                let x = [i as f64 / 20.0, j as f64 / 20.0];
                grid_best = grid_best.min(parking.cost(&x).unwrap().total);
            }
        }
        assert!(
            best.total <= grid_best * (1.0 + 1e-12),
            "coordinate search {} at {:?}, grid {grid_best}",
            best.total,
            best.positions
        );
    }

    /// The placement against an independent search: a scan of the parked cost at 2001
    /// equally spaced positions, from an off-centre start (0.2, so the search has to move).
    /// The paper's scenario is symmetric about 1/2, so the scan's minimiser or its mirror.
    #[test]
    fn the_best_single_placement_is_where_a_fine_scan_has_its_minimum() {
        let s = team(&[0.2]);
        let best = best_placement(&s, Criterion::WorstCase).unwrap();
        let mut parking = Parking::new(&s, Criterion::WorstCase).unwrap();
        let n = 2000;
        let (mut x_scan, mut c_scan) = (0.0, f64::INFINITY);
        for j in 0..=n {
            let x = j as f64 / n as f64;
            let c = parking.cost(&[x]).unwrap().total;
            if c < c_scan {
                (x_scan, c_scan) = (x, c);
            }
        }
        let x = best.positions[0];
        let off = (x - x_scan).abs().min((x - (1.0 - x_scan)).abs());
        assert!(
            off <= 1.0 / n as f64,
            "search at {x} ({}), scan at {x_scan} ({c_scan})",
            best.total
        );
        assert!(
            best.total <= c_scan * (1.0 + 1e-12),
            "search {} at {x}, scan {c_scan} at {x_scan}",
            best.total
        );
        // The stated cost is the cost of parking at the stated position.
        assert_eq!(parking.cost(&best.positions).unwrap().total, best.total);
        // The mirror image costs the same (the symmetry the scan's comparison relies on).
        let mirror = parking.cost(&[1.0 - x]).unwrap().total;
        assert!((mirror - best.total).abs() < 1e-9 * best.total);
    }
}
