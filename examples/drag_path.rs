//! The scripted drag of `tests/e2e/bench.mjs` (e) natively: ξ0 of the paper example from 0.1
//! to 0.9 by `STEP` (default 0.04, about a second's drag at 20 results a second), each
//! re-solve warm from the last and following its trail as the page's worker does. For each:
//! the time, the evaluations (those of the coarse phase apart), the cost, and a cold
//! multistart's cost at that ξ0 (`NOCOLD=1` leaves it out). Last, the work of all the
//! re-solves in fine evaluations (a coarse one counted as 1/COARSE_TIME_FACTOR).
//!
//! `XS="0.105 0.125 …"` re-solves at those positions instead (a drag the page logged).
//!
//!   cargo run --release --example drag_path        (STEP=0.023 NOCOLD=1 …)
use diffusion_guidance::optimize::multistart::COARSE_TIME_FACTOR;
use diffusion_guidance::optimize::{
    criterion_for, default_starts, starts_with_warm, MultistartRun, Options,
};
use diffusion_guidance::Scenario;
use std::time::Instant;

fn cold(s: &Scenario) -> MultistartRun {
    let criterion = criterion_for(s, false).unwrap();
    let mut c =
        MultistartRun::new(s, criterion, default_starts(s), 0, 1, Options::default()).unwrap();
    c.run_to_end().unwrap();
    c
}

fn main() {
    let step: f64 = std::env::var("STEP").map_or(0.04, |v| v.parse().unwrap());
    let compare = std::env::var("NOCOLD").is_err();
    let mut base = Scenario::default();
    base.actuators[0].start = 0.1;
    let criterion = criterion_for(&base, false).unwrap();
    let mut trail = cold(&base).trail().unwrap();
    let (mut work, mut total) = (0.0, 0.0);
    // XS="0.105 0.125 …": those positions instead of the steps
    let listed: Option<Vec<f64>> = std::env::var("XS")
        .ok()
        .map(|v| v.split_whitespace().map(|x| x.parse().unwrap()).collect());
    let mut k = 1;
    loop {
        let xi = match &listed {
            Some(xs) => match xs.get(k - 1) {
                Some(&x) => x,
                None => break,
            },
            None => 0.1 + step * k as f64,
        };
        if xi > 0.9 + 1e-9 {
            break;
        }
        k += 1;
        let mut s = base.clone();
        s.actuators[0].start = xi;
        let t = Instant::now();
        let starts = starts_with_warm(&s, Some(trail.guidance().to_vec()), false);
        let mut warm =
            MultistartRun::new(&s, criterion.clone(), starts, 0, 1, Options::default()).unwrap();
        assert!(warm.follow(trail));
        warm.run_to_end().unwrap();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        total += ms;
        let best = &warm.result().unwrap().best;
        let (_, coarse) = warm.coarse_phase();
        work += (best.evaluations - coarse) as f64 + coarse as f64 / COARSE_TIME_FACTOR as f64;
        let against = if compare {
            let c = cold(&s).result().unwrap().best.cost.total;
            format!(
                ", cold multistart {c:.10} ({:+.1e})",
                (best.cost.total - c) / c
            )
        } else {
            String::new()
        };
        println!(
            "ξ0 {xi:.3}: {ms:5.1} ms, {:3} evaluations ({coarse:3} coarse), cost {:.10}{against}{}",
            best.evaluations,
            best.cost.total,
            if std::env::var("WHY").is_ok() {
                format!(
                    " [{:?}, smoothed {}, gap {:.1e}]",
                    best.termination,
                    best.smoothed,
                    best.eigen_gap / best.lambda_max
                )
            } else {
                String::new()
            }
        );
        trail = warm.trail().unwrap();
    }
    println!("re-solves: {total:.1} ms, {work:.1} fine evaluations");
}
