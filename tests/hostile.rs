//! Random valid scenarios over the whole documented ranges: every entry point returns a
//! finite result or a typed error — never a panic, never a NaN in a result. Half the draws
//! use moderate gains, weights and sizes so that most cases get past validation.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::optimize::{Options, Run};
use diffusion_guidance::simulate::simulate;
use diffusion_guidance::stationary::parked_at_start;
use diffusion_guidance::{Actuator, Criterion, Error, Objective, Scenario};
use proptest::prelude::*;

/// Log-uniform in [lo, hi].
fn logu(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn actuator() -> impl Strategy<Value = Actuator> {
    (
        (
            -1.0..2.0f64,
            -1e3..1e3f64,
            logu(1e-6, 1e6),
            -50.0..50.0f64,
            -1e3..1e3f64,
        ),
        (
            logu(1e-6, 1e6),
            prop_oneof![Just(0.0), logu(1e-6, 1e6)],
            prop_oneof![Just(0.0), logu(1e-6, 1e6)],
        ),
        (0.0..1.0f64, logu(1e-4, 0.5)),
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

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        (
            1usize..=64,
            logu(1e-6, 1.0),
            logu(1e-3, 100.0),
            1usize..=1000,
        ),
        (
            prop_oneof![Just(0.0), logu(1e-6, 1e6)],
            prop_oneof![Just(0.0), logu(1e-6, 1e6)],
            logu(1e-6, 1e6),
        ),
        prop::collection::vec(actuator(), 1..=8),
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

fn typed(e: &Error) -> bool {
    !e.to_string().is_empty()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_entry_point_is_finite_or_a_typed_error(s in scenario(), seed in 0u64..1000) {
        // The scenario as a file would carry it.
        let parsed = Scenario::from_json(&s.to_json());
        let s = match parsed {
            Ok(s) => s,
            Err(e) => { prop_assert!(typed(&e)); return Ok(()); }
        };
        // Keep each case to a fraction of a second: the largest valid sweeps are measured in
        // the docs, not here.
        if s.modes * s.modes * s.time_steps() * s.m() > 3_000_000 {
                        return Ok(());
        }
        let dim = s.intervals * s.m();
        let p: Vec<f64> = (0..dim).map(|i| 10.0 * ((i as f64 + 1.0) * (seed as f64 + 0.5)).sin()).collect();
        let z0: Vec<f64> = (0..s.modes).map(|i| ((i as u64 + seed) as f64).cos()).collect();
        match Objective::new(&s, Criterion::WorstCase).and_then(|mut o| o.evaluate(&p)) {
            Ok(ev) => prop_assert!(ev.total.is_finite() && ev.lambda_max.is_finite() && ev.top_vector.iter().all(|v| v.is_finite())),
            Err(e) => prop_assert!(typed(&e)),
        }
        match simulate(&s, &p, &z0, 5) {
            Ok(sim) => prop_assert!(sim.cost.is_finite() && sim.norms.iter().all(|v| v.is_finite())),
            Err(e) => prop_assert!(typed(&e)),
        }
        match parked_at_start(&s, Criterion::Known(z0.clone())) {
            Ok(c) => prop_assert!(c.total.is_finite()),
            Err(e) => prop_assert!(typed(&e)),
        }
        let options = Options { max_iterations: 2, ..Options::default() };
        match Objective::new(&s, Criterion::WorstCase).and_then(|o| Run::new(o, &p, options)).and_then(|mut r| r.run_to_end().map(|pr| (pr, r.guidance().to_vec()))) {
            Ok((pr, g)) => prop_assert!(pr.cost.is_finite() && g.iter().all(|v| v.is_finite())),
            Err(e) => prop_assert!(typed(&e)),
        }
    }
}
