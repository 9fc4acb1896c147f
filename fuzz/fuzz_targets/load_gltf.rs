//! Fuzzes the glTF loader and the preprocessing after it (see `../check.rs`).
//!
//! ```text
//! cargo +nightly fuzz run load_gltf fuzz/corpus/load_gltf -- -max_total_time=600
//! ```

#![no_main]

#[allow(dead_code)] // Each target uses one of check.rs's properties.
#[path = "../check.rs"]
mod check;

libfuzzer_sys::fuzz_target!(|data: &[u8]| check::check_gltf(data));
