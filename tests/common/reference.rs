//! Values computed identically natively and in the browser (tests/reference.rs, tests/web.rs).

use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::optimize::{default_starts, Options, Run};
use diffusion_guidance::{Actuator, Criterion, Objective, Scenario};

/// Named reference quantities, each a list of numbers.
pub fn compute() -> Vec<(&'static str, Vec<f64>)> {
    let paper = Scenario::default();
    let start = default_starts(&paper)[5].guidance.clone(); // "sine 2 +"
    let mut obj = Objective::new(&paper, Criterion::WorstCase).unwrap();
    let mut grad = vec![0.0; obj.dim()];
    let ev = obj.evaluate_with_gradient(&start, &mut grad).unwrap();

    let team = Scenario {
        intervals: 20,
        actuators: vec![
            Actuator {
                start: 0.25,
                drift: -0.3,
                position_weight: 0.2,
                ..Actuator::default()
            },
            Actuator {
                start: 0.8,
                half_width: 0.05,
                terminal_position_weight: 1.0,
                target: 0.6,
                ..Actuator::default()
            },
        ],
        ..Scenario::default()
    };
    let z0: Vec<f64> = (0..team.modes).map(|i| 1.0 / (1.0 + i as f64)).collect();
    let tstart = default_starts(&team)[3].guidance.clone();
    let mut p1 = Objective::new(&team, Criterion::Known(z0.clone())).unwrap();
    let mut g1 = vec![0.0; p1.dim()];
    let e1 = p1.evaluate_with_gradient(&tstart, &mut g1).unwrap();
    let sim = simulate(&team, &tstart, &z0, 11).unwrap();

    // A full solve's stopping point moves with the last bits of rounding (libm differs
    // between platforms), so the optimiser is compared over its first iterations.
    let objective = Objective::new(&paper, Criterion::WorstCase).unwrap();
    let mut run = Run::new(
        objective,
        &default_starts(&paper)[1].guidance,
        Options::default(),
    )
    .unwrap();
    for _ in 0..5 {
        run.step().unwrap();
    }
    let single = run.progress();
    vec![
        (
            "paper_cost_lambda_gap",
            vec![ev.total, ev.lambda_max, ev.eigen_gap],
        ),
        ("paper_gradient", grad),
        ("team_p1_cost", vec![e1.total, e1.mobility]),
        ("team_p1_gradient", g1),
        (
            "team_closed_loop",
            vec![sim.cost, sim.predicted_cost, *sim.norms.last().unwrap()],
        ),
        (
            "paper_five_lbfgs_iterations",
            vec![single.cost, single.gradient_norm],
        ),
    ]
}

/// Parses the committed reference file.
pub fn committed() -> Vec<(String, Vec<f64>)> {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("../reference/native.json")).unwrap();
    v.as_object()
        .unwrap()
        .iter()
        .map(|(k, x)| {
            (
                k.clone(),
                x.as_array()
                    .unwrap()
                    .iter()
                    .map(|y| y.as_f64().unwrap())
                    .collect(),
            )
        })
        .collect()
}

/// Largest relative difference between computed and committed values of one quantity,
/// relative to the largest magnitude in it.
pub fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
}

/// Asserts that `now` matches the committed values to 1e-12 relative, quantity by quantity.
pub fn assert_matches_committed(now: &[(&'static str, Vec<f64>)]) {
    let committed = committed();
    assert_eq!(now.len(), committed.len());
    for (name, values) in now {
        let (_, want) = committed
            .iter()
            .find(|(k, _)| k == name)
            .expect("quantity in file");
        let d = max_rel_diff(values, want);
        assert!(d <= 1e-12, "{name}: relative difference {d:e}");
    }
}
