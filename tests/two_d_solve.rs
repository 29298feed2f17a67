//! The optimiser, the closed loop, the comparison and the stationary placement on 2D and
//! advection scenarios: the closed-loop cost equals Z0ᵀ S_N(0) Z0, the multistart's starts are
//! closed under the square's symmetries, which start wins P1 at AP's worst case (AP's
//! optimum, with P1's own starts still below V(AP)), the best parked place near a fine grid's, and the top-eigenspace report fits the gradient where
//! λ_max is simple.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::analysis::compare;
use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::{best_placement, parked_at_start, Parking};
use diffusion_guidance::objective::FIRST_SMOOTHING;
use diffusion_guidance::optimize::{default_starts, solve, solve_from, Options};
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
fn a_2d_ap_solve_descends_to_a_certified_crossing() {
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
    assert!(sol.smoothed || sol.crossing || sol.iterations > 0);
    assert_eq!(sol.guidance[0].len(), 4);
    assert_eq!(sol.trajectory.len(), s.intervals + 1);
    assert_eq!(sol.worst_case_profile.len(), 21 * 21);
    let top = sol
        .certificate
        .clone()
        .expect("an AP solution carries its certificate");
    assert!(top.multiplicity >= 1 && top.values.len() == top.multiplicity);
    // The dual matrix is on the spectraplex: symmetric, trace 1, positive semidefinite.
    let r = top.multiplicity;
    let trace: f64 = (0..r).map(|a| top.dual[a][a]).sum();
    assert!((trace - 1.0).abs() < 1e-9, "trace {trace}");
    let y = nalgebra::DMatrix::from_fn(r, r, |a, b| top.dual[a][b]);
    assert!(y.clone().symmetric_eigen().eigenvalues.min() > -1e-9);
    // The crossing step finished the run, at a cost no higher than the smoothing
    // continuation's from the same start and within 1e-5 of stationarity (this start's minimum
    // lies in a valley so flat that the cost moves by 1e-14 an iteration: measured 2.0e-6
    // against the smoothing's 4.4e-6 relative at the old time steps, 4.8e-6 against 4.7e-6 at
    // the time plan's 40 steps an interval, neither converged), and its certificate says
    // converged exactly when the relative stationarity is within the tolerance.
    assert!(sol.crossing, "the crossing step finished the run");
    let smoothing = Options {
        crossing: false,
        ..Options::default()
    };
    let smoothed = solve_from(&s, Criterion::WorstCase, &starts[0].guidance, smoothing).unwrap();
    let other = smoothed.certificate.unwrap();
    assert!(
        top.relative < 1e-5 && other.relative < 1e-5,
        "relative stationarity {} against the smoothing's {}",
        top.relative,
        other.relative
    );
    assert!(sol.cost.total <= smoothed.cost.total + 1e-12);
    assert_eq!(top.converged, top.relative <= 1e-6);
    // The solution is (nearly) first-order optimal in the measure that fits the eigenspace:
    // much smaller than the scale of the gradient at the start.
    let mut g = vec![0.0; obj.dim()];
    obj.evaluate_with_gradient(&starts[0].guidance, &mut g)
        .unwrap();
    let g0 = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        top.stationarity < 1e-2 * g0,
        "stationarity {} vs start gradient {g0}",
        top.stationarity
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
        (top.stationarity - norm).abs() <= 1e-12 * norm,
        "{} vs {norm}",
        top.stationarity
    );
}

/// P1 at the 2D worst case. V(P1) ≤ V(AP) from AP's optimum holds by construction (that run
/// starts at V(AP) and only descends), so the test checks what does not: P1 solved from its
/// own 13 starts alone also ends below V(AP) (Proposition 1 as an outcome). Which start wins
/// P1 depends on which of AP's near-equal minima ranks first (measured with the crossing step:
/// V(AP) 0.5305202 from "x sine 1 +", P1 0.34848 from its own "y sine 1 −", 0.48288 from AP's
/// optimum; with the smoothing continuation V(AP) 0.5305210 from "x sine 2 +", whose worst case
/// led P1 to 0.39182 from AP's optimum), so the test does not fix it.
#[test]
fn p1_at_the_2d_worst_case_and_from_its_own_starts_stays_below_ap() {
    let s = two_d("");
    let options = Options {
        max_iterations: 40,
        ..Options::default()
    };
    let (ap, p1) = compare(&s, options).unwrap();
    let top = ap.best.certificate.as_ref().unwrap();
    assert!(top.worst_case.contains("first unit eigenvector"));
    let own = solve(
        &s,
        Criterion::Known(ap.best.worst_case_ic.clone()),
        &[],
        options,
    )
    .unwrap();
    let (v_ap, v_p1, v_own) = (ap.best.cost.total, p1.best.cost.total, own.best.cost.total);
    assert!(v_p1 <= v_ap, "V(P1) {v_p1} vs V(AP) {v_ap}");
    assert!(
        v_own < v_ap,
        "P1 from its own starts {v_own} vs V(AP) {v_ap}"
    );
    assert!(
        v_p1 <= v_own,
        "P1 with AP's optimum as a start {v_p1}, without {v_own}"
    );
    // The runs of P1's own starts are the same in both multistarts (deterministic, and
    // none depends on AP's guidance).
    assert_eq!(p1.runs[..p1.runs.len() - 1], own.runs[..]);
}

/// The best parked place of one actuator in a 2D flow against an independent search: the
/// parked cost on a 101 × 101 grid of the square, refined on a grid of step 1e-3 over ±0.04
/// around the grid's best. Measured: the coordinate search ends at (0.3463, 0.6076), cost
/// 0.9498391; the coarse grid's best is 0.9499885 at (0.37, 0.59); the fine grid's 0.9497892
/// at (0.338, 0.613), 5.2e-5 below the search, 0.0095 away. The coordinate sweeps (one
/// coordinate at a time) stall in a diagonal valley of λ_max short of its bottom, so this
/// test holds the search to what it does reach: below the coarse grid, within 1e-4 of the
/// fine grid's minimum and 0.02 of its place (docs/testing.md, the finding).
#[test]
fn the_best_2d_placement_is_near_where_a_fine_grid_of_the_square_has_its_minimum() {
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
    let (mut fine, mut fine_at) = (f64::INFINITY, (0.0, 0.0));
    for i in -40..=40 {
        for j in -40..=40 {
            let p = [at.0 + i as f64 * 1e-3, at.1 + j as f64 * 1e-3];
            let c = parking.cost(&p).unwrap().total;
            if c < fine {
                (fine, fine_at) = (c, (p[0], p[1]));
            }
        }
    }
    let (x, y) = (best.positions[0], best.positions[1]);
    println!(
        "search {} at ({x}, {y}); grid {grid} at {at:?}; fine grid {fine} at {fine_at:?}",
        best.total
    );
    assert!(
        best.total <= grid * (1.0 + 1e-12),
        "search {} at ({x}, {y}), grid {grid} at {at:?}",
        best.total
    );
    assert!(
        best.total <= fine * (1.0 + 1e-4),
        "search {} at ({x}, {y}), fine grid {fine} at {fine_at:?}",
        best.total
    );
    assert!(
        (x - fine_at.0).hypot(y - fine_at.1) <= 0.02,
        "search at ({x}, {y}), fine grid at {fine_at:?}"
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
    use diffusion_guidance::objective::COARSE_STEPS;
    use diffusion_guidance::sweep::plan::TimeScheme;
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
        TimeScheme::Dense(diffusion_guidance::sweep::plan::dense_path(&s)),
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
