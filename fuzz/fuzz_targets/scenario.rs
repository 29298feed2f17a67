//! Arbitrary bytes through scenario parsing, validation and a bounded solve.
//! `cargo +nightly fuzz run scenario` (from the repository root).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../tests/common/untrusted.rs"]
mod untrusted;

fuzz_target!(|data: &[u8]| untrusted::check(data));
