//! The optimiser, the closed loop, the comparison and the stationary placement on 2D and
//! advection scenarios: the closed-loop cost equals Z0ᵀ S_N(0) Z0, the multistart's starts are
//! closed under the square's symmetries, P1 at AP's worst case wins from its own starts, the
//! best parked place is a fine grid's, and the top-eigenspace report fits the gradient where
//! λ_max is simple.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::objective::FIRST_SMOOTHING;
use diffusion_guidance::optimize::{compare, default_starts, solve, solve_from, Options};
use diffusion_guidance::simulate::simulate;
use diffusion_guidance::stationary::{best_placement, parked_at_start, Parking};
use diffusion_guidance::{validate, Criterion, Objective, Scenario};

fn two_d(extra: &str) -> Scenario {
    validate(&format!(
        r#"{{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.3, -0.2],
            "actuators": [{{"start": [0.3, 0.6], "half_width": 0.1}},
                          {{"start": [0.7, 0.4], "half_width": 0.1}}]{extra}}}"#
    ))
    .unwrap()
}

#[test]
fn closed_loop_cost_equals_the_riccati_prediction_in_2d_and_with_advection() {
    let one = validate(r#"{"modes": 6, "intervals": 10, "advection": 0.8, "actuators": [{"half_width": 0.05, "start": 0.3}]}"#).unwrap();
    for s in [two_d(""), one] {
        let p: Vec<f64> = (0..s.intervals * s.width())
            .map(|i| 0.3 * (i as f64 * 0.9).sin())
            .collect();
        let z0: Vec<f64> = (0..s.n_modes()).map(|i| 1.0 / (1.0 + i as f64)).collect();
        let sim = simulate(&s, &p, &z0, 11).unwrap();
        let rel = (sim.cost - sim.predicted_cost).abs() / sim.predicted_cost;
        assert!(
            rel < 1e-6,
            "d = {}: {} vs {} ({rel:e})",
            s.dimension,
            sim.cost,
            sim.predicted_cost
        );
        // The prediction is Z0ᵀ S_N(0) Z0 of the P1 objective.
        let mut obj = Objective::new(&s, Criterion::Known(z0.clone())).unwrap();
        assert_eq!(obj.evaluate(&p).unwrap().pde, sim.predicted_cost);
        assert_eq!(sim.field_times.len(), s.intervals + 1);
        if s.dimension == 2 {
            assert_eq!(sim.field_2d.len(), s.intervals + 1);
            assert_eq!((sim.field_2d[0].len(), sim.field_2d[0][0].len()), (11, 11));
            assert_eq!(sim.positions[0], vec![0.3, 0.6, 0.7, 0.4]);
        }
        assert!(sim.norms[0] > *sim.norms.last().unwrap());
    }
}

#[test]
fn the_2d_starts_are_closed_under_the_mirrors_and_the_swap() {
    let s = two_d("");
    let starts = default_starts(&s);
    assert_eq!(starts.len(), 13);
    let has = |g: &[f64]| {
        starts
            .iter()
            .any(|t| t.guidance.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-15))
    };
    for st in &starts {
        assert_eq!(st.guidance.len(), s.intervals * 4);
        let mirror_x: Vec<f64> = st
            .guidance
            .iter()
            .enumerate()
            .map(|(i, v)| if i % 2 == 0 { -v } else { *v })
            .collect();
        let mut swap = st.guidance.clone();
        for row in swap.chunks_exact_mut(2) {
            row.swap(0, 1);
        }
        assert!(has(&mirror_x), "{} has no x mirror", st.label);
        assert!(has(&swap), "{} has no swap", st.label);
    }
}

