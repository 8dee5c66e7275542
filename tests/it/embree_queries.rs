//! Ray queries against analytic geometry, packets against single rays, threads against one thread.

use glam::Vec3;
use rayon::prelude::*;
use veach::embree::{Coherence, Device, EmbreeError, Scene, SceneBuilder};
use veach::math::ray::{GeometryId, Hit, Ray};
use veach::math::sphere::Sphere;
use veach::mesh::terrain;
use veach::sampling::Rng;

/// A counter-clockwise unit right triangle in z = 0 (id 0) and a sphere at (5, 0, 0), r = 0.5 (id 1).
fn triangle_and_sphere() -> Scene {
    let device = Device::new().unwrap();
    let mut builder = SceneBuilder::new(&device).unwrap();
    let triangle = [Vec3::ZERO, Vec3::X, Vec3::Y];
    assert_eq!(builder.add_triangle_mesh(&triangle, &[[0, 1, 2]]).unwrap(), GeometryId(0));
    let sphere = Sphere { center: Vec3::new(5.0, 0.0, 0.0), radius: 0.5 };
    assert_eq!(builder.add_spheres(&[sphere]).unwrap(), GeometryId(1));
    builder.commit().unwrap()
}

fn assert_close(actual: f32, expected: f32, what: &str) {
    assert!((actual - expected).abs() < 1e-5, "{what}: {actual} vs {expected}");
}

fn assert_vec_close(actual: Vec3, expected: Vec3, what: &str) {
    assert!((actual - expected).length() < 1e-5, "{what}: {actual} vs {expected}");
}

#[test]
fn ray_hits_triangle_with_analytic_t_barycentrics_and_normal() {
    let scene = triangle_and_sphere();
    let hit = scene.intersect(&Ray::new(Vec3::new(0.2, 0.3, 1.0), -Vec3::Z)).expect("hit");
    assert_eq!((hit.geometry, hit.primitive), (GeometryId(0), 0));
    assert_close(hit.t, 1.0, "t");
    assert_close(hit.u, 0.2, "u");
    assert_close(hit.v, 0.3, "v");
    assert_vec_close(hit.geometric_normal, Vec3::Z, "normal");
    // From behind: same normal (it follows the winding, not the ray).
    let back = scene.intersect(&Ray::new(Vec3::new(0.2, 0.3, -2.0), Vec3::Z)).expect("hit");
    assert_close(back.t, 2.0, "t from behind");
    assert_vec_close(back.geometric_normal, Vec3::Z, "normal from behind");
}

#[test]
fn ray_hits_sphere_with_analytic_t_and_normal() {
    let scene = triangle_and_sphere();
    let hit = scene.intersect(&Ray::new(Vec3::new(5.3, 0.0, 3.0), -Vec3::Z)).expect("hit");
    assert_eq!((hit.geometry, hit.primitive), (GeometryId(1), 0));
    // z of the hit = sqrt(0.25 - 0.09) = 0.4, so t = 3 - 0.4.
    assert_close(hit.t, 2.6, "t");
    assert_vec_close(hit.geometric_normal, Vec3::new(0.6, 0.0, 0.8), "normal");
}

#[test]
fn rays_beside_the_shapes_miss() {
    let scene = triangle_and_sphere();
    for origin in [Vec3::new(0.8, 0.8, 1.0), Vec3::new(-0.01, 0.5, 1.0), Vec3::new(5.51, 0.0, 3.0)] {
        assert_eq!(scene.intersect(&Ray::new(origin, -Vec3::Z)), None, "{origin}");
        assert!(!scene.occluded(&Ray::new(origin, -Vec3::Z)), "{origin}");
    }
    // Pointing away from everything.
    assert_eq!(scene.intersect(&Ray::new(Vec3::new(0.2, 0.3, 1.0), Vec3::Z)), None);
}

#[test]
fn occluded_honours_tfar_and_tnear() {
    let scene = triangle_and_sphere();
    let origin = Vec3::new(0.2, 0.3, 1.0);
    assert!(!scene.occluded(&Ray::segment(origin, -Vec3::Z, 0.0, 1.0 - 1e-4)));
    assert!(scene.occluded(&Ray::segment(origin, -Vec3::Z, 0.0, 1.0 + 1e-4)));
    assert!(!scene.occluded(&Ray::segment(origin, -Vec3::Z, 1.0 + 1e-4, 5.0)));
    // Closest hit honours them too.
    assert_eq!(scene.intersect(&Ray::segment(origin, -Vec3::Z, 0.0, 0.99)), None);
}

