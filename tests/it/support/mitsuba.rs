//! Mitsuba scene files in tests: the bundled ones, and what `veach import` makes of one.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::common::{scratch, stderr, veach};

pub fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

pub fn bundled(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mitsuba").join(name)
}

/// The imported scene file (written to a scratch folder, never beside a bundled XML), parsed.
pub fn imported(xml: &Path, extra: &[&str]) -> toml::Table {
    let out = scratch("imported").join(xml.file_name().unwrap()).with_extension("toml");
    let run = veach(&[&["import", path(xml), "-o", path(&out)], extra].concat());
    assert!(run.status.success(), "{}", stderr(&run));
    std::fs::read_to_string(&out).unwrap().parse().unwrap()
}

pub fn triple(value: &toml::Value) -> Vec3 {
    let numbers: Vec<f32> = value.as_array().unwrap().iter().map(|v| v.as_float().unwrap() as f32).collect();
    Vec3::new(numbers[0], numbers[1], numbers[2])
}

pub fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() <= 1e-5 * b.length().max(1.0)
}