#[test]
fn a_2d_ap_solve_descends_and_reports_its_top_eigenspace() {
    let s = two_d("");
    let starts = default_starts(&s);
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    let initial = obj.evaluate(&starts[0].guidance).unwrap().total;
    let sol = solve_from(
        &s,
        Criterion::WorstCase,
        &starts[0].guidance,
        Options::default(),
    )
    .unwrap();
    assert!(sol.cost.total < initial, "{} vs {initial}", sol.cost.total);
    assert!(sol.smoothed || sol.iterations > 0);
    assert_eq!(sol.guidance[0].len(), 4);
    assert_eq!(sol.trajectory.len(), s.intervals + 1);
    assert_eq!(sol.worst_case_profile.len(), 21 * 21);
    let top = sol
        .top_eigenspace
        .clone()
        .expect("a 2D AP solution reports its top eigenspace");
    assert!(top.multiplicity >= 1 && top.values.len() == top.multiplicity);
    // The solution is (nearly) first-order optimal in the measure that fits the eigenspace:
    // much smaller than the scale of the gradient at the start.
    let mut g = vec![0.0; obj.dim()];
    obj.evaluate_with_gradient(&starts[0].guidance, &mut g)
        .unwrap();
    let g0 = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        top.optimality < 1e-2 * g0,
        "optimality {} vs start gradient {g0}",
        top.optimality
    );
}

#[test]
fn where_lambda_max_is_simple_the_optimality_measure_is_the_gradient_norm() {
    // One actuator off-centre in a 1D flow: a simple top eigenvalue.
    let s = validate(r#"{"modes": 5, "intervals": 4, "advection": 0.5, "actuators": [{"start": 0.3, "half_width": 0.05}]}"#).unwrap();
    let p = vec![0.1, -0.2, 0.3, 0.0];
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    let mut g = vec![0.0; 4];
    let ev = obj.evaluate_with_gradient(&p, &mut g).unwrap();
    assert!(ev.eigen_gap > 1e-2 * ev.lambda_max);
    let top = diffusion_guidance::optimize::eigenspace::report(&s, &mut obj, &p)
        .unwrap()
        .unwrap();
    let norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert_eq!(top.multiplicity, 1);
    assert!(
        (top.optimality - norm).abs() <= 1e-12 * norm,
        "{} vs {norm}",
        top.optimality
    );
}

#[test]
fn p1_at_the_2d_worst_case_wins_from_its_own_starts() {
    let s = two_d("");
    let options = Options {
        max_iterations: 40,
        ..Options::default()
    };
    let (ap, p1) = compare(&s, options).unwrap();
    let top = ap.best.top_eigenspace.as_ref().unwrap();
    assert!(top.worst_case.contains("first unit eigenvector"));
    // V(P1) ≤ V(AP) holds by construction from the "AP optimum" start; what says something
    // is that one of P1's own starts wins, the one that wins P1 solved without AP's optimum.
    let own = solve(
        &s,
        Criterion::Known(ap.best.worst_case_ic.clone()),
        &[],
        options,
    )
    .unwrap();
    assert_ne!(p1.best.start, "AP optimum", "P1's runs {:?}", p1.runs);
    assert_eq!(p1.best.start, own.best.start, "P1's runs {:?}", p1.runs);
    assert!(own.best.cost.total < ap.best.cost.total);
}

/// The best parked place of one actuator in a 2D flow against an independent search: the
/// parked cost on a 101 × 101 grid of the square. The coordinate search may not end above
/// the grid's best, and ends within two grid steps of it (the flow leaves no mirror image).
#[test]
fn the_best_2d_placement_is_where_a_grid_of_the_square_has_its_minimum() {
    let s = validate(
        r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.3, -0.2],
            "actuators": [{"start": [0.2, 0.7], "half_width": 0.1}]}"#,
    )
    .unwrap();
    let best = best_placement(&s, Criterion::WorstCase).unwrap();
    let mut parking = Parking::new(&s, Criterion::WorstCase).unwrap();
    let n = 100;
    let (mut at, mut grid) = ((0.0, 0.0), f64::INFINITY);
    for i in 0..=n {
        for j in 0..=n {
            let x = [i as f64 / n as f64, j as f64 / n as f64];
            let c = parking.cost(&x).unwrap().total;
            if c < grid {
                (at, grid) = ((x[0], x[1]), c);
            }
        }
    }
    let (x, y) = (best.positions[0], best.positions[1]);
    assert!(
        best.total <= grid * (1.0 + 1e-12),
        "search {} at ({x}, {y}), grid {grid} at {at:?}",
        best.total
    );
    assert!(
        (x - at.0).abs() <= 2.0 / n as f64 && (y - at.1).abs() <= 2.0 / n as f64,
        "search at ({x}, {y}), grid at {at:?}"
    );
    assert_eq!(parking.cost(&best.positions).unwrap().total, best.total);
    // And the start was not already the answer.
    let parked = parked_at_start(&s, Criterion::WorstCase).unwrap();
    assert!(best.total < 0.99 * parked.total);
}

