//! `simulate`: the closed loop under a result's guidance.
//!
//! The initial condition is the one the result was optimised for: AP's worst case a_IC·v
//! (`worst_case_ic`) for an AP result, the scenario's `initial_condition` for a P1 result.

use std::fmt::Write as _;

use diffusion_guidance::analysis::simulate::{self as closed_loop, Simulation, MAX_GRID_POINTS};
use diffusion_guidance::model::galerkin;
use diffusion_guidance::Scenario;
use serde_json::{json, Value};

use crate::cli::{CliError, CliResult, SimulateArgs, Which};
use crate::input::{self, Input};
use crate::report::scenario_value;

/// What a result file holds for a simulation.
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// `"AP"` or `"P1"`.
    pub problem: String,
    /// The guidance, flat (interval-major).
    pub guidance: Vec<f64>,
    /// The initial condition, N coefficients.
    pub z0: Vec<f64>,
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(|x| x.as_f64()).collect()
}

/// Reads a result (of `solve`, or one half of a `compare` result).
pub fn load(input: &Input, which: Which) -> CliResult<Loaded> {
    let name = &input.name;
    let (prefix, result) = match (input.value.get("ap"), input.value.get("p1")) {
        (Some(ap), Some(p1)) => match which {
            Which::Ap => ("ap.", ap),
            Which::P1 => ("p1.", p1),
        },
        _ => ("", &input.value),
    };
    let field_error = |field: &str, problem: String, allowed: String| {
        CliError::Input(format!(
            "{name}: {prefix}{field}: {problem}; allowed: {allowed}"
        ))
    };
    let scenario = Input {
        name: name.clone(),
        value: result.clone(),
    }
    .scenario()?;
    let (k, m, n) = (scenario.intervals, scenario.width(), scenario.n_modes());
    let rows_allowed = format!("{k} rows of {m} numbers (the guidance of a `solve` result)");
    let rows = result
        .get("guidance")
        .ok_or_else(|| field_error("guidance", "missing".into(), rows_allowed.clone()))?
        .as_array()
        .ok_or_else(|| field_error("guidance", "not a list".into(), rows_allowed.clone()))?;
    if rows.len() != k {
        return Err(field_error(
            "guidance",
            format!("got {} rows", rows.len()),
            rows_allowed,
        ));
    }
    let mut guidance = Vec::with_capacity(k * m);
    for (i, row) in rows.iter().enumerate() {
        match numbers(row) {
            Some(r) if r.len() == m && r.iter().all(|x| x.is_finite()) => guidance.extend(r),
            _ => {
                return Err(field_error(
                    &format!("guidance[{i}]"),
                    "not a row of finite numbers of the right length".into(),
                    format!("{m} finite numbers"),
                ))
            }
        }
    }
    let problem = result
        .get("problem")
        .and_then(Value::as_str)
        .unwrap_or("AP")
        .to_string();
    let z0 = if problem == "P1" {
        scenario.initial_coefficients().ok_or_else(|| {
            field_error(
                "scenario.initial_condition",
                "missing in a P1 result".into(),
                "coefficients or samples".into(),
            )
        })?
    } else {
        let allowed = format!("{n} finite numbers (AP's worst-case initial condition)");
        match result.get("worst_case_ic").map(numbers) {
            Some(Some(z)) if z.len() == n && z.iter().all(|x| x.is_finite()) => z,
            Some(_) => return Err(field_error("worst_case_ic", "malformed".into(), allowed)),
            None => return Err(field_error("worst_case_ic", "missing".into(), allowed)),
        }
    };
    Ok(Loaded {
        scenario,
        problem,
        guidance,
        z0,
    })
}

/// Runs the closed loop of a loaded result.
pub fn simulate(name: &str, l: &Loaded, grid: usize) -> CliResult<Simulation> {
    closed_loop::simulate(&l.scenario, &l.guidance, &l.z0, grid)
        .map_err(|e| CliError::library(name, e))
}

/// The simulation as CSV: one row per time step of the Riccati grid with t, ‖Z‖, u_i, ξ_i,
/// then z(x, t) at each grid point. In 2D (`modes` n per axis): ξ_i as `xi{i}x`, `xi{i}y`, then
/// z(x, y, t) at every point of the grid × grid, columns `z(x;y)` row by row from y = 0.
pub fn csv_for(sim: &Simulation, s: &diffusion_guidance::Scenario) -> String {
    let two = s.dimension == 2;
    let m = sim.controls.first().map_or(0, Vec::len);
    let r6 = |x: f64| (x * 1e6).round() / 1e6;
    let mut t = String::from("t,norm");
    for i in 1..=m {
        let _ = write!(t, ",u{i}");
    }
    for i in 1..=m {
        let _ = if two {
            write!(t, ",xi{i}x,xi{i}y")
        } else {
            write!(t, ",xi{i}")
        };
    }
    if two {
        for y in &sim.grid {
            for x in &sim.grid {
                let _ = write!(t, ",z({};{})", r6(*x), r6(*y));
            }
        }
    } else {
        for x in &sim.grid {
            let _ = write!(t, ",z({})", r6(*x));
        }
    }
    t.push('\n');
    for j in 0..sim.times.len() {
        let _ = write!(t, "{},{}", sim.times[j], sim.norms[j]);
        for v in sim.controls[j].iter().chain(&sim.positions[j]) {
            let _ = write!(t, ",{v}");
        }
        let field = if two {
            galerkin::field_2d(&sim.states[j], s.modes, &sim.grid, &sim.grid).concat()
        } else {
            galerkin::field(&sim.states[j], &sim.grid)
        };
        for z in field {
            let _ = write!(t, ",{z}");
        }
        t.push('\n');
    }
    t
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
    let inp = input::read_json(Some(&a.result))?;
    let loaded = load(&inp, a.which)?;
    let sim = simulate(&inp.name, &loaded, a.grid)?;
    let rel = (sim.cost - sim.predicted_cost).abs() / sim.predicted_cost.abs().max(1e-300);
    let summary = format!(
        "closed loop of {} from {}: J = {:.10} (Riccati prediction Z0ᵀ S_N(0) Z0 = {:.10}, relative difference {:.1e}); ‖Z(0)‖ = {:.6} → ‖Z(t_f)‖ = {:.6}; {} time steps, field on {} points\n",
        loaded.problem,
        inp.name,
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
        csv_for(&sim, &loaded.scenario)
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
