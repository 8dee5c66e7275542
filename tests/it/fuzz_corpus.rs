//! Replays every committed fuzz input (the fuzzers' corpus, merged to the inputs that add
//! coverage, and the inputs that once failed) through the fuzz targets' harness on the stable
//! toolchain, so a regression fails `cargo test`.

use crate::support::fuzz_harness as harness;

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let mut count = 0;
    for folder in ["corpus", "regressions"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz").join(folder).join(target);
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries {
            let path = entry.unwrap().path();
            let data = std::fs::read(&path).unwrap();
            let outcome = std::panic::catch_unwind(|| run(&data));
            assert!(outcome.is_ok(), "{target}: {} fails", path.display());
            count += 1;
        }
    }
    assert!(count > 0, "{target}: no committed inputs");
}

#[test]
fn scene_file_inputs() {
    replay("scene_file", harness::scene_file);
}

#[test]
fn obj_mtl_inputs() {
    replay("obj_mtl", harness::obj_mtl);
}

#[test]
fn environment_map_inputs() {
    replay("environment_map", harness::environment_map);
}

#[test]
fn ply_inputs() {
    replay("ply", harness::ply);
}

#[test]
fn serialized_inputs() {
    replay("serialized", harness::serialized);
}

#[test]
fn saved_render_inputs() {
    replay("saved_render", harness::saved_render);
}

#[test]
fn job_file_inputs() {
    replay("job_file", harness::job_file);
}

#[test]
fn results_log_inputs() {
    replay("results_log", harness::results_log);
}

#[test]
fn mitsuba_xml_inputs() {
    replay("mitsuba_xml", harness::mitsuba_xml);
}

#[test]
fn mitsuba_include_inputs() {
    replay("mitsuba_includes", harness::mitsuba_includes);
}

#[test]
fn mitsuba_define_inputs() {
    replay("mitsuba_defines", harness::mitsuba_defines);
}
