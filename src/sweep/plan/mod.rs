//! The time-step plan, the one place a scenario's time scheme and steps per guidance interval
//! are chosen ([`TimeScheme::for_scenario`]) for every sweep the crate runs: the objective,
//! the closed loop ([`TimeScheme::for_closed_loop`]), the parked cost, the error estimate.
//! [`stiffness`](mod@stiffness) bounds the right-hand side and gives RK4's stable step, [`size`] the one
//! bound on a sweep's size, [`estimate`] the time tolerance ([`TIME_TOLERANCE_1D`],
//! [`TIME_TOLERANCE_2D`]) and the step-halving estimate that meets it.
//!
//! A plan is a pure function of its key ([`plan_key`]: the model, not the starts, the mobility
//! weights and targets or the initial condition), and one solve asks for it several times, as
//! does each re-solve of a drag, on every thread of a multistart: the process remembers the
//! last [`PLANS_REMEMBERED`] plans (in the page, each worker's module remembers its own
//! between solves).
//!
//! May use: both models' sweeps through [`crate::sweep::Sweep`], [`crate::model`],
//! [`crate::linalg`], [`crate::format`], [`crate::error`].

pub mod estimate;
pub mod size;
pub mod stiffness;

pub use estimate::{
    estimate_scenario, reference_guidances, time_tolerance, DENSE_SPLITTING_STEP_RATIO,
    ESTIMATE_MARGIN, MAX_SPLITTING_STEPS, SPLITTING_STEP_RATIO, SPLITTING_TOLERANCE,
    TIME_TOLERANCE_1D, TIME_TOLERANCE_2D,
};
pub use size::{check_size, fits, MAX_DENSE_WORK, MAX_TAPE_ENTRIES};
pub use stiffness::{
    rk4_steps_per_interval, rk4_time_steps, stiffness, MAX_STIFF_STEP, MIN_STEPS_PER_INTERVAL,
};

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::model::eigenbasis::Basis;
use crate::model::symmetry;
use crate::model::Criterion;
use crate::sweep::dense::Path;
use crate::sweep::paper::Scheme;
pub use crate::sweep::TimeScheme;

/// How many plans [`TimeScheme::for_scenario`] remembers (the process's, shared by its
/// threads).
pub const PLANS_REMEMBERED: usize = 16;

/// The fastest kernel of the dense sweep for `s`: diagonal without advection, else the
/// eigenbasis where [`Basis::for_scenario`] gives one, else [`Path::sine_basis`].
pub fn dense_path(s: &Scenario) -> Path {
    match Path::sine_basis(s) {
        Path::Diagonal => Path::Diagonal,
        _ if Basis::for_scenario(s).is_some() => Path::Eigenbasis,
        other => other,
    }
}

/// Steps per guidance interval of the paper's model on `scheme`: RK4's stable step
/// ([`rk4_steps_per_interval`]), or the splitting's by accuracy (the plan's own where it chose
/// the splitting, else [`estimate::splitting_steps`], at most [`MAX_SPLITTING_STEPS`]). For
/// convergence studies and baselines that fix the scheme.
pub fn steps_per_interval(s: &Scenario, scheme: Scheme) -> usize {
    match (scheme, TimeScheme::for_scenario(s)) {
        (Scheme::Rk4, _) => rk4_steps_per_interval(s),
        (Scheme::Splitting, (TimeScheme::Paper(Scheme::Splitting), n)) => n,
        (Scheme::Splitting, _) => {
            estimate::splitting_steps(&plan_key(s)).unwrap_or(MAX_SPLITTING_STEPS)
        }
    }
}

/// What a plan depends on: [`estimate_scenario`], the scenario with its starts at fixed
/// positions and what no sweep reads (the mobility weights and targets, the initial
/// condition) at their defaults. Two scenarios that differ only there share one plan.
pub fn plan_key(s: &Scenario) -> Scenario {
    estimate_scenario(s)
}

