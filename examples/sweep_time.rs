//! Times one cost and one cost and gradient of the paper example (ξ0 = 0.5, a_IC² = 10,
//! "constant +") under each time scheme: the fastest of 15 batches of 200, which is steadier
//! than a mean on a shared machine. `cargo run --release --example sweep_time`; `SCHEME=Rk4`
//! or `SCHEME=Splitting` times one of them only.
use diffusion_guidance::optimize::default_starts;
use diffusion_guidance::sweep::paper::Scheme;
use diffusion_guidance::{Criterion, Objective, Scenario};
use std::time::Instant;

fn fastest(mut f: impl FnMut()) -> f64 {
    (0..15)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..200 {
                f();
            }
            t.elapsed().as_secs_f64() / 200.0
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let s = Scenario {
        ic_norm_squared: 10.0,
        ..Scenario::default()
    };
    let start = default_starts(&s)[1].guidance.clone();
    let only = std::env::var("SCHEME").ok();
    for scheme in [Scheme::Rk4, Scheme::Splitting] {
        if only.as_deref().is_some_and(|o| o != format!("{scheme:?}")) {
            continue;
        }
        let n_sub = diffusion_guidance::sweep::plan::steps_per_interval(&s, scheme);
        let mut obj = Objective::with_scheme(&s, Criterion::WorstCase, scheme, n_sub).unwrap();
        let mut grad = vec![0.0; obj.dim()];
        let cost = fastest(|| {
            obj.evaluate(&start).unwrap();
        });
        let both = fastest(|| {
            obj.evaluate_with_gradient(&start, &mut grad).unwrap();
        });
        println!(
            "{scheme:?} ({n_sub} steps/interval): cost {:.3} ms, cost and gradient {:.3} ms",
            cost * 1e3,
            both * 1e3
        );
    }
}
