//! How far V(P1) moves with AP's end point where AP's minimum is flat: at ξ0 = 0.3,
//! a_IC² = 10, each default start's AP optimum and P1 at its worst-case z₀ (as `compare` solves
//! it). The AP ends agree to 2e-10; V(P1) at them spreads over 3e-6 relative, which is why
//! tests/e2e/sweep.test.mjs holds V(P1) there to 1e-4. `cargo run --release --example p1_spread`.
use diffusion_guidance::optimize::{default_starts, solve, solve_from, Options, Start};
use diffusion_guidance::{Criterion, Scenario};
fn main() {
    let s =
        Scenario::from_json(r#"{"ic_norm_squared": 10, "actuators": [{"start": 0.3}]}"#).unwrap();
    for st in default_starts(&s) {
        let ap = solve_from(&s, Criterion::WorstCase, &st.guidance, Options::default()).unwrap();
        let warm = Start {
            label: "AP optimum".into(),
            guidance: ap.flat_guidance(),
        };
        let p1 = solve(
            &s,
            Criterion::Known(ap.worst_case_ic.clone()),
            &[warm],
            Options::default(),
        )
        .unwrap();
        println!(
            "{:12} AP {:.12} P1 {:.12}",
            st.label, ap.cost.total, p1.best.cost.total
        );
    }
}
