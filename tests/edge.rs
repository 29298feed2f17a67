//! Edge cases of valid scenarios: every entry point returns a finite result or a typed error.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::best_placement;
use diffusion_guidance::optimize::{default_starts, solve, Options};
use diffusion_guidance::{Actuator, Criterion, Scenario};

fn quick() -> Options {
    Options {
        max_iterations: 30,
        ..Options::default()
    }
}

fn check(s: &Scenario) {
    let ms = solve(s, Criterion::WorstCase, &[], quick()).expect("a valid scenario solves");
    let b = &ms.best;
    assert!(b.cost.total.is_finite() && b.cost.total > 0.0, "{s:?}");
    assert!(b.trajectory.iter().flatten().all(|x| x.is_finite()));
    assert!(b.worst_case_ic.iter().all(|x| x.is_finite()));
    let sim = simulate(s, &b.flat_guidance(), &b.worst_case_ic, 11).expect("closed loop");
    assert!(sim.cost.is_finite());
    assert!(
        (sim.cost - sim.predicted_cost).abs() <= 1e-4 * sim.predicted_cost.max(1e-12),
        "{} vs {}",
        sim.cost,
        sim.predicted_cost
    );
}

#[test]
fn one_mode_and_one_interval() {
    check(&Scenario {
        modes: 1,
        intervals: 1,
        ..Scenario::default()
    });
}

#[test]
fn actuators_on_the_boundary_outside_and_at_the_same_place() {
    check(&Scenario {
        intervals: 10,
        actuators: vec![
            Actuator {
                start: 0.0,
                ..Actuator::default()
            },
            Actuator {
                start: 1.7,
                ..Actuator::default()
            },
            Actuator {
                start: 0.4,
                ..Actuator::default()
            },
            Actuator {
                start: 0.4,
                ..Actuator::default()
            },
        ],
        ..Scenario::default()
    });
}

#[test]
fn unstable_motion_and_strong_steering_stay_finite() {
    check(&Scenario {
        intervals: 10,
        horizon: 5.0,
        actuators: vec![Actuator {
            drift: 10.0,
            steering: 100.0,
            ..Actuator::default()
        }],
        ..Scenario::default()
    });
}

#[test]
fn tiny_and_huge_weights() {
    check(&Scenario {
        intervals: 10,
        state_weight: 1e6,
        terminal_weight: 0.0,
        ic_norm_squared: 1e6,
        actuators: vec![Actuator {
            control_weight: 1e6,
            guidance_weight: 1e-6,
            position_weight: 1e6,
            terminal_position_weight: 1e6,
            ..Actuator::default()
        }],
        ..Scenario::default()
    });
}

#[test]
fn the_maximum_team_solves() {
    let actuators = (0..8)
        .map(|i| Actuator {
            start: (i as f64 + 0.5) / 8.0,
            half_width: 0.02,
            ..Actuator::default()
        })
        .collect();
    let s = Scenario {
        intervals: 10,
        modes: 10,
        actuators,
        ..Scenario::default()
    };
    check(&s);
    let placed = best_placement(
        &Scenario {
            intervals: 5,
            modes: 6,
            ..s.clone()
        },
        Criterion::WorstCase,
    )
    .unwrap();
    assert!(placed.total.is_finite());
}

#[test]
fn starts_are_finite_even_without_steering() {
    let s = Scenario {
        actuators: vec![Actuator {
            steering: 0.0,
            ..Actuator::default()
        }],
        ..Scenario::default()
    };
    assert!(default_starts(&s)
        .iter()
        .all(|st| st.guidance.iter().all(|v| *v == 0.0)));
    check(&Scenario { intervals: 5, ..s });
}

#[test]
fn an_actuator_steered_out_of_the_domain_stops_acting_and_stays_finite() {
    use diffusion_guidance::Objective;
    let s = Scenario {
        intervals: 10,
        ..Scenario::default()
    };
    let mut o = Objective::new(&s, Criterion::WorstCase).unwrap();
    // p = 10 throughout moves the actuator from 0.5 to 10.5: it leaves [0, 1] in the first interval.
    let out = vec![10.0; 10];
    let ev = o.evaluate(&out).unwrap();
    let last = o.boundaries()[10];
    assert!((last - 10.5).abs() < 1e-12, "{last}");
    // Outside the domain B = 0, so the PDE part is at least that of a team that never acts
    // after leaving, and every number is finite.
    assert!(ev.total.is_finite() && ev.pde > 0.0);
    let mut g = vec![0.0; 10];
    o.evaluate_with_gradient(&out, &mut g).unwrap();
    assert!(g.iter().all(|v| v.is_finite()));
    // Once the whole footprint is outside for good, the last intervals' guidance only costs
    // mobility: its PDE derivative is zero, so the gradient is exactly 2γΔp there.
    let gamma_term = 2.0 * 0.1 * (1.0 / 10.0) * 10.0;
    assert!(
        (g[9] - gamma_term).abs() < 1e-12,
        "{} vs {gamma_term}",
        g[9]
    );
}
