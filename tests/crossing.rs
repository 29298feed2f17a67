//! The crossing step (`optimize::crossing`) and the certificate (`optimize::eigenspace`): the
//! gradients they are built from against central differences of the same discrete
//! quantities, and the runs at a crossing of λ_max against the smoothing continuation from the
//! same start (the same minimum or lower, and a certificate that says converged).

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::optimize::{criterion_for, default_starts, solve_from, Options};
use diffusion_guidance::{validate, Criterion, Objective, Scenario};

const ONE_D: &str = r#"{"modes": 6, "intervals": 5, "advection": 0.4,
    "actuators": [{"start": 0.3}, {"start": 0.7, "half_width": 0.05}]}"#;
const TWO_D: &str = r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.5, 0.2],
    "actuators": [{"start": [0.3, 0.6], "half_width": 0.1}]}"#;

fn guidance(dim: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| 0.3 * ((i as f64 + 1.0) * 1.7).sin())
        .collect()
}

/// uᵀ S_N(0; p) v at p.
fn bilinear(obj: &mut Objective, p: &[f64], u: &[f64], v: &[f64]) -> f64 {
    obj.evaluate(p).unwrap();
    let n = obj.n_modes();
    let s = obj.s0();
    (0..n)
        .map(|i| (0..n).map(|j| u[i] * s[i * n + j] * v[j]).sum::<f64>())
        .sum()
}

fn check_gradients(s: &Scenario) {
    let mut obj = Objective::new(s, Criterion::WorstCase).unwrap();
    let p = guidance(obj.dim());
    let n = obj.n_modes();
    let u: Vec<f64> = (0..n).map(|i| ((i + 1) as f64 * 0.9).cos()).collect();
    let v: Vec<f64> = (0..n).map(|i| ((i + 2) as f64 * 0.4).sin()).collect();
    obj.evaluate_spectrum(&p, true).unwrap();
    let g = obj.bilinear_gradient(&p, &u, &v);
    let gm = obj.mobility_gradient(&p);
    let e = 1e-6;
    let (mut worst, mut worst_m) = (0.0f64, 0.0f64);
    for i in 0..p.len() {
        let (mut pp, mut pm) = (p.clone(), p.clone());
        pp[i] += e;
        pm[i] -= e;
        let fd = (bilinear(&mut obj, &pp, &u, &v) - bilinear(&mut obj, &pm, &u, &v)) / (2.0 * e);
        worst = worst.max((g[i] - fd).abs());
        let mp = obj.evaluate(&pp).unwrap().mobility;
        let mm = obj.evaluate(&pm).unwrap().mobility;
        worst_m = worst_m.max((gm[i] - (mp - mm) / (2.0 * e)).abs());
    }
    let scale = g.iter().chain(&gm).fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-6, "a gradient that vanishes checks nothing");
    assert!(
        worst <= 1e-6 * scale.max(1.0),
        "∇(uᵀSv) off by {worst} (scale {scale})"
    );
    assert!(
        worst_m <= 1e-6 * scale.max(1.0),
        "∇J_m off by {worst_m} (scale {scale})"
    );
}

#[test]
fn the_bilinear_and_mobility_gradients_match_central_differences_in_1d() {
    check_gradients(&validate(ONE_D).unwrap());
}

#[test]
fn the_bilinear_and_mobility_gradients_match_central_differences_in_2d() {
    check_gradients(&validate(TWO_D).unwrap());
}

