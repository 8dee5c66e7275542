//! Spheres the tracer intersects itself, outside Embree: Debian's Embree sphere primitive costs
//! every ray of a scene about 24 ns even when the ray misses it, and a few analytic tests cost
//! a few. Meshes still occlude them through Embree; the closer hit wins.

use crate::math::ray::{GeometryId, Hit, Ray};
use crate::math::sphere::Sphere;

/// At most this many spheres are intersected one by one; more go into Embree's BVH, whose
/// sphere primitive then costs less than testing each of them.
pub const MAX_ANALYTIC_SPHERES: usize = 64;

/// One geometry of spheres; a hit's primitive is the sphere's index.
pub(super) struct SphereSet {
    pub(super) geometry: GeometryId,
    pub(super) spheres: Vec<Sphere>,
    /// Lights, which `intersect_emitters` finds too.
    pub(super) emissive: bool,
}

impl SphereSet {
    /// `hit`, or a sphere's hit if one lies closer along the ray.
    #[inline(always)]
    pub(super) fn closest(&self, ray: &Ray, hit: Option<Hit>) -> Option<Hit> {
        let mut closest = hit;
        let mut segment = *ray;
        for (index, sphere) in self.spheres.iter().enumerate() {
            if let Some(hit) = &closest {
                segment.tfar = hit.t;
            }
            if let Some(t) = sphere.intersect(&segment) {
                let normal = (ray.at(t) - sphere.center).normalize_or(glam::Vec3::Z);
                closest = Some(Hit {
                    t,
                    geometry: self.geometry,
                    primitive: index as u32,
                    u: 0.0,
                    v: 0.0,
                    geometric_normal: normal,
                    instance: None,
                });
            }
        }
        closest
    }

    /// Whether any of the spheres lies along the ray segment.
    #[inline(always)]
    pub(super) fn blocks(&self, ray: &Ray) -> bool {
        self.spheres.iter().any(|sphere| sphere.intersect(ray).is_some())
    }
}

/// Each set's hits merged into `hits` (from Embree, for the same rays); with `emitters_only`,
/// the lights' sets alone.
#[inline(always)]
pub(super) fn closest_of_all(
    sets: &[SphereSet],
    rays: &[Ray],
    hits: &mut [Option<Hit>],
    emitters_only: bool,
) {
    for set in sets.iter().filter(|set| set.emissive || !emitters_only) {
        for (ray, hit) in rays.iter().zip(hits.iter_mut()) {
            *hit = set.closest(ray, *hit);
        }
    }
}

/// Each set's occlusion added to `occluded` (from Embree, for the same rays).
#[inline(always)]
pub(super) fn block_all(sets: &[SphereSet], rays: &[Ray], occluded: &mut [bool]) {
    for set in sets {
        for (ray, occluded) in rays.iter().zip(occluded.iter_mut()) {
            *occluded = *occluded || set.blocks(ray);
        }
    }
}
