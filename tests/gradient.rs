//! The discrete-adjoint gradient against central finite differences of the same discrete
//! objective, over random valid scenarios (proptest with a fixed seed, so a failure is
//! reproduced by running the test again; `PROPTEST_RNG_SEED` is not read).
//! tests/numerics.rs checks a fixed set natively and in the browser.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::{Actuator, Criterion, Objective, Scenario};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

#[path = "common/fd.rs"]
mod fd;
use fd::{fd_mismatch, test_guidance};

fn actuator() -> impl Strategy<Value = Actuator> {
    (
        prop_oneof![0.0..1.0f64, Just(0.02), Just(0.98)], // starts, some with footprints over the boundary
        0.5..2.0f64,
        0.05..1.0f64,
        prop_oneof![Just(0.0), -1.5..1.5f64],
        0.5..1.5f64,
        0.02..0.5f64,
        prop_oneof![Just(0.0), 0.0..2.0f64],
        prop_oneof![Just(0.0), 0.0..2.0f64],
        0.0..1.0f64,
        prop_oneof![Just(0.005), 0.01..0.3f64],
    )
        .prop_map(
            |(start, gain, r, drift, steering, gamma, q, qf, target, w)| Actuator {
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
        2usize..9,
        0.005..0.05f64,
        0.5..1.5f64,
        2usize..10,
        prop::collection::vec(actuator(), 1..=3),
        0.5..2.0f64,
        0.0..2.0f64,
        0.5..10.0f64,
    )
        .prop_map(|(modes, a, t, k, actuators, w, wf, aic2)| Scenario {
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

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 60,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x5eed_0011),
        ..ProptestConfig::default()
    })]

    #[test]
    fn adjoint_gradient_matches_central_differences(s in scenario(), seed in 0u64..1000) {
        let dim = s.intervals * s.m();
        let p = test_guidance(dim, seed);
        let z0: Vec<f64> = (0..s.modes).map(|i| ((i + seed as usize) as f64).cos()).collect();

        let mut p1 = Objective::new(&s, Criterion::Known(z0)).unwrap();
        let (err, gmax) = fd_mismatch(&mut p1, &p);
        prop_assert!(err <= 1e-6 * gmax.max(1e-3), "P1: {err:e} vs max|g| {gmax:e}");

        let mut ap = Objective::new(&s, Criterion::WorstCase).unwrap();
        let ev = ap.evaluate(&p).unwrap();
        // λ_max is differentiable only where it is simple: skip near-crossings (reported as the gap).
        if ev.eigen_gap > 1e-3 * ev.lambda_max {
            let (err, gmax) = fd_mismatch(&mut ap, &p);
            prop_assert!(err <= 1e-6 * gmax.max(1e-3), "AP: {err:e} vs max|g| {gmax:e}");
        }
        // The smoothed maximum is differentiable everywhere.
        ap.smoothing = 0.05 * ev.lambda_max;
        let (err, gmax) = fd_mismatch(&mut ap, &p);
        prop_assert!(err <= 1e-6 * gmax.max(1e-3), "smoothed AP: {err:e} vs max|g| {gmax:e}");
    }
}
