//! Criterion benchmarks of the paper example (ξ0 = 0.5, a_IC² = 10): one cost, one
//! cost-and-gradient, one single-start AP solve and the full multistart.
//! Run with `cargo bench --bench solver`.

use criterion::{black_box, criterion_group, criterion_main, Criterion as Bench};
use diffusion_guidance::optimize::{default_starts, solve, solve_from, Options};
use diffusion_guidance::{Criterion, Objective, Scenario};

fn paper() -> Scenario {
    Scenario {
        ic_norm_squared: 10.0,
        ..Scenario::default()
    }
}

fn benches(c: &mut Bench) {
    let s = paper();
    let start = default_starts(&s)[1].guidance.clone(); // "constant +"
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    let mut grad = vec![0.0; obj.dim()];
    c.bench_function("cost", |b| {
        b.iter(|| obj.evaluate(black_box(&start)).unwrap().total)
    });
    c.bench_function("cost_and_gradient", |b| {
        b.iter(|| {
            obj.evaluate_with_gradient(black_box(&start), &mut grad)
                .unwrap()
                .total
        })
    });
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
    group.bench_function("multistart_ap", |b| {
        b.iter(|| {
            solve(&s, Criterion::WorstCase, &[], Options::default())
                .unwrap()
                .best
                .cost
                .total
        })
    });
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
        // N = 64: the tape bound allows 2048 steps; the stiffness needs about 1400 for one
        // default actuator, whatever K (at most 200 would fit at 5 steps per interval).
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
    for (name, s) in cases {
        s.validate().expect("at the bounds, still valid");
        let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
        let p = default_starts(&s)[1].guidance.clone();
        let mut g = vec![0.0; obj.dim()];
        group.bench_function(name, |b| {
            b.iter(|| obj.evaluate_with_gradient(&p, &mut g).unwrap().total)
        });
    }
    group.finish();
}

criterion_group!(solver, benches, limits);
criterion_main!(solver);
