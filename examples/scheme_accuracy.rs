//! The two time schemes against a fine-step reference on the paper example: the total cost of
//! AP's optimum (a_IC² = 10 and the default 1) under RK4 and the splitting at their default
//! steps and at finer ones, and what one cost and gradient takes with each.
//!
//! `cargo run --release --example scheme_accuracy`; quoted in docs/performance.md.

use diffusion_guidance::optimize::{criterion_for, solve, Options};
use diffusion_guidance::sweep::paper::Scheme;
use diffusion_guidance::{Objective, Scenario};
use std::time::Instant;

fn main() {
    for ic in [1.0, 10.0] {
        let s = Scenario {
            ic_norm_squared: ic,
            ..Scenario::default()
        };
        let ap = criterion_for(&s, false).expect("AP");
        let best = solve(&s, ap.clone(), &[], Options::default())
            .expect("solves")
            .best;
        let p: Vec<f64> = best.guidance.concat();
        let cost = |scheme: Scheme, n_sub: usize| {
            let mut o = Objective::with_scheme(&s, ap.clone(), scheme, n_sub).expect("valid");
            o.evaluate(&p).expect("evaluates").total
        };
        let reference = cost(Scheme::Rk4, 80);
        println!("a_IC² = {ic}: optimum cost {:.13}, reference (RK4, 80 steps per interval) {reference:.13}", best.cost.total);
        for scheme in [Scheme::Rk4, Scheme::Splitting] {
            let d = diffusion_guidance::sweep::plan::steps_per_interval(&s, scheme);
            for n_sub in [d, 2 * d] {
                let c = cost(scheme, n_sub);
                let mut o = Objective::with_scheme(&s, ap.clone(), scheme, n_sub).expect("valid");
                let mut g = vec![0.0; p.len()];
                let reps = 400;
                let t = Instant::now();
                for _ in 0..reps {
                    o.evaluate_with_gradient(&p, &mut g).expect("evaluates");
                }
                let per = t.elapsed().as_secs_f64() / reps as f64;
                println!(
                    "  {scheme:?} {n_sub:>3} steps/interval: {c:.13}  rel. error {:.1e}  cost+gradient {:.3} ms",
                    (c - reference).abs() / reference,
                    per * 1e3
                );
            }
        }
    }
}
