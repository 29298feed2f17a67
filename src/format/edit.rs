//! Edits of a scenario's JSON by path, `PATH=VALUE` (the CLI's `--set`, the Python package's
//! keyword edits): `modes=6`, `actuators[1].start=[0.3,0.7]`, `advection[0]=0.5`. The value is
//! JSON; the edited scenario is then validated as any other, so a bad value gets the field's
//! own error with its path and range.
//!
//! A path is keys separated by `.`, each optionally followed by `[i]` indices. An index may be
//! one past the end of a list, which appends (`actuators[1].start=0.7` on a one-actuator
//! scenario adds a second actuator with that start and every other field its default; where
//! the scenario omits its team, `actuators[i]` edits the default team).

use serde_json::{Map, Value};

use super::scenario::{Scenario, MAX_ACTUATORS, MAX_SCENARIO_BYTES};
use crate::error::{Error, Result};

/// The longest path accepted, in characters.
pub const MAX_PATH_CHARS: usize = 200;

/// The largest list index a path may name: past any list a scenario may hold
/// ([`MAX_ACTUATORS`] actuators; a list of coefficients or samples is given whole instead).
pub const MAX_INDEX: usize = MAX_ACTUATORS;

/// One step of a path: a key of an object or an index of a list.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// The error of an assignment to `path`: "--set PATH: got PROBLEM; allowed: ALLOWED".
fn bad(path: &str, problem: impl Into<String>, allowed: &str) -> Error {
    Error::invalid(
        format!("--set {path}"),
        format!("got {}", problem.into()),
        allowed,
    )
}

const PATH_ALLOWED: &str =
    "keys joined by '.', each with optional [i] indices, e.g. actuators[0].start";

