//! Spheres the tracer intersects itself, outside Embree: Debian's Embree sphere primitive costs
//! every ray of a scene about 24 ns even when the ray misses it, and a few analytic tests cost
//! a few, run on `S::F32_LANES` rays at a time. Meshes still occlude them through Embree; the
//! closer hit wins.

use pulp::Simd;

use super::ray_lanes::{RayLanes, CHUNK};
use crate::math::ray::{GeometryId, Hit, Ray};
use crate::math::sphere::Sphere;
use crate::simd::lanes::{load, negated, store, V3};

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
    /// `hit`, or a sphere's hit if one lies closer along the ray (at the same t, the sphere's).
    #[inline(always)]
    fn closest(&self, ray: &Ray, hit: Option<Hit>, t: f32, index: f32) -> Option<Hit> {
        let Ok(index) = usize::try_from(index as i32) else { return hit };
        let sphere = &self.spheres[index];
        Some(Hit {
            t,
            geometry: self.geometry,
            primitive: index as u32,
            u: 0.0,
            v: 0.0,
            geometric_normal: (ray.at(t) - sphere.center).normalize_or(glam::Vec3::Z),
            instance: None,
        })
    }

    /// Each lane's nearest sphere within its ray's interval, up to `tfar` (a closer hit's t),
    /// as its index (−1 for none) and t.
    #[inline(always)]
    fn nearest_lanes<S: Simd>(&self, simd: S, rays: &RayLanes, mut tfar: S::f32s) -> (S::f32s, S::f32s) {
        let (origin, direction, tnear) = (rays.origin(simd), rays.direction(simd), rays.tnear(simd));
        let mut nearest = simd.splat_f32s(-1.0);
        for (index, sphere) in self.spheres.iter().enumerate() {
            let (t, hit) = intersect_sphere_lanes(simd, sphere, origin, direction, tnear, tfar);
            tfar = simd.select_f32s(hit, t, tfar);
            nearest = simd.select_f32s(hit, simd.splat_f32s(index as f32), nearest);
        }
        (nearest, tfar)
    }

    /// Whether any of the spheres lies along each lane's ray segment.
    #[inline(always)]
    fn blocks_lanes<S: Simd>(&self, simd: S, rays: &RayLanes) -> S::m32s {
        let (origin, direction, tnear, tfar) =
            (rays.origin(simd), rays.direction(simd), rays.tnear(simd), rays.tfar(simd));
        let zero = simd.splat_f32s(0.0);
        // False in every lane: nothing blocks yet.
        let mut blocked = simd.less_than_f32s(zero, zero);
        for sphere in &self.spheres {
            blocked =
                simd.or_m32s(blocked, intersect_sphere_lanes(simd, sphere, origin, direction, tnear, tfar).1);
        }
        blocked
    }
}

