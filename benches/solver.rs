//! Criterion benchmarks of the paper example (ξ0 = 0.5, a_IC² = 10): one cost and one
//! cost-and-gradient with each time scheme (`rk4`, today's default there, and `splitting`),
//! one single-start AP solve and the full multistart; and the largest scenarios, N = 64 with
//! both schemes; the 2D preset of issue 15 (`two_d_n8_k50_m2`: today's default beside RK4 on the
//! Kronecker kernel and the dense reference); and a mild flow on the
//! eigenbasis path and the sine-basis one (`mild_flow`); the time plan's choice of steps
//! (`plan`: computed, and found remembered after a drag). Run with
//! `cargo bench --bench solver`; figures in docs/performance.md.

#[path = "../examples/common/preset_2d.rs"]
mod preset;
use criterion::{black_box, criterion_group, criterion_main, Criterion as Bench};
use diffusion_guidance::optimize::{default_starts, solve, solve_from, Options};
use diffusion_guidance::sweep::paper::Scheme;
use diffusion_guidance::sweep::plan;
use diffusion_guidance::{Criterion, Objective, Scenario};
use preset::preset_2d;

fn paper() -> Scenario {
    Scenario {
        ic_norm_squared: 10.0,
        ..Scenario::default()
    }
}

/// The objective with `scheme` at that scheme's own step count.
fn with_scheme(s: &Scenario, scheme: Scheme) -> Objective {
    let n_sub = plan::steps_per_interval(s, scheme);
    Objective::with_scheme(s, Criterion::WorstCase, scheme, n_sub).unwrap()
}

fn name(scheme: Scheme) -> &'static str {
    match scheme {
        Scheme::Rk4 => "rk4",
        Scheme::Splitting => "splitting",
    }
}

fn benches(c: &mut Bench) {
    let s = paper();
    let start = default_starts(&s)[1].guidance.clone(); // "constant +"
    let mut cost = c.benchmark_group("cost");
    for scheme in [Scheme::Rk4, Scheme::Splitting] {
        let mut obj = with_scheme(&s, scheme);
        cost.bench_function(name(scheme), |b| {
            b.iter(|| obj.evaluate(black_box(&start)).unwrap().total)
        });
    }
    cost.finish();
    let mut both = c.benchmark_group("cost_and_gradient");
    for scheme in [Scheme::Rk4, Scheme::Splitting] {
        let mut obj = with_scheme(&s, scheme);
        let mut grad = vec![0.0; obj.dim()];
        both.bench_function(name(scheme), |b| {
            b.iter(|| {
                obj.evaluate_with_gradient(black_box(&start), &mut grad)
                    .unwrap()
                    .total
            })
        });
    }
    both.finish();
    let mut group = c.benchmark_group("solve");
    group.sample_size(10);
    group.bench_function("single_start_ap", |b| {
        b.iter(|| {
            solve_from(&s, Criterion::WorstCase, &start, Options::default())
                .unwrap()
                .cost
                .total
        })
    });
    // Today's multistart (the ∓ starts mapped from the ± ones by the mirror x ↦ 1 − x) beside
    // the baseline that runs every start.
    for (label, symmetry) in [
        ("multistart_ap", true),
        ("multistart_ap/every_start", false),
    ] {
        let options = Options {
            symmetry,
            ..Options::default()
        };
        group.bench_function(label, |b| {
            b.iter(|| {
                solve(&s, Criterion::WorstCase, &[], options)
                    .unwrap()
                    .best
                    .cost
                    .total
            })
        });
    }
    group.finish();
}

/// The largest scenarios validation accepts: one cost-and-gradient (one L-BFGS iteration
/// costs about one of these).
fn limits(c: &mut Bench) {
    use diffusion_guidance::Actuator;
    let team = |m: usize| -> Vec<Actuator> {
        (0..m)
            .map(|i| Actuator {
                start: (i as f64 + 0.5) / m as f64,
                ..Actuator::default()
            })
            .collect()
    };
    let cases: [(&str, Scenario); 2] = [
        // N = 64: RK4's stability bound asks for 14 steps per interval (2800 steps); the
        // splitting's step is set by accuracy (plan::steps_per_interval).
        (
            "modes64_k200_m1",
            Scenario {
                modes: 64,
                intervals: 200,
                ..Scenario::default()
            },
        ),
        (
            "modes14_k1000_m8",
            Scenario {
                intervals: 1000,
                actuators: team(8),
                ..Scenario::default()
            },
        ),
    ];
    let mut group = c.benchmark_group("limits");
    group.sample_size(10);
    for (case, s) in cases {
        s.validate().expect("at the bounds, still valid");
        let p = default_starts(&s)[1].guidance.clone();
        for scheme in [Scheme::Rk4, Scheme::Splitting] {
            let mut obj = with_scheme(&s, scheme);
            let mut g = vec![0.0; obj.dim()];
            group.bench_function(format!("{case}/{}", name(scheme)), |b| {
                b.iter(|| obj.evaluate_with_gradient(&p, &mut g).unwrap().total)
            });
        }
    }
    group.finish();
}

