//! Reading the scenario format: every field through the tables of [`crate::format::scenario`], so
//! that every error names the offending field with its full path (`actuators[1].half_width`)
//! and the allowed range. Parsing is done by hand from a [`serde_json::Value`] for that reason.

use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::format::field::{fmt_num, Field};
use crate::format::scenario::{
    actuator_fields, actuator_keys, top_fields, top_keys, Actuator, InitialCondition, Scenario,
    FORMAT_VERSION, IC_KINDS, MAX_ACTUATORS, MAX_MODES_2D, MAX_SAMPLES, MAX_SCENARIO_BYTES,
};

/// A JSON value in words, for an error: `got 3`, `got a list of 2 values`.
pub(crate) fn describe_value(v: &Value) -> String {
    let s = match v {
        Value::String(s) => {
            let short: String = s.chars().take(40).collect();
            format!("the string {short:?}")
        }
        Value::Array(a) => format!("a list of {} values", a.len()),
        Value::Object(_) => "an object".to_string(),
        Value::Bool(b) => format!("{b}"),
        Value::Null => "null".to_string(),
        Value::Number(n) => n.as_f64().map(fmt_num).unwrap_or_else(|| n.to_string()),
    };
    format!("got {s}")
}

/// The paper's symbols and other names people write for a field, and the field's key.
const ALIASES: [(&str, &str); 16] = [
    ("xi0", "start"),
    ("xi_0", "start"),
    ("ξ0", "start"),
    ("ξ₀", "start"),
    ("a_ic2", "ic_norm_squared"),
    ("aic2", "ic_norm_squared"),
    ("a_ic", "ic_norm_squared"),
    ("n", "modes"),
    ("k", "intervals"),
    ("a", "diffusivity"),
    ("t_f", "horizon"),
    ("tf", "horizon"),
    ("v", "advection"),
    ("velocity", "advection"),
    ("z0", "initial_condition"),
    ("width", "half_width"),
];

/// The allowed key an unknown `key` most likely meant: the key its symbol names
/// ([`ALIASES`], any case), else the nearest by edit distance within a third of its length
/// (at least 1, at most 3 edits).
fn suggest(key: &str, allowed: &[&'static str]) -> Option<String> {
    let lower = key.to_lowercase();
    if let Some((_, k)) = ALIASES
        .iter()
        .find(|(alias, k)| *alias == lower && allowed.contains(k))
    {
        return Some((*k).to_string());
    }
    let limit = (lower.chars().count() / 3).clamp(1, 3);
    allowed
        .iter()
        .map(|k| (edit_distance(&lower, k), *k))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k.to_string())
}

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

