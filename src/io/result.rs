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
use crate::optimize::{Multistart, Problem, Solution};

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

/// A multistart as a result object (keys in sorted order); `extra` fields (an object) are
/// added at top level.
pub fn result_value(s: &Scenario, ms: &Multistart, seconds: f64, extra: Option<Value>) -> Value {
    let mut v = serde_json::to_value(&ms.best).expect("a solution serialises");
    v["scenario"] = serde_json::from_str(&s.to_json()).expect("a scenario is a JSON object");
    v["minima"] = minima_value(ms);
    v["runs"] = serde_json::to_value(&ms.runs).expect("runs serialise");
    v["seconds"] = json!(seconds);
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
