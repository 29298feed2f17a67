//! The native values that tests/web.rs checks the wasm build against (1e-12 relative).
//! Regenerate with `UPDATE_REFERENCE=1 cargo test --release --test reference`.

#![cfg(not(target_arch = "wasm32"))]

#[path = "common/reference.rs"]
mod reference;

#[test]
fn committed_reference_values_are_the_native_results() {
    let now = reference::compute();
    if std::env::var_os("UPDATE_REFERENCE").is_some() {
        let map: serde_json::Map<String, serde_json::Value> = now
            .iter()
            .map(|(k, v)| (k.to_string(), serde_json::json!(v)))
            .collect();
        std::fs::write(
            "tests/reference/native.json",
            serde_json::to_string_pretty(&map).unwrap(),
        )
        .unwrap();
    }
    reference::assert_matches_committed(&now);
}
