//! Replays the fuzzer's corpus (fuzz/corpus/scenario) and a few hostile inputs, so that a
//! regression found once fails CI for good.

#![cfg(not(target_arch = "wasm32"))]

#[path = "common/untrusted.rs"]
mod untrusted;

#[test]
fn fuzz_corpus_replays_without_panics() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/scenario");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("the corpus is committed") {
        let path = entry.unwrap().path();
        untrusted::check(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n >= 10, "only {n} corpus entries in {}", dir.display());
}

#[test]
fn hostile_inputs_are_errors_not_panics() {
    let deep = "[".repeat(10_000);
    let cases = [
        &b"\xff\xfe"[..],
        b"",
        b"null",
        b"{\"modes\": 1e400}",
        b"{\"modes\": -0}",
        b"{\"actuators\": [{\"start\": NaN}]}",
        b"{\"horizon\": 1e-320}",
        b"{\"intervals\": 18446744073709551616}",
        deep.as_bytes(),
    ];
    for c in cases {
        untrusted::check(c);
    }
}
