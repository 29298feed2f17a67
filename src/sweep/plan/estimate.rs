//! The time error the plan aims at and how it estimates it: λ_max(S_N(0)) under one reference
//! guidance at n₀ and 2n₀ steps per interval (step halving, n₀ = 2 on 32 intervals or more),
//! carried to n steps at fourth order, for both models' splittings; RK4 likewise at its
//! stable step where the splitting would need many more steps ([`choose`]).

use super::size::fits;
use super::stiffness::rk4_steps_per_interval;
use crate::format::scenario::{Actuator, Scenario};
use crate::linalg::spectrum::Spectrum;
use crate::model::motion::Motion;
use crate::sweep::paper::Scheme;
use crate::sweep::{Sweep, TimeScheme};

/// The time error bar a result is held to in 1D, relative to its cost: the plan chooses the
/// steps per interval for it ([`time_tolerance`]), and [`crate::analysis::accuracy`] reports
/// the error bar it is compared with.
pub const TIME_TOLERANCE_1D: f64 = 1e-8;
/// The same on the square (its mode error is far larger: 2 % at n = 6).
pub const TIME_TOLERANCE_2D: f64 = 1e-7;

/// The time error a result of `s` is held to, relative: [`TIME_TOLERANCE_2D`] on the square,
/// else [`TIME_TOLERANCE_1D`].
pub fn time_tolerance(s: &Scenario) -> f64 {
    if s.dimension == 2 {
        TIME_TOLERANCE_2D
    } else {
        TIME_TOLERANCE_1D
    }
}

/// How far below [`time_tolerance`] the plan holds the reference guidance's error: the error
/// at an optimum is not the reference's. With this margin the errors at the optima of the
/// page's presets and of `tests/time_plan.rs`'s scenarios were at most 0.58 of the tolerance
/// (eight long intervals in 1D, 5.8e-9) and 0.52 (the 2D still-water preset at n = 3, 5.2e-8,
/// whose optimum sits where the top eigenvalues cross, at the point where the splitting's
/// errors favour it most); with 4, 1.1 of it on both. It is not a bound: on four long
/// intervals with a flow (`tests/two_d_solve.rs`'s 2D scenario) the optimum's error is 3.6e-7
/// (4.0e-7 on the plan that chose by RK4's accuracy at its stability bound).
pub const ESTIMATE_MARGIN: f64 = 8.0;

/// Half of [`TIME_TOLERANCE_1D`]: the relative error that the paper model's tests hold a
/// splitting's S_N(0) to at the plan's step.
pub const SPLITTING_TOLERANCE: f64 = 0.5 * TIME_TOLERANCE_1D;
/// Most splitting steps per interval that the plan chooses.
pub const MAX_SPLITTING_STEPS: usize = 256;

/// The paper's model takes the splitting while its steps per interval are at most this many
/// times RK4's: per step per interval the paper example's cost and gradient takes 0.064 ms
/// with the splitting and 0.43 ms with RK4 (`cargo run --release --example sweep_time`).
pub const SPLITTING_STEP_RATIO: usize = 4;
/// The same for a flow or the square: there a splitting step's cost and gradient costs about
/// 1/2.7 of RK4's (the 2D preset n = 8, K = 50: 8.0 against 21.6 ms per step per interval;
/// n = 6, K = 10: 0.45 against 1.21 ms); set below that, so that RK4 is kept where the
/// splitting is not clearly the cheaper.
pub const DENSE_SPLITTING_STEP_RATIO: usize = 2;

/// The reference guidance's amplitude: it moves each actuator by ± this on each axis and
/// back twice over the horizon, times √a_IC² (at most [`MAX_REFERENCE_AMPLITUDE`]): a larger
/// unknown z0 weighs more against the cost of moving, and the optimum moves faster (the
/// paper example's largest guidance is 2.4 at a_IC² = 1, 6.9 at a_IC² = 10).
pub const REFERENCE_AMPLITUDE: f64 = 0.125;
/// The largest amplitude of the reference guidance.
pub const MAX_REFERENCE_AMPLITUDE: f64 = 0.4;

