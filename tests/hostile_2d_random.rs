//! Random 2D and advection scenarios, as a file or a link could carry them, through the same
//! checks as tests/hostile.rs: every entry point returns a finite result or an error of the
//! kind that fits, never a panic; a refusal names a field of the format (with its `[0]`/`[1]`
//! component for a per-axis field); a validated scenario is never refused later.

#![cfg(not(target_arch = "wasm32"))]

use std::cell::Cell;

use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::parked_at_start;
use diffusion_guidance::format::scenario::{actuator_keys, top_keys};
use diffusion_guidance::optimize::{Options, Run};
use diffusion_guidance::{Criterion, Error, Objective};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError, TestRunner};
use serde_json::{json, Value};

fn logu(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// A per-axis value: mostly right for the dimension, sometimes the other shape.
fn axis(d: usize, lo: f64, hi: f64) -> impl Strategy<Value = Value> {
    prop_oneof![
        28 => (lo..hi, lo..hi).prop_map(move |(x, y)| if d == 2 { json!([x, y]) } else { json!(x) }),
        1 => (lo..hi, lo..hi).prop_map(move |(x, y)| if d == 2 { json!(x) } else { json!([x, y]) }),
        1 => (lo..hi).prop_map(|x| json!([x, x, x])),
    ]
}

fn actuator(d: usize, full: bool) -> impl Strategy<Value = Value> {
    let (r, w) = if full {
        ((1e-6, 1e6), (1e-4, 0.5))
    } else {
        ((1e-2, 10.0), (0.03, 0.5))
    };
    (
        axis(d, -0.2, 1.2),
        axis(d, 0.0, 1.0),
        -5.0..5.0f64,
        logu(r.0, r.1),
        -3.0..3.0f64,
        0.1..3.0f64,
        logu(1e-3, 10.0),
        logu(w.0, w.1),
    )
        .prop_map(|(start, target, gain, r, drift, steer, gamma, w)| {
            json!({"start": start, "target": target, "gain": gain, "control_weight": r,
                   "drift": drift, "steering": steer, "guidance_weight": gamma, "half_width": w})
        })
}

fn scenario() -> impl Strategy<Value = Value> {
    (1usize..=2, prop::bool::weighted(0.25)).prop_flat_map(|(d, full)| {
        let modes = if full { 1usize..=20 } else { 1usize..=5 };
        (
            modes,
            logu(1e-3, if full { 1.0 } else { 0.05 }),
            axis(
                d,
                if full { -100.0 } else { -2.0 },
                if full { 100.0 } else { 2.0 },
            ),
            1usize..=(if full { 1000 } else { 6 }),
            prop::collection::vec(actuator(d, full), 1..=3),
            0.1..5.0f64,
        )
            .prop_map(move |(modes, a, v, k, acts, aic2)| {
                json!({"dimension": d, "modes": modes, "diffusivity": a, "advection": v,
                       "intervals": k, "actuators": acts, "ic_norm_squared": aic2})
            })
    })
}

/// The fields of `v` that are wrong on their own (independently of the others): a per-axis
/// field of the other dimension's shape, or of 3 values; `modes` over 16 in 2D. Every other
/// drawn value is inside its documented range.
fn wrong_fields(v: &Value) -> Vec<String> {
    let d = v["dimension"].as_u64().unwrap();
    let shape_ok = |x: &Value| {
        if d == 2 {
            x.as_array().is_some_and(|a| a.len() == 2)
        } else {
            x.is_number()
        }
    };
    let mut wrong = Vec::new();
    if d == 2 && v["modes"].as_u64().unwrap() > 16 {
        wrong.push("modes".to_string());
    }
    if !shape_ok(&v["advection"]) {
        wrong.push("advection".to_string());
    }
    for (i, a) in v["actuators"].as_array().unwrap().iter().enumerate() {
        for key in ["start", "target"] {
            if !shape_ok(&a[key]) {
                wrong.push(format!("actuators[{i}].{key}"));
            }
        }
    }
    wrong
}

fn refusal_fits(e: &Error, m: usize, wrong: &[String]) -> std::result::Result<(), TestCaseError> {
    let Error::InvalidField {
        field,
        problem,
        allowed,
    } = e
    else {
        return Err(TestCaseError::fail(format!("refused with {e:?}")));
    };
    let base = field
        .strip_suffix("[0]")
        .or_else(|| field.strip_suffix("[1]"))
        .unwrap_or(field);
    let known = top_keys().contains(&base)
        || base
            .strip_prefix("actuators[")
            .and_then(|rest| rest.split_once("]."))
            .is_some_and(|(i, key)| {
                i.parse::<usize>().is_ok_and(|i| i < m) && actuator_keys().contains(&key)
            });
    prop_assert!(known, "the refusal names no field of the format: {e}");
    prop_assert!(!problem.is_empty() && !allowed.is_empty(), "{e:?}");
    match wrong {
        // One wrong field: the refusal names that one.
        [one] => prop_assert_eq!(
            base,
            one.as_str(),
            "{} is the wrong field, refused as {}",
            one,
            e
        ),
        // Several: one of them.
        [_, _, ..] => prop_assert!(
            wrong.iter().any(|w| w == base),
            "{:?} are wrong, refused as {}",
            wrong,
            e
        ),
        // None: a bound over several fields (the drift × horizon, the sweep's size).
        [] => prop_assert!(
            problem.contains("would need") || problem.contains("× horizon"),
            "no field is wrong on its own, refused as {}",
            e
        ),
    }
    Ok(())
}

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
fn every_2d_and_advection_entry_point_is_finite_or_an_error_that_fits() {
    let config = ProptestConfig {
        cases: 120,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x2d_4057),
        ..ProptestConfig::default()
    };
    let (refused, too_big, reached) = (Cell::new(0), Cell::new(0), Cell::new(0));
    let one_wrong = Cell::new(0);
    let mut runner = TestRunner::new(config);
    let outcome = runner.run(&(scenario(), 0u64..1000), |(v, seed)| {
        let m = v["actuators"].as_array().map_or(0, Vec::len);
        let s = match diffusion_guidance::validate(&v.to_string()) {
            Ok(s) => s,
            Err(e) => {
                refused.set(refused.get() + 1);
                let wrong = wrong_fields(&v);
                if wrong.len() == 1 {
                    one_wrong.set(one_wrong.get() + 1);
                }
                return refusal_fits(&e, m, &wrong);
            }
        };
        let n = s.n_modes();
        if n * n * diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s) * s.intervals
            > 2_000_000
        {
            too_big.set(too_big.get() + 1);
            return Ok(());
        }
        reached.set(reached.get() + 1);
        let dim = s.intervals * s.width();
        let p: Vec<f64> = (0..dim)
            .map(|i| 3.0 * ((i as f64 + 1.0) * (seed as f64 + 0.5)).sin())
            .collect();
        let z0: Vec<f64> = (0..n).map(|i| ((i as u64 + seed) as f64).cos()).collect();
        match Objective::new(&s, Criterion::WorstCase).and_then(|mut o| o.evaluate(&p)) {
            Ok(ev) => prop_assert!(ev.total.is_finite() && ev.lambda_max.is_finite()),
            Err(e) => solver_error_fits(&e, "the AP cost")?,
        }
        match simulate(&s, &p, &z0, 3) {
            Ok(sim) => prop_assert!(sim.cost.is_finite()),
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
    println!(
        "{total} cases: {} reached every solver, {} refused ({} with one wrong field), {} over \
         the time budget",
        reached.get(),
        refused.get(),
        one_wrong.get(),
        too_big.get()
    );
    if let Err(e) = outcome {
        panic!("{e}");
    }
    assert!(
        reached.get() * 4 >= total,
        "only {} of {total} reached the solvers",
        reached.get()
    );
    assert!(
        one_wrong.get() >= 10,
        "{} cases with one wrong field: the test does not reach its check",
        one_wrong.get()
    );
}
