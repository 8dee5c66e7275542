//! A Mitsuba 3 scene file under -D parameters, imported and loaded.
#![no_main]

use libfuzzer_sys::fuzz_target;

// Each target calls one of the harness's entry points.
#[allow(dead_code)]
#[path = "../../tests/it/support/fuzz_harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| {
    harness::mitsuba_defines(data);
});
