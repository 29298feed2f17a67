//! Random scenarios, as a file or a link could carry them: every entry point returns a finite
//! result or an error of the kind that fits — never a panic, never a NaN in a result.
//!
//! A quarter of the draws span the whole documented ranges (most of them are refused: the
//! drift × horizon and Riccati-work bounds reject stiff or huge scenarios), and three quarters
//! stay in moderate ranges, so that at least half of all cases pass validation and reach every
//! solver. The test prints the fractions and fails if fewer than half reach the solvers.
//!
//! What "fits" means:
//! - a refused scenario is an [`Error::InvalidField`] naming one of the format's fields, and
//!   its message reads `field: problem; allowed: range`;
//! - a scenario that passed validation is never refused later (no `InvalidField`,
//!   `UnknownField` or `Json` from a solver); a solver may only fail numerically
//!   (`NonFinite`, `EigenNotConverged`, `Optimizer`).

#![cfg(not(target_arch = "wasm32"))]

use std::cell::Cell;

use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::parked_at_start;
use diffusion_guidance::format::scenario::{actuator_keys, top_keys};
use diffusion_guidance::optimize::{Options, Run};
use diffusion_guidance::{Actuator, Criterion, Error, Objective, Scenario};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError, TestRunner};

/// Log-uniform in [lo, hi].
fn logu(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// 0 or log-uniform in [lo, hi].
fn weight(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), logu(lo, hi)]
}

#[allow(clippy::type_complexity)]
fn actuator(full: bool) -> impl Strategy<Value = Actuator> {
    let (gain, r, drift, steer, gamma, q, w) = if full {
        // the format's ranges
        (
            1e3,
            (1e-6, 1e6),
            50.0,
            1e3,
            (1e-6, 1e6),
            (1e-6, 1e6),
            (1e-4, 0.5),
        )
    } else {
        (
            5.0,
            (1e-2, 10.0),
            3.0,
            5.0,
            (1e-3, 10.0),
            (1e-3, 10.0),
            (1e-3, 0.5),
        )
    };
    (
        (
            -1.0..2.0f64,
            -gain..gain,
            logu(r.0, r.1),
            -drift..drift,
            -steer..steer,
        ),
        (logu(gamma.0, gamma.1), weight(q.0, q.1), weight(q.0, q.1)),
        (0.0..1.0f64, logu(w.0, w.1)),
    )
        .prop_map(
            |((start, gain, r, drift, steering), (gamma, q, qf), (target, w))| Actuator {
                start,
                gain,
                control_weight: r,
                drift,
                steering,
                guidance_weight: gamma,
                position_weight: q,
                terminal_position_weight: qf,
                target,
                half_width: w,
            },
        )
}

fn scenario_in(full: bool) -> impl Strategy<Value = Scenario> {
    let (modes, a, t, k, m, wt) = if full {
        (64, (1e-6, 1.0), (1e-3, 100.0), 1000, 8, (1e-6, 1e6))
    } else {
        (16, (1e-4, 0.05), (0.1, 3.0), 60, 3, (1e-2, 10.0))
    };
    (
        (1usize..=modes, logu(a.0, a.1), logu(t.0, t.1), 1usize..=k),
        (weight(wt.0, wt.1), weight(wt.0, wt.1), logu(wt.0, wt.1)),
        prop::collection::vec(actuator(full), 1..=m),
    )
        .prop_map(|((modes, a, t, k), (w, wf, aic2), actuators)| Scenario {
            modes,
            diffusivity: a,
            horizon: t,
            intervals: k,
            state_weight: w,
            terminal_weight: wf,
            ic_norm_squared: aic2,
            actuators,
            ..Scenario::default()
        })
}

fn scenario() -> impl Strategy<Value = Scenario> {
    prop_oneof![1 => scenario_in(true), 3 => scenario_in(false)]
}

