//! The paper's example (Section IV-A): symmetry, Proposition 1 (V(P1) ≤ V(AP), with P1
//! solved from its own starts), the closed loop at the optimum, what mobility buys, and the
//! convergence study in time step and modes.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::analysis;
use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::{best_placement, parked_at_start};
use diffusion_guidance::optimize::{self, default_starts, solve, solve_from, Options};
use diffusion_guidance::sweep::plan::TimeScheme;
use diffusion_guidance::{Criterion, Objective, Scenario};

#[path = "common/paper.rs"]
mod paper;
use paper::paper;

#[test]
fn worst_case_cost_is_symmetric_about_the_midpoint() {
    for (xi0, aic2) in [(0.2, 1.0), (0.35, 10.0)] {
        let left = solve(
            &paper(xi0, aic2),
            Criterion::WorstCase,
            &[],
            Options::default(),
        )
        .unwrap();
        let right = solve(
            &paper(1.0 - xi0, aic2),
            Criterion::WorstCase,
            &[],
            Options::default(),
        )
        .unwrap();
        let (a, b) = (left.best.cost.total, right.best.cost.total);
        assert!((a - b).abs() <= 1e-6 * a, "xi0={xi0}: {a} vs {b}");
        // and the optimal trajectories mirror each other
        let mirrored = left
            .best
            .trajectory
            .iter()
            .zip(&right.best.trajectory)
            .all(|(l, r)| (l[0] - (1.0 - r[0])).abs() < 1e-3);
        assert!(mirrored, "xi0={xi0}: trajectories are not mirror images");
    }
}

/// Proposition 1 (V(P1) ≤ V(AP)) where it says something. `compare` starts P1 at AP's
/// optimum, where both costs are equal, so there it holds by construction; here P1 is solved
/// from its own starts only and still ends at or below V(AP), at the minimum `compare` finds,
/// and strictly below where knowing z0 lets the actuator do better (0.35 ≤ ξ0 ≤ 0.65).
#[test]
fn p1_from_its_own_starts_costs_no_more_than_the_worst_case() {
    for aic2 in [1.0, 10.0] {
        for xi0 in [0.2, 0.35, 0.5] {
            let s = paper(xi0, aic2);
            let (ap, p1) = analysis::compare(&s, Options::default()).unwrap();
            let (ap, p1) = (ap.best, p1.best);
            let z0 = ap.worst_case_ic.clone();
            // a_IC v has norm a_IC, and Z0ᵀ S(0) Z0 at AP's guidance equals V(AP)'s PDE part.
            let norm2: f64 = z0.iter().map(|v| v * v).sum();
            assert!((norm2 - aic2).abs() < 1e-10 * aic2);
            let own = solve(&s, Criterion::Known(z0), &[], Options::default())
                .unwrap()
                .best;
            let (v_ap, v_own) = (ap.cost.total, own.cost.total);
            assert!(
                v_own <= v_ap * (1.0 + 1e-9),
                "xi0={xi0}, a_IC²={aic2}: P1 from its own starts {v_own} > V(AP) {v_ap}"
            );
            assert!(
                (v_own - p1.cost.total).abs() <= 1e-9 * v_own,
                "xi0={xi0}, a_IC²={aic2}: P1 from its own starts {v_own}, from AP's optimum too {}",
                p1.cost.total
            );
            // P1's own starts reach V(P1) without AP's optimum among them (the two asserts
            // above), so `compare`'s V(P1) ≤ V(AP) is this outcome too, not the construction
            // (the "AP optimum" run starts at V(AP) and only descends). Which of the runs that
            // end at that minimum ranks first is not asserted: at ξ0 = 0.2 the "AP optimum"
            // run and "sine 1 +" end within 1e-12 of each other.
            if xi0 >= 0.35 {
                assert!(
                    v_own < 0.99 * v_ap,
                    "xi0={xi0}, a_IC²={aic2}: knowing z0 should pay: {v_own} vs {v_ap}"
                );
            }
        }
    }
}

