//! What the fuzzer and the corpus replay (tests/fuzz_corpus.rs) run on untrusted bytes:
//! parse, validate and, for scenarios small enough to finish quickly, a bounded solve.
//! Every outcome must be a value or a typed error: a panic, a hang or a NaN in a result fails.

use diffusion_guidance::optimize::{default_starts, Options, Run};
use diffusion_guidance::{Criterion, Objective};

/// Largest N² × steps × m solved (bigger valid scenarios are only parsed and validated).
pub const SOLVE_BUDGET: usize = 200_000;

pub fn check(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(s) = diffusion_guidance::validate(text) else {
        return;
    };
    // A valid scenario writes and reads back unchanged.
    assert_eq!(diffusion_guidance::validate(&s.to_json()).as_ref(), Ok(&s));
    if s.modes * s.modes * diffusion_guidance::sweep::plan::rk4_time_steps(&s) * s.m()
        > SOLVE_BUDGET
    {
        return;
    }
    let criterion = match s.initial_coefficients() {
        Some(z0) => Criterion::Known(z0),
        None => Criterion::WorstCase,
    };
    let objective = match Objective::new(&s, criterion) {
        Ok(o) => o,
        Err(_) => return,
    };
    let start = &default_starts(&s)[1].guidance;
    let options = Options {
        max_iterations: 3,
        ..Options::default()
    };
    if let Ok(mut run) = Run::new(objective, start, options) {
        if run.run_to_end().is_ok() {
            let p = run.progress();
            assert!(p.cost.is_finite(), "non-finite cost for {text}");
            assert!(run.guidance().iter().all(|v| v.is_finite()));
        }
    }
}
