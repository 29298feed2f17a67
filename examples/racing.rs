//! How much "racing" the multistart would save (issue 13, item 2): each 2-worker share of the
//! default starts runs as today, and a run counts as heading into a minimum its share has
//! already found from the first iteration where its cost is within CTOL (relative) of that
//! minimum's and its guidance within GTOL (largest difference) of it. The iterations after
//! that point are what dropping the run there would save; "same" says whether the run did end
//! in that minimum (1e-6 relative, as `same_minimum`).
//!
//! `cargo run --release --example racing [CTOL] [GTOL]` (default 1e-3 0.05); the figures are
//! quoted in docs/performance.md.

use diffusion_guidance::optimize::{criterion_for, default_starts, Options, Run};
use diffusion_guidance::{Objective, Scenario};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let ctol = args.first().copied().unwrap_or(1e-3);
    let gtol = args.get(1).copied().unwrap_or(0.05);
    for xi0 in [0.5, 0.3, 0.62] {
        for aic2 in [1.0, 10.0] {
            let mut s = Scenario {
                ic_norm_squared: aic2,
                ..Scenario::default()
            };
            s.actuators[0].start = xi0;
            let ap = criterion_for(&s, false).expect("AP");
            let starts = default_starts(&s);
            let (mut total, mut saved, mut wrong) = (0, 0, 0);
            for share in 0..2 {
                let mut found: Vec<(f64, Vec<f64>)> = Vec::new();
                for start in starts.iter().skip(share).step_by(2) {
                    let objective = Objective::new(&s, ap.clone())
                        .and_then(|o| o.smoothed_for_start(&start.guidance))
                        .expect("valid");
                    let mut run =
                        Run::new(objective, &start.guidance, Options::default()).expect("runs");
                    let mut hit: Option<(usize, usize)> = None;
                    while !run.is_done() {
                        let progress = run.step().expect("steps");
                        if hit.is_some() {
                            continue;
                        }
                        hit = found
                            .iter()
                            .position(|(c, g)| {
                                let dc = (progress.cost - c).abs() / c.abs();
                                let dg = run
                                    .guidance()
                                    .iter()
                                    .zip(g)
                                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                                dc < ctol && dg < gtol
                            })
                            .map(|k| (progress.iteration, k));
                    }
                    let end = run.progress();
                    total += end.iteration;
                    let same_as = |c: f64| (end.cost - c).abs() <= 1e-6 * (1.0 + end.cost.abs());
                    match hit {
                        Some((at, k)) if same_as(found[k].0) => saved += end.iteration - at,
                        Some(_) => wrong += 1,
                        None => {}
                    }
                    let guidance = run.guidance().to_vec();
                    let known = found.iter().any(|(c, g)| {
                        same_as(*c) && guidance.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-2)
                    });
                    if !known {
                        found.push((end.cost, guidance));
                    }
                }
            }
            println!(
                "ξ0 = {xi0}, a_IC² = {aic2}: {total} iterations, {saved} after the run came near a \
                 minimum found before ({:.0} %), {wrong} runs that came near one and ended elsewhere",
                100.0 * saved as f64 / total as f64
            );
        }
    }
}