/// Where the estimate starts actuator i of m on axis c: (i + 1 + `START_OFFSET[c]`)/(m + 1),
/// evenly spread but off the lines of symmetry of the interval and the square. At a
/// symmetric start a sine mode that vanishes there is not touched by the actuator, and the
/// estimate misses that mode's error (on the 2D preset n = 8, K = 50, parked at y = 0.5 the
/// error at 2 steps is 3e-14; at y = 0.57 it is 5e-7, against 3e-6 at the optimum).
pub const START_OFFSET: [f64; 2] = [-0.2, 0.14];

/// What a plan depends on, and so the scenario its estimate sweeps: `s` with the actuators
/// started at [`START_OFFSET`]'s positions, what the Riccati sweep never reads (the mobility
/// weights and targets, the initial condition) set to their defaults, and the flow's
/// components made non-negative, largest first (a model and its mirror images or its swap on
/// the square, whose costs are equal, share one plan, so that their costs stay equal). The plan is
/// then a property of the model, not of where the actuators start or what moving them costs:
/// one estimate serves a whole drag of a start or a scrubbed weight, and the objective is one
/// smooth function of the starts (a step count that changed along a drag would move the cost
/// by its time error in a jump).
pub fn estimate_scenario(s: &Scenario) -> Scenario {
    let mut key = s.clone();
    let m = key.m();
    let mobility = Actuator::default();
    for a in key.actuators.iter_mut() {
        a.guidance_weight = mobility.guidance_weight;
        a.position_weight = mobility.position_weight;
        a.terminal_position_weight = mobility.terminal_position_weight;
        a.target = mobility.target;
    }
    if key.dimension == 2 {
        key.actuators_y = key.actuators.clone();
    }
    for i in 0..m {
        let start: Vec<f64> = START_OFFSET[..key.dimension]
            .iter()
            .map(|off| (i as f64 + 1.0 + off) / (m as f64 + 1.0))
            .collect();
        key.set_start(i, &start);
    }
    // The mirrors of the interval and the square reverse a flow's components, the swap of
    // the square exchanges them: one plan for a model and its images.
    let (vx, vy) = (key.advection.abs(), key.advection_y.abs());
    (key.advection, key.advection_y) = if key.dimension == 2 {
        (vx.max(vy), vx.min(vy))
    } else {
        (vx, vy)
    };
    key.initial_condition = None;
    key
}

/// The two reference guidances (K × m·d values, row k, actuator i, axis c at
/// `k·m·d + i·d + c`): none (drift only), and the one the plan's estimate sweeps, which moves
/// every actuator by ±[`REFERENCE_AMPLITUDE`]·√a_IC² on each axis and back twice over the
/// horizon.
pub fn reference_guidances(s: &Scenario) -> [Vec<f64>; 2] {
    let (k, width, d) = (s.intervals, s.width(), s.dimension);
    let w = 4.0 * std::f64::consts::PI / s.horizon;
    let amplitude = (REFERENCE_AMPLITUDE * s.ic_norm_squared.sqrt()).min(MAX_REFERENCE_AMPLITUDE);
    let mut moving = vec![0.0; k * width];
    for row in 0..k {
        let t = (row as f64 + 0.5) * s.horizon / k as f64;
        for (i, a) in s.actuators.iter().enumerate() {
            if a.steering.abs() > 1e-12 {
                for c in 0..d {
                    moving[row * width + i * d + c] = amplitude * w * (w * t).cos() / a.steering;
                }
            }
        }
    }
    [vec![0.0; k * width], moving]
}

/// The `k` largest eigenvalues of S_N(0) (largest first) of `s` under each of `guidances`, on
/// `kind` with `n_sub` steps per interval (what an objective's evaluation computes, without
/// its mobility cost); `None` if a sweep fails.
fn top_spectra(
    s: &Scenario,
    kind: TimeScheme,
    n_sub: usize,
    guidances: &[Vec<f64>],
    k: usize,
) -> Option<Vec<Vec<f64>>> {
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
            let values = Spectrum::new(sweep.s0(), s.n_modes()).ok()?.values;
            Some(values[..k.min(values.len())].to_vec())
        })
        .collect()
}

