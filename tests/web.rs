//! The wasm binding inside headless Chromium (`wasm-pack test --headless --chrome -- --test web`):
//! the numerical core against the native results committed in tests/reference/native.json,
//! errors, the stepped solver and the stepped placement. The numerical tests themselves (the
//! library's unit tests and tests/numerics.rs) run in the browser too: see scripts/test.sh.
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
    let err = diffusion_guidance::validate(r#"{"actuators": [{"half_width": 0}]}"#).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("actuators[0].half_width: got 0; allowed: a number in [0.0001, 0.5]"),
        "{err}"
    );
}

#[wasm_bindgen_test]
fn wasm_solver_steps_and_reports_progress() {
    use diffusion_guidance::bindings::wasm::Solver;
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

    // The error bars, asked for apart from the closed loop, are the best guidance's.
    let get = |v: &wasm_bindgen::JsValue, k: &str| js_sys::Reflect::get(v, &k.into()).unwrap();
    let estimate = solver.error_estimate().unwrap();
    assert_eq!(get(&estimate, "cost").as_f64(), Some(total));
    let s = diffusion_guidance::validate("{\"intervals\": 10, \"modes\": 6}").unwrap();
    let guidance: Vec<f64> = js_sys::Array::from(&get(&best, "guidance"))
        .iter()
        .flat_map(|row| js_sys::Array::from(&row).iter().collect::<Vec<_>>())
        .map(|x| x.as_f64().unwrap())
        .collect();
    let direct = diffusion_guidance::analysis::accuracy::error_estimate(
        &s,
        &diffusion_guidance::Criterion::WorstCase,
        &guidance,
    )
    .unwrap();
    assert_eq!(get(&estimate, "time").as_f64(), Some(direct.time));
    assert_eq!(get(&estimate, "modes").as_f64(), direct.modes);
}