/// A refusal names a field of the format (`modes`, `actuators[3].drift`, …) and reads
/// `field: problem; allowed: …`.
fn refusal_fits(e: &Error, s: &Scenario) -> std::result::Result<(), TestCaseError> {
    let Error::InvalidField {
        field,
        problem,
        allowed,
    } = e
    else {
        return Err(TestCaseError::fail(format!("refused with {e:?}")));
    };
    let known = top_keys().contains(&field.as_str())
        || field
            .strip_prefix("actuators[")
            .and_then(|rest| rest.split_once("]."))
            .is_some_and(|(i, key)| {
                i.parse::<usize>().is_ok_and(|i| i < s.m()) && actuator_keys().contains(&key)
            });
    prop_assert!(known, "the refusal names no field of the format: {e}");
    prop_assert!(!problem.is_empty() && !allowed.is_empty(), "{e:?}");
    // Every single field of these draws is inside its documented range (the generator's
    // bounds are the ranges), so a refusal is a bound over several fields. Check the one this
    // test can recompute: |α|·t_f ≤ 50, which names the actuator's drift.
    if let Some(i) = field
        .strip_prefix("actuators[")
        .and_then(|r| r.strip_suffix("].drift"))
    {
        let i: usize = i.parse().unwrap();
        prop_assert!(
            s.actuators[i].drift.abs() * s.horizon > 50.0,
            "{e}: |α|·t_f = {}",
            s.actuators[i].drift.abs() * s.horizon
        );
    } else {
        prop_assert!(problem.contains("would need"), "not a bound: {e}");
    }
    // The named field carries the fault: with it back at its default, this refusal goes.
    let mut v: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    match field.split_once("].") {
        Some((head, key)) => {
            let i: usize = head.trim_start_matches("actuators[").parse().unwrap();
            v["actuators"][i].as_object_mut().unwrap().remove(key);
        }
        None => {
            v.as_object_mut().unwrap().remove(field.as_str());
        }
    }
    if let Err(again) = diffusion_guidance::validate_value(&v) {
        prop_assert_ne!(
            again.to_string(),
            e.to_string(),
            "the same refusal without {}",
            field
        );
    }
    Ok(())
}

/// A solver on a validated scenario may fail only numerically.
fn solver_error_fits(e: &Error, what: &str) -> std::result::Result<(), TestCaseError> {
    prop_assert!(
        matches!(
            e,
            Error::NonFinite { .. } | Error::EigenNotConverged { .. } | Error::Optimizer { .. }
        ),
        "{what} refused a validated scenario: {e:?}"
    );
    Ok(())
}

#[test]
fn every_entry_point_is_finite_or_an_error_that_fits() {
    let config = ProptestConfig {
        cases: 160,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x4057_11e5),
        ..ProptestConfig::default()
    };
    let (refused, too_big, reached) = (Cell::new(0), Cell::new(0), Cell::new(0));
    let mut runner = TestRunner::new(config);
    let outcome = runner.run(&(scenario(), 0u64..1000), |(s, seed)| {
        // The scenario as a file would carry it.
        let s = match diffusion_guidance::validate(&s.to_json()) {
            Ok(s) => s,
            Err(e) => {
                refused.set(refused.get() + 1);
                return refusal_fits(&e, &s);
            }
        };
        // Keep each case to a fraction of a second: the largest valid sweeps are measured in
        // the docs, not here.
        if s.modes * s.modes * diffusion_guidance::sweep::plan::rk4_time_steps(&s) * s.m()
            > 3_000_000
        {
            too_big.set(too_big.get() + 1);
            return Ok(());
        }
        reached.set(reached.get() + 1);
        let dim = s.intervals * s.m();
        let p: Vec<f64> = (0..dim)
            .map(|i| 10.0 * ((i as f64 + 1.0) * (seed as f64 + 0.5)).sin())
            .collect();
        let z0: Vec<f64> = (0..s.modes)
            .map(|i| ((i as u64 + seed) as f64).cos())
            .collect();
        match Objective::new(&s, Criterion::WorstCase).and_then(|mut o| o.evaluate(&p)) {
            Ok(ev) => prop_assert!(
                ev.total.is_finite()
                    && ev.lambda_max.is_finite()
                    && ev.top_vector.iter().all(|v| v.is_finite())
            ),
            Err(e) => solver_error_fits(&e, "the AP cost")?,
        }
        match simulate(&s, &p, &z0, 5) {
            Ok(sim) => {
                prop_assert!(sim.cost.is_finite() && sim.norms.iter().all(|v| v.is_finite()))
            }
            Err(e) => solver_error_fits(&e, "the closed loop")?,
        }
        match parked_at_start(&s, Criterion::Known(z0.clone())) {
            Ok(c) => prop_assert!(c.total.is_finite()),
            Err(e) => solver_error_fits(&e, "the parked cost")?,
        }
        let options = Options {
            max_iterations: 2,
            ..Options::default()
        };
        let run = Objective::new(&s, Criterion::WorstCase)
            .and_then(|o| Run::new(o, &p, options))
            .and_then(|mut r| r.run_to_end().map(|pr| (pr, r.guidance().to_vec())));
        match run {
            Ok((pr, g)) => prop_assert!(pr.cost.is_finite() && g.iter().all(|v| v.is_finite())),
            Err(e) => solver_error_fits(&e, "an L-BFGS run")?,
        }
        Ok(())
    });
    let total = refused.get() + too_big.get() + reached.get();
    let fraction = reached.get() as f64 / total as f64;
    println!(
        "{total} cases: {} reached every solver ({:.0} %), {} refused by validation, {} valid but \
         over this test's time budget",
        reached.get(),
        100.0 * fraction,
        refused.get(),
        too_big.get()
    );
    if let Err(e) = outcome {
        panic!("{e}");
    }
    assert!(
        fraction >= 0.5,
        "only {:.0} % of the cases reached the solvers",
        100.0 * fraction
    );
}

