//! The result file: what `diffusion-guidance solve --out` writes and the page exports, from
//! one function, so the two are the same bytes for the same result. The best solution's
//! fields at top level, then `scenario` (complete), `minima` (briefly), `runs` and `seconds`,
//! and whatever the writer adds about itself (the page: `explorer`). A result file is also a
//! scenario input: [`read_input`] is the one rule, for the CLI, the page's import and
//! [`crate::validate`].

use serde::Serialize;
use serde_json::{json, Value};

use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::optimize::{Multistart, Options, Problem, Solution};

pub use crate::format::scenario::MAX_RESULT_BYTES;

/// [`read_input`], then the bound on the Riccati sweep's size ([`crate::sweep::plan::check_size`],
/// its error at the scenario's path in the file): what [`crate::validate`] and the page's
/// import accept is never refused later.
pub fn read_for_solving(value: &Value) -> Result<Input> {
    let input = read_input(value)?;
    crate::sweep::plan::check_size(&input.scenario).map_err(|e| e.under(input.path))?;
    Ok(input)
}

/// Reads an input file's text (at most [`MAX_RESULT_BYTES`]) by [`read_for_solving`].
pub fn read_input_text(text: &str) -> Result<Input> {
    read_for_solving(&crate::format::parse::json_within(text, MAX_RESULT_BYTES)?)
}

/// What an input file holds: its scenario, and when it is a result, the problem and cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Input {
    /// The scenario (complete).
    pub scenario: Scenario,
    /// The result's problem, when the input is a result.
    pub problem: Option<Problem>,
    /// The result's total cost, when it has one.
    pub cost: Option<f64>,
    /// The field path of the scenario in the file (`""`, `"scenario."` or `"ap.scenario."`).
    pub path: &'static str,
    /// What it is, in words: "a scenario", "an AP result", "a P1 result" or "the AP half of
    /// a compare result".
    pub what: &'static str,
}

/// Reads a scenario input: a scenario; a result (`solve`'s, `simulate`'s or the page's: an
/// object with a `scenario` field), whose `problem` (AP when absent) and `cost.total` are
/// kept; or a `compare` result `{ap, p1, …}`, of which the AP half is taken. Errors name the
/// field by its path in the file (`scenario.modes`, `ap.scenario.modes`); a P1 result must
/// carry its initial condition.
pub fn read_input(value: &Value) -> Result<Input> {
    let (result, at, compare) = match (value.get("ap"), value.get("p1")) {
        (Some(ap), Some(p1)) if ap.is_object() && p1.is_object() => (ap, "ap.", true),
        _ => (value, "", false),
    };
    let Some(inner) = result.get("scenario").filter(|_| result.is_object()) else {
        return Ok(Input {
            scenario: Scenario::from_value(value)?,
            problem: None,
            cost: None,
            path: "",
            what: "a scenario",
        });
    };
    let path = if compare { "ap.scenario." } else { "scenario." };
    if !inner.is_object() {
        return Err(Error::invalid(
            path.trim_end_matches('.'),
            crate::format::parse::describe_value(inner),
            "a JSON object",
        ));
    }
    let scenario = Scenario::from_value(inner).map_err(|e| e.under(path))?;
    let problem = match result.get("problem") {
        None => Problem::AP,
        Some(p) if p == "AP" => Problem::AP,
        Some(p) if p == "P1" => Problem::P1,
        Some(_) => {
            return Err(Error::invalid(
                format!("{at}problem"),
                "is neither",
                "\"AP\" or \"P1\"",
            ))
        }
    };
    if problem == Problem::P1 {
        crate::optimize::criterion_for(&scenario, true).map_err(|e| e.under(path))?;
    }
    let cost = result
        .get("cost")
        .and_then(|c| c.get("total"))
        .and_then(Value::as_f64)
        .filter(|c| c.is_finite());
    let what = match (compare, problem) {
        (true, _) => "the AP half of a compare result",
        (false, Problem::AP) => "an AP result",
        (false, Problem::P1) => "a P1 result",
    };
    Ok(Input {
        scenario,
        problem: Some(problem),
        cost,
        path,
        what,
    })
}