#[wasm_bindgen_test]
fn placement_stepped_in_the_browser_beats_every_point_of_a_grid() {
    use diffusion_guidance::analysis::stationary::Parking;
    use diffusion_guidance::bindings::wasm::Placement;
    use diffusion_guidance::Criterion;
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
    let total = get(&stepped, "total").as_f64().unwrap();
    let positions: Vec<f64> = js_sys::Array::from(&get(&stepped, "positions"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(positions.len(), 2);
    // The search never visits this grid: its result must be at least as good as all of it.
    let s = diffusion_guidance::validate(json).unwrap();
    let mut parking = Parking::new(&s, Criterion::WorstCase).unwrap();
    let mut grid_best = f64::INFINITY;
    for i in 0..=10 {
        for j in 0..=10 {
            let x = [i as f64 / 10.0, j as f64 / 10.0];
            grid_best = grid_best.min(parking.cost(&x).unwrap().total);
        }
    }
    assert!(
        total <= grid_best * (1.0 + 1e-12),
        "stepped placement {total} at {positions:?}, grid {grid_best}"
    );
    // and the reported total is the cost of the reported positions
    let again = parking.cost(&positions).unwrap().total;
    assert!((again - total).abs() <= 1e-12 * total, "{again} vs {total}");
}

/// The page's result file is the CLI's: the multistart crosses to JS (`Solver::result`) and
/// back (`resultJson`), and the text equals the library's `result_json` of the same solve, to
/// the byte (so no digit is lost on the way and the page has no serialiser of its own).
#[wasm_bindgen_test]
fn the_page_writes_the_cli_result_file_to_the_byte() {
    use diffusion_guidance::bindings::wasm::{result_json, Solver};
    use diffusion_guidance::optimize::{self, Options};
    use diffusion_guidance::{Criterion, Scenario};
    let json = r#"{"intervals": 10, "modes": 6}"#;
    let mut solver = Solver::new(json, false, true, None, None, None).unwrap();
    let through_js = result_json(
        json,
        solver.solve().unwrap(),
        2.5,
        wasm_bindgen::JsValue::UNDEFINED,
    )
    .unwrap();
    let s = Scenario::from_json(json).unwrap();
    let ms = optimize::solve(&s, Criterion::WorstCase, &[], Options::default()).unwrap();
    let direct = diffusion_guidance::io::result::result_json(&s, &ms, 2.5, None);
    assert_eq!(through_js, direct);
}

/// A closed loop crosses to the page as flat Float64Arrays with their shapes (frame-major; in
/// 2D each frame by y, then x), holding the library's simulation's numbers exactly: the 2D
/// field, the 1D field and the states, for a square and an interval.
#[wasm_bindgen_test]
fn a_closed_loop_reaches_the_page_as_flat_float64_arrays_of_the_simulations_numbers() {
    use diffusion_guidance::analysis::simulate::simulate;
    use diffusion_guidance::bindings::wasm::closed_loop_of;
    use diffusion_guidance::format::schema::SAMPLING;
    use wasm_bindgen::{JsCast, JsValue};
    let get = |v: &JsValue, k: &str| js_sys::Reflect::get(v, &k.into()).unwrap();
    let shape = |v: &JsValue| -> Vec<usize> {
        js_sys::Array::from(v)
            .iter()
            .map(|x| x.as_f64().unwrap() as usize)
            .collect()
    };
    let flat = |v: JsValue| v.dyn_into::<js_sys::Float64Array>().unwrap().to_vec();
    for json in [
        r#"{"dimension": 2, "modes": 3, "intervals": 4, "advection": [0.5, 0], "actuators": [{"start": [0.3, 0.6], "half_width": 0.05}]}"#,
        r#"{"modes": 5, "intervals": 6, "actuators": [{"start": 0.2}]}"#,
    ] {
        let s = diffusion_guidance::validate(json).unwrap();
        let d = s.dimension;
        // A guidance that moves (so frames differ) and a z0 with every coefficient.
        let guidance: Vec<f64> = (0..s.intervals * d)
            .map(|i| 0.2 + 0.6 * i as f64 / (s.intervals * d) as f64)
            .collect();
        let n = s.n_modes();
        let z0: Vec<f64> = (0..n).map(|i| 1.0 / (1 + i) as f64).collect();
        let out = closed_loop_of(json, false, guidance.clone(), z0.clone(), None, None).unwrap();
        let sim = get(&out, "simulation");
        let native = simulate(&s, &guidance, &z0, SAMPLING.field_points_for(d)).unwrap();
        let states_shape = shape(&get(&sim, "states_shape"));
        assert_eq!(states_shape, [native.states.len(), n]);
        assert_eq!(flat(get(&sim, "states")), native.states.concat());
        let field_shape = shape(&get(&sim, "field_shape"));
        let field = flat(get(&sim, "field"));
        assert_eq!(field, native.field.concat());
        assert_eq!(field.len(), field_shape.iter().product::<usize>());
        if d == 2 {
            let shape_2d = shape(&get(&sim, "field_2d_shape"));
            let (frames, ny, nx) = (shape_2d[0], shape_2d[1], shape_2d[2]);
            assert_eq!(frames, s.intervals + 1);
            let field_2d = flat(get(&sim, "field_2d"));
            assert_eq!(field_2d.len(), frames * ny * nx);
            for (k, frame) in native.field_2d.iter().enumerate() {
                for (y, row) in frame.iter().enumerate() {
                    for (x, &z) in row.iter().enumerate() {
                        assert_eq!(field_2d[(k * ny + y) * nx + x].to_bits(), z.to_bits());
                    }
                }
            }
        } else {
            assert_eq!(field_shape, [native.field.len(), native.grid.len()]);
            assert!(get(&sim, "field_2d").is_undefined());
            assert!(get(&sim, "field_2d_shape").is_undefined());
        }
        // The short series stay plain numbers and arrays.
        assert_eq!(get(&sim, "cost").as_f64(), Some(native.cost));
        assert_eq!(
            js_sys::Array::from(&get(&sim, "norms")).length() as usize,
            native.norms.len()
        );
    }
}