/// How many of the top eigenvalues the estimate watches: at an AP optimum they cross as a
/// rule (multiplicity 2 or 3 in 2D, issue 27), and the computed λ_max's time error there is
/// that of any of them. On the 2D still-water preset (n = 3), watching the top one alone
/// chose 20 steps, where the optimum's error was 6.9e-7; watching three, 38 steps and 5.2e-8.
pub const WATCHED_EIGENVALUES: usize = 3;

/// The relative time error between two sweeps' top eigenvalues (`coarse` at n, `fine` at 2n):
/// 16/15 of the largest change of the [`WATCHED_EIGENVALUES`] top ones, relative to λ_max.
fn halving_error(coarse: &[f64], fine: &[f64]) -> f64 {
    let change = coarse
        .iter()
        .zip(fine)
        .fold(0.0f64, |c, (a, b)| c.max((a - b).abs()));
    change / fine[0].abs() * 16.0 / 15.0
}

/// The relative error of `kind` at `n_sub` steps per interval under the moving reference
/// guidance of `key`, by step halving: both schemes are fourth order, so it is 16/15 of the
/// change from n to 2n ([`WATCHED_EIGENVALUES`]). `None` if a sweep fails.
fn error_at(key: &Scenario, kind: TimeScheme, n_sub: usize) -> Option<f64> {
    let [_, moving] = reference_guidances(key);
    let guidance = [moving];
    let top = |n: usize| top_spectra(key, kind, n, &guidance, WATCHED_EIGENVALUES);
    let e = halving_error(&top(n_sub)?[0], &top(2 * n_sub)?[0]);
    e.is_finite().then_some(e)
}

/// The fewest steps n ≥ `n_at` whose error `error`·(`n_at`/n)⁴ (fourth order from `error` at
/// `n_at` steps) is at most `target`.
fn fewest_steps(error: f64, n_at: usize, target: f64) -> usize {
    let n = n_at as f64 * (error / target).powf(0.25);
    if n.is_finite() && n < (1u64 << 40) as f64 {
        (n.ceil() as usize).max(n_at)
    } else {
        usize::MAX / 4
    }
}

/// The relative error the plan aims at on the reference guidance of `s`: [`time_tolerance`]
/// over [`ESTIMATE_MARGIN`].
pub fn aim(s: &Scenario) -> f64 {
    time_tolerance(s) / ESTIMATE_MARGIN
}

/// The splitting of `key`'s model: the paper's, or the dense one for a flow or the square.
fn splitting_of(key: &Scenario) -> TimeScheme {
    if key.is_extended() {
        TimeScheme::DenseSplitting
    } else {
        TimeScheme::Paper(Scheme::Splitting)
    }
}

/// The fewest steps over the horizon of the estimate's coarser level: the reference guidance
/// then turns by at most 4π/64 ≈ 0.2 rad a step. Coarser, the splitting is not yet in its
/// fourth-order regime and step halving misleads: on K = 8 intervals (N = 6) the reference's
/// error is 6.3e-5 at 2 steps per interval and 6.4e-5 at 4, then 5.0e-6 at 8, 3.1e-7 at 16.
pub const COARSE_STEPS_PER_HORIZON: usize = 64;