/// What the closed loop of a result needs: its scenario, problem, guidance and an initial
/// condition: the scenario's `initial_condition` where it names one (a P1 result's own; for
/// an AP result, AP's guidance on that known z₀), else AP's worst case `worst_case_ic`.
#[derive(Debug, Clone, PartialEq)]
pub struct Guided {
    /// The scenario (complete).
    pub scenario: Scenario,
    /// The result's problem (AP when the file does not say).
    pub problem: Problem,
    /// The guidance, flat (interval-major, m·d values an interval).
    pub guidance: Vec<f64>,
    /// The initial condition, N coefficients.
    pub z0: Vec<f64>,
    /// Whether `z0` is AP's worst case (`worst_case_ic`); else it is the scenario's
    /// `initial_condition`.
    pub z0_is_worst_case: bool,
}

fn numbers(v: &Value) -> Option<Vec<f64>> {
    v.as_array()?.iter().map(Value::as_f64).collect()
}

/// Reads a result's guidance and initial condition (a `solve` result, the page's export, or
/// the `half` of a `compare` result `{ap, p1}`), for its closed loop. Errors name the field
/// by its path in the file (`p1.guidance[3]`, `ap.scenario.modes`).
pub fn read_guided(value: &Value, half: Problem) -> Result<Guided> {
    let (prefix, result) = match (value.get("ap"), value.get("p1")) {
        (Some(ap), Some(p1)) => match half {
            Problem::AP => ("ap.", ap),
            Problem::P1 => ("p1.", p1),
        },
        _ => ("", value),
    };
    let field = |name: &str, problem: String, allowed: String| {
        Error::invalid(format!("{prefix}{name}"), problem, allowed)
    };
    let scenario = read_for_solving(result)
        .map_err(|e| e.under(prefix))?
        .scenario;
    let (k, m, n) = (scenario.intervals, scenario.width(), scenario.n_modes());
    let rows_allowed = format!("{k} rows of {m} numbers (the guidance of a `solve` result)");
    let rows = result
        .get("guidance")
        .ok_or_else(|| field("guidance", "missing".into(), rows_allowed.clone()))?
        .as_array()
        .ok_or_else(|| field("guidance", "not a list".into(), rows_allowed.clone()))?;
    if rows.len() != k {
        return Err(field(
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
                return Err(field(
                    &format!("guidance[{i}]"),
                    "not a row of finite numbers of the right length".into(),
                    format!("{m} finite numbers"),
                ))
            }
        }
    }
    let problem = match result.get("problem").and_then(Value::as_str) {
        Some("P1") => Problem::P1,
        _ => Problem::AP,
    };
    // An AP result whose scenario names an initial condition (added to the file, or with
    // `--set`) is run from that z₀: AP's guidance on a known initial condition.
    let known = scenario.initial_coefficients();
    let z0_is_worst_case = problem == Problem::AP && known.is_none();
    let z0 = if !z0_is_worst_case {
        known.ok_or_else(|| {
            field(
                "scenario.initial_condition",
                "missing in a P1 result".into(),
                "coefficients or samples".into(),
            )
        })?
    } else {
        let allowed = format!("{n} finite numbers (AP's worst-case initial condition)");
        match result.get("worst_case_ic").map(numbers) {
            Some(Some(z)) if z.len() == n && z.iter().all(|x| x.is_finite()) => z,
            Some(_) => return Err(field("worst_case_ic", "malformed".into(), allowed)),
            None => return Err(field("worst_case_ic", "missing".into(), allowed)),
        }
    };
    Ok(Guided {
        scenario,
        problem,
        guidance,
        z0,
        z0_is_worst_case,
    })
}

/// Whether the optimum of a solve of `from` (for P1 when `from_known_ic`) can warm-start a
/// solve of `to`: the same problem, and guidance of the same shape (K intervals, m actuators,
/// d axes). A switch between AP and P1 is not: AP's optimum is a stationary point of P1 at
/// AP's worst-case z₀ (the two gradients coincide there), so a warm P1 would not move from it.
pub fn warm_starts(from: &Scenario, from_known_ic: bool, to: &Scenario, to_known_ic: bool) -> bool {
    from_known_ic == to_known_ic
        && from.intervals == to.intervals
        && from.dimension == to.dimension
        && from.m() == to.m()
}

