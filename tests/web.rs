//! The numerical core inside headless Chromium (`wasm-pack test --headless --chrome -- --test web`),
//! checked against the native results committed in tests/reference/native.json.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::*;

#[path = "common/reference.rs"]
mod reference;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn wasm_results_agree_with_native_to_1e_12() {
    let now = reference::compute();
    reference::assert_matches_committed(&now);
}

#[wasm_bindgen_test]
fn validation_errors_keep_their_message_in_the_browser() {
    let err = diffusion_guidance::Scenario::from_json(r#"{"actuators": [{"half_width": 0}]}"#)
        .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("actuators[0].half_width: got 0; allowed: a number in [0.0001, 0.5]"),
        "{err}"
    );
}

#[wasm_bindgen_test]
fn wasm_solver_steps_and_reports_progress() {
    use diffusion_guidance::wasm::Solver;
    let mut solver = Solver::new(
        "{\"intervals\": 10, \"modes\": 6}",
        false,
        false,
        None,
        None,
        None,
    )
    .unwrap();
    let first = solver.step().unwrap();
    let done = js_sys::Reflect::get(&first, &"done".into()).unwrap();
    assert_eq!(done.as_bool(), Some(false));
    let result = solver.solve().unwrap();
    let best = js_sys::Reflect::get(&result, &"best".into()).unwrap();
    let cost = js_sys::Reflect::get(&best, &"cost".into()).unwrap();
    let total = js_sys::Reflect::get(&cost, &"total".into())
        .unwrap()
        .as_f64()
        .unwrap();
    assert!(total.is_finite() && total > 0.0);
}

#[wasm_bindgen_test]
fn placement_stepped_in_the_browser_is_the_one_call_placement() {
    use diffusion_guidance::wasm::{best_placement, Placement};
    let json = r#"{"intervals": 10, "modes": 6, "actuators": [{"start": 0.1}, {"start": 0.7}]}"#;
    let get = |v: &wasm_bindgen::JsValue, k: &str| js_sys::Reflect::get(v, &k.into()).unwrap();
    let mut search = Placement::new(json, false).unwrap();
    let mut steps = 0;
    loop {
        let report = search.step().unwrap();
        steps += 1;
        assert_eq!(
            get(&report, "evaluations").as_f64(),
            Some(1.0 + steps as f64)
        );
        if get(&report, "done").as_bool() == Some(true) {
            break;
        }
    }
    let stepped = search.result().unwrap();
    let whole = best_placement(json, false).unwrap();
    assert_eq!(
        get(&stepped, "total").as_f64(),
        get(&whole, "total").as_f64()
    );
    let positions = |v: &wasm_bindgen::JsValue| {
        js_sys::Array::from(&get(v, "positions"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(positions(&stepped), positions(&whole));
    assert_eq!(positions(&whole).len(), 2);
}