fn terrain_scene() -> Scene {
    let mesh = terrain(20_000);
    let device = Device::new().unwrap();
    let mut builder = SceneBuilder::new(&device).unwrap();
    builder.add_triangle_mesh(&mesh.positions, &mesh.triangles).unwrap();
    builder.add_spheres(&[Sphere { center: Vec3::new(0.0, 0.3, 0.0), radius: 0.2 }]).unwrap();
    builder.commit().unwrap()
}

/// Rays from a box around the terrain in uniformly random directions, some as short segments.
fn random_rays(count: usize) -> Vec<Ray> {
    let mut rng = Rng::new(42, 7);
    (0..count)
        .map(|i| {
            let origin = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 3.0 - Vec3::splat(1.5);
            let z = 1.0 - 2.0 * rng.next_f32();
            let phi = std::f32::consts::TAU * rng.next_f32();
            let r = (1.0 - z * z).sqrt();
            let direction = Vec3::new(r * phi.cos(), z, r * phi.sin());
            let tfar = if i % 3 == 0 { 0.5 } else { f32::INFINITY };
            Ray::segment(origin, direction, 0.0, tfar)
        })
        .collect()
}

fn same_hit(a: &Option<Hit>, b: &Option<Hit>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.geometry == b.geometry
                && a.primitive == b.primitive
                && (a.t - b.t).abs() <= 1e-5 * a.t.max(1.0)
                && (a.geometric_normal - b.geometric_normal).length() < 1e-5
        }
        _ => false,
    }
}

#[test]
fn packets_and_batches_agree_with_single_rays() {
    let scene = terrain_scene();
    let rays = random_rays(100_000);
    let single: Vec<Option<Hit>> = rays.iter().map(|r| scene.intersect(r)).collect();
    let single_occluded: Vec<bool> = rays.iter().map(|r| scene.occluded(r)).collect();
    let hits = single.iter().filter(|h| h.is_some()).count();
    assert!(hits > 5_000 && hits < 95_000, "the ray set should both hit and miss: {hits}");

    for coherence in [Coherence::Coherent, Coherence::Incoherent] {
        let mut batch = vec![None; rays.len()];
        scene.intersect_batch(&rays, &mut batch, coherence);
        let mut batch_occluded = vec![false; rays.len()];
        scene.occluded_batch(&rays, &mut batch_occluded, coherence);

        let mut active8 = [true; 8];
        active8[3] = false;
        let mut active16 = [true; 16];
        active16[11] = false;
        for (chunk_index, chunk) in rays.chunks_exact(16).enumerate() {
            let base = chunk_index * 16;
            let rays16: &[Ray; 16] = chunk.try_into().unwrap();
            let rays8: &[Ray; 8] = chunk[..8].try_into().unwrap();
            let packet8 = scene.intersect8(rays8, &active8, coherence);
            let occluded8 = scene.occluded8(rays8, &active8, coherence);
            let packet16 = scene.intersect16(rays16, &active16, coherence);
            let occluded16 = scene.occluded16(rays16, &active16, coherence);
            for lane in 0..16 {
                let i = base + lane;
                assert!(same_hit(&batch[i], &single[i]), "batch ray {i}, {coherence:?}");
                assert_eq!(batch_occluded[i], single_occluded[i], "batch occlusion {i}");
                assert_eq!(single_occluded[i], single[i].is_some(), "occluded iff hit, ray {i}");
                let (expect16, expect_occluded16) =
                    if active16[lane] { (single[i], single_occluded[i]) } else { (None, false) };
                assert!(same_hit(&packet16[lane], &expect16), "packet16 ray {i}, {coherence:?}");
                assert_eq!(occluded16[lane], expect_occluded16, "packet16 occlusion {i}");
                if lane < 8 {
                    let (expect8, expect_occluded8) =
                        if active8[lane] { (single[i], single_occluded[i]) } else { (None, false) };
                    assert!(same_hit(&packet8[lane], &expect8), "packet8 ray {i}, {coherence:?}");
                    assert_eq!(occluded8[lane], expect_occluded8, "packet8 occlusion {i}");
                }
            }
        }
    }
}

#[test]
fn eight_threads_give_exactly_the_results_of_one() {
    let scene = terrain_scene();
    let rays = random_rays(50_000);
    let one: Vec<Option<Hit>> = rays.iter().map(|r| scene.intersect(r)).collect();
    let pool = veach::embree::tracing_thread_pool(8).unwrap();
    let many: Vec<Option<Hit>> = pool.install(|| rays.par_iter().map(|r| scene.intersect(r)).collect());
    assert_eq!(one, many);
    let one_occluded: Vec<bool> = rays.iter().map(|r| scene.occluded(r)).collect();
    let many_occluded: Vec<bool> = pool.install(|| rays.par_iter().map(|r| scene.occluded(r)).collect());
    assert_eq!(one_occluded, many_occluded);
}