/// The paper's example from ξ0 = 0.24 ends where λ₁ and λ₂ of S_N(0) cross. From each of
/// three starts the crossing step ends converged by its certificate (multiplicity 2,
/// relative stationarity ≤ 10⁻⁶, a dual Y of trace 1 with both eigenvalues positive), at a
/// cost no higher than the smoothing continuation's from the same start (to 10⁻¹²), in fewer
/// evaluations.
#[test]
fn at_the_1d_crossing_the_crossing_step_certifies_what_smoothing_does_not_reach() {
    let s = validate(r#"{"actuators": [{"start": 0.24}]}"#).unwrap();
    let ap = criterion_for(&s, false).unwrap();
    for start in default_starts(&s).iter().take(3) {
        let crossing = solve_from(&s, ap.clone(), &start.guidance, Options::default()).unwrap();
        let smoothing = Options {
            crossing: false,
            ..Options::default()
        };
        let smoothed = solve_from(&s, ap.clone(), &start.guidance, smoothing).unwrap();
        let c = crossing.certificate.as_ref().unwrap();
        assert!(crossing.crossing, "{}: the crossing step ran", start.label);
        assert_eq!(c.multiplicity, 2, "{}", start.label);
        assert!(
            c.converged && c.relative <= 1e-6,
            "{}: {}",
            start.label,
            c.relative
        );
        let y = nalgebra::DMatrix::from_fn(2, 2, |a, b| c.dual[a][b]);
        let eig = y.symmetric_eigen().eigenvalues;
        assert!(
            (eig.sum() - 1.0).abs() < 1e-9 && eig.min() > 1e-3,
            "{}: Y {:?}",
            start.label,
            c.dual
        );
        assert!(
            crossing.cost.total <= smoothed.cost.total + 1e-12,
            "{}: {} vs {}",
            start.label,
            crossing.cost.total,
            smoothed.cost.total
        );
        assert!(
            crossing.evaluations < smoothed.evaluations,
            "{}: {} vs {} evaluations",
            start.label,
            crossing.evaluations,
            smoothed.evaluations
        );
    }
}

/// Where λ_max stays simple (one actuator from ξ0 = 0.3, 8 modes, 20 intervals), the crossing
/// option without the handover changes nothing: the same run, the same cost to the last bit.
#[test]
fn where_lambda_max_is_simple_the_crossing_option_changes_nothing() {
    let s = validate(r#"{"modes": 8, "intervals": 20, "actuators": [{"start": 0.3}]}"#).unwrap();
    let ap = criterion_for(&s, false).unwrap();
    let start = &default_starts(&s)[1];
    let no_handover = Options {
        crossing_gap: 0.0,
        ..Options::default()
    };
    let on = solve_from(&s, ap.clone(), &start.guidance, no_handover).unwrap();
    let off = Options {
        crossing: false,
        ..Options::default()
    };
    let off = solve_from(&s, ap, &start.guidance, off).unwrap();
    assert!(
        !on.gap_small(),
        "the test needs a simple λ_max: gap {}",
        on.eigen_gap
    );
    assert!(!on.crossing);
    assert_eq!(on.cost, off.cost);
    assert_eq!(on.certificate.as_ref().unwrap().multiplicity, 1);
}

/// Where λ_max is simple, L-BFGS's cost-change rule stops the paper example's best start at
/// about 6e-5 of the certificate's scale; the polish takes it on until the certificate says
/// converged, at no higher cost, and the multistart's best says so too.
#[test]
fn the_polish_certifies_a_simple_optimum_the_cost_change_rule_left_short() {
    let s = Scenario::default();
    // "sine 3 +", the best start, with the handover to the crossing step off: the L-BFGS run
    // alone is what the polish finishes.
    let start = &default_starts(&s)[7].guidance;
    let lbfgs = Options {
        crossing_gap: 0.0,
        ..Options::default()
    };
    let polished = solve_from(&s, Criterion::WorstCase, start, lbfgs).unwrap();
    let plain = Options {
        polish: false,
        ..lbfgs
    };
    let stopped = solve_from(&s, Criterion::WorstCase, start, plain).unwrap();
    let (c, c0) = (
        polished.certificate.clone().unwrap(),
        stopped.certificate.unwrap(),
    );
    assert_eq!(c.multiplicity, 1);
    assert!(!c0.converged, "the cost-change rule: {:e}", c0.relative);
    assert!(c.converged && c.relative <= 0.5e-6, "{:e}", c.relative);
    assert!(polished.cost.total <= stopped.cost.total);
    assert!(polished.evaluations > stopped.evaluations);
    let best =
        diffusion_guidance::optimize::solve(&s, Criterion::WorstCase, &[], Options::default())
            .unwrap()
            .best;
    assert!(best.certificate.unwrap().converged);
}

/// A cold 1D run hands over to the crossing step once the relative eigen-gap is below
/// `optimize::CROSSING_GAP` (`Termination::Crossing`), instead of letting L-BFGS crawl along the kink:
/// at ξ0 = 0.24, where the minimum is a crossing, and on the paper example, whose minimum is
/// simple but 3e-3 from one, every default start reaches the same minimum, certified, and the
/// starts together take fewer evaluations than with the handover off.
#[test]
fn the_handover_to_the_crossing_step_reaches_the_same_minima_in_fewer_evaluations() {
    for json in [r#"{"actuators": [{"start": 0.24}]}"#, "{}"] {
        let s = validate(json).unwrap();
        let ap = criterion_for(&s, false).unwrap();
        let off = Options {
            crossing_gap: 0.0,
            ..Options::default()
        };
        let (mut with, mut without, mut handed) = (0, 0, 0);
        for start in default_starts(&s).iter().skip(1) {
            let on = solve_from(&s, ap.clone(), &start.guidance, Options::default()).unwrap();
            let base = solve_from(&s, ap.clone(), &start.guidance, off).unwrap();
            let c = on.certificate.as_ref().unwrap();
            assert!(c.converged, "{json} {}: {:e}", start.label, c.relative);
            assert!(
                (on.cost.total - base.cost.total).abs() <= 1e-9 * base.cost.total,
                "{json} {}: {} vs {}",
                start.label,
                on.cost.total,
                base.cost.total
            );
            handed += usize::from(on.crossing);
            with += on.evaluations;
            without += base.evaluations;
        }
        assert!(handed > 0, "{json}: no start handed over");
        assert!(with < without, "{json}: {with} vs {without} evaluations");
    }
}

/// argmin's L-BFGS drops the objective when its line search fails; a run keeps its own handle,
/// so an iteration cut short by its evaluation budget stops the run at its last point.
#[test]
fn a_line_search_cut_short_stops_the_run_at_its_last_point() {
    let s = Scenario::default();
    let start = default_starts(&s)[1].guidance.clone();
    let objective = Objective::new(&s, Criterion::WorstCase).unwrap();
    let options = Options {
        line_search_evaluations: 1,
        ..Options::default()
    };
    let mut run = diffusion_guidance::optimize::Run::new(objective, &start, options).unwrap();
    let first = run.progress().cost;
    let p = run.run_to_end().unwrap();
    assert_eq!(
        p.termination,
        Some(diffusion_guidance::optimize::Termination::LineSearch)
    );
    assert!(p.cost <= first);
    let (mut objective, g, _, evaluations, _) = run.into_parts();
    assert_eq!(objective.evaluate(&g).unwrap().objective, p.cost);
    assert!(evaluations >= 2);
}
