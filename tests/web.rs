// TEMPORARY (helper's local check of the wasm layer; not to be committed)
use wasm_bindgen_test::*;
wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn version_is_semver() {
    assert_eq!(diffusion_guidance::wasm::version().split('.').count(), 3);
}