/// `Sphere::intersect` for each lane's ray (origin, direction, [tnear, tfar]), with its
/// operations in its order: the nearest root in range, and whether there is one.
#[inline(always)]
fn intersect_sphere_lanes<S: Simd>(
    simd: S,
    sphere: &Sphere,
    origin: V3<S::f32s>,
    direction: V3<S::f32s>,
    tnear: S::f32s,
    tfar: S::f32s,
) -> (S::f32s, S::m32s) {
    let radius = simd.splat_f32s(sphere.radius);
    let offset = origin.sub(simd, V3::splat(simd, sphere.center));
    let a = direction.dot(simd, direction);
    let half_b = offset.dot(simd, direction);
    let across = offset.sub(simd, direction.scale(simd, simd.div_f32s(half_b, a)));
    let across = simd.sqrt_f32s(across.dot(simd, across));
    let discriminant = simd.mul_f32s(simd.sub_f32s(radius, across), simd.add_f32s(radius, across));
    let distance = simd.sqrt_f32s(offset.dot(simd, offset));
    let c = simd.mul_f32s(simd.sub_f32s(distance, radius), simd.add_f32s(distance, radius));
    let root = simd.sqrt_f32s(simd.mul_f32s(a, discriminant));
    let signed_root = simd.or_f32s(simd.and_f32s(half_b, simd.splat_f32s(-0.0)), simd.abs_f32s(root));
    let q = simd.sub_f32s(negated(simd, half_b), signed_root);
    let (t0, t1) = (simd.div_f32s(c, q), simd.div_f32s(q, a));
    // f32::min and max: a NaN operand gives the other.
    let t0_nan = simd.not_m32s(simd.equal_f32s(t0, t0));
    let near = simd.select_f32s(simd.or_m32s(t0_nan, simd.less_than_f32s(t1, t0)), t1, t0);
    let far = simd.select_f32s(simd.or_m32s(t0_nan, simd.greater_than_f32s(t1, t0)), t1, t0);
    // A tangent ray through the centre's foot: one root, at the foot itself.
    let tangent = simd.equal_f32s(q, simd.splat_f32s(0.0));
    let foot = simd.div_f32s(negated(simd, half_b), a);
    let (near, far) = (simd.select_f32s(tangent, foot, near), simd.select_f32s(tangent, foot, far));
    let (near_in, far_in) = (within(simd, near, tnear, tfar), within(simd, far, tnear, tfar));
    // A NaN discriminant gives NaN roots, which no range holds.
    let hit = simd.and_m32s(
        simd.not_m32s(simd.less_than_f32s(discriminant, simd.splat_f32s(0.0))),
        simd.or_m32s(near_in, far_in),
    );
    (simd.select_f32s(near_in, near, far), hit)
}

/// Whether t lies in [tnear, tfar] (not where it is NaN).
#[inline(always)]
fn within<S: Simd>(simd: S, t: S::f32s, tnear: S::f32s, tfar: S::f32s) -> S::m32s {
    simd.and_m32s(simd.greater_than_or_equal_f32s(t, tnear), simd.less_than_or_equal_f32s(t, tfar))
}

/// Each set's hits merged into `hits` (from Embree, for the same rays), `simd`'s lanes at a
/// time; with `emitters_only`, the lights' sets alone.
#[inline(always)]
pub(super) fn closest_of_all<S: Simd>(
    simd: S,
    sets: &[SphereSet],
    rays: &[Ray],
    hits: &mut [Option<Hit>],
    emitters_only: bool,
) {
    let mut lanes = RayLanes::new();
    let (mut nearest, mut nearest_t) = ([0.0f32; CHUNK], [0.0f32; CHUNK]);
    for set in sets {
        if !set.emissive && emitters_only {
            continue;
        }
        for (chunk, chunk_hits) in rays.chunks(S::F32_LANES).zip(hits.chunks_mut(S::F32_LANES)) {
            lanes.gather(chunk);
            // No closures here: one would be compiled apart, for the baseline level alone.
            for (lane, (ray, hit)) in chunk.iter().zip(chunk_hits.iter()).enumerate() {
                nearest_t[lane] = match hit {
                    Some(hit) => hit.t,
                    None => ray.tfar,
                };
            }
            let (index, t) = set.nearest_lanes(simd, &lanes, load(simd, &nearest_t, 0));
            store(simd, &mut nearest, 0, index);
            store(simd, &mut nearest_t, 0, t);
            for (lane, (ray, hit)) in chunk.iter().zip(chunk_hits.iter_mut()).enumerate() {
                *hit = set.closest(ray, *hit, nearest_t[lane], nearest[lane]);
            }
        }
    }
}

