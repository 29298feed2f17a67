//! The scenario format: the public contract shared by files, the CLI and share links.
//!
//! A scenario is a JSON object whose fields are all optional; the defaults are the paper's
//! numerical example (Section IV-A), so `{}` is that example. Parsing is done by hand from a
//! [`serde_json::Value`] so that every error names the offending field with its full path
//! (`actuators[1].half_width`) and the allowed range.
//!
//! # Bounds
//! Sizes are bounded so that no scenario can freeze a browser tab or exhaust memory:
//!
//! | quantity | bound |
//! |---|---|
//! | scenario text | [`MAX_SCENARIO_BYTES`] bytes |
//! | `modes` N | 1 ..= [`MAX_MODES`] |
//! | `intervals` K | 1 ..= [`MAX_INTERVALS`] |
//! | `actuators` m | 1 ..= [`MAX_ACTUATORS`] |
//! | `initial_condition.samples` | 2 ..= [`MAX_SAMPLES`] |
//! | Riccati work N²·(time steps) | ≤ [`MAX_TAPE_ENTRIES`] (the stored sweep is 4 N² values a step) |

use serde::Serialize;
use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::schema::{self, fmt_num, Field};

/// The format version this library reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// Largest scenario text accepted, in bytes.
pub const MAX_SCENARIO_BYTES: usize = 1 << 20;
/// Largest number of sine modes N.
pub const MAX_MODES: usize = 64;
/// Largest number of guidance intervals K.
pub const MAX_INTERVALS: usize = 1000;
/// Largest number of actuators m.
pub const MAX_ACTUATORS: usize = 8;
/// Largest number of initial-condition samples.
pub const MAX_SAMPLES: usize = 10_001;
/// Bound on N² × (number of RK4 steps): the Riccati tape holds four N×N matrices per step,
/// so this caps it at 4 × 8 bytes × 2²³ = 256 MiB.
pub const MAX_TAPE_ENTRIES: usize = 1 << 23;

/// One mobile actuator: its motion ξ' = αξ + βp, its footprint and its costs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Actuator {
    /// Initial position ξ0.
    pub start: f64,
    /// Input gain b.
    pub gain: f64,
    /// Control weight R_ii.
    pub control_weight: f64,
    /// Drift α in ξ' = αξ + βp.
    pub drift: f64,
    /// Steering gain β in ξ' = αξ + βp.
    pub steering: f64,
    /// Guidance weight γ in the mobility cost ∫ γ p² dt.
    pub guidance_weight: f64,
    /// Position weight q in the mobility cost ∫ q ξ² dt.
    pub position_weight: f64,
    /// Terminal position weight q_f in q_f (ξ(t_f) − ξ_f)².
    pub terminal_position_weight: f64,
    /// Terminal target ξ_f.
    pub target: f64,
    /// Half width of the rectangular footprint; its height is 1/(2·half_width).
    pub half_width: f64,
    /// A field that only the field table reads (the `probe-field` feature, for the tests
    /// that show a new field reaching the page with no other change).
    #[cfg(feature = "probe-field")]
    pub probe: f64,
}

impl Default for Actuator {
    /// The paper's actuator: every field at its default in [`crate::schema::actuator_fields`].
    fn default() -> Self {
        let mut a = Actuator {
            start: 0.0,
            gain: 0.0,
            control_weight: 0.0,
            drift: 0.0,
            steering: 0.0,
            guidance_weight: 0.0,
            position_weight: 0.0,
            terminal_position_weight: 0.0,
            target: 0.0,
            half_width: 0.0,
            #[cfg(feature = "probe-field")]
            probe: 0.0,
        };
        for f in schema::actuator_fields() {
            f.set(&mut a, f.default);
        }
        a
    }
}

/// A known initial condition z0 (problem P1).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialCondition {
    /// The N sine-mode coefficients ⟨z0, φ_n⟩, φ_n(x) = √2 sin(nπx).
    Coefficients(Vec<f64>),
    /// Values on a uniform grid of [0, 1], endpoints included; projected onto the modes.
    Samples(Vec<f64>),
}

/// A complete scenario, defaults filled in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// Format version, [`FORMAT_VERSION`].
    pub version: u32,
    /// Number of sine modes N.
    pub modes: usize,
    /// Diffusivity a.
    pub diffusivity: f64,
    /// Horizon t_f.
    pub horizon: f64,
    /// Number K of equal intervals on which the guidance is constant.
    pub intervals: usize,
    /// Q = w·I.
    pub state_weight: f64,
    /// Q_f = w·I.
    pub terminal_weight: f64,
    /// a_IC², the squared norm of the unknown initial condition.
    pub ic_norm_squared: f64,
    /// The actuators.
    pub actuators: Vec<Actuator>,
    /// The known initial condition for P1, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_condition: Option<InitialCondition>,
}