/// The start a result file `value` (of `solve`, of the page's export, or a `compare` file's AP
/// half) gives a solve of `s` (P1 when `known_ic`): its guidance, labelled "warm start"
/// (`solve --warm-start`, the Python package's `solve(warm_start=…)`). Refused, naming
/// `warm_start`, where the file has no guidance or where [`warm_starts`] says it does not fit.
pub fn warm_start(value: &Value, s: &Scenario, known_ic: bool) -> Result<crate::optimize::Start> {
    let guided = read_guided(value, Problem::AP)?;
    let from_p1 = guided.problem == Problem::P1;
    if !warm_starts(&guided.scenario, from_p1, s, known_ic) {
        let shape = |x: &Scenario, p1: bool| {
            format!(
                "{}, K = {}, m = {}, dimension {}",
                if p1 { "P1" } else { "AP" },
                x.intervals,
                x.m(),
                x.dimension
            )
        };
        return Err(Error::invalid(
            "warm_start",
            format!("its guidance is for {}", shape(&guided.scenario, from_p1)),
            format!(
                "a result of the same problem and shape ({})",
                shape(s, known_ic)
            ),
        ));
    }
    Ok(crate::optimize::Start {
        label: "warm start".into(),
        guidance: guided.guidance,
    })
}

/// Starts whose final cost equals this minimum's (to 10⁻⁶ relative), by label (mirror-image
/// minima have equal costs, so both list the starts of either).
fn reaching(ms: &Multistart, m: &Solution) -> Vec<String> {
    ms.runs
        .iter()
        .filter(|r| (r.cost - m.cost.total).abs() <= 1e-6 * (1.0 + m.cost.total.abs()))
        .map(|r| r.start.clone())
        .collect()
}

/// The distinct minima, briefly (the best first), and how many starts reached each.
fn minima_value(ms: &Multistart) -> Value {
    Value::Array(
        ms.minima
            .iter()
            .map(|m| {
                let mut v = json!({
                    "start": m.start,
                    "cost": m.cost,
                    "lambda_max": m.lambda_max,
                    "eigen_gap": m.eigen_gap,
                    "iterations": m.iterations,
                    "termination": m.termination,
                    "final_position": m.trajectory.last().cloned().unwrap_or_default(),
                    "starts_with_equal_cost": reaching(ms, m),
                });
                if let Some(of) = &m.image_of {
                    v["image_of"] = json!(of);
                }
                v
            })
            .collect(),
    )
}

/// Where a result came from, the `provenance` of every result file: the software and its
/// version, the git commit it was built from (`null` outside git; "-dirty" where the checkout
/// had uncommitted changes), the build (native or wasm), the time scheme and its steps per
/// guidance interval, the modes (per axis in 2D, and in all), the tolerances the solve was
/// held to, and its wall time in seconds.
pub fn provenance(s: &Scenario, options: &Options, seconds: f64) -> Value {
    let (scheme, steps) = crate::sweep::plan::TimeScheme::for_scenario(s);
    json!({
        "software": env!("CARGO_PKG_NAME"),
        "version": env!("CARGO_PKG_VERSION"),
        "commit": option_env!("DG_GIT_COMMIT"),
        "build": if cfg!(target_arch = "wasm32") { "wasm" } else { "native" },
        "time_scheme": scheme.label(),
        "steps_per_interval": steps,
        "modes": s.modes,
        "modes_in_all": s.n_modes(),
        "tolerances": {
            "cost_change": options.cost_tolerance,
            "cost_change_iterations": options.cost_iterations,
            "gradient_norm": options.gradient_tolerance,
            "max_iterations": options.max_iterations,
            "certificate_stationarity": crate::optimize::eigenspace::STATIONARITY_TOLERANCE,
            "time_error": crate::sweep::plan::time_tolerance(s),
            "eigen_gap": crate::optimize::GAP_TOLERANCE,
        },
        "crossing_step": options.crossing,
        "polish": options.polish,
        "symmetry": options.symmetry,
        "seconds": seconds,
    })
}