#[test]
fn parked_start_at_the_centre_is_a_stationary_point_and_other_starts_do_better() {
    let s = paper(0.5, 1.0);
    let ms = solve(&s, Criterion::WorstCase, &[], Options::default()).unwrap();
    let parked_run = ms.runs.iter().find(|r| r.start == "parked").unwrap();
    let parked = parked_at_start(&s, Criterion::WorstCase).unwrap();
    assert!(
        (parked_run.cost - parked.total).abs() < 1e-12 * parked.total,
        "p ≡ 0 should not move"
    );
    assert!(
        ms.best.cost.total < 0.6 * parked.total,
        "mobility should pay: {} vs {}",
        ms.best.cost.total,
        parked.total
    );
    assert!(ms.minima.len() >= 2, "several local minima are expected");
    // The best stationary placement of one actuator is the centre here.
    let best_static = best_placement(&s, Criterion::WorstCase).unwrap();
    assert!(
        (best_static.positions[0] - 0.5).abs() < 1e-3
            && (best_static.total - parked.total).abs() <= 1e-9 * parked.total,
        "best placement {:?} at {} vs the centre's {}",
        best_static.positions,
        best_static.total,
        parked.total
    );
    assert!(ms.best.cost.total < best_static.total);
}

#[test]
fn closed_loop_at_the_optimum_costs_what_the_riccati_equation_predicts() {
    let s = paper(0.5, 10.0);
    let ap = solve(&s, Criterion::WorstCase, &[], Options::default())
        .unwrap()
        .best;
    let sim = simulate(&s, &ap.flat_guidance(), &ap.worst_case_ic, 101).unwrap();
    let rel = (sim.cost - ap.cost.pde).abs() / ap.cost.pde;
    assert!(
        rel < 1e-6,
        "closed loop {} vs a_IC² λ_max {} ({rel:e})",
        sim.cost,
        ap.cost.pde
    );
}

#[test]
fn paper_stopping_rule_stops_earlier_than_the_default() {
    let s = paper(0.5, 1.0);
    let start = &default_starts(&s)[1].guidance;
    let loose = solve_from(&s, Criterion::WorstCase, start, Options::paper()).unwrap();
    let tight = solve_from(&s, Criterion::WorstCase, start, Options::default()).unwrap();
    assert!(loose.iterations < tight.iterations);
    assert_eq!(loose.termination, optimize::Termination::CostChange);
    // Each run's own rule held where it stopped, and not before: the costs of every
    // iteration, recorded step by step, and |f_{k+1} − f_k| ≤ tol·(1 + |f_k|) checked on them
    // here (the paper's 1e-6 once; the default 1e-10 twice in a row). The default run without
    // its handover to the crossing step, which would stop it where the eigen-gap closes.
    let default = Options {
        crossing_gap: 0.0,
        ..Options::default()
    };
    for (options, name) in [(Options::paper(), "paper"), (default, "default")] {
        let objective = Objective::new(&s, Criterion::WorstCase).unwrap();
        let mut run = optimize::Run::new(objective, start, options).unwrap();
        let mut costs = vec![run.progress().cost];
        while !run.is_done() {
            costs.push(run.step().unwrap().cost);
        }
        assert_eq!(
            run.progress().termination,
            Some(optimize::Termination::CostChange)
        );
        let held: Vec<bool> = costs
            .windows(2)
            .map(|w| (w[1] - w[0]).abs() <= options.cost_tolerance * (1.0 + w[0].abs()))
            .collect();
        let k = options.cost_iterations;
        let first = held
            .windows(k)
            .position(|w| w.iter().all(|&h| h))
            .unwrap_or_else(|| panic!("{name}: the rule never held on {costs:?}"));
        assert_eq!(
            first + k,
            held.len(),
            "{name}: the rule held after iteration {} but the run went on to {}",
            first + k,
            held.len()
        );
        // The run's reported end is the cost of its guidance.
        let mut check = Objective::new(&s, Criterion::WorstCase).unwrap();
        assert_eq!(
            check.evaluate(run.guidance()).unwrap().total,
            *costs.last().unwrap()
        );
        if name == "paper" {
            assert_eq!(
                costs.len() - 1,
                loose.iterations,
                "solve_from's run is this run"
            );
        }
    }
}

