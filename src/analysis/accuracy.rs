//! How far a computed cost may be from the converged one: the discretisation error of the
//! cost of a guidance, in time and in modes, each estimated by refining once.
//!
//! - **Time**: the cost with twice as many steps per interval (same scheme, same N). Both
//!   schemes are fourth order, so the error of the coarse cost is about 16/15 of the change.
//!   The plan chooses the steps so that this is at most
//!   [`time_tolerance`](crate::sweep::plan::time_tolerance) of the cost (1e-8 in 1D, 1e-7 in
//!   2D; `tests/time_plan.rs` checks it at the page presets' optima against RK4 at 8 times
//!   its stable step).
//! - **Modes**: the cost of the same guidance with 2N modes (at most [`MAX_MODES`]), minus
//!   today's. The guidance stays optimal for N modes, not 2N; since the cost is stationary at
//!   its optimum the re-optimised V(2N) differs from it only to second order (the README's
//!   convergence study: 0.32 % at the N = 14 optimum against 0.30 % re-optimised). It is the
//!   error against 2N modes, a lower bound on the error against infinitely many: the narrow
//!   footprint excites high modes, and the changes fall slowly (0.21 % from 14 to 20 modes,
//!   0.09 % from 20 to 28).
//!
//! The mode error dwarfs the time error at the defaults (3e-3 against 1.3e-9 relative for the
//! paper example), so [`solve_converged`] raises N until the mode error is below a tolerance.

use serde::Serialize;

use crate::error::Result;
use crate::format::scenario::{InitialCondition, Scenario, MAX_MODES};
use crate::objective::{Criterion, Objective};
use crate::optimize::{self, Multistart, Options, Start};
use crate::sweep::plan::{self, TimeScheme};

/// Default relative mode error that [`solve_converged`] asks for.
pub const MODE_TOLERANCE: f64 = 1e-4;

/// Estimated discretisation errors of a cost (absolute, same units as the cost).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorEstimate {
    /// The cost.
    pub cost: f64,
    /// The error from the time step: 16/15 of the change when the step is halved (the plan's
    /// steps aim at [`time_tolerance`](crate::sweep::plan::time_tolerance) of the cost).
    pub time: f64,
    /// The change when the modes are doubled (to `refined_modes`); `None` at [`MAX_MODES`].
    pub modes: Option<f64>,
    /// The mode count the mode error compares with (2N, at most [`MAX_MODES`]).
    pub refined_modes: usize,
}

/// `criterion` for the scenario `fine`, which has more modes than the one it was made for:
/// a given z0 is taken from `fine`'s own initial condition (samples are projected anew,
/// coefficients padded with zeros).
fn refined(criterion: &Criterion, fine: &Scenario) -> Criterion {
    match criterion {
        Criterion::WorstCase => Criterion::WorstCase,
        Criterion::Known(z0) => match &fine.initial_condition {
            Some(InitialCondition::Samples(_)) | Some(InitialCondition::Grid(_)) => {
                Criterion::Known(fine.initial_coefficients().expect("samples are given"))
            }
            _ => Criterion::Known(pad(z0, fine)),
        },
    }
}

/// Coefficients of a scenario with fewer modes per axis, padded with zeros to `fine`'s (in 2D
/// each x index's row of y coefficients is padded).
fn pad(z0: &[f64], fine: &Scenario) -> Vec<f64> {
    if fine.dimension == 1 {
        let mut padded = z0.to_vec();
        padded.resize(fine.modes, 0.0);
        return padded;
    }
    let n = (z0.len() as f64).sqrt().round() as usize;
    let nf = fine.modes;
    let mut out = vec![0.0; nf * nf];
    for j in 0..n.min(nf) {
        for k in 0..n.min(nf) {
            out[j * nf + k] = z0[j * n + k];
        }
    }
    out
}

/// The errors of the cost of `guidance` (K·m values) for `s` under `criterion`.
pub fn error_estimate(
    s: &Scenario,
    criterion: &Criterion,
    guidance: &[f64],
) -> Result<ErrorEstimate> {
    let (scheme, n_sub) = TimeScheme::for_scenario(s);
    let cost_with = |sc: &Scenario, c: &Criterion, scheme, n_sub| -> Result<f64> {
        Ok(Objective::with_time_scheme(sc, c.clone(), scheme, n_sub)?
            .evaluate(guidance)?
            .total)
    };
    let cost = cost_with(s, criterion, scheme, n_sub)?;
    let finer = cost_with(s, criterion, scheme, 2 * n_sub)?;
    let time = (finer - cost).abs() * 16.0 / 15.0;
    let max_modes = if s.dimension == 2 {
        crate::format::scenario::MAX_MODES_2D
    } else {
        MAX_MODES
    };
    let refined_modes = (2 * s.modes).min(max_modes);
    let modes = if refined_modes > s.modes {
        let mut fine = s.clone();
        fine.modes = refined_modes;
        if let Some(InitialCondition::Coefficients(c)) = &fine.initial_condition {
            let padded = pad(c, &fine);
            fine.initial_condition = Some(InitialCondition::Coefficients(padded));
        }
        // A refinement too large to sweep (the tape bound) leaves the mode error unknown.
        let (fine_scheme, fine_sub) = TimeScheme::for_refined_modes(&fine, (scheme, n_sub));
        let refined_objective = plan::check_size(&fine).and_then(|()| {
            Objective::with_time_scheme(&fine, refined(criterion, &fine), fine_scheme, fine_sub)
        });
        match refined_objective {
            Ok(mut o) => Some((o.evaluate(guidance)?.total - cost).abs()),
            Err(_) => None,
        }
    } else {
        None
    };
    Ok(ErrorEstimate {
        cost,
        time,
        modes,
        refined_modes,
    })
}

