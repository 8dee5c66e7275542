//! An EXR environment map from the fuzz input, read and turned into an emitter.
#![no_main]

use libfuzzer_sys::fuzz_target;

// Each target calls one of the harness's entry points.
#[allow(dead_code)]
#[path = "../../tests/it/support/fuzz_harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| {
    harness::environment_map(data);
});
