//! The result file: what `diffusion-guidance solve --out` writes and the page exports, from
//! one function, so the two are the same bytes for the same result. The best solution's
//! fields at top level, then `scenario` (complete), `minima` (briefly), `runs` and `seconds`,
//! and whatever the writer adds about itself (the page: `explorer`). A result file is also a
//! scenario input ([`crate::Scenario::from_json`] reads it through its `scenario` field).

use serde_json::{json, Value};

use crate::optimize::{Multistart, Solution};
use crate::scenario::Scenario;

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
                json!({
                    "start": m.start,
                    "cost": m.cost,
                    "lambda_max": m.lambda_max,
                    "eigen_gap": m.eigen_gap,
                    "iterations": m.iterations,
                    "termination": m.termination,
                    "final_position": m.trajectory.last().cloned().unwrap_or_default(),
                    "starts_with_equal_cost": reaching(ms, m),
                })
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
        assert_eq!(Scenario::from_json(&text).unwrap(), s);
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
}
