//! `bench`: the paper's method (fixed-step gradient descent, the gradient from K·m
//! directional derivatives, the paper's stopping rule; [`diffusion_guidance::analysis::paper_method`])
//! against ours (adjoint gradient, L-BFGS; [`optimize::solve_from`]), both from the
//! "constant +" start of [`optimize::default_starts`], both on one thread.

use std::fmt::Write as _;
use std::time::Instant;

use diffusion_guidance::analysis::paper_method;
use diffusion_guidance::optimize::{self, Options};
use diffusion_guidance::Criterion;
use serde_json::json;

use crate::cli::{BenchArgs, CliError, CliResult};
use crate::input;
use crate::progress::clock;
use crate::report::describe_scenario;

/// Index of the "constant +" start in [`optimize::default_starts`].
const START: usize = 1;

/// `bench`.
pub fn run(a: &BenchArgs) -> CliResult<()> {
    let (name, s) = input::scenario(a.scenario.as_deref(), &a.edits.set)?;
    if let Some(out) = &a.out {
        input::check_output(out)?;
    }
    let lib = |e| CliError::library(&name, e);
    let start = optimize::default_starts(&s)
        .into_iter()
        .nth(START)
        .ok_or_else(|| CliError::Failed("no \"constant +\" start".into()))?;

    input::print_stderr(&format!(
        "bench: ours (L-BFGS) from \"{}\" ...\n",
        start.label
    ));
    let t0 = Instant::now();
    let ours = optimize::solve_from(
        &s,
        Criterion::WorstCase,
        &start.guidance,
        Options::default(),
    )
    .map_err(lib)?;
    let t_ours = t0.elapsed().as_secs_f64();

    input::print_stderr(&format!(
        "bench: the paper's method from \"{}\" (at most {} iterations; minutes on the paper's example) ...\n",
        start.label, a.max_iterations
    ));
    let t0 = Instant::now();
    let paper = paper_method::paper_descent(&s, &start.guidance, a.max_iterations).map_err(lib)?;
    let t_paper = t0.elapsed().as_secs_f64();

    let ratio = t_paper / t_ours;
    let diff = ours.cost.total - paper.cost;
    let rel = diff / paper.cost.abs();
    let no_worse = rel <= 1e-6;
    let mut t = String::new();
    let _ = writeln!(t, "{}", describe_scenario(&name, &s));
    let _ = writeln!(
        t,
        "both from the \"{}\" start ({} guidance values), on one thread each",
        start.label,
        start.guidance.len()
    );
    let _ = writeln!(
        t,
        "  {:<15} {:>10} {:>11} {:>13} {:>16}  termination",
        "", "time", "iterations", "evaluations", "final cost"
    );
    let _ = writeln!(
        t,
        "  {:<15} {:>10} {:>11} {:>13} {:>16.10}  {}",
        "paper's method",
        clock(t_paper),
        paper.iterations,
        format!("{}+{}", paper.evaluations, paper.probe_evaluations),
        paper.cost,
        paper.termination
    );
    let _ = writeln!(
        t,
        "  {:<15} {:>10} {:>11} {:>13} {:>16.10}  {}",
        "ours (L-BFGS)",
        clock(t_ours),
        ours.iterations,
        ours.evaluations,
        ours.cost.total,
        ours.termination.as_str()
    );
    let _ = writeln!(
        t,
        "  paper's fixed step α = {:.4e}; its evaluations are descent + step-size probe, each K·m = {} directional derivatives",
        paper.step_size,
        start.guidance.len()
    );
    let _ = writeln!(
        t,
        "speed ratio {ratio:.1}× (paper's time / ours); final cost ours − paper's = {diff:.3e} ({rel:.2e} relative)"
    );
    if paper.termination != "cost_change" && no_worse {
        let _ = writeln!(
            t,
            "  the paper's method stopped by {} before its own rule, at a higher cost: the ratio is a lower bound",
            paper.termination
        );
    }
    let _ = writeln!(
        t,
        "target (ours ≥ 100× faster, final cost no worse than the paper's within 1e-6 relative): {}",
        if ratio >= 100.0 && no_worse {
            "met"
        } else {
            "NOT met"
        }
    );
    if let Some(out) = &a.out {
        let v = json!({
            "scenario": crate::report::scenario_value(&s),
            "start": start.label,
            "paper": {
                "seconds": t_paper,
                "iterations": paper.iterations,
                "evaluations": paper.evaluations,
                "probe_evaluations": paper.probe_evaluations,
                "step_size": paper.step_size,
                "cost": paper.cost,
                "termination": paper.termination,
            },
            "ours": {
                "seconds": t_ours,
                "iterations": ours.iterations,
                "evaluations": ours.evaluations,
                "cost": ours.cost.total,
                "termination": ours.termination,
            },
            "speed_ratio": ratio,
            "relative_cost_difference": rel,
        });
        let text = serde_json::to_string_pretty(&v).expect("a report serialises") + "\n";
        input::write_output(out, &text)?;
    }
    input::print_stdout(&t);
    Ok(())
}
