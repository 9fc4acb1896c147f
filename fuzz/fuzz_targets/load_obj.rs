//! Fuzzes the OBJ/MTL loader and the preprocessing after it (see `../check.rs`).
//!
//! ```text
//! cargo +nightly fuzz run load_obj fuzz/corpus/load_obj -- -max_total_time=600
//! ```

#![no_main]

#[allow(dead_code)] // Each target uses one of check.rs's properties.
#[path = "../check.rs"]
mod check;

libfuzzer_sys::fuzz_target!(|data: &[u8]| check::check(data));
