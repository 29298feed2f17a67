//! The crossing step against the smoothing continuation, start by start, on the same starts
//! (issue 27, item 1): for each scenario and each of its default starts, the evaluations,
//! the end cost, the certificate's relative stationarity and the time of
//! `optimize::solve_from` with [`Options::crossing`] on and off.
//!
//! `cargo run --release --example crossing_vs_smoothing [NAME ...]` (all by default); quoted in
//! docs/performance.md.

#[path = "common/preset_2d.rs"]
mod preset;
use diffusion_guidance::optimize::{criterion_for, default_starts, solve_from, Options};
use std::time::Instant;

const SCENARIOS: &[(&str, &str)] = &[
    ("paper", r#"{}"#),
    ("paper-0.24", r#"{"actuators": [{"start": 0.24}]}"#),
    (
        "still",
        r#"{"dimension": 2, "modes": 3, "intervals": 10,
            "actuators": [{"start": [0.3, 0.3], "half_width": 0.05}]}"#,
    ),
    (
        "cross",
        r#"{"dimension": 2, "modes": 3, "intervals": 10, "advection": [0.5, 0],
            "actuators": [{"start": [0.5, 0.25], "half_width": 0.05},
                          {"start": [0.5, 0.75], "half_width": 0.05}]}"#,
    ),
    (
        "strong",
        r#"{"dimension": 2, "modes": 3, "intervals": 10, "advection": [2, 0],
            "actuators": [{"half_width": 0.05}]}"#,
    ),
    (
        "diagonal",
        r#"{"dimension": 2, "modes": 4, "intervals": 12, "advection": [0.5, 0.5],
            "ic_norm_squared": 3, "actuators": [{"start": [0.3, 0.6]}]}"#,
    ),
    ("n8", preset::PRESET_2D),
];

fn main() {
    let which: Vec<String> = std::env::args().skip(1).collect();
    for (name, json) in SCENARIOS {
        if !which.is_empty() && !which.iter().any(|w| w == name) {
            continue;
        }
        let s = diffusion_guidance::validate(json).expect("valid");
        let ap = criterion_for(&s, false).expect("AP");
        println!("{name}");
        let (mut best_on, mut best_off) = (f64::INFINITY, f64::INFINITY);
        for start in default_starts(&s) {
            let mut row = format!("  {:>14}", start.label);
            for crossing in [true, false] {
                let options = Options {
                    crossing,
                    ..Options::default()
                };
                let t0 = Instant::now();
                let sol = solve_from(&s, ap.clone(), &start.guidance, options).expect("solves");
                let c = sol.certificate.as_ref();
                if crossing {
                    best_on = best_on.min(sol.cost.total);
                } else {
                    best_off = best_off.min(sol.cost.total);
                }
                row += &format!(
                    " | {}: {:3} ev {:6.3} s J {:.10} r {} rel {:.1e}{}",
                    if crossing { "crossing" } else { "smoothing" },
                    sol.evaluations,
                    t0.elapsed().as_secs_f64(),
                    sol.cost.total,
                    c.map_or(0, |c| c.multiplicity),
                    c.map_or(f64::NAN, |c| c.relative),
                    if c.is_some_and(|c| c.converged) {
                        ""
                    } else {
                        " NC"
                    },
                );
            }
            println!("{row}");
        }
        println!(
            "  best: crossing {best_on:.12}, smoothing {best_off:.12}, difference {:.1e}",
            best_on - best_off
        );
    }
}