fn check_keys(obj: &Map<String, Value>, allowed: &[&'static str], prefix: &str) -> Result<()> {
    for key in obj.keys() {
        if !allowed.contains(&key.as_str()) {
            let short: String = key.chars().take(40).collect();
            return Err(Error::UnknownField {
                field: format!("{prefix}{short}"),
                allowed: allowed.join(", "),
                suggestion: suggest(key, allowed),
            });
        }
    }
    Ok(())
}

/// Reads one number of field `f` at `path` (`what` names the list form in 2D errors).
fn read_number<T>(v: &Value, f: &Field<T>, path: &str, allowed: &str) -> Result<f64> {
    let x = v
        .as_f64()
        .ok_or_else(|| Error::invalid(path, describe_value(v), allowed))?;
    if !f.range.contains(x) {
        return Err(Error::invalid(path, format!("got {}", fmt_num(x)), allowed));
    }
    Ok(x)
}

/// Reads the numeric field `f` of `obj` (its default when absent); `prefix` is the object's
/// path (`actuators[1].`). A per-axis field is a number in 1D and a list `[x, y]` in 2D
/// (returned as (x, Some(y))).
fn read_field<T>(
    obj: &Map<String, Value>,
    f: &Field<T>,
    prefix: &str,
    dimension: usize,
) -> Result<(f64, Option<f64>)> {
    let two = f.per_axis && dimension == 2;
    let Some(v) = obj.get(f.key) else {
        return Ok((f.default, two.then_some(f.default)));
    };
    let path = format!("{prefix}{}", f.key);
    if !two {
        let allowed = if f.per_axis {
            format!("{} (one number: dimension is 1)", f.allowed)
        } else {
            f.allowed.clone()
        };
        return Ok((read_number(v, f, &path, &allowed)?, None));
    }
    let allowed = format!(
        "a list [x, y] of two numbers, each {} (dimension is 2)",
        f.allowed
    );
    match v.as_array() {
        Some(a) if a.len() == 2 => Ok((
            read_number(&a[0], f, &format!("{path}[0]"), &f.allowed)?,
            Some(read_number(&a[1], f, &format!("{path}[1]"), &f.allowed)?),
        )),
        _ => Err(Error::invalid(path, describe_value(v), allowed)),
    }
}

/// Reads every field of `table` from `obj` into `target`; the y component of a per-axis
/// field goes to its y accessor, or else into `twin` (an actuator's y twin).
fn read_fields<T>(
    obj: &Map<String, Value>,
    table: &[Field<T>],
    prefix: &str,
    dimension: usize,
    target: &mut T,
    mut twin: Option<&mut T>,
) -> Result<()> {
    for f in table {
        let (x, y) = read_field(obj, f, prefix, dimension)?;
        f.set(target, x);
        if let Some(y) = y {
            match (&f.y, twin.as_deref_mut()) {
                (Some(_), _) => f.set_y(target, y),
                (None, Some(t)) => f.set(t, y),
                (None, None) => {}
            }
        }
    }
    Ok(())
}

fn read_numbers(v: &Value, path: &str, min_len: usize, max_len: usize) -> Result<Vec<f64>> {
    let allowed = if min_len == max_len {
        format!("a list of exactly {min_len} finite numbers")
    } else {
        format!("a list of {min_len} to {max_len} finite numbers")
    };
    let arr = v
        .as_array()
        .ok_or_else(|| Error::invalid(path, describe_value(v), allowed.clone()))?;
    if arr.len() < min_len || arr.len() > max_len {
        return Err(Error::invalid(
            path,
            format!(
                "got {} value{}",
                arr.len(),
                if arr.len() == 1 { "" } else { "s" }
            ),
            allowed,
        ));
    }
    arr.iter()
        .enumerate()
        .map(|(i, x)| match x.as_f64() {
            Some(f) if f.is_finite() && f.abs() <= 1e12 => Ok(f),
            _ => Err(Error::invalid(
                format!("{path}[{i}]"),
                describe_value(x),
                "a finite number of magnitude at most 1e12",
            )),
        })
        .collect()
}

/// A 2D sample grid: 2 or more rows of equal length 2 or more, at most [`MAX_SAMPLES`]
/// values in all.
fn read_grid(v: &Value) -> Result<Vec<Vec<f64>>> {
    let path = "initial_condition.samples";
    let allowed = format!(
        "a list of at least 2 rows, each a list of the same number (at least 2) of finite numbers, at most {MAX_SAMPLES} values in all (dimension is 2)"
    );
    let rows = v
        .as_array()
        .ok_or_else(|| Error::invalid(path, describe_value(v), allowed.clone()))?;
    if rows.len() < 2 || rows.len() > MAX_SAMPLES / 2 {
        return Err(Error::invalid(
            path,
            format!("got {} rows", rows.len()),
            allowed,
        ));
    }
    let width = match rows[0].as_array() {
        Some(r) => r.len(),
        None => {
            return Err(Error::invalid(
                format!("{path}[0]"),
                format!("{} (a number, as in 1D)", describe_value(&rows[0])),
                allowed,
            ))
        }
    };
    if width < 2 || width.saturating_mul(rows.len()) > MAX_SAMPLES {
        return Err(Error::invalid(
            path,
            format!("got {} rows of {width} values", rows.len()),
            allowed,
        ));
    }
    rows.iter()
        .enumerate()
        .map(|(j, r)| read_numbers(r, &format!("{path}[{j}]"), width, width))
        .collect()
}

/// Reads actuator i, and in 2D its y twin ([`Scenario::actuators_y`]).
fn parse_actuator(v: &Value, i: usize, dimension: usize) -> Result<(Actuator, Actuator)> {
    let prefix = format!("actuators[{i}].");
    let obj = v.as_object().ok_or_else(|| {
        Error::invalid(
            format!("actuators[{i}]"),
            describe_value(v),
            "an object with the actuator's fields",
        )
    })?;
    check_keys(obj, &actuator_keys(), &prefix)?;
    let mut a = Actuator::default();
    let mut twin = Actuator::default();
    read_fields(
        obj,
        actuator_fields(),
        &prefix,
        dimension,
        &mut a,
        Some(&mut twin),
    )?;
    Ok((a, twin))
}

/// Reads JSON text of at most [`MAX_SCENARIO_BYTES`] bytes (the size is checked first).
pub fn json_value(text: &str) -> Result<Value> {
    json_within(text, MAX_SCENARIO_BYTES)
}

/// Reads JSON text of at most `limit` bytes (the size is checked first).
pub fn json_within(text: &str, limit: usize) -> Result<Value> {
    if text.len() > limit {
        return Err(Error::Json {
            message: format!(
                "the text is {} bytes; at most {limit} bytes are accepted",
                text.len()
            ),
        });
    }
    serde_json::from_str(text).map_err(|e| Error::Json {
        message: e.to_string(),
    })
}

impl Scenario {
    /// Parses and validates a scenario from JSON text.
    ///
    /// A scenario only; a result file (whose `scenario` field holds one) is read by
    /// [`crate::io::result::read_input`], which [`crate::validate`] uses.
    pub fn from_json(text: &str) -> Result<Scenario> {
        Scenario::from_value(&json_value(text)?)
    }

    /// Validates a scenario given as a JSON value (see [`Scenario::from_json`]).
    pub fn from_value(value: &Value) -> Result<Scenario> {
        let obj = value
            .as_object()
            .ok_or_else(|| Error::invalid("scenario", describe_value(value), "a JSON object"))?;
        check_keys(obj, &top_keys(), "")?;
        let version = match obj.get("version") {
            None => FORMAT_VERSION,
            // 1.0 is 1, as for every whole-number field (a JavaScript writer may not tell them apart).
            Some(v) if v.as_f64() == Some(f64::from(FORMAT_VERSION)) => FORMAT_VERSION,
            Some(v) => {
                return Err(Error::invalid(
                    "version",
                    format!(
                        "{} (this is format version {FORMAT_VERSION}; the scenario may come from a newer release)",
                        describe_value(v)
                    ),
                    format!("{FORMAT_VERSION}"),
                ))
            }
        };
        let mut scenario = Scenario {
            version,
            ..Scenario::default()
        };
        // The dimension first: it decides how the per-axis fields are written.
        let dim_field = top_fields()
            .iter()
            .find(|f| f.key == "dimension")
            .expect("the table has a dimension");
        let dimension = read_field(obj, dim_field, "", 1)?.0 as usize;
        read_fields(obj, top_fields(), "", dimension, &mut scenario, None)?;
        let modes = scenario.modes;
        if dimension == 2 && modes > MAX_MODES_2D {
            return Err(Error::invalid(
                "modes",
                format!("got {modes} with dimension 2"),
                format!("a whole number in [1, {MAX_MODES_2D}] when dimension is 2 (N = modes²)"),
            ));
        }
        let n_total = modes.pow(dimension as u32);
        let pairs: Vec<(Actuator, Actuator)> = match obj.get("actuators") {
            None => vec![(Actuator::default(), Actuator::default())],
            Some(v) => {
                let allowed = format!("a list of 1 to {MAX_ACTUATORS} actuator objects");
                let arr = v.as_array().ok_or_else(|| {
                    Error::invalid("actuators", describe_value(v), allowed.clone())
                })?;
                if arr.is_empty() || arr.len() > MAX_ACTUATORS {
                    return Err(Error::invalid(
                        "actuators",
                        format!("got {} actuators", arr.len()),
                        allowed,
                    ));
                }
                arr.iter()
                    .enumerate()
                    .map(|(i, a)| parse_actuator(a, i, dimension))
                    .collect::<Result<Vec<_>>>()?
            }
        };
        let initial_condition = match obj.get("initial_condition") {
            None | Some(Value::Null) => None,
            Some(v) => {
                let allowed = "an object with exactly one of `coefficients` or `samples`";
                let ic = v.as_object().ok_or_else(|| {
                    Error::invalid("initial_condition", describe_value(v), allowed)
                })?;
                check_keys(
                    ic,
                    &IC_KINDS.iter().map(|k| k.key).collect::<Vec<_>>(),
                    "initial_condition.",
                )?;
                match (ic.get("coefficients"), ic.get("samples")) {
                    (Some(c), None) => Some(InitialCondition::Coefficients(read_numbers(
                        c,
                        "initial_condition.coefficients",
                        n_total,
                        n_total,
                    )?)),
                    (None, Some(s)) if dimension == 1 => {
                        if s.as_array().is_some_and(|a| a.iter().any(|r| r.is_array())) {
                            return Err(Error::invalid(
                                "initial_condition.samples",
                                "got a list of rows (a 2D grid) with dimension 1",
                                format!("a list of 2 to {MAX_SAMPLES} finite numbers (dimension is 1; rows need dimension 2)"),
                            ));
                        }
                        Some(InitialCondition::Samples(read_numbers(
                            s,
                            "initial_condition.samples",
                            2,
                            MAX_SAMPLES,
                        )?))
                    }
                    (None, Some(s)) => Some(InitialCondition::Grid(read_grid(s)?)),
                    _ => {
                        return Err(Error::invalid(
                            "initial_condition",
                            "got neither or both",
                            allowed,
                        ))
                    }
                }
            }
        };
        scenario.actuators = pairs.iter().map(|p| p.0.clone()).collect();
        scenario.actuators_y = if dimension == 2 {
            pairs.into_iter().map(|p| p.1).collect()
        } else {
            Vec::new()
        };
        scenario.initial_condition = initial_condition;
        scenario.validate()?;
        Ok(scenario)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn err(text: &str) -> String {
        Scenario::from_json(text).unwrap_err().to_string()
    }

    #[test]
    fn empty_object_is_the_papers_example() {
        let s = Scenario::from_json("{}").unwrap();
        assert_eq!(s, Scenario::default());
        assert_eq!(s.modes, 14);
        assert_eq!(s.actuators[0].half_width, 0.005);
    }

    #[test]
    fn version_one_may_be_written_as_a_float() {
        assert_eq!(
            Scenario::from_json(r#"{"version": 1.0}"#).unwrap(),
            Scenario::default()
        );
    }

    #[test]
    fn written_scenario_reads_back_identically() {
        let mut s = Scenario::default();
        s.actuators.push(Actuator {
            start: 0.2,
            drift: -0.3,
            ..Actuator::default()
        });
        s.initial_condition = Some(InitialCondition::Samples(vec![0.0, 1.0, 0.0]));
        assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    }

    #[test]
    fn an_unknown_field_suggests_the_field_it_most_likely_meant() {
        for (text, field, meant) in [
            (r#"{"interval": 50}"#, "interval", Some("intervals")),
            (r#"{"mode": 6}"#, "mode", Some("modes")),
            (r#"{"N": 6}"#, "N", Some("modes")),
            (r#"{"aic2": 3}"#, "aic2", Some("ic_norm_squared")),
            (
                r#"{"actuators": [{"xi0": 0.3}]}"#,
                "actuators[0].xi0",
                Some("start"),
            ),
            (
                r#"{"actuators": [{"halfwidth": 0.1}]}"#,
                "actuators[0].halfwidth",
                Some("half_width"),
            ),
            (r#"{"colour": 1}"#, "colour", None),
            (r#"{"xi0": 0.3}"#, "xi0", None),
        ] {
            let e = Scenario::from_json(text).unwrap_err();
            let Error::UnknownField {
                field: f,
                suggestion,
                ..
            } = &e
            else {
                panic!("{text}: {e}")
            };
            assert_eq!(
                (f.as_str(), suggestion.as_deref()),
                (field, meant),
                "{text}"
            );
            let hint = meant
                .map(|m| format!(" (did you mean {m}?)"))
                .unwrap_or_default();
            assert!(
                e.to_string()
                    .starts_with(&format!("{field}: unknown field{hint}; allowed")),
                "{e}"
            );
        }
    }

    #[test]
    fn every_field_error_names_the_field_and_range() {
        let cases: &[(&str, &str)] = &[
            (
                "[]",
                "scenario: got a list of 0 values; allowed: a JSON object",
            ),
            (
                r#"{"modes": 0}"#,
                "modes: got 0; allowed: a whole number in [1, 64]",
            ),
            (
                r#"{"modes": 65}"#,
                "modes: got 65; allowed: a whole number in [1, 64]",
            ),
            (
                r#"{"modes": 2.5}"#,
                "modes: got 2.5; allowed: a whole number in [1, 64]",
            ),
            (
                r#"{"intervals": "ten"}"#,
                "intervals: got the string \"ten\"",
            ),
            (
                r#"{"intervals": 1001}"#,
                "allowed: a whole number in [1, 1000]",
            ),
            (
                r#"{"diffusivity": 0}"#,
                "diffusivity: got 0; allowed: a number in (0, 1]",
            ),
            (r#"{"diffusivity": -1}"#, "diffusivity: got -1"),
            (
                r#"{"horizon": 1e300}"#,
                "horizon: got 1e300; allowed: a number in (0, 100]",
            ),
            (
                r#"{"state_weight": -1}"#,
                "state_weight: got -1; allowed: a number in [0, 1e6]",
            ),
            (r#"{"terminal_weight": null}"#, "terminal_weight: got null"),
            (
                r#"{"ic_norm_squared": 0}"#,
                "ic_norm_squared: got 0; allowed: a number in (0, 1e6]",
            ),
            (
                r#"{"version": 2}"#,
                "version: got 2 (this is format version 1",
            ),
            (
                r#"{"version": 1.5}"#,
                "version: got 1.5 (this is format version 1",
            ),
            (
                r#"{"colour": 1}"#,
                "colour: unknown field; allowed fields here: version, modes",
            ),
            (
                r#"{"actuators": []}"#,
                "actuators: got 0 actuators; allowed: a list of 1 to 8",
            ),
            (r#"{"actuators": {}}"#, "actuators: got an object"),
            (
                r#"{"actuators": [1]}"#,
                "actuators[0]: got 1; allowed: an object",
            ),
            (
                r#"{"actuators": [{}, {"half_width": 0}]}"#,
                "actuators[1].half_width: got 0; allowed: a number in [0.0001, 0.5]",
            ),
            (
                r#"{"actuators": [{"start": 3}]}"#,
                "actuators[0].start: got 3; allowed: a number in [-1, 2]",
            ),
            (r#"{"actuators": [{"gain": 1e4}]}"#, "actuators[0].gain"),
            (
                r#"{"actuators": [{"control_weight": 0}]}"#,
                "actuators[0].control_weight: got 0",
            ),
            (
                r#"{"actuators": [{"drift": 60}]}"#,
                "actuators[0].drift: got 60",
            ),
            (
                r#"{"horizon": 10, "actuators": [{"drift": 6}]}"#,
                "actuators[0].drift: |drift| × horizon = 60",
            ),
            (
                r#"{"actuators": [{"steering": true}]}"#,
                "actuators[0].steering: got true",
            ),
            (
                r#"{"actuators": [{"guidance_weight": 0}]}"#,
                "actuators[0].guidance_weight",
            ),
            (
                r#"{"actuators": [{"position_weight": -1}]}"#,
                "actuators[0].position_weight",
            ),
            (
                r#"{"actuators": [{"terminal_position_weight": -1}]}"#,
                "actuators[0].terminal_position_weight",
            ),
            (
                r#"{"actuators": [{"target": 1.5}]}"#,
                "actuators[0].target: got 1.5; allowed: a number in [0, 1]",
            ),
            (
                r#"{"actuators": [{"speed": 1}]}"#,
                "actuators[0].speed: unknown field",
            ),
            (
                r#"{"initial_condition": {"coefficients": [1]}}"#,
                "initial_condition.coefficients: got 1 value; allowed: a list of exactly 14 finite numbers",
            ),
            (
                r#"{"initial_condition": {"samples": [1]}}"#,
                "initial_condition.samples: got 1 value;",
            ),
            (
                r#"{"initial_condition": {"samples": [1, "x"]}}"#,
                "initial_condition.samples[1]: got the string",
            ),
            (
                r#"{"initial_condition": {}}"#,
                "initial_condition: got neither or both",
            ),
            (
                r#"{"initial_condition": {"formula": "x"}}"#,
                "initial_condition.formula: unknown field",
            ),
            (r#"{"initial_condition": 3}"#, "initial_condition: got 3"),
            ("{", "scenario is not valid JSON"),
        ];
        for (text, want) in cases {
            let got = err(text);
            assert!(
                got.contains(want),
                "{text}: {got:?} does not contain {want:?}"
            );
        }
    }

    #[test]
    fn oversized_text_is_rejected_before_parsing() {
        let text = format!("{{\"modes\": 14{}}}", " ".repeat(MAX_SCENARIO_BYTES));
        assert!(err(&text).contains("bytes are accepted"));
    }
}
