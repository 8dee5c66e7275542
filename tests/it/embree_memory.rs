//! Dropping scenes and devices releases Embree's memory (own process: RSS is per process).

use glam::Vec3;
use veach::embree::{Device, SceneBuilder};
use veach::math::ray::Ray;
use veach::math::sphere::Sphere;
use veach::mesh::generate::terrain::terrain;

fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[test]
fn creating_and_dropping_a_thousand_scenes_does_not_grow_memory() {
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
