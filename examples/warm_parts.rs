//! What a warm re-solve pays besides its L-BFGS iterations, on the paper example: choosing the
//! time step (`Objective::new`), the error estimate that every result carries, and the closed
//! loop and parked cost that the page draws with it (`simulate` at the page's 101 x points,
//! `parked_at_start`). `cargo run --release --example warm_parts`.
use diffusion_guidance::analysis::accuracy::error_estimate;
use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::analysis::stationary::parked_at_start;
use diffusion_guidance::optimize::default_starts;
use diffusion_guidance::{Criterion, Objective, Scenario};
use std::time::Instant;

fn main() {
    let s = Scenario::default();
    let g = default_starts(&s)[1].guidance.clone();
    for _ in 0..3 {
        let t = Instant::now();
        let mut o = Objective::new(&s, Criterion::WorstCase).unwrap();
        let t_new = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let ev = o.evaluate(&g).unwrap();
        let t_eval = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let e = error_estimate(&s, &Criterion::WorstCase, &g).unwrap();
        let t_err = t.elapsed().as_secs_f64();
        let a = s.ic_norm_squared.sqrt();
        let z0: Vec<f64> = ev.top_vector.iter().map(|v| a * v).collect();
        let t = Instant::now();
        simulate(&s, &g, &z0, 101).unwrap();
        let t_sim = t.elapsed().as_secs_f64();
        let t = Instant::now();
        parked_at_start(&s, Criterion::WorstCase).unwrap();
        let t_park = t.elapsed().as_secs_f64();
        println!(
            "Objective::new {:.2} ms, one cost {:.2} ms, error_estimate {:.2} ms (time ±{:.1e}, modes ±{:.1e}), simulate {:.2} ms, parked_at_start {:.2} ms",
            t_new * 1e3,
            t_eval * 1e3,
            t_err * 1e3,
            e.time,
            e.modes.unwrap_or(f64::NAN),
            t_sim * 1e3,
            t_park * 1e3
        );
    }
}
