//! The time scheme `Objective::new` picks for a few 2D and flow scenarios
//! ([`diffusion_guidance::sweep::plan::TimeScheme::for_scenario`]), what choosing it took, and
//! its error against RK4 at four times its stability-bound step (λ_max under the moving
//! reference guidance) next to the error of RK4 at its bound, and one cost and gradient with
//! each.
//!
//! `cargo run --release --example time_scheme`; quoted in docs/performance.md.

#[path = "common/preset_2d.rs"]
mod preset;
use diffusion_guidance::sweep::plan::reference_guidances;
use diffusion_guidance::sweep::plan::TimeScheme;
use diffusion_guidance::{Criterion, Objective};
use preset::PRESET_2D;
use std::time::Instant;

fn main() {
    for (label, json) in [
        ("2D preset, n = 8, K = 50, v = (0.3, 0)", PRESET_2D),
        (
            "still water, n = 3, K = 10 (defaults)",
            r#"{"dimension": 2, "modes": 3, "intervals": 10}"#,
        ),
        (
            "strong flow v = (2, 0), w = 0.05, n = 3, K = 10",
            r#"{"dimension": 2, "modes": 3, "intervals": 10, "advection": [2, 0],
                "actuators": [{"half_width": 0.05}]}"#,
        ),
        (
            "1D flow, N = 14, v = 0.3",
            r#"{"modes": 14, "advection": 0.3}"#,
        ),
    ] {
        let s = diffusion_guidance::validate(json).expect("valid");
        let t = Instant::now();
        let (scheme, n_sub) = TimeScheme::for_scenario(&s);
        let chosen_in = t.elapsed().as_secs_f64() * 1e3;
        let rk4 = diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
        let rk4_scheme = TimeScheme::Dense(diffusion_guidance::sweep::plan::dense_path(&s));
        let [_, moving] = reference_guidances(&s);
        let objective = |scheme: TimeScheme, n: usize| {
            Objective::with_time_scheme(&s, Criterion::WorstCase, scheme, n).expect("valid")
        };
        let top = |scheme: TimeScheme, n: usize| {
            objective(scheme, n)
                .evaluate(&moving)
                .expect("evaluates")
                .lambda_max
        };
        let timed = |scheme: TimeScheme, n: usize| {
            let mut o = objective(scheme, n);
            let mut g = vec![0.0; moving.len()];
            let t = Instant::now();
            for _ in 0..3 {
                o.evaluate_with_gradient(&moving, &mut g)
                    .expect("evaluates");
            }
            t.elapsed().as_secs_f64() / 3.0 * 1e3
        };
        let reference = top(rk4_scheme, 4 * rk4);
        let err = |l: f64| (l - reference).abs() / reference;
        println!(
            "{label}: {scheme:?} at {n_sub} steps per interval (RK4's bound {rk4}), chosen in \
             {chosen_in:.0} ms; error {:.1e}, cost and gradient {:.1} ms (RK4 at its bound: \
             {:.1e}, {:.1} ms)",
            err(top(scheme, n_sub)),
            timed(scheme, n_sub),
            err(top(rk4_scheme, rk4)),
            timed(rk4_scheme, rk4),
        );
    }
}
