//! The splitting scheme ([`Scheme::Splitting`]): its discrete-adjoint gradient against central
//! differences of the same discrete objective (random scenarios with a fixed seed, and N = 64),
//! and its cost at N = 64, K = 200 against a fine-step reference.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::optimize::default_starts;
use diffusion_guidance::sweep::paper::Scheme;
use diffusion_guidance::{Actuator, Criterion, Objective, Scenario};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

#[path = "common/fd.rs"]
mod fd;
use fd::{fd_mismatch, test_guidance as guidance};

fn splitting(s: &Scenario, c: Criterion) -> Objective {
    let n_sub = diffusion_guidance::sweep::plan::steps_per_interval(s, Scheme::Splitting);
    Objective::with_scheme(s, c, Scheme::Splitting, n_sub).unwrap()
}

fn scenario() -> impl Strategy<Value = Scenario> {
    (
        prop_oneof![2usize..9, Just(20usize)],
        0.005..0.2f64,
        0.5..1.5f64,
        2usize..8,
        prop::collection::vec(
            (
                0.0..1.0f64,
                0.5..2.0f64,
                0.05..1.0f64,
                -1.0..1.0f64,
                0.01..0.3f64,
            ),
            1..=3,
        ),
        0.5..2.0f64,
        0.0..2.0f64,
    )
        .prop_map(|(modes, a, t, k, acts, w, wf)| Scenario {
            modes,
            diffusivity: a,
            horizon: t,
            intervals: k,
            state_weight: w,
            terminal_weight: wf,
            actuators: acts
                .into_iter()
                .map(|(start, gain, r, drift, hw)| Actuator {
                    start,
                    gain,
                    control_weight: r,
                    drift,
                    half_width: hw,
                    position_weight: 0.3,
                    ..Actuator::default()
                })
                .collect(),
            ..Scenario::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 40,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x5eed_5717),
        ..ProptestConfig::default()
    })]

    #[test]
    fn splitting_gradient_matches_central_differences(s in scenario(), seed in 0u64..1000) {
        let p = guidance(s.intervals * s.m(), seed);
        let z0: Vec<f64> = (0..s.modes).map(|i| ((i + seed as usize) as f64).cos()).collect();
        let mut p1 = splitting(&s, Criterion::Known(z0));
        let (err, gmax) = fd_mismatch(&mut p1, &p);
        prop_assert!(err <= 1e-6 * gmax.max(1e-3), "P1: {err:e} vs max|g| {gmax:e}");
        let mut ap = splitting(&s, Criterion::WorstCase);
        let ev = ap.evaluate(&p).unwrap();
        ap.smoothing = 0.05 * ev.lambda_max;
        let (err, gmax) = fd_mismatch(&mut ap, &p);
        prop_assert!(err <= 1e-6 * gmax.max(1e-3), "smoothed AP: {err:e} vs max|g| {gmax:e}");
    }
}

#[test]
fn splitting_gradient_matches_central_differences_at_64_modes() {
    let s = Scenario {
        modes: 64,
        intervals: 6,
        actuators: vec![
            Actuator {
                start: 0.3,
                ..Actuator::default()
            },
            Actuator {
                start: 0.7,
                half_width: 0.05,
                ..Actuator::default()
            },
        ],
        ..Scenario::default()
    };
    let p = guidance(s.intervals * s.m(), 7);
    let z0: Vec<f64> = (0..s.modes).map(|i| 1.0 / (1.0 + i as f64)).collect();
    let mut p1 = splitting(&s, Criterion::Known(z0));
    let (err, gmax) = fd_mismatch(&mut p1, &p);
    assert!(err <= 1e-6 * gmax, "P1: {err:e} vs max|g| {gmax:e}");
}

/// The benchmark case of docs/performance.md: N = 64, K = 200, the default scheme (splitting)
/// against RK4 at twice its stability-bound step count, at the "constant +" start.
#[test]
fn high_mode_cost_matches_a_fine_step_reference() {
    let s = Scenario {
        modes: 64,
        intervals: 200,
        ..Scenario::default()
    };
    let p = default_starts(&s)[1].guidance.clone();
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    assert_eq!(
        obj.sweep().scheme(),
        diffusion_guidance::sweep::TimeScheme::Paper(Scheme::Splitting)
    );
    let v = obj.evaluate(&p).unwrap().total;
    let fine = 2 * diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
    let mut reference = Objective::with_steps_per_interval(&s, Criterion::WorstCase, fine).unwrap();
    let r = reference.evaluate(&p).unwrap().total;
    let rel = (v - r).abs() / r;
    println!(
        "splitting, {} steps/interval: {v:.12}; RK4, {fine} steps/interval: {r:.12}; rel {rel:.2e}",
        obj.sweep().steps_per_interval()
    );
    assert!(rel <= 1e-8, "{v} vs {r}: {rel:e}");
}

#[test]
#[ignore]
fn convergence_table() {
    let s = Scenario {
        modes: 64,
        intervals: 200,
        ..Scenario::default()
    };
    for start in [1usize, 5] {
        let p = default_starts(&s)[start].guidance.clone();
        for n in [2, 4, 8, 16] {
            let mut o =
                Objective::with_scheme(&s, Criterion::WorstCase, Scheme::Splitting, n).unwrap();
            println!(
                "start {start} splitting {n}: {:.13}",
                o.evaluate(&p).unwrap().total
            );
        }
        for n in [8, 16, 32] {
            let mut o = Objective::with_steps_per_interval(&s, Criterion::WorstCase, n).unwrap();
            println!(
                "start {start} rk4 {n}: {:.13}",
                o.evaluate(&p).unwrap().total
            );
        }
    }
}