impl Default for Scenario {
    /// The paper's numerical example: every field at its default in
    /// [`crate::schema::top_fields`], one default actuator, no initial condition.
    fn default() -> Self {
        let mut s = Scenario {
            version: FORMAT_VERSION,
            modes: 0,
            diffusivity: 0.0,
            horizon: 0.0,
            intervals: 0,
            state_weight: 0.0,
            terminal_weight: 0.0,
            ic_norm_squared: 0.0,
            actuators: vec![Actuator::default()],
            initial_condition: None,
        };
        for f in schema::top_fields() {
            f.set(&mut s, f.default);
        }
        s
    }
}

/// The keys of a scenario object: `version`, the numeric fields of
/// [`crate::schema::top_fields`], `actuators` and `initial_condition`.
pub fn top_keys() -> Vec<&'static str> {
    let mut keys = vec!["version"];
    keys.extend(schema::top_fields().iter().map(|f| f.key));
    keys.extend(["actuators", "initial_condition"]);
    keys
}
/// The keys of an actuator object (`actuators[i]`): [`crate::schema::actuator_fields`].
pub fn actuator_keys() -> Vec<&'static str> {
    schema::actuator_fields().iter().map(|f| f.key).collect()
}
const IC_FIELDS: &[&str] = &["coefficients", "samples"];

/// Largest |drift|·horizon, so that e^{α t_f} stays far from overflow.
pub const MAX_DRIFT_HORIZON: f64 = 50.0;

