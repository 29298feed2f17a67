//! `simulate`: the closed loop under a result's guidance.
//!
//! The initial condition is the scenario's `initial_condition` where it names one (a P1
//! result's own; AP's guidance on a known z0 when added to an AP result, e.g. with
//! `--set initial_condition.coefficients=[…]`), else AP's worst case a_IC·v (`worst_case_ic`).
//! The summary says which.

use diffusion_guidance::analysis::simulate::{self as closed_loop, Simulation, MAX_GRID_POINTS};
use diffusion_guidance::io::result::{self, Guided};
use diffusion_guidance::optimize::Problem;
use serde_json::json;

use crate::cli::{CliError, CliResult, SimulateArgs, Which};
use crate::input::{self, Input};
use crate::report::scenario_value;

/// Reads a result (of `solve`, or one half of a `compare` result) by the library's rule
/// ([`result::read_guided`]).
pub fn load(input: &Input, which: Which) -> CliResult<Guided> {
    let half = match which {
        Which::Ap => Problem::AP,
        Which::P1 => Problem::P1,
    };
    result::read_guided(&input.value, half).map_err(|e| CliError::library(&input.name, e))
}

/// Runs the closed loop of a loaded result.
pub fn simulate(name: &str, l: &Guided, grid: usize) -> CliResult<Simulation> {
    closed_loop::simulate(&l.scenario, &l.guidance, &l.z0, grid)
        .map_err(|e| CliError::library(name, e))
}

/// `simulate`.
pub fn run(a: &SimulateArgs) -> CliResult<()> {
    if !(2..=MAX_GRID_POINTS).contains(&a.grid) {
        return Err(CliError::Input(format!(
            "--grid: got {}; allowed: a whole number in [2, {MAX_GRID_POINTS}]",
            a.grid
        )));
    }
    if let Some(out) = &a.out {
        input::check_output(out)?;
    }
    let inp = input::read_json(Some(&a.result), &a.edits.set)?;
    let loaded = load(&inp, a.which)?;
    let sim = simulate(&inp.name, &loaded, a.grid)?;
    let rel = (sim.cost - sim.predicted_cost).abs() / sim.predicted_cost.abs().max(1e-300);
    let summary = format!(
        "closed loop of {:?} from {} ({}): J = {:.10} (Riccati prediction Z0ᵀ S_N(0) Z0 = {:.10}, relative difference {:.1e}); ‖Z(0)‖ = {:.6} → ‖Z(t_f)‖ = {:.6}; {} time steps, field on {} points\n",
        loaded.problem,
        inp.name,
        if loaded.z0_is_worst_case {
            "z0 = AP's worst case a_IC·v, worst_case_ic"
        } else {
            "z0 = the scenario's initial_condition"
        },
        sim.cost,
        sim.predicted_cost,
        rel,
        sim.norms.first().copied().unwrap_or(f64::NAN),
        sim.norms.last().copied().unwrap_or(f64::NAN),
        sim.times.len() - 1,
        a.grid
    );
    let json_out = a
        .out
        .as_deref()
        .and_then(|p| p.extension())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let text = if json_out {
        let mut v = serde_json::to_value(&sim).expect("a simulation serialises");
        v["scenario"] = scenario_value(&loaded.scenario);
        v["problem"] = json!(loaded.problem);
        v["z0"] = json!(loaded.z0);
        serde_json::to_string(&v).expect("a simulation serialises") + "\n"
    } else {
        diffusion_guidance::io::csv::closed_loop(&sim, &loaded.scenario)
    };
    match &a.out {
        Some(out) if out.as_os_str() != "-" => {
            input::write_output(out, &text)?;
            input::print_stdout(&format!("{summary}wrote {}\n", out.display()));
        }
        _ => {
            input::print_stderr(&summary);
            input::print_stdout(&text);
        }
    }
    Ok(())
}
