//! Sphere lights traced outside Embree (a few, analytically) against the same spheres traced by
//! Embree's sphere primitive (many, past `MAX_ANALYTIC_SPHERES`): the same hits, occlusion and
//! emitter hits, with meshes in front of and behind them; batches and runs as single rays.

use glam::Vec3;
use veach::math::ray::{Hit, Ray};
use veach::math::sphere::{Sphere, SURFACE_ERROR_ULPS};
use veach::mesh::TriangleMesh;
use veach::sampling::Rng;
use veach::tracer::{Bvh, Tracer, TracerBuilder, MAX_ANALYTIC_SPHERES};

/// A floor quad under a grid of spheres, the spheres added as one set or in sets of `per_set`.
fn tracer(spheres: &[Sphere], per_set: usize) -> Tracer {
    let mut builder = TracerBuilder::new(Bvh::Balanced).unwrap();
    let floor = TriangleMesh {
        positions: vec![
            Vec3::new(-9.0, 0.0, -9.0),
            Vec3::new(9.0, 0.0, -9.0),
            Vec3::new(9.0, 0.0, 9.0),
            Vec3::new(-9.0, 0.0, 9.0),
        ]
        .into(),
        triangles: vec![[0, 2, 1], [0, 3, 2]].into(),
        normals: None,
        uvs: None,
    };
    builder.add_mesh(&floor, false).unwrap();
    for set in spheres.chunks(per_set) {
        builder.add_spheres(set, true).unwrap();
    }
    builder.commit().unwrap()
}

fn sphere_grid() -> Vec<Sphere> {
    let mut spheres = Vec::new();
    for i in 0..(2 * MAX_ANALYTIC_SPHERES + 2) {
        let (x, z) = ((i % 12) as f32 - 5.5, (i / 12) as f32 - 5.5);
        spheres.push(Sphere {
            center: Vec3::new(x, 0.3 + 0.1 * (i % 3) as f32, z),
            radius: 0.2 + 0.02 * (i % 5) as f32,
        });
    }
    spheres
}

fn rays(count: usize) -> Vec<Ray> {
    let mut rng = Rng::new(5, 0);
    (0..count)
        .map(|_| {
            let origin = Vec3::new(
                12.0 * rng.next_f32() - 6.0,
                0.05 + 2.0 * rng.next_f32(),
                12.0 * rng.next_f32() - 6.0,
            );
            let target =
                Vec3::new(12.0 * rng.next_f32() - 6.0, 0.6 * rng.next_f32(), 12.0 * rng.next_f32() - 6.0);
            let direction = (target - origin).normalize();
            match rng.next_f32() < 0.5 {
                true => Ray::new(origin, direction),
                false => Ray::segment(origin, direction, 0.0, 3.0 * rng.next_f32()),
            }
        })
        .collect()
}

/// The point a hit names, and how far from it two renderings of one surface may differ.
fn point(ray: &Ray, hit: &Hit) -> Vec3 {
    ray.at(hit.t)
}

fn assert_same_surface(ray: &Ray, analytic: Option<Hit>, embree: Option<Hit>, what: &str) {
    // Embree's sphere test rounds as it does: both sit on the sphere within a few ulps of its
    // scale, so their points agree within twice the bound (a graze may hit in one alone).
    let tolerance = 4.0 * SURFACE_ERROR_ULPS * f32::EPSILON * 20.0;
    match (analytic, embree) {
        (Some(a), Some(b)) => {
            let gap = (point(ray, &a) - point(ray, &b)).length();
            assert!(gap <= tolerance.max(1e-4 * a.t), "{what}: {a:?} vs {b:?} along {ray:?}");
        }
        (None, None) => {}
        (a, b) => panic!("{what}: one finds {a:?}, the other {b:?}, along {ray:?}"),
    }
}

#[test]
fn spheres_outside_embree_give_embree_s_hits_occlusion_and_emitter_hits() {
    let spheres = sphere_grid();
    assert!(spheres.len() > MAX_ANALYTIC_SPHERES, "one set of these goes to Embree");
    let by_embree = tracer(&spheres, spheres.len());
    let analytic = tracer(&spheres, MAX_ANALYTIC_SPHERES / 2);
    let rays = rays(20_000);
    let (mut sphere_hits, mut floor_hits, mut blocked) = (0, 0, 0);
    for ray in &rays {
        let (a, b) = (analytic.intersect(ray), by_embree.intersect(ray));
        assert_same_surface(ray, a, b, "intersect");
        match a {
            Some(hit) if hit.geometry.0 > 0 => sphere_hits += 1,
            Some(_) => floor_hits += 1,
            None => {}
        }
        let occluded = analytic.occluded(ray);
        assert_eq!(occluded, by_embree.occluded(ray), "occluded along {ray:?}");
        blocked += occluded as usize;
        assert_same_surface(
            ray,
            analytic.intersect_emitters(ray),
            by_embree.intersect_emitters(ray),
            "emitters",
        );
    }
    assert!(
        sphere_hits > 2_000 && floor_hits > 2_000 && blocked > 5_000,
        "{sphere_hits} {floor_hits} {blocked}"
    );
}

#[test]
fn batches_and_runs_of_analytic_spheres_are_single_rays_exactly() {
    let spheres = sphere_grid();
    let tracer = tracer(&spheres[..MAX_ANALYTIC_SPHERES], MAX_ANALYTIC_SPHERES);
    let rays = rays(4_000);
    let single: Vec<Option<Hit>> = rays.iter().map(|ray| tracer.intersect(ray)).collect();
    let mut batch = vec![None; rays.len()];
    tracer.intersect_batch(&rays, &mut batch);
    assert_eq!(batch, single);
    for (run, expected) in rays.chunks(16).zip(single.chunks(16)) {
        let mut hits = vec![None; run.len()];
        tracer.intersect_run(pulp::Scalar::new(), run, &mut hits);
        // A coherent packet may break a tie on the floor's shared edge another way; spheres never tie.
        for ((ray, hit), expected) in run.iter().zip(&hits).zip(expected) {
            assert_same_surface(ray, *hit, *expected, "run");
        }
    }
    let mut occluded = vec![false; rays.len()];
    tracer.occluded_batch(pulp::Scalar::new(), &rays, &mut occluded);
    assert_eq!(occluded, rays.iter().map(|ray| tracer.occluded(ray)).collect::<Vec<_>>());
    let mut emitters = vec![None; rays.len()];
    tracer.intersect_emitters_batch(pulp::Scalar::new(), &rays, &mut emitters);
    assert_eq!(emitters, rays.iter().map(|ray| tracer.intersect_emitters(ray)).collect::<Vec<_>>());
    assert!(emitters.iter().any(Option::is_some), "some rays reach a sphere");
}
