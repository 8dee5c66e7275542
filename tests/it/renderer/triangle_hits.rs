//! Camera hits on plain meshes reconstructed as vectors (`TriangleHits`) against the scalar
//! `Scene::surface`, at every instruction-set level this CPU has: the same bits, lane by lane,
//! with vertex normals (env-spheres) and without (cornell-box, veach-mis).

use glam::Vec2;
use veach::math::ray::Hit;
use veach::scene::{Scene, TriangleHits};
use veach::simd::Isa;

use crate::support::common::{bundled_scene, scratch};

/// Gathers `hits` on plain meshes and reconstructs them under one level.
struct Reconstruct<'a> {
    scene: &'a Scene,
    hits: &'a [Hit],
}

impl pulp::WithSimd for Reconstruct<'_> {
    type Output = TriangleHits;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> TriangleHits {
        let mut gathered = TriangleHits::default();
        for (lane, hit) in self.hits.iter().enumerate() {
            if let Some(shape) = self.scene.plain_mesh(hit) {
                gathered.push(lane, shape, *hit);
            }
        }
        gathered.reconstruct(simd);
        gathered
    }
}

#[test]
fn vector_reconstruction_gives_the_scalar_surface_bits_at_every_level() {
    let dir = scratch("triangle-hits");
    for name in ["cornell-box", "veach-mis", "env-spheres"] {
        let loaded = Scene::load(&bundled_scene(name, &dir, 64, 48)).unwrap();
        let scene = &loaded.scene;
        let camera = &scene.camera;
        // Every pixel's corner and an off-centre point in it: 6 144 rays, some odd lane counts.
        let films = (0..48 * 64).flat_map(|i| {
            let pixel = Vec2::new((i % 64) as f32, (i / 64) as f32);
            [pixel, pixel + Vec2::new(0.37, 0.71)]
        });
        let rays: Vec<_> = films.map(|film| camera.ray(film)).take(6_141).collect();
        let hits: Vec<(usize, Hit)> =
            rays.iter().enumerate().filter_map(|(i, ray)| Some((i, scene.tracer.intersect(ray)?))).collect();
        let only_hits: Vec<Hit> = hits.iter().map(|&(_, hit)| hit).collect();
        // Batches below the gathering's capacity (a wave's 256 lanes), the last of odd length.
        let mut compared = 0;
        let levels = Isa::available();
        let batches = levels
            .iter()
            .flat_map(|&level| only_hits.chunks(250).zip(hits.chunks(250)).map(move |b| (level, b)));
        for (level, (batch, batch_hits)) in batches {
            let gathered = level.run(Reconstruct { scene, hits: batch });
            compared += gathered.count();
            for index in 0..gathered.count() {
                let lane = gathered.lanes[index] as usize;
                let (ray_index, hit) = batch_hits[lane];
                let expected = scene.surface(&rays[ray_index], &hit);
                let what = format!("{name}, {level}, ray {ray_index}");
                let point = gathered.point(index);
                assert_eq!(
                    point.position.to_array().map(f32::to_bits),
                    expected.position.to_array().map(f32::to_bits),
                    "{what}"
                );
                assert_eq!(
                    point.error.to_array().map(f32::to_bits),
                    expected.error.to_array().map(f32::to_bits),
                    "{what}"
                );
                let frame = |p: &veach::scene::SurfacePoint| {
                    [p.shading.tangent, p.shading.bitangent, p.shading.normal]
                        .map(|v| v.to_array().map(f32::to_bits))
                };
                assert_eq!(frame(&point), frame(&expected), "{what}");
                assert_eq!((point.material, point.emitter), (expected.material, expected.emitter), "{what}");
            }
        }
        assert!(compared > levels.len() * only_hits.len() / 2, "{name}: most hits are on plain meshes");
    }
}
