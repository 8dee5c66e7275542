//! A scene file and the OBJ mesh it names, both from the fuzz input: loading must give a
//! scene or one error, never a panic; tiny films are also rendered and must stay finite.
#![no_main]

use libfuzzer_sys::fuzz_target;

// Each target calls one of the harness's entry points.
#[allow(dead_code)]
#[path = "../../tests/it/support/fuzz_harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| {
    harness::scene_file(data);
});
