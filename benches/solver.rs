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

criterion_group!(solver, benches);
criterion_main!(solver);