thread_local! {
    static COMPUTED_HERE: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many plans this thread has computed (not found remembered) so far: a re-solve with
/// other starts finds its plan and leaves this unchanged.
pub fn plans_computed() -> usize {
    COMPUTED_HERE.get()
}

impl TimeScheme {
    /// The scheme and its steps per interval for `s`: [`estimate::choose`] on its
    /// [`plan_key`], remembered ([`PLANS_REMEMBERED`]), so that a re-solve with other starts
    /// or mobility weights, and every thread of a multistart, takes the plan computed once.
    ///
    /// The fewest steps whose time error under the reference guidance is within
    /// [`time_tolerance`] (with a margin, [`ESTIMATE_MARGIN`]), on
    /// the splitting unless RK4 is the cheaper: two sweeps at 2 and 4 steps, and two RK4
    /// sweeps only where the splitting needs many more steps than RK4's stability bound
    /// (few long intervals). The paper example: the splitting at 8 steps (time error 1.3e-9
    /// relative at its optimum); the 2D preset n = 8, K = 50: the splitting at 6.
    pub fn for_scenario(s: &Scenario) -> (TimeScheme, usize) {
        type Plans = Vec<(Scenario, (TimeScheme, usize))>;
        static PLANS: std::sync::Mutex<Plans> = std::sync::Mutex::new(Vec::new());
        let key = plan_key(s);
        // Held while a plan is computed, so that the threads of a multistart compute it once.
        let mut plans = PLANS
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(&(_, plan)) = plans.iter().find(|(k, _)| *k == key) {
            return plan;
        }
        let plan = estimate::choose(&key);
        COMPUTED_HERE.set(COMPUTED_HERE.get() + 1);
        if plans.len() == PLANS_REMEMBERED {
            plans.remove(0);
        }
        plans.push((key, plan));
        plan
    }

    /// The scheme the closed loop ([`crate::analysis::simulate`]) reads S(t) from: RK4 at its
    /// stable step for the paper's model (the loop is RK4 on the same steps and needs that
    /// step: the splitting's is set by accuracy alone), the plan's own otherwise.
    pub fn for_closed_loop(s: &Scenario) -> (TimeScheme, usize) {
        if s.is_extended() {
            TimeScheme::for_scenario(s)
        } else {
            (TimeScheme::Paper(Scheme::Rk4), rk4_steps_per_interval(s))
        }
    }

    /// The scheme of the mode error's refined cost ([`crate::analysis::accuracy`]), for `fine`
    /// (a scenario with more modes than one whose plan is `coarse`), chosen without sweeping
    /// `fine` (a plan of its own would sweep it eight more times; the schemes agree to the
    /// time error, far below the mode error). The paper's model: the coarse plan's scheme and
    /// steps per interval. 2D or flow: RK4 at its stability bound on [`dense_path`].
    pub fn for_refined_modes(fine: &Scenario, coarse: (TimeScheme, usize)) -> (TimeScheme, usize) {
        if fine.is_extended() {
            (
                TimeScheme::Dense(dense_path(fine)),
                rk4_steps_per_interval(fine),
            )
        } else {
            coarse
        }
    }

    /// The scheme of the model of `s` that stands for the paper model's `scheme`: itself for
    /// the paper's model; a 2D or advection scenario ignores it and takes RK4 on
    /// [`dense_path`].
    pub fn with_scheme(s: &Scenario, scheme: Scheme) -> TimeScheme {
        if s.is_extended() {
            TimeScheme::Dense(dense_path(s))
        } else {
            TimeScheme::Paper(scheme)
        }
    }

    /// Refuses a scheme that cannot sweep `s`: the paper's schemes are for 1D without flow
    /// (the dense ones take any scenario, the paper's too, as its reference); the Kronecker
    /// kernel is the square's, and the eigenbasis needs a flow that has one.
    pub fn check_for(self, s: &Scenario) -> Result<()> {
        let refuse =
            |field: &str, got: &str, allowed: &str| Err(Error::invalid(field, got, allowed));
        match self {
            TimeScheme::Paper(_) if s.is_extended() => refuse(
                "dimension",
                "a 2D or advection scenario for the paper model's sweep",
                "1 and no advection (else a dense time scheme)",
            ),
            TimeScheme::Dense(Path::Kronecker) if s.dimension != 2 => refuse(
                "dimension",
                "got 1 for the Kronecker path",
                "2 (the Kronecker path is the square's)",
            ),
            TimeScheme::Dense(Path::Eigenbasis) if Basis::for_scenario(s).is_none() => refuse(
                "advection",
                "a flow whose A_N has no real, well-conditioned eigenbasis",
                "a flow for which eigenbasis::Basis::for_scenario gives a basis (else the sine-basis paths)",
            ),
            _ => Ok(()),
        }
    }

    /// The moving reference guidance of [`reference_guidances`] with the sign of each axis
    /// flipped (2 in 1D, 4 in 2D), less those that a symmetry of the scenario
    /// ([`symmetry::of`]) maps an earlier one onto, whose λ_max is the earlier one's (on the
    /// 2D preset, the mirror in y leaves 2 of the 4). For studies of the estimate: the plan
    /// sweeps the reference alone, at its key's starts (off every symmetry), within its time
    /// budget.
    pub fn reference_images(s: &Scenario) -> Vec<Vec<f64>> {
        let [_, moving] = reference_guidances(s);
        let d = s.dimension;
        let symmetries = symmetry::of(s, &Criterion::WorstCase);
        let mut images: Vec<Vec<f64>> = Vec::with_capacity(1 << d);
        for flips in 0..1usize << d {
            let mut p = moving.clone();
            for (j, v) in p.iter_mut().enumerate() {
                if flips >> (j % d) & 1 == 1 {
                    *v = -*v;
                }
            }
            let known = images
                .iter()
                .any(|q| symmetries.iter().any(|sym| sym.guidance(s, q) == p));
            if !known {
                images.push(p);
            }
        }
        images
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;
    use crate::format::scenario::Actuator;
    use crate::sweep::paper::{Scheme, Tape};
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_sweep_too_large_is_refused_naming_the_field_that_makes_it_stiff() {
        for (text, want) in [
            (
                r#"{"modes": 64, "intervals": 50, "diffusivity": 1}"#,
                "diffusivity: the Riccati sweep would need",
            ),
            // Too large even at the fewest steps: lowering the diffusivity cannot help.
            (
                r#"{"modes": 64, "intervals": 1000, "diffusivity": 1}"#,
                "modes: the Riccati sweep would need",
            ),
            (
                r#"{"actuators": [{"control_weight": 1e-6}]}"#,
                "actuators[0].control_weight: the Riccati sweep would need",
            ),
        ] {
            // The format accepts it; validation for solving does not.
            let s = Scenario::from_json(text).unwrap();
            let e = check_size(&s).unwrap_err().to_string();
            assert!(e.contains(want), "{text}: {e}");
        }
    }

    /// The splitting's step is a property of the model: the same wherever the actuators start
    /// and whatever moving them costs (it is the estimate at the evenly spread starts). Swept
    /// at each start instead, the paper example's estimate is 16 for ξ0 in 0.3–0.6 but 8 at
    /// 0.5 and outside that band, so a drag's cost jumped by its time error where it changed.
    #[test]
    fn the_splitting_step_does_not_depend_on_the_starts_or_the_mobility_cost() {
        let at = |starts: &[f64], weight: f64| {
            let mut s = Scenario::default();
            let one = s.actuators[0].clone();
            s.actuators = starts
                .iter()
                .map(|&start| Actuator {
                    start,
                    guidance_weight: weight,
                    position_weight: weight,
                    ..one.clone()
                })
                .collect();
            assert!(matches!(
                TimeScheme::for_scenario(&s).0,
                TimeScheme::Paper(Scheme::Splitting)
            ));
            steps_per_interval(&s, Scheme::Splitting)
        };
        let one = at(&[0.5], 1.0);
        assert_eq!(one, 8, "the paper example's step");
        for xi in [0.05, 0.3, 0.45, 0.51, 0.6, 0.95] {
            for weight in [0.0, 1.0, 10.0] {
                assert_eq!(at(&[xi], weight), one, "ξ0 = {xi}, weights {weight}");
            }
        }
        let two = at(&[1.0 / 3.0, 2.0 / 3.0], 1.0);
        for starts in [[0.1, 0.2], [0.3, 0.7], [0.8, 0.5]] {
            assert_eq!(at(&starts, 0.1), two, "starts {starts:?}");
        }
        let mut s = Scenario::default();
        s.actuators[0].start = 0.3;
        assert_eq!(
            estimate_scenario(&s),
            estimate_scenario(&Scenario::default())
        );
    }

    #[test]
    fn paper_example_time_step_is_set_by_accuracy_not_stability() {
        let s = Scenario::default();
        assert_eq!(rk4_steps_per_interval(&s), MIN_STEPS_PER_INTERVAL);
    }

    /// What the step bound h·ρ ≤ [`MAX_STIFF_STEP`] is for: on a scenario whose step is set by
    /// stability (a = 1, N = 32: the fastest mode of S decays at 2a(Nπ)²), RK4 at the chosen
    /// step is stable and accurate (S_N(0) within 1e-6 of RK4 at 4× the steps, relative to
    /// ‖S_N(0)‖), while a step past RK4's stability limit on the negative real axis (h·2a(Nπ)²
    /// = 3.2 > 2.785, amplification |R(−3.2)| = 1.83 a step) blows the sweep up.
    #[test]
    fn the_stiff_step_bound_keeps_rk4_stable_and_accurate() {
        let stiff = Scenario {
            diffusivity: 1.0,
            modes: 32,
            ..Scenario::default()
        };
        let n_ok = rk4_steps_per_interval(&stiff);
        assert!(
            n_ok > MIN_STEPS_PER_INTERVAL,
            "the step is set by stability"
        );
        let sweep = |n_sub: usize| -> Result<Vec<f64>> {
            let mut tape = Tape::with_scheme(&stiff, Scheme::Rk4, n_sub);
            let motion = crate::model::motion::Motion::with_steps_per_interval(&stiff, n_sub);
            let p = vec![0.0; stiff.intervals];
            let mut bounds = vec![0.0; stiff.intervals + 1];
            let mut nodes = vec![0.0; motion.node_count()];
            motion.boundaries(&p, &mut bounds);
            motion.nodes(&p, &bounds, &mut nodes);
            tape.set_positions(&nodes, false);
            tape.sweep()?;
            Ok(tape.s0().to_vec())
        };
        let (d, q) = stiffness(&stiff);
        let interval = stiff.horizon / stiff.intervals as f64;
        println!(
            "{n_ok} steps per interval: h·2a(Nπ)² = {:.3}, h·ρ = {:.3}",
            interval / n_ok as f64 * d,
            interval / n_ok as f64 * (d + q)
        );
        let at = sweep(n_ok).unwrap();
        let fine = sweep(4 * n_ok).unwrap();
        let scale = fine.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = at
            .iter()
            .zip(&fine)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(
            err <= 1e-6 * scale,
            "S_N(0) {err:e} from 4× the steps (scale {scale})"
        );
        let n_bad = (interval * d / 3.2).floor() as usize;
        assert!(n_bad < n_ok && n_bad >= MIN_STEPS_PER_INTERVAL);
        match sweep(n_bad) {
            Err(Error::NonFinite { .. }) => {}
            Ok(s0) => {
                let err = s0
                    .iter()
                    .zip(&fine)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                panic!("{n_bad} steps per interval gave S_N(0) {err:e} from the reference");
            }
            Err(e) => panic!("{e}"),
        }
    }

    /// Where the stiffness of the N = 64, K = 200 benchmark comes from (docs in
    /// [`crate::sweep::paper::splitting`]): the diffusion's 2a(Nπ)² against the quadratic term's bound
    /// 2‖S‖‖G‖ of [`stiffness`] and its actual largest value along an RK4 sweep with
    /// the actuator moved by zero guidance (‖·‖ spectral norms, S and G both ⪰ 0).
    #[test]
    #[cfg(not(target_arch = "wasm32"))]
    fn stiffness_comes_from_the_quadratic_term_at_64_modes() {
        use crate::linalg::spectrum::Spectrum;
        let s = Scenario {
            modes: 64,
            intervals: 200,
            ..Scenario::default()
        };
        let (diffusion, bound) = stiffness(&s);
        let mut tape = Tape::with_scheme(&s, Scheme::Rk4, rk4_steps_per_interval(&s));
        let motion =
            crate::model::motion::Motion::with_steps_per_interval(&s, tape.steps_per_interval());
        let p = vec![0.0; s.intervals];
        let mut bounds = vec![0.0; s.intervals + 1];
        let mut nodes = vec![0.0; motion.node_count()];
        motion.boundaries(&p, &mut bounds);
        motion.nodes(&p, &bounds, &mut nodes);
        tape.set_positions(&nodes, false);
        tape.sweep().unwrap();
        let n = s.modes;
        let (mut s_max, mut g_max, mut sg_max) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..=tape.steps() {
            let sn = Spectrum::new(tape.s_at(j), n).unwrap().max();
            let b = tape.b_at(2 * j);
            let gn = crate::linalg::vector::dot(b, b) / s.actuators[0].control_weight;
            s_max = s_max.max(sn);
            g_max = g_max.max(gn);
            sg_max = sg_max.max(2.0 * sn * gn);
        }
        println!(
            "N = {n}: diffusion 2a(Nπ)² = {diffusion:.3e}; quadratic bound 2‖S‖‖G‖ = {bound:.3e}; \
             actual max ‖S‖ = {s_max:.4}, max ‖G‖ = {g_max:.3e}, max 2‖S(t)‖‖G(t)‖ = {sg_max:.3e}; \
             RK4 steps per interval {}",
            rk4_steps_per_interval(&s)
        );
        assert!(sg_max <= bound && sg_max > diffusion);
    }
}
