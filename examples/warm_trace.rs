//! A drag of the paper example's ξ0 by 0.01 a step, re-solved as the page does (warm start,
//! following the trail): each re-solve's cost at every L-BFGS iteration, its evaluations, and
//! its end cost. `cargo run --release --example warm_trace [alternate]`: ξ0 = 0.51, 0.52, …
//! (`STEP=0.05`: 0.55, 0.6, …),
//! or with `alternate` 0.51, 0.50, 0.51, … (as `tests/e2e/bench.mjs` (c) did before it stepped
//! on).
use diffusion_guidance::optimize::{
    criterion_for, default_starts, starts_with_warm, MultistartRun, Options,
};
use diffusion_guidance::Scenario;
use std::time::Instant;

fn main() {
    let base = Scenario::default();
    let criterion = criterion_for(&base, false).unwrap();
    let mut cold = MultistartRun::new(
        &base,
        criterion.clone(),
        default_starts(&base),
        0,
        1,
        Options::default(),
    )
    .unwrap();
    cold.run_to_end().unwrap();
    let mut trail = cold.trail().unwrap();
    let alternate = std::env::args().any(|a| a == "alternate");
    for k in 1..=6 {
        let mut s = base.clone();
        let step = if alternate { (k % 2) as f64 } else { k as f64 };
        let size: f64 = std::env::var("STEP").map_or(0.01, |v| v.parse().unwrap());
        s.actuators[0].start = 0.5 + size * step;
        let t = Instant::now();
        let mut warm = MultistartRun::new(
            &s,
            criterion.clone(),
            starts_with_warm(&s, Some(trail.guidance().to_vec()), false),
            0,
            1,
            Options::default(),
        )
        .unwrap();
        let t_new = t.elapsed().as_secs_f64();
        assert!(warm.follow(trail.clone()));
        let mut costs = Vec::new();
        while !warm.step().unwrap() {
            costs.push(warm.report().cost);
        }
        let t_all = t.elapsed().as_secs_f64();
        let r = warm.result().unwrap();
        let end = r.best.cost.total;
        let gaps: Vec<String> = costs
            .iter()
            .map(|c| format!("{:.1e}", (c - end) / end))
            .collect();
        println!(
            "ξ0 {:.2}: new {:.1} ms, all {:.1} ms, {} evaluations, {} iterations; cost {:.10}; rel. above end: {}",
            s.actuators[0].start, t_new * 1e3, t_all * 1e3, r.best.evaluations, costs.len(), end, gaps.join(" ")
        );
        trail = warm.trail().unwrap();
    }
}