/// Each set's occlusion added to `occluded` (from Embree, for the same rays), `simd`'s lanes
/// at a time.
#[inline(always)]
pub(super) fn block_all<S: Simd>(simd: S, sets: &[SphereSet], rays: &[Ray], occluded: &mut [bool]) {
    let mut lanes = RayLanes::new();
    let mut blocked = [0.0f32; CHUNK];
    let (yes, no) = (simd.splat_f32s(1.0), simd.splat_f32s(0.0));
    for set in sets {
        for (chunk, chunk_occluded) in rays.chunks(S::F32_LANES).zip(occluded.chunks_mut(S::F32_LANES)) {
            lanes.gather(chunk);
            store(simd, &mut blocked, 0, simd.select_f32s(set.blocks_lanes(simd, &lanes), yes, no));
            for (lane, occluded) in chunk_occluded.iter_mut().enumerate() {
                *occluded = *occluded || blocked[lane] != 0.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use crate::simd::Isa;
    use glam::Vec3;

    /// `closest_of_all` and `block_all` over one set, under one level.
    struct Lanes<'a> {
        set: &'a SphereSet,
        rays: &'a [Ray],
    }

    impl pulp::WithSimd for Lanes<'_> {
        type Output = (Vec<Option<Hit>>, Vec<bool>);

        #[inline(always)]
        fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
            let (mut hits, mut occluded) = (vec![None; self.rays.len()], vec![false; self.rays.len()]);
            closest_of_all(simd, std::slice::from_ref(self.set), self.rays, &mut hits, false);
            block_all(simd, std::slice::from_ref(self.set), self.rays, &mut occluded);
            (hits, occluded)
        }
    }

    /// Rays from outside and inside the spheres, toward them and grazing them, whole and
    /// as segments, some directions not of unit length; an odd count.
    fn rays(spheres: &[Sphere]) -> Vec<Ray> {
        let mut rng = Rng::new(9, 0);
        (0..5_001)
            .map(|case| {
                let sphere = spheres[case % spheres.len()];
                let (a, b, c) = (rng.next_vec2(), rng.next_f32(), rng.next_f32());
                let around = Vec3::new(a.x - 0.5, a.y - 0.5, b - 0.5).normalize_or(Vec3::X);
                let origin = sphere.center + around * sphere.radius * (0.5 + 4.0 * c);
                let aim = sphere.center + Vec3::new(a.y - 0.5, b - 0.5, a.x - 0.5) * sphere.radius * 2.4;
                let direction = if case % 3 == 0 { aim - origin } else { (aim - origin).normalize() };
                match case % 4 {
                    0 => Ray::segment(origin, direction, 0.0, 2.0 * c * sphere.radius),
                    1 => Ray::segment(origin, direction, c * sphere.radius, f32::INFINITY),
                    _ => Ray::new(origin, direction),
                }
            })
            .collect()
    }

    #[test]
    fn the_vector_test_gives_sphere_intersect_s_bits_at_every_level() {
        let spheres = vec![
            Sphere { center: Vec3::ZERO, radius: 1.0 },
            Sphere { center: Vec3::new(1.2, 0.3, -0.4), radius: 0.5 },
            Sphere { center: Vec3::new(1e3, -2.0, 5.0), radius: 1e-2 },
        ];
        let set = SphereSet { geometry: GeometryId(3), spheres: spheres.clone(), emissive: true };
        let rays = rays(&spheres);
        // The scalar test, each sphere in turn against the segment that ends at the nearest so far.
        let expected: Vec<Option<(u32, u32)>> = rays
            .iter()
            .map(|ray| {
                let (mut segment, mut nearest) = (*ray, None);
                for (index, sphere) in spheres.iter().enumerate() {
                    if let Some(t) = sphere.intersect(&segment) {
                        (segment.tfar, nearest) = (t, Some((index as u32, t.to_bits())));
                    }
                }
                nearest
            })
            .collect();
        let hits = expected.iter().filter(|hit| hit.is_some()).count();
        assert!(hits > 1_500 && hits < 4_500, "{hits} of {} rays hit", rays.len());
        for level in Isa::available() {
            let (found, occluded) = level.run(Lanes { set: &set, rays: &rays });
            let found: Vec<Option<(u32, u32)>> =
                found.iter().map(|hit| hit.map(|hit| (hit.primitive, hit.t.to_bits()))).collect();
            assert_eq!(found, expected, "{level}");
            let blocked: Vec<bool> = expected.iter().map(Option::is_some).collect();
            assert_eq!(occluded, blocked, "{level}");
        }
    }
}
