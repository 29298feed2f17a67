//! The time of one cost and gradient, and of one cost, of a scenario file's AP objective at
//! its second default start, with the time plan's scheme and steps (printed first): the
//! figure behind docs/performance.md's per-evaluation times.
//!
//!   cargo run --release --example eval_time -- SCENARIO.json [REPEATS, default 50]

use diffusion_guidance::format::scenario::Scenario;
use diffusion_guidance::objective::{Criterion, Objective};
use diffusion_guidance::optimize::default_starts;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let reps: usize = std::env::args().nth(2).map_or(50, |v| v.parse().unwrap());
    let s = Scenario::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut o = Objective::new(&s, Criterion::WorstCase).unwrap();
    eprintln!("scheme {:?} N {}", o.time_scheme(), s.n_modes());
    let g = default_starts(&s)[1].guidance.clone();
    let mut grad = vec![0.0; g.len()];
    let t = std::time::Instant::now();
    for _ in 0..reps {
        o.evaluate_with_gradient(&g, &mut grad).unwrap();
    }
    eprintln!(
        "cost+grad {:.3} ms",
        t.elapsed().as_secs_f64() * 1e3 / reps as f64
    );
    let t = std::time::Instant::now();
    for _ in 0..reps {
        o.evaluate(&g).unwrap();
    }
    eprintln!(
        "cost {:.3} ms",
        t.elapsed().as_secs_f64() * 1e3 / reps as f64
    );
}