#[test]
fn scenes_are_shared_across_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Scene>();
    assert_send_sync::<Device>();
}

#[test]
fn bad_geometry_is_an_error_before_embree_sees_it() {
    let device = Device::new().unwrap();
    let mut builder = SceneBuilder::new(&device).unwrap();
    let nan = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y];
    assert!(matches!(
        builder.add_triangle_mesh(&nan, &[[0, 1, 2]]),
        Err(EmbreeError::PositionOutOfRange { index: 1, .. })
    ));
    let inf = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::INFINITY, 0.0)];
    assert!(matches!(
        builder.add_triangle_mesh(&inf, &[[0, 1, 2]]),
        Err(EmbreeError::PositionOutOfRange { index: 2, .. })
    ));
    // Finite but beyond Embree's ray range: Embree itself would abort on it.
    let huge = [Vec3::ZERO, Vec3::new(1e25, 0.0, 0.0), Vec3::Y];
    assert!(matches!(
        builder.add_triangle_mesh(&huge, &[[0, 1, 2]]),
        Err(EmbreeError::PositionOutOfRange { index: 1, .. })
    ));
    let huge_sphere = Sphere { center: Vec3::new(0.0, 1e20, 0.0), radius: 1.0 };
    assert!(matches!(builder.add_spheres(&[huge_sphere]), Err(EmbreeError::InvalidSphere { index: 0, .. })));
    let good = [Vec3::ZERO, Vec3::X, Vec3::Y];
    assert_eq!(
        builder.add_triangle_mesh(&good, &[[0, 1, 2], [0, 3, 1]]),
        Err(EmbreeError::IndexOutOfRange { triangle: 1, vertex: 3, vertex_count: 3 })
    );
    assert_eq!(builder.add_triangle_mesh(&[], &[]), Err(EmbreeError::EmptyMesh));
    assert_eq!(builder.add_triangle_mesh(&good, &[]), Err(EmbreeError::EmptyMesh));
    assert_eq!(builder.add_spheres(&[]), Err(EmbreeError::NoSpheres));
    let flat = Sphere { center: Vec3::ZERO, radius: 0.0 };
    assert!(matches!(builder.add_spheres(&[flat]), Err(EmbreeError::InvalidSphere { index: 0, .. })));
    // The builder is still usable, and ids stay dense after rejected geometry.
    assert_eq!(builder.add_triangle_mesh(&good, &[[0, 1, 2]]).unwrap(), GeometryId(0));
    let scene = builder.commit().unwrap();
    assert_eq!(scene.geometry_count(), 1);
}

#[test]
fn device_config_errors_are_results() {
    assert!(matches!(Device::with_config("threads=1\0"), Err(EmbreeError::ConfigContainsNul(_))));
    assert!(matches!(
        Device::with_config("threads=abc"),
        Err(EmbreeError::Embree { operation: "device creation", .. })
    ));
    assert!(Device::with_config("threads=1,verbose=0").is_ok());
}

/// Every `bvh` choice (compact leaves, spatial splits, robust traversal) builds a scene that
/// finds the default build's hits, ray by ray.
#[test]
fn every_bvh_choice_finds_the_same_hits() {
    use clap::ValueEnum;
    use veach::embree::BuildQuality;
    use veach::tracer::Bvh;
    let mesh = terrain(20_000);
    let device = Device::new().unwrap();
    let build = |bvh: Bvh| {
        let mut builder = SceneBuilder::with_options(&device, bvh.build_options()).unwrap();
        builder.add_triangle_mesh(&mesh.positions, &mesh.triangles).unwrap();
        builder.commit().unwrap()
    };
    let rays = random_rays(20_000);
    let default = build(Bvh::default());
    let expected: Vec<Option<Hit>> = rays.iter().map(|ray| default.intersect(ray)).collect();
    let hits = expected.iter().filter(|hit| hit.is_some()).count();
    assert!(hits > 2_000, "only {hits} rays hit the terrain");
    for &bvh in Bvh::value_variants() {
        let scene = build(bvh);
        let differing = rays.iter().zip(&expected).filter(|(ray, hit)| !same_hit(&scene.intersect(ray), hit));
        assert_eq!(differing.count(), 0, "{bvh:?}");
    }
    // Embree ignores HIGH in a robust scene, so `quality` must not ask for robust traversal.
    let quality = Bvh::Quality.build_options();
    assert_eq!((quality.quality, quality.robust), (BuildQuality::High, false));
    assert!(Bvh::Robust.build_options().robust);
}