/// The axes of a sweep, in the CSV's order: each swept field's path and its values.
pub type SweepAxes = Vec<(String, Vec<f64>)>;

/// The provenance file of a sweep (`sweep --out F.csv` writes it beside the CSV, as
/// [`sweep_provenance_path`] names it; the Python package's `sweep(out=…)` too): the base
/// scenario, the axes swept (`{path, values}` each: `xi0`, `yi0`, `aic2`, or the fields of
/// `--grid`), the CSV's columns and rows, and [`provenance`] of the base scenario with the
/// sweep's wall time. A CSV stays plain (any reader takes it); where a point's fields change the
/// time plan or the modes (a grid over `modes`), the provenance is the base's.
pub fn sweep_provenance(
    base: &Scenario,
    options: &Options,
    axes: &SweepAxes,
    columns: &[String],
    rows: usize,
    seconds: f64,
) -> Value {
    let axes: Vec<Value> = axes
        .iter()
        .map(|(path, values)| json!({ "path": path, "values": values }))
        .collect();
    json!({
        "scenario": serde_json::from_str::<Value>(&base.to_json()).expect("a scenario is a JSON object"),
        "axes": axes,
        "columns": columns,
        "rows": rows,
        "provenance": provenance(base, options, seconds),
    })
}

/// Where a sweep's CSV `csv` keeps its provenance ([`sweep_provenance`]): beside it, its name's
/// `.csv` (if any) replaced by `.provenance.json` (`fig1.csv` → `fig1.provenance.json`).
pub fn sweep_provenance_path(csv: &std::path::Path) -> std::path::PathBuf {
    let name = csv
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = name.strip_suffix(".csv").unwrap_or(&name);
    csv.with_file_name(format!("{stem}.provenance.json"))
}

/// A multistart as a result object (keys in sorted order); `extra` fields (an object) are
/// added at top level. Its `provenance` is [`provenance`] under the default options unless
/// `extra` gives one (the CLI's, with the options it solved with).
pub fn result_value(s: &Scenario, ms: &Multistart, seconds: f64, extra: Option<Value>) -> Value {
    let mut v = serde_json::to_value(&ms.best).expect("a solution serialises");
    v["scenario"] = serde_json::from_str(&s.to_json()).expect("a scenario is a JSON object");
    v["minima"] = minima_value(ms);
    v["runs"] = serde_json::to_value(&ms.runs).expect("runs serialise");
    v["seconds"] = json!(seconds);
    v["provenance"] = provenance(s, &Options::default(), seconds);
    if let Some(Value::Object(fields)) = extra {
        for (k, x) in fields {
            v[k] = x;
        }
    }
    v
}