/// The 2D preset of issue 15: n = 8 modes per axis (N = 64), K = 50, two actuators in a
/// cross flow v = (0.3, 0), footprint half width 0.1: one cost and one cost-and-gradient on
/// the Kronecker RK4 path (its stability bound sets the step count, `dense::steps_per_interval`),
/// and the same on the dense reference path.
fn two_d(c: &mut Bench) {
    use diffusion_guidance::sweep::dense::Path;
    let s = preset_2d();
    let p = default_starts(&s)[1].guidance.clone();
    let n_sub = diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
    let mut group = c.benchmark_group("two_d_n8_k50_m2");
    group.sample_size(10);
    // Today's default (objective::TimeScheme: the splitting at its chosen steps) beside RK4
    // at its stability bound on the Kronecker kernel (the default before) and the dense
    // reference.
    let mut objectives = vec![("default", Objective::new(&s, Criterion::WorstCase).unwrap())];
    for (label, path) in [("kronecker", Path::Kronecker), ("dense", Path::Dense)] {
        objectives.push((
            label,
            Objective::with_path(&s, Criterion::WorstCase, path, n_sub).unwrap(),
        ));
    }
    for (label, mut obj) in objectives {
        let mut g = vec![0.0; obj.dim()];
        group.bench_function(format!("cost/{label}"), |b| {
            b.iter(|| obj.evaluate(black_box(&p)).unwrap().total)
        });
        group.bench_function(format!("cost_and_gradient/{label}"), |b| {
            b.iter(|| {
                obj.evaluate_with_gradient(black_box(&p), &mut g)
                    .unwrap()
                    .total
            })
        });
    }
    group.finish();
}

/// A mild flow (diffusivity 0.1, Péclet number 3–5), where A_N has a real, well-conditioned
/// eigenbasis: the eigenbasis path against the sine-basis one, 1D N = 32 (dense there) and
/// the 2D n = 8, K = 50, m = 2 layout (Kronecker there).
fn mild_flow(c: &mut Bench) {
    use diffusion_guidance::sweep::dense::Path;
    let cases = [
        (
            "1d_n32_k50",
            r#"{"modes": 32, "diffusivity": 0.1, "advection": 0.5, "intervals": 50}"#,
            Path::Dense,
        ),
        (
            "2d_n8_k50_m2",
            r#"{"dimension": 2, "modes": 8, "diffusivity": 0.1, "intervals": 50,
                "advection": [0.3, 0],
                "actuators": [{"start": [0.3, 0.5], "half_width": 0.1},
                              {"start": [0.7, 0.5], "half_width": 0.1}]}"#,
            Path::Kronecker,
        ),
    ];
    let mut group = c.benchmark_group("mild_flow");
    group.sample_size(10);
    for (case, json, sine) in cases {
        let s = diffusion_guidance::validate(json).expect("valid");
        let p = default_starts(&s)[1].guidance.clone();
        let n_sub = diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
        for (label, path) in [("eigenbasis", Path::Eigenbasis), ("sine_basis", sine)] {
            let mut obj = Objective::with_path(&s, Criterion::WorstCase, path, n_sub).unwrap();
            let mut g = vec![0.0; obj.dim()];
            group.bench_function(format!("{case}/cost_and_gradient/{label}"), |b| {
                b.iter(|| {
                    obj.evaluate_with_gradient(black_box(&p), &mut g)
                        .unwrap()
                        .total
                })
            });
        }
    }
    group.finish();
}

/// The time plan's choice (`sweep::plan`, issue 27 item 4: at most 50 ms): computed for the
/// paper example, the page's 2D cross-flow preset raised to n = 6 and the 2D preset of issue
/// 15; and found remembered for the last with its starts moved, as in a drag.
fn plan_choice(c: &mut Bench) {
    use diffusion_guidance::sweep::plan::{estimate, plan_key, TimeScheme};
    let cases = [
        ("paper_example", "{}".to_string()),
        (
            "two_d_n6_cross_flow",
            r#"{"dimension": 2, "modes": 6, "intervals": 10, "advection": [0.5, 0],
                "actuators": [{"start": [0.5, 0.25], "half_width": 0.05},
                              {"start": [0.5, 0.75], "half_width": 0.05}]}"#
                .to_string(),
        ),
        ("two_d_n8_k50_m2", preset::PRESET_2D.to_string()),
    ];
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    for (case, json) in &cases {
        let s = diffusion_guidance::validate(json).expect("valid");
        let key = plan_key(&s);
        group.bench_function(format!("choose/{case}"), |b| {
            b.iter(|| estimate::choose(black_box(&key)))
        });
    }
    let mut dragged = preset_2d();
    TimeScheme::for_scenario(&dragged);
    let mut x = 0.3;
    group.bench_function("remembered_after_a_drag/two_d_n8_k50_m2", |b| {
        b.iter(|| {
            x = if x > 0.4 { 0.3 } else { x + 0.001 };
            dragged.set_start(0, &[x, 0.5]);
            TimeScheme::for_scenario(black_box(&dragged))
        })
    });
    group.finish();
}

criterion_group!(solver, benches, limits, two_d, mild_flow, plan_choice);
criterion_main!(solver);
