//! The time-step plan, the one place a scenario's time scheme and steps per guidance interval
//! are chosen ([`TimeScheme::for_scenario`]) for every sweep the crate runs: the objective,
//! the closed loop ([`TimeScheme::for_closed_loop`]), the parked cost, the error estimate.
//! [`stiffness`](mod@stiffness) bounds the right-hand side and gives RK4's stable step, [`size`] the one
//! bound on a sweep's size, [`estimate`] the step-halving estimates.
//!
//! A plan is a pure function of the model (not of the mobility weights, the targets or the
//! initial condition, and for the paper's model not of the starts either), and one solve asks
//! for it several times, as does each re-solve of a drag: each thread remembers the last
//! [`PLANS_REMEMBERED`] plans.
//!
//! May use: both models' sweeps through [`crate::sweep::Sweep`], [`crate::model`],
//! [`crate::linalg`], [`crate::format`], [`crate::error`].

pub mod estimate;
pub mod size;
pub mod stiffness;

pub use estimate::{
    estimate_scenario, reference_guidances, MAX_SPLITTING_STEPS, SPLITTING_STEP_RATIO,
    SPLITTING_TOLERANCE,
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

/// How many plans [`TimeScheme::for_scenario`] remembers per thread.
pub const PLANS_REMEMBERED: usize = 4;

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
/// ([`rk4_steps_per_interval`]), or the splitting's by accuracy ([`estimate::splitting_steps`]:
/// the plan's own where it chose the splitting, else estimated up to
/// [`MAX_SPLITTING_STEPS`]). For convergence studies and baselines that fix the scheme.
pub fn steps_per_interval(s: &Scenario, scheme: Scheme) -> usize {
    match (scheme, TimeScheme::for_scenario(s)) {
        (Scheme::Rk4, _) => rk4_steps_per_interval(s),
        (Scheme::Splitting, (TimeScheme::Paper(Scheme::Splitting), n)) => n,
        (Scheme::Splitting, _) => {
            estimate::splitting_steps(&estimate_scenario(s), MAX_SPLITTING_STEPS)
                .unwrap_or(MAX_SPLITTING_STEPS)
        }
    }
}

/// What a plan depends on: `s` with what no sweep reads (the mobility weights and targets,
/// the initial condition) set to their defaults, and for the paper's model the starts spread
/// evenly ([`estimate_scenario`]).
fn plan_key(s: &Scenario) -> Scenario {
    if !s.is_extended() {
        return estimate_scenario(s);
    }
    let mut key = estimate_scenario(s);
    for (a, b) in key.actuators.iter_mut().zip(&s.actuators) {
        a.start = b.start;
    }
    key.actuators_y.clone_from(&s.actuators_y);
    key
}

impl TimeScheme {
    /// The scheme and its steps per interval for `s`, remembered per thread
    /// ([`PLANS_REMEMBERED`]).
    ///
    /// The paper's model: the splitting where its step estimate
    /// ([`estimate::default_splitting_steps`]) asks at most [`SPLITTING_STEP_RATIO`] times RK4's
    /// steps per interval, RK4 at its stable step otherwise. At its own step the splitting is
    /// the more accurate (the paper example, 8 steps against RK4's 5: 1.3e-9 against 2.9e-9
    /// relative in the cost) and a step costs about a quarter of RK4's; with few long intervals
    /// it asks far more steps than RK4's stability bound (K = 8, N = 6: 256 against 19), and
    /// RK4 is the cheaper.
    ///
    /// 2D or flow: RK4 on [`dense_path`] at its stability bound, unless that bound is above
    /// the accuracy floor [`MIN_STEPS_PER_INTERVAL`], RK4 at twice its steps still fits the
    /// size bound ([`fits`]), and the splitting is as accurate with fewer steps. Both errors
    /// are estimated by step halving (both schemes are fourth order, so the error at n is 16/15
    /// of the change from n to 2n) of λ_max(S_N(0)) under the moving reference guidance of
    /// [`reference_guidances`] and its mirror images ([`TimeScheme::reference_images`]), the
    /// largest of them: RK4's at its bound, the splitting's at 2 steps, carried to n steps as
    /// (2/n)⁴. The splitting takes the fewest even steps whose error is at most RK4's, if that
    /// is fewer than RK4's.
    pub fn for_scenario(s: &Scenario) -> (TimeScheme, usize) {
        thread_local! {
            static PLANS: std::cell::RefCell<Vec<(Scenario, (TimeScheme, usize))>> =
                const { std::cell::RefCell::new(Vec::new()) };
        }
        let key = plan_key(s);
        if let Some(plan) = PLANS.with_borrow(|m| m.iter().find(|(k, _)| *k == key).map(|e| e.1)) {
            return plan;
        }
        let plan = if key.is_extended() {
            dense_plan(&key)
        } else {
            match estimate::default_splitting_steps(&key) {
                Some(n) => (TimeScheme::Paper(Scheme::Splitting), n),
                None => (TimeScheme::Paper(Scheme::Rk4), rk4_steps_per_interval(&key)),
            }
        };
        PLANS.with_borrow_mut(|m| {
            if m.len() == PLANS_REMEMBERED {
                m.remove(0);
            }
            m.push((key, plan));
        });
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

    /// The guidances the error estimate of [`TimeScheme::for_scenario`] sweeps: the moving
    /// reference guidance of [`reference_guidances`] with the sign of each axis flipped (2 in
    /// 1D, 4 in 2D), less those that a symmetry of the scenario ([`symmetry::of`]) maps an
    /// earlier one onto, whose λ_max is the earlier one's (on the 2D preset, the mirror in y
    /// leaves 2 of the 4).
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

/// [`TimeScheme::for_scenario`] for 2D or flow.
fn dense_plan(s: &Scenario) -> (TimeScheme, usize) {
    let path = dense_path(s);
    let rk4 = rk4_steps_per_interval(s);
    let rk4_scheme = (TimeScheme::Dense(path), rk4);
    // The estimate sweeps RK4 at twice its steps: never beyond what check_size admits.
    if rk4 <= MIN_STEPS_PER_INTERVAL || !fits(s, 2 * rk4) {
        return rk4_scheme;
    }
    let images = TimeScheme::reference_images(s);
    // The largest step-halving error over the images, or None if a sweep fails.
    let error = |scheme: TimeScheme, n_sub: usize| -> Option<f64> {
        let coarse = estimate::top_eigenvalues(s, scheme, n_sub, &images)?;
        let fine = estimate::top_eigenvalues(s, scheme, 2 * n_sub, &images)?;
        let worst = coarse.iter().zip(&fine).fold(0.0f64, |w, (a, b)| {
            w.max((a - b).abs() / b.abs() * 16.0 / 15.0)
        });
        worst.is_finite().then_some(worst)
    };
    let (Some(e_rk4), Some(e_split)) = (
        error(TimeScheme::Dense(path), rk4),
        error(TimeScheme::DenseSplitting, 2),
    ) else {
        return rk4_scheme;
    };
    if e_rk4 <= 0.0 {
        return rk4_scheme;
    }
    // e_split·(2/n)⁴ ≤ e_rk4, n even.
    let n: f64 = 2.0 * (e_split / e_rk4).powf(0.25);
    let split = (n.ceil() as usize).max(2).next_multiple_of(2);
    if split < rk4 {
        (TimeScheme::DenseSplitting, split)
    } else {
        rk4_scheme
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
