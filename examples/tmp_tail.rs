use diffusion_guidance::optimize::{default_starts, Options, Run};
use diffusion_guidance::{Criterion, Objective, Scenario};
fn main() {
    let s = Scenario::default();
    for st in default_starts(&s).iter().step_by(1) {
        let obj = Objective::new(&s, Criterion::WorstCase).unwrap().smoothed_for_start(&st.guidance).unwrap();
        let mut run = Run::new(obj, &st.guidance, Options::default()).unwrap();
        let mut hist = vec![];
        while !run.is_done() { let p = run.step().unwrap(); hist.push((p.cost, p.evaluations)); }
        if hist.is_empty() { continue; } let f = hist.last().unwrap().0;
        let first = |tol: f64| hist.iter().position(|h| (h.0 - f).abs() <= tol * f).unwrap_or(0);
        println!("{:12} its {:4} evals {:4} final {:.12}  within 1e-3 at {:3}, 1e-4 {:3}, 1e-6 at {:3}, 1e-8 at {:3}", st.label, hist.len(), hist.last().unwrap().1, f, first(1e-3), first(1e-4), first(1e-6), first(1e-8));
    }
}
