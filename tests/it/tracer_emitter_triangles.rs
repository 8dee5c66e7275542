//! Emissive triangles tested outside Embree (a few, up to `MAX_ANALYTIC_TRIANGLES`) against the
//! same triangles in Embree's emitter scene (past it): the same emitter hits; no ray through a
//! quad's shared diagonal passes between its triangles; batches at every instruction-set level
//! give the single ray's bits.

use glam::Vec3;
use veach::math::ray::{Hit, Ray};
use veach::mesh::TriangleMesh;
use veach::sampling::Rng;
use veach::simd::Isa;
use veach::tracer::{Bvh, Tracer, TracerBuilder, MAX_ANALYTIC_TRIANGLES};

fn mesh(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> TriangleMesh {
    TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals: None, uvs: None }
}

/// A box light of 12 triangles over a floor that does not emit, and with `far_away`, a far
/// emissive mesh that puts the emitters past `MAX_ANALYTIC_TRIANGLES` (into Embree); every
/// coordinate times `scale`.
fn tracer(far_away: bool, scale: f32) -> Tracer {
    let mesh =
        |positions: Vec<Vec3>, triangles| mesh(positions.into_iter().map(|p| p * scale).collect(), triangles);
    let mut builder = TracerBuilder::new(Bvh::Balanced).unwrap();
    let floor = [(-9.0, -9.0), (9.0, -9.0), (9.0, 9.0), (-9.0, 9.0)].map(|(x, z)| Vec3::new(x, 0.0, z));
    builder.add_mesh(&mesh(floor.to_vec(), vec![[0, 2, 1], [0, 3, 2]]), false).unwrap();
    let corners: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new([-1.5, 2.0][i & 1], [0.4, 1.3][(i >> 1) & 1], [-2.0, 1.0][i >> 2]))
        .collect();
    let faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
    let box_triangles = faces.iter().flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]]).collect();
    builder.add_mesh(&mesh(corners, box_triangles), true).unwrap();
    if far_away {
        let count = MAX_ANALYTIC_TRIANGLES as u32;
        let positions =
            (0..count + 2).map(|i| Vec3::new(1e4 + i as f32 * 1e-3, 1e4, 1e4 + (i % 2) as f32 * 1e-3));
        let triangles = (0..count).map(|i| [i, i + 1, i + 2]).collect();
        builder.add_mesh(&mesh(positions.collect(), triangles), true).unwrap();
    }
    builder.commit().unwrap()
}

fn rays(count: usize, scale: f32) -> Vec<Ray> {
    let mut rng = Rng::new(11, 0);
    let mut coordinate = |scale: f32| scale * (2.0 * rng.next_f32() - 1.0);
    (0..count)
        .map(|_| {
            let origin = Vec3::new(coordinate(6.0), 0.05 + coordinate(2.0).abs(), coordinate(6.0));
            let target = Vec3::new(coordinate(2.5), 0.8 + coordinate(0.8), coordinate(2.5));
            Ray::new(origin * scale, (target - origin).normalize())
        })
        .collect()
}

#[test]
fn few_emissive_triangles_give_embree_s_emitter_hits() {
    // At the unit scale and six orders of magnitude either way.
    for scale in [1e-6, 1.0, 1e6] {
        let (analytic, by_embree) = (tracer(false, scale), tracer(true, scale));
        assert!(!analytic.emitters_in_embree() && by_embree.emitters_in_embree());
        let (mut hits, mut inside) = (0, 0);
        for ray in &rays(20_000, scale) {
            let (a, b) = (analytic.intersect_emitters(ray), by_embree.intersect_emitters(ray));
            match (a, b) {
                (Some(a), Some(b)) => {
                    assert_eq!((a.geometry, a.primitive), (b.geometry, b.primitive), "along {ray:?}");
                    // Each rounds as it does: within a few ulps of the box's coordinates (2 scale).
                    assert!((a.t - b.t).abs() <= 1e-5 * (b.t + scale), "t {a:?} vs {b:?}");
                    assert!((a.u - b.u).abs() <= 1e-5 && (a.v - b.v).abs() <= 1e-5, "{a:?} vs {b:?}");
                    assert!((a.geometric_normal - b.geometric_normal).length() < 1e-6, "{a:?} vs {b:?}");
                    hits += 1;
                    inside += (ray.origin.y < 1.3 * scale && ray.origin.x.abs() < 1.5 * scale) as usize;
                }
                (None, None) => {}
                (a, b) => panic!("scale {scale}: one finds {a:?}, the other {b:?}, along {ray:?}"),
            }
        }
        assert!(hits > 5_000 && inside > 100, "scale {scale}: {hits} hits, {inside} from under the box");
    }
}

#[test]
fn no_ray_through_a_shared_edge_passes_between_its_triangles() {
    // The box's bottom face: triangles 4 and 5, which share the diagonal from corner 0 to 5.
    let tracer = tracer(false, 1.0);
    let (from, to) = (Vec3::new(-1.5, 0.4, -2.0), Vec3::new(2.0, 0.4, 1.0));
    let mut rng = Rng::new(3, 0);
    for step in 1..4_000 {
        let on_edge = from.lerp(to, step as f32 / 4_000.0);
        let origin = Vec3::new(8.0 * rng.next_f32() - 4.0, 0.01, 8.0 * rng.next_f32() - 4.0);
        let ray = Ray::new(origin, (on_edge - origin).normalize());
        let hit = tracer.intersect_emitters(&ray);
        assert!(hit.is_some_and(|hit| hit.primitive / 2 == 2), "{ray:?} finds {hit:?}");
    }
}

/// `intersect_emitters_batch` under one level.
struct Batch<'a> {
    tracer: &'a Tracer,
    rays: &'a [Ray],
}

impl pulp::WithSimd for Batch<'_> {
    type Output = Vec<Option<Hit>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Vec<Option<Hit>> {
        let mut hits = vec![None; self.rays.len()];
        self.tracer.intersect_emitters_batch(simd, self.rays, &mut hits);
        hits
    }
}

#[test]
fn batches_at_every_level_give_the_single_ray_s_bits() {
    let tracer = tracer(false, 1.0);
    // An odd count: the last chunk's lanes are partly empty.
    let rays = rays(3_001, 1.0);
    let single: Vec<Option<Hit>> = rays.iter().map(|ray| tracer.intersect_emitters(ray)).collect();
    assert!(single.iter().filter(|hit| hit.is_some()).count() > 500);
    for level in Isa::available() {
        assert_eq!(level.run(Batch { tracer: &tracer, rays: &rays }), single, "{level}");
    }
}