/// The splitting's steps per interval for `key` ([`estimate_scenario`]'s): the fewest even
/// count whose error, carried at fourth order from step halving at n₀ and 2n₀,
/// is at most [`aim`]. n₀ is the fewest even count with [`COARSE_STEPS_PER_HORIZON`] steps
/// over the horizon (2 for K ≥ 32), doubled while the count found is above 4n₀ (an
/// extrapolation beyond twice the finer level). `None` if a sweep fails or the count is above
/// [`MAX_SPLITTING_STEPS`].
pub fn splitting_steps(key: &Scenario) -> Option<usize> {
    let kind = splitting_of(key);
    let [_, moving] = reference_guidances(key);
    let guidance = [moving];
    let top = |n: usize| {
        top_spectra(key, kind, n, &guidance, WATCHED_EIGENVALUES).map(|mut v| v.remove(0))
    };
    let mut n0 = COARSE_STEPS_PER_HORIZON
        .div_ceil(key.intervals)
        .max(2)
        .next_multiple_of(2);
    let (first, second) = both(|| top(n0), || top(2 * n0));
    let (mut coarse, mut fine) = (first?, second?);
    loop {
        let e = halving_error(&coarse, &fine);
        if !e.is_finite() {
            return None;
        }
        let n = fewest_steps(e, n0, aim(key)).next_multiple_of(2);
        if n <= 4 * n0 || 4 * n0 > MAX_SPLITTING_STEPS {
            return (n <= MAX_SPLITTING_STEPS).then_some(n);
        }
        n0 *= 2;
        coarse = fine;
        fine = top(2 * n0)?;
    }
}

/// `a()` and `b()`, natively on two threads (the estimate's two sweeps: the plan is asked for
/// on one core while the other waits for it), in wasm one after the other.
fn both<A: Send, B: Send>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::thread::scope(|scope| {
            let other = scope.spawn(b);
            let first = a();
            (first, other.join().expect("an estimate's sweep panicked"))
        })
    }
    #[cfg(target_arch = "wasm32")]
    {
        (a(), b())
    }
}

/// The most steps per interval below `cap` whose sweep of `s` fits [`super::check_size`]'s
/// bounds ([`fits`]), at least `floor`.
fn most_that_fit(s: &Scenario, floor: usize, cap: usize) -> usize {
    let (mut lo, mut hi) = (floor, cap.max(floor));
    if fits(s, hi) {
        return hi;
    }
    // fits(lo) or lo is the floor; fits is monotone in the step count
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(s, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The scheme and steps per interval for `key` ([`estimate_scenario`]'s), the fewest that meet
/// [`aim`] on the reference guidance, and of the two schemes the cheaper:
///
/// 1. the splitting's steps ([`splitting_steps`]: two sweeps, at 2 and 4 steps on 32
///    intervals or more);
/// 2. if that is at most [`SPLITTING_STEP_RATIO`] (a flow or the square:
///    [`DENSE_SPLITTING_STEP_RATIO`]) times RK4's stable step count, the splitting: RK4
///    cannot take fewer steps, and each costs more;
/// 3. else RK4's error at its stable step (step halving) sets its own count, at least the
///    stable one, and the splitting is taken only if within the ratio of that.
///
/// RK4 on the paper's model or on [`super::dense_path`]. No count is above what the size
/// bounds admit ([`fits`]); where the aim needs more, the result's error bar says so.
pub fn choose(key: &Scenario) -> (TimeScheme, usize) {
    let stable = rk4_steps_per_interval(key);
    let ratio = if key.is_extended() {
        DENSE_SPLITTING_STEP_RATIO
    } else {
        SPLITTING_STEP_RATIO
    };
    // RK4's size bound at the same count (the splitting keeps X and Z at h and 2h: about
    // three times RK4's tape)
    let split = splitting_steps(key).map(|n| (most_that_fit(key, 2, n) / 2 * 2).max(2));
    if let Some(n) = split {
        if n <= ratio * stable {
            return (splitting_of(key), n);
        }
    }
    // (dense_path decomposes A_N for the eigenbasis: only where RK4 is a candidate)
    let rk4 = if key.is_extended() {
        TimeScheme::Dense(super::dense_path(key))
    } else {
        TimeScheme::Paper(Scheme::Rk4)
    };
    let rk4_steps = if fits(key, 2 * stable) {
        match error_at(key, rk4, stable) {
            Some(e) => {
                let want = fewest_steps(e, stable, aim(key));
                most_that_fit(key, stable, want)
            }
            None => stable,
        }
    } else {
        stable
    };
    match split {
        Some(n) if n <= ratio * rk4_steps => (splitting_of(key), n),
        _ => (rk4, rk4_steps),
    }
}