/// A multistart with modes raised until the mode error is below `tolerance` relative.
#[derive(Debug, Clone)]
pub struct Converged {
    /// The scenario finally solved (its `modes` raised).
    pub scenario: Scenario,
    /// Its multistart.
    pub result: Multistart,
    /// The error estimate of its best cost.
    pub estimate: ErrorEstimate,
    /// The mode counts solved, in order.
    pub modes_tried: Vec<usize>,
}

/// Solves `s` (P1 when `known_ic`), then while the mode error of the best cost is above
/// `tolerance` relative doubles N (up to [`MAX_MODES`]) and solves again, the previous
/// optimum added to the starts (the guidance does not depend on N).
pub fn solve_converged(
    s: &Scenario,
    known_ic: bool,
    tolerance: f64,
    options: Options,
) -> Result<Converged> {
    solve_converged_with(s, known_ic, tolerance, |scenario, criterion, extra| {
        optimize::solve(scenario, criterion, extra, options)
    })
}

/// [`solve_converged`] with the caller's multistart `solve(scenario, criterion, extra starts)`
/// (the Python package's, stepped so that Ctrl-C and progress reach it), which must be
/// [`optimize::solve`]'s; its error type takes the library's.
pub fn solve_converged_with<E: From<crate::error::Error>>(
    s: &Scenario,
    known_ic: bool,
    tolerance: f64,
    mut solve: impl FnMut(&Scenario, Criterion, &[Start]) -> std::result::Result<Multistart, E>,
) -> std::result::Result<Converged, E> {
    let mut scenario = s.clone();
    let mut extra: Vec<Start> = Vec::new();
    let mut modes_tried = Vec::new();
    loop {
        let criterion = optimize::criterion_for(&scenario, known_ic)?;
        let result = solve(&scenario, criterion.clone(), &extra)?;
        modes_tried.push(scenario.modes);
        let estimate = error_estimate(&scenario, &criterion, &result.best.flat_guidance())?;
        // Done when the mode error is small enough, or cannot be estimated (N at its largest).
        if estimate
            .modes
            .is_none_or(|e| e <= tolerance * estimate.cost.abs())
        {
            return Ok(Converged {
                scenario,
                result,
                estimate,
                modes_tried,
            });
        }
        extra = vec![Start {
            label: format!("optimum at N = {}", scenario.modes),
            guidance: result.best.flat_guidance(),
        }];
        scenario.modes = estimate.refined_modes;
        if let Some(InitialCondition::Coefficients(c)) = &mut scenario.initial_condition {
            c.resize(scenario.modes, 0.0);
        }
        plan::check_size(&scenario)?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_errors_are_the_changes_under_refinement() {
        let s = Scenario::from_json(r#"{"modes": 6, "intervals": 10}"#).unwrap();
        let g: Vec<f64> = (0..10).map(|k| 0.3 * (k as f64 * 0.7).sin()).collect();
        let e = error_estimate(&s, &Criterion::WorstCase, &g).unwrap();
        // the default scheme (the splitting) at its own step, and refined
        let (TimeScheme::Paper(scheme), n) = TimeScheme::for_scenario(&s) else {
            panic!("the paper model's plan");
        };
        let at = |sc: &Scenario, n| {
            Objective::with_scheme(sc, Criterion::WorstCase, scheme, n)
                .unwrap()
                .evaluate(&g)
                .unwrap()
                .total
        };
        assert_eq!(e.cost, at(&s, n));
        assert!((e.time - (at(&s, 2 * n) - e.cost).abs() * 16.0 / 15.0).abs() <= 1e-15);
        // the time error is a good estimate of the error against a much finer step
        let fine = at(&s, 16 * n);
        let actual = (e.cost - fine).abs();
        assert!(
            e.time > 0.5 * actual && e.time < 2.0 * actual,
            "{} vs {actual}",
            e.time
        );
        let mut s12 = s.clone();
        s12.modes = 12;
        assert_eq!(e.refined_modes, 12);
        // at the same steps per interval
        assert!((e.modes.unwrap() - (at(&s12, n) - e.cost).abs()).abs() <= 1e-15);
    }

    #[test]
    fn at_the_largest_mode_count_the_mode_error_is_not_estimated() {
        let s = Scenario::from_json(r#"{"modes": 64, "intervals": 4}"#).unwrap();
        let e = error_estimate(&s, &Criterion::WorstCase, &[0.0; 4]).unwrap();
        assert_eq!((e.modes, e.refined_modes), (None, 64));
    }

    #[test]
    fn a_known_z0_given_by_samples_is_projected_on_the_refined_modes() {
        let s = Scenario::from_json(
            r#"{"modes": 4, "intervals": 6, "initial_condition": {"samples": [0, 1, 0.5, 0]}}"#,
        )
        .unwrap();
        let c = optimize::criterion_for(&s, true).unwrap();
        let e = error_estimate(&s, &c, &[0.1; 6]).unwrap();
        let mut fine = s.clone();
        fine.modes = 8;
        // at the N-mode scenario's scheme and step, as the mode error evaluates it
        let (scheme, n_sub) = TimeScheme::for_scenario(&s);
        let direct = Objective::with_time_scheme(
            &fine,
            Criterion::Known(fine.initial_coefficients().unwrap()),
            scheme,
            n_sub,
        )
        .unwrap()
        .evaluate(&[0.1; 6])
        .unwrap()
        .total;
        assert!((e.modes.unwrap() - (direct - e.cost).abs()).abs() <= 1e-15);
    }
}
