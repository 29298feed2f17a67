//! One start at a time on the 2D preset of issue 15 (n = 8, K = 50, two actuators, v = (0.3, 0)):
//! its time, evaluations, end cost and eigen-gap, through `optimize::solve_from` (the time
//! scheme's choice included).
//!
//! `cargo run --release --example single_2d [LABEL ...]` (all 13 documented starts by
//! default); quoted in docs/performance.md.

#[path = "common/preset_2d.rs"]
mod preset;
use diffusion_guidance::optimize::{criterion_for, default_starts, solve_from, Options};
use preset::preset_2d;
use std::time::Instant;

fn main() {
    let s = preset_2d();
    let which: Vec<String> = std::env::args().skip(1).collect();
    let ap = criterion_for(&s, false).expect("AP");
    for start in default_starts(&s) {
        if !which.is_empty() && !which.contains(&start.label) {
            continue;
        }
        let t0 = Instant::now();
        let sol = solve_from(&s, ap.clone(), &start.guidance, Options::default()).expect("solves");
        println!(
            "{:>14}: {:6.2} s, {:3} evaluations, cost {:.12}, eigen-gap {:.1e}",
            start.label,
            t0.elapsed().as_secs_f64(),
            sol.evaluations,
            sol.cost.total,
            sol.eigen_gap,
        );
    }
}
