//! Dropping scenes and devices releases Embree's memory. RSS is per process and the other
//! tests of this binary run beside these, so each measurement runs alone in a child process.

use glam::Vec3;
use veach::embree::{Device, SceneBuilder};
use veach::math::ray::Ray;
use veach::math::sphere::Sphere;
use veach::mesh::terrain;

/// Set in the child that measures.
const ALONE: &str = "VEACH_MEMORY_TEST_ALONE";

/// Runs `measure` when this is the measuring child; else starts this test binary again with
/// only `test` (one thread) and asserts that it passed.
fn in_own_process(test: &str, measure: impl FnOnce()) {
    if std::env::var_os(ALONE).is_some() {
        return measure();
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let out = std::process::Command::new(exe)
        .args([test, "--exact", "--test-threads", "1", "--nocapture"])
        .env(ALONE, "1")
        .output()
        .expect("the test binary starts again");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("1 passed"),
        "{test} alone: {text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[test]
fn creating_and_dropping_a_thousand_scenes_does_not_grow_memory() {
    in_own_process("embree_memory::creating_and_dropping_a_thousand_scenes_does_not_grow_memory", scenes);
}

fn scenes() {
    let mesh = terrain(5_000);
    let device = Device::new().unwrap();
    let build_and_trace = || {
        let mut builder = SceneBuilder::new(&device).unwrap();
        builder.add_triangle_mesh(&mesh.positions, &mesh.triangles).unwrap();
        builder.add_spheres(&[Sphere { center: Vec3::Y, radius: 0.1 }]).unwrap();
        let scene = builder.commit().unwrap();
        assert!(scene.intersect(&Ray::new(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y)).is_some());
    };
    // Warm up allocator pools and Embree's thread-local state before the baseline.
    (0..50).for_each(|_| build_and_trace());
    let before = resident_bytes();
    (0..1000).for_each(|_| build_and_trace());
    let grown = resident_bytes().saturating_sub(before);
    // One leaked scene of this mesh holds about 0.5 MB, so 1000 leaks would be ~500 MB.
    assert!(grown < 32 << 20, "resident memory grew by {} MB", grown >> 20);
}

#[test]
fn creating_and_dropping_devices_does_not_grow_memory() {
    in_own_process("embree_memory::creating_and_dropping_devices_does_not_grow_memory", devices);
}

fn devices() {
    let make = || {
        let device = Device::with_config("threads=1").unwrap();
        let mut builder = SceneBuilder::new(&device).unwrap();
        builder.add_spheres(&[Sphere { center: Vec3::ZERO, radius: 1.0 }]).unwrap();
        drop(builder.commit().unwrap());
    };
    (0..5).for_each(|_| make());
    let before = resident_bytes();
    (0..100).for_each(|_| make());
    let grown = resident_bytes().saturating_sub(before);
    assert!(grown < 32 << 20, "resident memory grew by {} MB", grown >> 20);
}
