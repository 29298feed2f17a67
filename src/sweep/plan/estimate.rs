//! The step-halving estimates the plan makes: λ_max(S_N(0)) under reference guidances at n and
//! 2n steps per interval, for the paper model's splitting ([`splitting_steps`]) and for a flow's
//! choice between RK4 and the splitting ([`super::TimeScheme::for_scenario`]).

use super::stiffness::rk4_steps_per_interval;
use crate::format::scenario::Scenario;
use crate::linalg::spectrum::Spectrum;
use crate::model::motion::Motion;
use crate::sweep::{Sweep, TimeScheme};

/// Relative error of S_N(0)'s largest eigenvalue that [`super::steps_per_interval`] aims at for
/// [`Scheme::Splitting`](crate::sweep::paper::Scheme::Splitting) (half the 1e-8 that the high-N benchmark is held to).
pub const SPLITTING_TOLERANCE: f64 = 5e-9;
/// Most splitting steps per interval that [`super::steps_per_interval`] tries.
pub const MAX_SPLITTING_STEPS: usize = 256;

/// [`TimeScheme::for_scenario`](super::TimeScheme::for_scenario) takes the splitting while its steps per interval are at most this
/// many times RK4's: per step per interval the paper example's cost and gradient takes
/// 0.064 ms with the splitting (0.51 ms at 8) and 0.43 ms with RK4 (2.1 ms at 5)
/// (`cargo run --release --example sweep_time`).
pub const SPLITTING_STEP_RATIO: usize = 4;

/// The scenario the splitting's step estimate sweeps: `s` with its actuators started evenly
/// spread, actuator i of m at (i + 1)/(m + 1) (the paper example's 0.5 for one), and what the
/// Riccati sweep never reads (the mobility weights and targets, the initial condition) set to
/// their defaults. The step is then a property of the model, not of where the actuators
/// start or what moving them costs: one estimate serves a whole drag of a start, or a scrubbed
/// weight, and the objective is one smooth function of the starts (a step count that changed
/// along a drag would move the cost by its time error, about 10⁻⁹, in a jump).
pub fn estimate_scenario(s: &Scenario) -> Scenario {
    let mut key = s.clone();
    let m = key.actuators.len();
    let mobility = crate::format::scenario::Actuator::default();
    for (i, a) in key.actuators.iter_mut().enumerate() {
        a.start = (i + 1) as f64 / (m + 1) as f64;
        a.guidance_weight = mobility.guidance_weight;
        a.position_weight = mobility.position_weight;
        a.terminal_position_weight = mobility.terminal_position_weight;
        a.target = mobility.target;
    }
    key.initial_condition = None;
    key
}

/// The two reference guidances of a splitting's step estimate (K × m·d values, row k, actuator
/// i, axis c at `k·m·d + i·d + c`): none (drift only), and one that moves every actuator by
/// ±0.25 on each axis and back twice over the horizon.
pub fn reference_guidances(s: &Scenario) -> [Vec<f64>; 2] {
    let (k, width, d) = (s.intervals, s.width(), s.dimension);
    let w = 4.0 * std::f64::consts::PI / s.horizon;
    let mut moving = vec![0.0; k * width];
    for row in 0..k {
        let t = (row as f64 + 0.5) * s.horizon / k as f64;
        for (i, a) in s.actuators.iter().enumerate() {
            if a.steering.abs() > 1e-12 {
                for c in 0..d {
                    moving[row * width + i * d + c] = 0.25 * w * (w * t).cos() / a.steering;
                }
            }
        }
    }
    [vec![0.0; k * width], moving]
}

/// λ_max(S_N(0)) of `s` under each of `guidances`, on `kind` with `n_sub` steps per interval
/// (what an objective's evaluation computes, without its mobility cost); `None` if a sweep
/// fails.
pub fn top_eigenvalues(
    s: &Scenario,
    kind: TimeScheme,
    n_sub: usize,
    guidances: &[Vec<f64>],
) -> Option<Vec<f64>> {
    let mut sweep = Sweep::new(s, kind, n_sub);
    let n_sub = sweep.steps_per_interval();
    let motion = Motion::with_steps_per_interval(&s.axis_scenario(), n_sub);
    let w = s.width();
    let mut bounds = vec![0.0; (s.intervals + 1) * w];
    let mut nodes = vec![0.0; motion.node_count() * w];
    guidances
        .iter()
        .map(|p| {
            motion.boundaries(p, &mut bounds);
            motion.nodes(p, &bounds, &mut nodes);
            sweep.set_positions(&nodes, false);
            sweep.sweep().ok()?;
            Some(Spectrum::new(sweep.s0(), s.n_modes()).ok()?.max())
        })
        .collect()
}

/// The paper model's splitting: the first n = 2, 4, 8, … ≤ `limit` (and below
/// [`MAX_SPLITTING_STEPS`]) whose λ_max(S_N(0)) under both [`reference_guidances`] differs
/// from the one at 2n by at most [`SPLITTING_TOLERANCE`] relative (the extrapolated scheme is
/// fourth order, so that difference is 15/16 of the error at n), or `None` (also if a sweep
/// fails).
pub fn splitting_steps(s: &Scenario, limit: usize) -> Option<usize> {
    let references = reference_guidances(s);
    let kind = TimeScheme::Paper(crate::sweep::paper::Scheme::Splitting);
    let top = |n_sub: usize| top_eigenvalues(s, kind, n_sub, &references);
    let differ = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |d, (x, y)| d.max((x - y).abs() / y.abs()))
    };
    let mut n_sub = 2;
    let mut coarse = top(n_sub)?;
    while n_sub <= limit && n_sub < MAX_SPLITTING_STEPS {
        let fine = top(2 * n_sub)?;
        if differ(&coarse, &fine) <= SPLITTING_TOLERANCE {
            return Some(n_sub);
        }
        n_sub *= 2;
        coarse = fine;
    }
    None
}

/// [`splitting_steps`] up to [`SPLITTING_STEP_RATIO`] times RK4's steps: the paper model's
/// default when it is `Some`.
pub fn default_splitting_steps(key: &Scenario) -> Option<usize> {
    splitting_steps(key, SPLITTING_STEP_RATIO * rk4_steps_per_interval(key))
}