#[test]
fn a_2d_ap_run_is_smoothed_from_its_first_iteration_and_1d_and_p1_runs_are_not() {
    let s = two_d("");
    let p = default_starts(&s)[0].guidance.clone();
    let obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    let top = obj.clone().evaluate(&p).unwrap().lambda_max;
    let smoothed = obj.smoothed_for_start(&p).unwrap();
    assert!((smoothed.smoothing - FIRST_SMOOTHING * top).abs() <= 1e-15 * top);
    let z0 = vec![1.0; s.n_modes()];
    let p1 = Objective::new(&s, Criterion::Known(z0)).unwrap();
    assert_eq!(p1.smoothed_for_start(&p).unwrap().smoothing, 0.0);
    let one = Scenario::default();
    let q = default_starts(&one)[0].guidance.clone();
    let o = Objective::new(&one, Criterion::WorstCase).unwrap();
    assert_eq!(o.smoothed_for_start(&q).unwrap().smoothing, 0.0);
}

/// A 2D AP objective on the splitting at more than 2 steps has a coarse objective at 2 steps
/// (none in 1D, for P1, or on RK4), and a run that takes its early phases there reports the
/// cost of its guidance on the objective itself, which that guidance's evaluation confirms.
#[test]
fn a_2d_run_starts_on_the_coarse_objective_and_reports_the_fine_cost() {
    use diffusion_guidance::objective::{TimeScheme, COARSE_STEPS};
    let s = two_d("");
    let (scheme, n_sub) = TimeScheme::for_scenario(&s);
    assert_eq!(scheme, TimeScheme::DenseSplitting);
    assert!(n_sub > COARSE_STEPS, "{n_sub} steps");
    let fine = Objective::new(&s, Criterion::WorstCase).unwrap();
    let coarse = fine.coarse(&s).unwrap().expect("a coarse objective");
    let p = default_starts(&s)[3].guidance.clone();
    let (jf, jc) = (
        fine.clone().evaluate(&p).unwrap().total,
        coarse.clone().evaluate(&p).unwrap().total,
    );
    assert!(jf != jc && (jf - jc).abs() < 1e-3 * jf, "{jf} vs {jc}");
    let z0 = vec![1.0; s.n_modes()];
    let known = Objective::new(&s, Criterion::Known(z0)).unwrap();
    assert!(known.coarse(&s).unwrap().is_none(), "P1");
    let rk4 = Objective::with_time_scheme(
        &s,
        Criterion::WorstCase,
        TimeScheme::Dense(diffusion_guidance::dense::Path::for_scenario(&s)),
        n_sub,
    )
    .unwrap();
    assert!(rk4.coarse(&s).unwrap().is_none(), "RK4");
    let one = Scenario::default();
    let o = Objective::new(&one, Criterion::WorstCase).unwrap();
    assert!(o.coarse(&one).unwrap().is_none(), "1D");
    let sol = solve_from(&s, Criterion::WorstCase, &p, Options::default()).unwrap();
    let g = sol.flat_guidance();
    let mut check = fine.clone();
    let ev = check.evaluate(&g).unwrap();
    assert!(
        (ev.total - sol.cost.total).abs() <= 1e-13 * ev.total,
        "reported {} against {} on the objective itself",
        sol.cost.total,
        ev.total
    );
    assert!(ev.total < jf, "the run descends: {} from {jf}", ev.total);
}