fn describe_value(v: &Value) -> String {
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

fn check_keys(obj: &Map<String, Value>, allowed: &[&'static str], prefix: &str) -> Result<()> {
    for key in obj.keys() {
        if !allowed.contains(&key.as_str()) {
            let short: String = key.chars().take(40).collect();
            return Err(Error::UnknownField {
                field: format!("{prefix}{short}"),
                allowed: allowed.join(", "),
            });
        }
    }
    Ok(())
}

/// Reads the numeric field `f` of `obj` (its default when absent); `prefix` is the object's
/// path (`actuators[1].`).
fn read_field<T>(obj: &Map<String, Value>, f: &Field<T>, prefix: &str) -> Result<f64> {
    let Some(v) = obj.get(f.key) else {
        return Ok(f.default);
    };
    let path = || format!("{prefix}{}", f.key);
    let x = v
        .as_f64()
        .ok_or_else(|| Error::invalid(path(), describe_value(v), f.allowed.clone()))?;
    if !f.range.contains(x) {
        return Err(Error::invalid(
            path(),
            format!("got {}", fmt_num(x)),
            f.allowed.clone(),
        ));
    }
    Ok(x)
}

/// Reads every field of `table` from `obj` into `target`.
fn read_fields<T>(
    obj: &Map<String, Value>,
    table: &[Field<T>],
    prefix: &str,
    target: &mut T,
) -> Result<()> {
    for f in table {
        let x = read_field(obj, f, prefix)?;
        f.set(target, x);
    }
    Ok(())
}

fn read_numbers(v: &Value, path: &str, min_len: usize, max_len: usize) -> Result<Vec<f64>> {
    let allowed = format!("a list of {min_len} to {max_len} finite numbers");
    let arr = v
        .as_array()
        .ok_or_else(|| Error::invalid(path, describe_value(v), allowed.clone()))?;
    if arr.len() < min_len || arr.len() > max_len {
        return Err(Error::invalid(
            path,
            format!("got {} values", arr.len()),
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

fn parse_actuator(v: &Value, i: usize) -> Result<Actuator> {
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
    read_fields(obj, schema::actuator_fields(), &prefix, &mut a)?;
    Ok(a)
}

impl Scenario {
    /// Parses and validates a scenario from JSON text.
    ///
    /// A JSON object with a `scenario` field (a result file written by the CLI) is read
    /// through that field, so a result is also a valid scenario input.
    pub fn from_json(text: &str) -> Result<Scenario> {
        if text.len() > MAX_SCENARIO_BYTES {
            return Err(Error::Json {
                message: format!(
                    "the text is {} bytes; at most {MAX_SCENARIO_BYTES} bytes are accepted",
                    text.len()
                ),
            });
        }
        let value: Value = serde_json::from_str(text).map_err(|e| Error::Json {
            message: e.to_string(),
        })?;
        Scenario::from_value(&value)
    }

    /// Validates a scenario given as a JSON value (see [`Scenario::from_json`]).
    pub fn from_value(value: &Value) -> Result<Scenario> {
        let obj = value
            .as_object()
            .ok_or_else(|| Error::invalid("scenario", describe_value(value), "a JSON object"))?;
        if let (Some(inner), Some(_)) = (obj.get("scenario"), obj.get("cost")) {
            return Scenario::from_value(inner);
        }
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
        read_fields(obj, schema::top_fields(), "", &mut scenario)?;
        let modes = scenario.modes;
        let actuators = match obj.get("actuators") {
            None => scenario.actuators.clone(),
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
                    .map(|(i, a)| parse_actuator(a, i))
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
                check_keys(ic, IC_FIELDS, "initial_condition.")?;
                match (ic.get("coefficients"), ic.get("samples")) {
                    (Some(c), None) => Some(InitialCondition::Coefficients(read_numbers(
                        c,
                        "initial_condition.coefficients",
                        modes,
                        modes,
                    )?)),
                    (None, Some(s)) => Some(InitialCondition::Samples(read_numbers(
                        s,
                        "initial_condition.samples",
                        2,
                        MAX_SAMPLES,
                    )?)),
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
        scenario.actuators = actuators;
        scenario.initial_condition = initial_condition;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Checks the constraints that involve several fields (and, for scenarios built in code,
    /// the single-field ranges that the parser enforces are assumed).
    pub fn validate(&self) -> Result<()> {
        for (i, a) in self.actuators.iter().enumerate() {
            if a.drift.abs() * self.horizon > MAX_DRIFT_HORIZON {
                return Err(Error::invalid(
                    format!("actuators[{i}].drift"),
                    format!("|drift| × horizon = {}", a.drift.abs() * self.horizon),
                    format!("|drift| × horizon ≤ {MAX_DRIFT_HORIZON}"),
                ));
            }
        }
        let steps = crate::riccati::time_steps(self);
        let entries = steps.saturating_mul(self.modes * self.modes);
        if entries > MAX_TAPE_ENTRIES {
            let (diffusion, quadratic) = crate::riccati::stiffness(self);
            let field = if diffusion >= quadratic {
                "diffusivity".to_string()
            } else {
                let worst = (0..self.m())
                    .max_by(|&i, &j| {
                        let r = |k: usize| {
                            self.actuators[k].gain.powi(2) / self.actuators[k].control_weight
                        };
                        r(i).total_cmp(&r(j))
                    })
                    .unwrap_or(0);
                format!("actuators[{worst}].control_weight")
            };
            return Err(Error::invalid(
                field,
                format!(
                    "the Riccati sweep would need {steps} RK4 steps on {} modes (stiffness {:.3e} from \
                     diffusivity × modes², {:.3e} from gain²/control_weight)",
                    self.modes, diffusion, quadratic
                ),
                format!(
                    "modes² × RK4 steps ≤ {MAX_TAPE_ENTRIES}; lower modes, intervals, diffusivity, \
                     gain or the state weights, or raise control_weight"
                ),
            ));
        }
        Ok(())
    }

    /// Number of actuators m.
    pub fn m(&self) -> usize {
        self.actuators.len()
    }

    /// The scenario as JSON, every field written out.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// The initial condition's N mode coefficients, if one is given.
    pub fn initial_coefficients(&self) -> Option<Vec<f64>> {
        self.initial_condition.as_ref().map(|ic| match ic {
            InitialCondition::Coefficients(c) => c.clone(),
            InitialCondition::Samples(s) => crate::galerkin::project_samples(s, self.modes),
        })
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
                "initial_condition.coefficients: got 1 values; allowed: a list of 14 to 14",
            ),
            (
                r#"{"initial_condition": {"samples": [1]}}"#,
                "initial_condition.samples: got 1 values",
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
            (
                r#"{"modes": 64, "intervals": 1000, "diffusivity": 1}"#,
                "diffusivity: the Riccati sweep would need",
            ),
            (
                r#"{"actuators": [{"control_weight": 1e-6}]}"#,
                "actuators[0].control_weight: the Riccati sweep would need",
            ),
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

    #[test]
    fn a_result_file_is_read_through_its_scenario_field() {
        let text = r#"{"scenario": {"modes": 6}, "cost": {"total": 1}}"#;
        assert_eq!(Scenario::from_json(text).unwrap().modes, 6);
    }
}
