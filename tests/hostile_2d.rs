//! Hostile input for the fields of advection and the square: a field written for the other
//! dimension, a start of the wrong shape, a velocity out of range or not a number, a sample
//! grid of ragged rows, a 2D scenario too large to solve. Every refusal names the field path
//! and what is allowed; none panics.

use diffusion_guidance::{validate, Scenario};

fn err(text: &str) -> String {
    validate(text).expect_err(text).to_string()
}

#[test]
fn every_misplaced_or_bad_2d_field_is_refused_naming_the_field_and_what_is_allowed() {
    let cases: &[(&str, &str)] = &[
        (r#"{"dimension": 3}"#, "dimension: got 3; allowed: a whole number in [1, 2]"),
        (r#"{"dimension": 1.5}"#, "dimension: got 1.5"),
        (r#"{"dimension": "2"}"#, "dimension: got the string"),
        (r#"{"advection": [0.1, 0.2]}"#, "advection: got a list of 2 values; allowed: a number in [-100, 100] (one number: dimension is 1)"),
        (r#"{"dimension": 2, "advection": 0.1}"#, "advection: got 0.1; allowed: a list [x, y] of two numbers, each a number in [-100, 100] (dimension is 2)"),
        (r#"{"dimension": 2, "advection": [0.1]}"#, "advection: got a list of 1 values; allowed: a list [x, y]"),
        (r#"{"dimension": 2, "advection": [0.1, 0.2, 0.3]}"#, "advection: got a list of 3 values"),
        (r#"{"dimension": 2, "advection": [0.1, "x"]}"#, "advection[1]: got the string \"x\"; allowed: a number in [-100, 100]"),
        (r#"{"dimension": 2, "advection": [1e300, 0]}"#, "advection[0]: got 1e300; allowed: a number in [-100, 100]"),
        (r#"{"dimension": 2, "advection": [null, 0]}"#, "advection[0]: got null"),
        (r#"{"advection": 101}"#, "advection: got 101"),
        (r#"{"actuators": [{"start": [0.2, 0.3]}]}"#, "actuators[0].start: got a list of 2 values; allowed: a number in [-1, 2] (one number: dimension is 1)"),
        (r#"{"dimension": 2, "actuators": [{"start": 0.2}]}"#, "actuators[0].start: got 0.2; allowed: a list [x, y] of two numbers, each a number in [-1, 2] (dimension is 2)"),
        (r#"{"dimension": 2, "actuators": [{}, {"start": [0.2, 3]}]}"#, "actuators[1].start[1]: got 3; allowed: a number in [-1, 2]"),
        (r#"{"dimension": 2, "actuators": [{"target": [0.2, 0.3, 0.4]}]}"#, "actuators[0].target: got a list of 3 values"),
        (r#"{"dimension": 2, "actuators": [{"target": {"x": 1}}]}"#, "actuators[0].target: got an object"),
        (r#"{"actuators": [{"target": [0.5, 0.5]}]}"#, "actuators[0].target: got a list of 2 values"),
        (r#"{"dimension": 2, "modes": 17}"#, "modes: got 17 with dimension 2; allowed: a whole number in [1, 16] when dimension is 2"),
        (r#"{"dimension": 2, "modes": 4, "initial_condition": {"coefficients": [1, 2, 3, 4]}}"#, "initial_condition.coefficients: got 4 values; allowed: a list of exactly 16 finite numbers"),
        (r#"{"modes": 4, "initial_condition": {"samples": [[0, 1], [1, 0]]}}"#, "initial_condition.samples: got a list of rows (a 2D grid) with dimension 1"),
        (r#"{"dimension": 2, "initial_condition": {"samples": [0, 1, 0]}}"#, "initial_condition.samples[0]: got 0 (a number, as in 1D)"),
        (r#"{"dimension": 2, "initial_condition": {"samples": [[0, 1, 0], [0, 1]]}}"#, "initial_condition.samples[1]: got 2 values; allowed: a list of exactly 3 finite numbers"),
        (r#"{"dimension": 2, "initial_condition": {"samples": [[0, 1]]}}"#, "initial_condition.samples: got 1 rows"),
        (r#"{"dimension": 2, "initial_condition": {"samples": [[0], [1]]}}"#, "initial_condition.samples: got 2 rows of 1 values"),
        (r#"{"dimension": 2, "initial_condition": {"samples": [[0, 1], [1, "a"]]}}"#, "initial_condition.samples[1][1]: got the string"),
        (r#"{"dimension": 2, "initial_condition": {"samples": "x"}}"#, "initial_condition.samples: got the string"),
        // Too large to solve: each names the field to lower and the bound.
        (r#"{"dimension": 2, "modes": 16, "intervals": 1000}"#, "modes: the Riccati sweep would need"),
        (r#"{"dimension": 2, "modes": 10, "diffusivity": 1, "intervals": 100, "actuators": [{"half_width": 0.5}]}"#, "diffusivity: the Riccati sweep would need"),
        (r#"{"modes": 64, "advection": 100, "intervals": 100}"#, "advection: the Riccati sweep would need"),
        (r#"{"dimension": 2, "modes": 8, "actuators": [{"control_weight": 1e-6, "half_width": 0.1}]}"#, "actuators[0].control_weight: the Riccati sweep would need"),
    ];
    for (text, want) in cases {
        let got = err(text);
        assert!(
            got.contains(want),
            "{text}:\n  {got:?}\n  does not contain {want:?}"
        );
    }
}

#[test]
fn a_refused_size_states_the_bound() {
    let e = err(r#"{"dimension": 2, "modes": 16, "intervals": 1000}"#);
    assert!(e.contains("a tape of at most 8388608 numbers"), "{e}");
}

#[test]
fn every_accepted_2d_scenario_is_solvable_at_its_size_bound() {
    // The largest 2D scenarios the bound lets through still build an objective and evaluate.
    for text in [
        r#"{"dimension": 2, "modes": 6, "intervals": 10, "advection": [0.5, -0.2], "actuators": [{"half_width": 0.1}]}"#,
        r#"{"dimension": 2, "modes": 3, "intervals": 4}"#,
    ] {
        let s = validate(text).unwrap();
        let mut obj =
            diffusion_guidance::Objective::new(&s, diffusion_guidance::Criterion::WorstCase)
                .unwrap();
        let ev = obj.evaluate(&vec![0.0; s.intervals * s.width()]).unwrap();
        assert!(ev.total.is_finite() && ev.total > 0.0);
    }
}

#[test]
fn the_defaults_of_a_2d_scenario_are_the_tables_on_both_axes() {
    let s = Scenario::from_json(r#"{"dimension": 2, "modes": 3}"#).unwrap();
    assert_eq!(s.start_of(0), vec![0.5, 0.5]);
    assert_eq!((s.advection, s.advection_y), (0.0, 0.0));
    assert_eq!(s.n_modes(), 9);
    assert_eq!(s.width(), 2);
}