/// The result file's text: [`result_value`], pretty-printed, with a final newline.
pub fn result_json(s: &Scenario, ms: &Multistart, seconds: f64, extra: Option<Value>) -> String {
    serde_json::to_string_pretty(&result_value(s, ms, seconds, extra)).expect("a result serialises")
        + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_result_file_reads_back_as_its_scenario_and_lists_who_reached_each_minimum() {
        let s = Scenario::from_json(r#"{"modes": 4, "intervals": 6}"#).unwrap();
        let ms = crate::optimize::solve(
            &s,
            crate::Criterion::WorstCase,
            &[],
            crate::optimize::Options::default(),
        )
        .unwrap();
        let text = result_json(&s, &ms, 1.5, Some(json!({"explorer": {"workers": 2}})));
        let input = read_input(&serde_json::from_str(&text).unwrap()).unwrap();
        assert_eq!(
            (
                input.scenario.clone(),
                input.problem,
                input.cost,
                input.what
            ),
            (
                s.clone(),
                Some(Problem::AP),
                Some(ms.best.cost.total),
                "an AP result"
            )
        );
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["cost"]["total"], json!(ms.best.cost.total));
        assert_eq!(v["explorer"]["workers"], 2);
        let reached: usize = v["minima"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["starts_with_equal_cost"].as_array().unwrap().len())
            .sum();
        assert!(
            reached >= ms.runs.len(),
            "every start reached a listed minimum"
        );
        assert!(text.ends_with("}\n"));
    }

    #[test]
    fn a_results_guidance_and_initial_condition_are_read_with_errors_at_their_path() {
        let s = Scenario::from_json(r#"{"modes": 3, "intervals": 2}"#).unwrap();
        let ms = crate::optimize::solve(
            &s,
            crate::Criterion::WorstCase,
            &[],
            crate::optimize::Options::default(),
        )
        .unwrap();
        let v: Value = serde_json::from_str(&result_json(&s, &ms, 1.0, None)).unwrap();
        let g = read_guided(&v, Problem::AP).unwrap();
        assert_eq!(g.guidance, ms.best.flat_guidance());
        assert_eq!(g.z0, ms.best.worst_case_ic);
        assert_eq!((g.problem, g.scenario), (Problem::AP, s));
        let compare = json!({"ap": v.clone(), "p1": {"scenario": {}, "guidance": [[0.0]]}});
        assert_eq!(
            read_guided(&compare, Problem::AP).unwrap().guidance,
            g.guidance
        );
        let e = read_guided(&compare, Problem::P1).unwrap_err().to_string();
        assert!(
            e.starts_with("p1.guidance: got 1 rows; allowed: 100 rows"),
            "{e}"
        );
        let mut bad = v.clone();
        bad["guidance"][1] = json!([1.0, 2.0]);
        let e = read_guided(&bad, Problem::AP).unwrap_err().to_string();
        assert!(e.starts_with("guidance[1]: not a row"), "{e}");
        let mut bad = v.clone();
        bad.as_object_mut().unwrap().remove("worst_case_ic");
        let e = read_guided(&bad, Problem::AP).unwrap_err().to_string();
        assert_eq!(
            e,
            "worst_case_ic: missing; allowed: 3 finite numbers (AP's worst-case initial condition)"
        );
        let mut p1 = v;
        p1["problem"] = json!("P1");
        let e = read_guided(&p1, Problem::AP).unwrap_err().to_string();
        assert!(
            e.starts_with("scenario.initial_condition: is missing"),
            "{e}"
        );
    }

    #[test]
    fn a_warm_start_needs_the_same_problem_and_guidance_shape() {
        let s = |t: &str| Scenario::from_json(t).unwrap();
        let base = s(r#"{"intervals": 10}"#);
        assert!(warm_starts(
            &base,
            false,
            &s(r#"{"intervals": 10, "modes": 9}"#),
            false
        ));
        assert!(!warm_starts(&base, false, &base, true), "AP to P1 is cold");
        assert!(!warm_starts(
            &base,
            false,
            &s(r#"{"intervals": 11}"#),
            false
        ));
        let two = s(r#"{"intervals": 10, "actuators": [{}, {"start": 0.2}]}"#);
        assert!(!warm_starts(&base, false, &two, false));
        let square = s(r#"{"intervals": 10, "dimension": 2}"#);
        assert!(!warm_starts(&base, false, &square, false));
    }

    #[test]
    fn inputs_are_read_by_one_rule_and_errors_name_the_path_in_the_file() {
        let read = |t: &str| read_input(&serde_json::from_str(t).unwrap());
        assert_eq!(read(r#"{"modes": 6}"#).unwrap().what, "a scenario");
        let compare =
            read(r#"{"ap": {"scenario": {"modes": 5}, "cost": {"total": 2}}, "p1": {}}"#).unwrap();
        assert_eq!(
            (compare.scenario.modes, compare.cost, compare.path),
            (5, Some(2.0), "ap.scenario.")
        );
        for (text, want) in [
            (r#"{"scenario": {"modes": 0}}"#, "scenario.modes: got 0"),
            (
                r#"{"ap": {"scenario": {"modes": 99}}, "p1": {}}"#,
                "ap.scenario.modes: got 99",
            ),
            (
                r#"{"scenario": {}, "problem": "P2"}"#,
                "problem: is neither; allowed: \"AP\" or \"P1\"",
            ),
            (
                r#"{"scenario": {}, "problem": "P1"}"#,
                "scenario.initial_condition: is missing",
            ),
        ] {
            let e = read(text).unwrap_err().to_string();
            assert!(e.starts_with(want), "{text}: {e}");
        }
    }
}