fn steps(path: &str) -> Result<Vec<Step>> {
    if path.is_empty() || path.chars().count() > MAX_PATH_CHARS {
        return Err(bad(
            path,
            format!("a path of {} characters", path.chars().count()),
            &format!("1 to {MAX_PATH_CHARS} characters: {PATH_ALLOWED}"),
        ));
    }
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        let valid_key =
            !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !valid_key {
            return Err(bad(path, format!("the key {key:?}"), PATH_ALLOWED));
        }
        out.push(Step::Key(key.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .filter(|_| rest.starts_with('['))
                .ok_or_else(|| bad(path, format!("{rest:?}"), PATH_ALLOWED))?;
            let index: usize = rest[1..close]
                .parse()
                .ok()
                .filter(|&i| i <= MAX_INDEX)
                .ok_or_else(|| {
                    bad(
                        path,
                        format!("the index {:?}", &rest[1..close]),
                        &format!("a whole number in [0, {MAX_INDEX}]"),
                    )
                })?;
            out.push(Step::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

/// Sets `PATH=VALUE` (`assignment`) in `root`, creating objects and appending list entries
/// on the way as needed. Errors name the assignment; what the value means is checked when
/// the scenario is validated.
pub fn set(root: &mut Value, assignment: &str) -> Result<()> {
    let (path, text) = assignment.split_once('=').ok_or_else(|| {
        bad(
            assignment,
            "no '='".to_string(),
            "PATH=VALUE, e.g. modes=6 or actuators[0].start=0.3",
        )
    })?;
    let path = path.trim();
    let steps = steps(path)?;
    let value: Value =
        super::parse::json_within(text.trim(), MAX_SCENARIO_BYTES).map_err(|_| {
            bad(
                path,
                format!("the value {:?}, which is not JSON", truncate(text.trim())),
                "a JSON value: a number, true/false, a list [..] or an object {..}",
            )
        })?;
    let mut at = root;
    for (k, step) in steps.iter().enumerate() {
        let last = k + 1 == steps.len();
        let at_top = k == 0;
        let next_is_index = matches!(steps.get(k + 1), Some(Step::Index(_)));
        let fresh = || {
            if next_is_index {
                Value::Array(Vec::new())
            } else {
                Value::Object(Map::new())
            }
        };
        at = match step {
            Step::Key(key) => {
                let obj = at.as_object_mut().ok_or_else(|| {
                    bad(
                        path,
                        format!("the key {key} of a value that is not an object"),
                        PATH_ALLOWED,
                    )
                })?;
                if last {
                    obj.insert(key.clone(), value);
                    return Ok(());
                }
                if key == "actuators" && at_top && !obj.contains_key(key) {
                    // An omitted team is the default one: its actuators, each with every
                    // field at its default.
                    let team = Scenario::default().actuators.len();
                    obj.insert(
                        key.clone(),
                        Value::Array(vec![Value::Object(Map::new()); team]),
                    );
                }
                obj.entry(key.clone()).or_insert_with(fresh)
            }
            Step::Index(i) => {
                let arr = at.as_array_mut().ok_or_else(|| {
                    bad(
                        path,
                        format!("[{i}] of a value that is not a list"),
                        PATH_ALLOWED,
                    )
                })?;
                if *i > arr.len() {
                    return Err(bad(
                        path,
                        format!("[{i}] of a list of {}", arr.len()),
                        &format!("an index in [0, {}] (one past the end appends)", arr.len()),
                    ));
                }
                if *i == arr.len() {
                    arr.push(fresh());
                }
                if last {
                    arr[*i] = value;
                    return Ok(());
                }
                &mut arr[*i]
            }
        };
    }
    unreachable!("a path has at least one step")
}

/// The object of `root` a scenario edit applies to: a result's `scenario` (both halves' for a
/// `compare` result, `{ap, p1}`), else `root` itself.
pub fn scenario_objects(root: &mut Value) -> Vec<&mut Value> {
    let result = root.get("scenario").is_some();
    let halves = root.get("ap").is_some() && root.get("p1").is_some();
    if result {
        return root.get_mut("scenario").into_iter().collect();
    }
    if halves {
        if let Value::Object(obj) = root {
            return obj
                .iter_mut()
                .filter(|(k, _)| *k == "ap" || *k == "p1")
                .filter_map(|(_, half)| half.get_mut("scenario"))
                .collect();
        }
    }
    vec![root]
}

/// Applies every assignment in turn to the scenario of `root` ([`scenario_objects`]).
pub fn apply(root: &mut Value, assignments: &[String]) -> Result<()> {
    for a in assignments {
        for target in scenario_objects(root) {
            set(target, a)?;
        }
    }
    Ok(())
}

fn truncate(text: &str) -> String {
    let t: String = text.chars().take(40).collect();
    if t.len() < text.len() {
        format!("{t}…")
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_path_sets_creates_and_appends() {
        let mut v = json!({"modes": 14, "actuators": [{"start": 0.5}]});
        set(&mut v, "modes=6").unwrap();
        set(&mut v, "actuators[0].half_width = 0.1").unwrap();
        set(&mut v, "actuators[1].start=0.7").unwrap();
        set(&mut v, "advection=[0.5, 0]").unwrap();
        set(&mut v, "advection[1]=0.25").unwrap();
        assert_eq!(
            v,
            json!({"modes": 6, "advection": [0.5, 0.25],
                   "actuators": [{"start": 0.5, "half_width": 0.1}, {"start": 0.7}]})
        );
        // an omitted team is the default one (the paper's single actuator)
        let mut paper = json!({});
        set(&mut paper, "actuators[1].start=0.7").unwrap();
        assert_eq!(paper, json!({"actuators": [{}, {"start": 0.7}]}));
        let team = crate::validate_value(&paper).unwrap();
        assert_eq!(team.actuators[0], Scenario::default().actuators[0]);
        // then validated as any scenario: the edit's field gets its own error
        let mut bad_modes = json!({});
        set(&mut bad_modes, "modes=0").unwrap();
        let e = crate::validate_value(&bad_modes).unwrap_err().to_string();
        assert!(
            e.starts_with("modes: got 0; allowed: a whole number in [1, 64]"),
            "{e}"
        );
    }

    #[test]
    fn a_bad_assignment_names_itself_and_what_is_allowed() {
        for (a, says) in [
            ("modes", "--set modes: got no '='; allowed: PATH=VALUE"),
            (
                "modes=six",
                "--set modes: got the value \"six\", which is not JSON",
            ),
            ("=3", "--set : got a path of 0 characters"),
            (
                "actuators[3].start=0.1",
                "--set actuators[3].start: got [3] of a list of 1; allowed: an index in [0, 1]",
            ),
            (
                "actuators[99999].start=0.1",
                "--set actuators[99999].start: got the index \"99999\"",
            ),
            (
                "modes[0]=1",
                "--set modes[0]: got [0] of a value that is not a list",
            ),
            ("a b=1", "--set a b: got the key \"a b\""),
        ] {
            let mut v = json!({"modes": 14, "actuators": [{"start": 0.5}]});
            let e = set(&mut v, a).unwrap_err().to_string();
            assert!(e.starts_with(says), "{a}: {e}");
        }
    }

    #[test]
    fn an_edit_of_a_result_applies_to_its_scenario() {
        let mut result = json!({"scenario": {"modes": 14}, "guidance": [[0.0]]});
        apply(&mut result, &["modes=6".to_string()]).unwrap();
        assert_eq!(result["scenario"]["modes"], 6);
        let mut both = json!({"ap": {"scenario": {}}, "p1": {"scenario": {}}});
        apply(&mut both, &["horizon=2".to_string()]).unwrap();
        assert_eq!(
            (
                both["ap"]["scenario"]["horizon"].clone(),
                both["p1"]["scenario"]["horizon"].clone()
            ),
            (json!(2), json!(2))
        );
    }
}