/// A value outside each field's documented range (docs/format.md, written here by hand, not
/// read from the library's table), as (field, JSON value).
const OUT_OF_RANGE_TOP: &[(&str, &str)] = &[
    ("modes", "0"),
    ("modes", "65"),
    ("modes", "2.5"),
    ("intervals", "0"),
    ("intervals", "1001"),
    ("diffusivity", "0"),
    ("diffusivity", "1.5"),
    ("horizon", "0"),
    ("horizon", "101"),
    ("state_weight", "-1"),
    ("state_weight", "2e6"),
    ("terminal_weight", "-0.5"),
    ("ic_norm_squared", "0"),
    ("ic_norm_squared", "2e6"),
    ("advection", "101"),
    ("dimension", "3"),
];
const OUT_OF_RANGE_ACTUATOR: &[(&str, &str)] = &[
    ("start", "-1.5"),
    ("start", "2.5"),
    ("half_width", "0"),
    ("half_width", "0.6"),
    ("gain", "1001"),
    ("control_weight", "0"),
    ("control_weight", "2e6"),
    ("drift", "-51"),
    ("steering", "1001"),
    ("guidance_weight", "0"),
    ("position_weight", "-1"),
    ("terminal_position_weight", "-1"),
    ("target", "-0.1"),
    ("target", "1.1"),
    ("half_width", "\"x\""),
    ("gain", "null"),
];

/// Hostile cases with exactly one wrong field: a scenario that validates, with one field
/// (at the top or of one actuator) set outside its documented range. The refusal must name
/// exactly that field, with the actuator's index, and quote the value given.
#[test]
fn a_scenario_with_one_wrong_field_is_refused_naming_that_field() {
    let config = ProptestConfig {
        cases: 400,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x0e_f1e1d),
        ..ProptestConfig::default()
    };
    let (named, skipped) = (Cell::new(0), Cell::new(0));
    let mut runner = TestRunner::new(config);
    let cases = (
        scenario_in(false),
        0..OUT_OF_RANGE_TOP.len() + OUT_OF_RANGE_ACTUATOR.len(),
        0usize..8,
    );
    let outcome = runner.run(&cases, |(s, which, actuator)| {
        let text = s.to_json();
        if diffusion_guidance::validate(&text).is_err() {
            skipped.set(skipped.get() + 1);
            return Ok(());
        }
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let (path, value) = if which < OUT_OF_RANGE_TOP.len() {
            let (key, value) = OUT_OF_RANGE_TOP[which];
            v[key] = serde_json::from_str(value).unwrap();
            (key.to_string(), value)
        } else {
            let (key, value) = OUT_OF_RANGE_ACTUATOR[which - OUT_OF_RANGE_TOP.len()];
            let i = actuator % s.m();
            v["actuators"][i][key] = serde_json::from_str(value).unwrap();
            (format!("actuators[{i}].{key}"), value)
        };
        let e = diffusion_guidance::validate_value(&v)
            .expect_err("a field outside its range is refused");
        let Error::InvalidField { field, problem, .. } = &e else {
            return Err(TestCaseError::fail(format!("{path} = {value}: {e:?}")));
        };
        prop_assert_eq!(field, &path, "{} = {} refused as {}", path, value, e);
        let quoted = value.trim_matches('"');
        prop_assert!(
            problem.contains(quoted) || (value == "null" && problem.contains("null")),
            "{} = {}: {}",
            path,
            value,
            e
        );
        named.set(named.get() + 1);
        Ok(())
    });
    println!(
        "{} one-wrong-field cases named their field ({} base scenarios refused before the edit)",
        named.get(),
        skipped.get()
    );
    if let Err(e) = outcome {
        panic!("{e}");
    }
    assert!(
        named.get() >= 300,
        "only {} cases reached the check",
        named.get()
    );
}