/// The convergence study quoted in the README: the AP optimum's cost re-evaluated with finer
/// time steps and more modes.
#[test]
fn cost_converges_in_time_step_and_modes() {
    let s = paper(0.5, 10.0);
    let ap = solve(&s, Criterion::WorstCase, &[], Options::default())
        .unwrap()
        .best;
    let p = ap.flat_guidance();
    // the default scheme (the splitting) at its own step, halved and refined
    let (TimeScheme::Paper(scheme), default_sub) = TimeScheme::for_scenario(&s) else {
        panic!("the paper model's plan");
    };
    let at =
        |n_sub: usize| Objective::with_scheme(&s, Criterion::WorstCase, scheme, n_sub).unwrap();
    println!(
        "time-step study (N = 14, K = 100, AP optimum at xi0 = 0.5, a_IC^2 = 10, {scheme:?}):"
    );
    let mut prev: Option<f64> = None;
    let mut changes = Vec::new();
    for n_sub in [
        default_sub / 2,
        default_sub,
        2 * default_sub,
        4 * default_sub,
        8 * default_sub,
    ] {
        let c = at(n_sub).evaluate(&p).unwrap().total;
        let change = prev.map(|q| (c - q).abs() / c);
        println!(
            "  steps/interval {n_sub:3}  cost {c:.15}  change vs half {}",
            change.map(|x| format!("{x:.2e}")).unwrap_or("-".into())
        );
        if let Some(x) = change {
            changes.push((n_sub, x));
        }
        prev = Some(c);
    }
    // doubling the default step count changes the cost by less than 1e-7
    let doubled = changes
        .iter()
        .find(|(n, _)| *n == 2 * default_sub)
        .unwrap()
        .1;
    assert!(
        doubled < 1e-7,
        "doubling from {default_sub} changes the cost by {doubled:e}"
    );
    // and the changes fall like h⁴ (at least by 8× per halving until round-off)
    for w in changes.windows(2) {
        if w[0].1 > 1e-12 {
            assert!(w[1].1 < w[0].1 / 8.0, "{changes:?}");
        }
    }
    println!("mode study (guidance fixed, each N re-solved from the N = 14 optimum):");
    let mut costs = Vec::new();
    let mut fixed_costs = Vec::new();
    for modes in [14, 20, 28] {
        let sn = Scenario { modes, ..s.clone() };
        let sol = solve_from(&sn, Criterion::WorstCase, &p, Options::default()).unwrap();
        // at the N = 14 steps per interval, as the error estimate evaluates it
        let fixed = Objective::with_scheme(&sn, Criterion::WorstCase, scheme, default_sub)
            .unwrap()
            .evaluate(&p)
            .unwrap()
            .total;
        println!(
            "  N = {modes:2}  cost at N=14 guidance {fixed:.10}  re-optimised {:.10}",
            sol.cost.total
        );
        costs.push(sol.cost.total);
        fixed_costs.push(fixed);
    }
    let d1 = (costs[1] - costs[0]).abs();
    let d2 = (costs[2] - costs[1]).abs();
    println!("  differences 14→20 {d1:.3e}, 20→28 {d2:.3e}");
    assert!(d2 < d1, "mode refinement should converge: {costs:?}");

    // The error bars every result carries (src/accuracy.rs) are this study's refinements:
    // the time error 16/15 of the change at twice the steps, the mode error the change at
    // 2N = 28 modes of the N = 14 guidance, within 10 % of the re-optimised change.
    let e = diffusion_guidance::analysis::accuracy::error_estimate(&s, &Criterion::WorstCase, &p)
        .unwrap();
    let halved = (at(2 * default_sub).evaluate(&p).unwrap().total - e.cost).abs();
    println!(
        "error estimate: cost {:.10}, time ±{:.2e}, modes ±{:.2e} (N → {})",
        e.cost,
        e.time,
        e.modes.unwrap(),
        e.refined_modes
    );
    assert!((e.time - halved * 16.0 / 15.0).abs() <= 1e-12 * e.cost);
    assert!((e.modes.unwrap() - (fixed_costs[2] - fixed_costs[0]).abs()).abs() <= 1e-12 * e.cost);
    let reoptimised = (costs[2] - costs[0]).abs();
    assert!(
        (e.modes.unwrap() / reoptimised - 1.0).abs() < 0.1,
        "mode error {:e} vs re-optimised change {reoptimised:e}",
        e.modes.unwrap()
    );
}
