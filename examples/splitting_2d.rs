//! The 2D splitting (`dense_splitting.rs`) against RK4 on the 2D preset of issue 15 (n = 8,
//! K = 50, two actuators, v = (0.3, 0)): λ_max(S_N(0)) under three guidances (none, and the
//! splitting's reference sine moving each actuator by ±0.05 and ±0.25 on each axis) at 2–16
//! splitting steps per interval, each against RK4 at four times its stability-bound step, and
//! one cost and gradient with each.
//!
//! `cargo run --release --example splitting_2d`; quoted in docs/performance.md.

#[path = "common/preset_2d.rs"]
mod preset;
use diffusion_guidance::{Criterion, Objective};
use preset::preset_2d;
use std::time::Instant;

fn main() {
    let s = preset_2d();
    let (k, width, d) = (s.intervals, s.width(), s.dimension);
    let rk4 = diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
    let w = 4.0 * std::f64::consts::PI / s.horizon;
    let timed = |o: &mut Objective, p: &[f64]| {
        let mut g = vec![0.0; p.len()];
        o.evaluate_with_gradient(p, &mut g).expect("evaluates");
        let t = Instant::now();
        for _ in 0..3 {
            o.evaluate_with_gradient(p, &mut g).expect("evaluates");
        }
        t.elapsed().as_secs_f64() / 3.0 * 1e3
    };
    for amplitude in [0.0, 0.05, 0.25] {
        let mut p = vec![0.0; k * width];
        for row in 0..k {
            let t = (row as f64 + 0.5) * s.horizon / k as f64;
            for (i, a) in s.actuators.iter().enumerate() {
                for c in 0..d {
                    p[row * width + i * d + c] = amplitude * w * (w * t).cos() / a.steering;
                }
            }
        }
        let top = |mut o: Objective| o.evaluate(&p).expect("evaluates").lambda_max;
        let path = diffusion_guidance::sweep::plan::dense_path(&s);
        let reference = top(Objective::with_path(&s, Criterion::WorstCase, path, 4 * rk4).unwrap());
        let mut line = format!("amplitude {amplitude}: relative error of λ_max at n =");
        for n_sub in [2, 4, 8, 16] {
            let l = top(Objective::with_dense_splitting(&s, Criterion::WorstCase, n_sub).unwrap());
            line += &format!(" {n_sub}: {:.1e}", (l - reference).abs() / reference);
        }
        let l = top(Objective::with_path(&s, Criterion::WorstCase, path, rk4).unwrap());
        line += &format!("; RK4 at {rk4}: {:.1e}", (l - reference).abs() / reference);
        println!("{line}");
        if amplitude == 0.25 {
            let mut o = Objective::with_path(&s, Criterion::WorstCase, path, rk4).unwrap();
            println!(
                "  cost and gradient: RK4 at {rk4} steps {:.1} ms",
                timed(&mut o, &p)
            );
            for n_sub in [2, 4, 8] {
                let mut o =
                    Objective::with_dense_splitting(&s, Criterion::WorstCase, n_sub).unwrap();
                println!(
                    "  cost and gradient: splitting at {n_sub} steps {:.1} ms",
                    timed(&mut o, &p)
                );
            }
        }
    }
}
