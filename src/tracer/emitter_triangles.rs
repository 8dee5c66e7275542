//! Emissive triangles the tracer intersects itself when a scene has few: Embree traced a BSDF
//! ray through a scene of a quad light's two triangles in about 200 instructions, and a
//! watertight test costs a few per triangle with the rays in vector lanes.

use glam::Vec3;
use pulp::Simd;

use super::ray_lanes::{RayLanes, CHUNK};
use crate::math::ray::{GeometryId, Hit, Ray};
use crate::simd::lanes::{difference_of_products, store, V3};

/// At most this many emissive triangles are tested one by one; more go into Embree's BVH.
pub const MAX_ANALYTIC_TRIANGLES: usize = 16;

/// One emissive triangle, as the test reads it.
#[derive(Debug, Clone, Copy)]
struct EmitterTriangle {
    geometry: GeometryId,
    primitive: u32,
    corners: [Vec3; 3],
    /// Unit, on the side where the winding is counter-clockwise (as Embree's hits give it).
    normal: Vec3,
}

/// The emissive triangles of every emissive mesh, in the order they were added.
#[derive(Debug, Default)]
pub(super) struct EmitterTriangles {
    triangles: Vec<EmitterTriangle>,
}

/// The closest triangle each lane's ray hit (its index as a float; −1 for none), t, u and v.
struct HitLanes {
    triangle: [f32; CHUNK],
    t: [f32; CHUNK],
    u: [f32; CHUNK],
    v: [f32; CHUNK],
}

impl EmitterTriangles {
    /// Adds the triangles of geometry `geometry` (vertex positions and their corners' indices).
    pub(super) fn add_mesh(&mut self, geometry: GeometryId, positions: &[Vec3], triangles: &[[u32; 3]]) {
        for (primitive, corners) in triangles.iter().enumerate() {
            let corners = corners.map(|index| positions[index as usize]);
            let normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize_or_zero();
            let primitive = primitive as u32;
            self.triangles.push(EmitterTriangle { geometry, primitive, corners, normal });
        }
    }

    /// The closest triangle along each ray, into `hits` (which it overwrites), `S::F32_LANES`
    /// rays at a time.
    #[inline(always)]
    pub(super) fn intersect<S: Simd>(&self, simd: S, rays: &[Ray], hits: &mut [Option<Hit>]) {
        let mut lanes = RayLanes::new();
        let mut found =
            HitLanes { triangle: [-1.0; CHUNK], t: [0.0; CHUNK], u: [0.0; CHUNK], v: [0.0; CHUNK] };
        for (chunk, chunk_hits) in rays.chunks(S::F32_LANES).zip(hits.chunks_mut(S::F32_LANES)) {
            lanes.gather(chunk);
            self.intersect_lanes(simd, &lanes, &mut found);
            for (lane, hit) in chunk_hits.iter_mut().enumerate() {
                *hit = found.hit(&self.triangles, lane);
            }
        }
    }

    /// The watertight test of Woop, Benthin and Wald (2013) against every triangle, keeping
    /// each lane's closest hit in (tnear, tfar): the edge functions of an edge two triangles
    /// share are each other's negation, so a ray through it cannot pass between them.
    #[inline(always)]
    fn intersect_lanes<S: Simd>(&self, simd: S, rays: &RayLanes, found: &mut HitLanes) {
        let zero = simd.splat_f32s(0.0);
        let origin = rays.origin(simd);
        let space = RaySpace::new(simd, rays.direction(simd));
        let tnear = rays.tnear(simd);
        let mut closest = rays.tfar(simd);
        let (mut triangle, mut closest_u, mut closest_v) = (simd.splat_f32s(-1.0), zero, zero);
        for (index, shape) in self.triangles.iter().enumerate() {
            // No closures here: one would be compiled apart, for the baseline level alone.
            let a = space.sheared(simd, V3::splat(simd, shape.corners[0]).sub(simd, origin));
            let b = space.sheared(simd, V3::splat(simd, shape.corners[1]).sub(simd, origin));
            let c = space.sheared(simd, V3::splat(simd, shape.corners[2]).sub(simd, origin));
            // Each corner's weight, times twice the projected area.
            let weight_a = difference_of_products(simd, c.x, b.y, c.y, b.x);
            let weight_b = difference_of_products(simd, a.x, c.y, a.y, c.x);
            let weight_c = difference_of_products(simd, b.x, a.y, b.y, a.x);
            let some_below = simd.or_m32s(
                simd.or_m32s(simd.less_than_f32s(weight_a, zero), simd.less_than_f32s(weight_b, zero)),
                simd.less_than_f32s(weight_c, zero),
            );
            let some_above = simd.or_m32s(
                simd.or_m32s(simd.greater_than_f32s(weight_a, zero), simd.greater_than_f32s(weight_b, zero)),
                simd.greater_than_f32s(weight_c, zero),
            );
            let determinant = simd.add_f32s(simd.add_f32s(weight_a, weight_b), weight_c);
            let scaled_t = simd.add_f32s(
                simd.add_f32s(simd.mul_f32s(weight_a, a.z), simd.mul_f32s(weight_b, b.z)),
                simd.mul_f32s(weight_c, c.z),
            );
            let inverse = simd.div_f32s(simd.splat_f32s(1.0), determinant);
            let t = simd.mul_f32s(scaled_t, inverse);
            let crosses = simd.and_m32s(
                simd.or_m32s(simd.not_m32s(some_below), simd.not_m32s(some_above)),
                simd.not_m32s(simd.equal_f32s(determinant, zero)),
            );
            // Written so that NaN (a degenerate triangle) fails the comparisons.
            let within = simd.and_m32s(simd.greater_than_f32s(t, tnear), simd.less_than_f32s(t, closest));
            let nearer = simd.and_m32s(crosses, within);
            closest = simd.select_f32s(nearer, t, closest);
            closest_u = simd.select_f32s(nearer, simd.mul_f32s(weight_b, inverse), closest_u);
            closest_v = simd.select_f32s(nearer, simd.mul_f32s(weight_c, inverse), closest_v);
            triangle = simd.select_f32s(nearer, simd.splat_f32s(index as f32), triangle);
        }
        store(simd, &mut found.triangle, 0, triangle);
        store(simd, &mut found.t, 0, closest);
        store(simd, &mut found.u, 0, closest_u);
        store(simd, &mut found.v, 0, closest_v);
    }
}

/// Each lane's ray space: its direction's largest axis becomes z (the other two in the order
/// that keeps the winding), then a shear takes the direction to +z.
struct RaySpace<S: Simd> {
    z_is_x: S::m32s,
    z_is_y: S::m32s,
    swapped: S::m32s,
    shear_x: S::f32s,
    shear_y: S::f32s,
    shear_z: S::f32s,
}

impl<S: Simd> RaySpace<S> {
    #[inline(always)]
    fn new(simd: S, direction: V3<S::f32s>) -> Self {
        let size = direction.abs(simd);
        let z_is_x = simd.and_m32s(
            simd.greater_than_or_equal_f32s(size.x, size.y),
            simd.greater_than_or_equal_f32s(size.x, size.z),
        );
        let z_is_y = simd.and_m32s(simd.not_m32s(z_is_x), simd.greater_than_or_equal_f32s(size.y, size.z));
        let z = simd.select_f32s(z_is_x, direction.x, simd.select_f32s(z_is_y, direction.y, direction.z));
        let zero = simd.splat_f32s(0.0);
        let swapped = simd.less_than_f32s(z, zero);
        let mut space = RaySpace { z_is_x, z_is_y, swapped, shear_x: zero, shear_y: zero, shear_z: zero };
        let permuted = space.permuted(simd, direction);
        space.shear_x = simd.div_f32s(permuted.x, permuted.z);
        space.shear_y = simd.div_f32s(permuted.y, permuted.z);
        space.shear_z = simd.div_f32s(simd.splat_f32s(1.0), permuted.z);
        space
    }

    /// The coordinates of `p` in the order (next axis after z, the one after that, z), the
    /// first two swapped where the direction's z is negative.
    #[inline(always)]
    fn permuted(&self, simd: S, p: V3<S::f32s>) -> V3<S::f32s> {
        let z = simd.select_f32s(self.z_is_x, p.x, simd.select_f32s(self.z_is_y, p.y, p.z));
        let after_z = simd.select_f32s(self.z_is_x, p.y, simd.select_f32s(self.z_is_y, p.z, p.x));
        let last = simd.select_f32s(self.z_is_x, p.z, simd.select_f32s(self.z_is_y, p.x, p.y));
        V3 {
            x: simd.select_f32s(self.swapped, last, after_z),
            y: simd.select_f32s(self.swapped, after_z, last),
            z,
        }
    }

    /// `p` (relative to the ray's origin) in ray space, z scaled so that the ray reaches it at t = z.
    #[inline(always)]
    fn sheared(&self, simd: S, p: V3<S::f32s>) -> V3<S::f32s> {
        let p = self.permuted(simd, p);
        V3 {
            x: simd.sub_f32s(p.x, simd.mul_f32s(self.shear_x, p.z)),
            y: simd.sub_f32s(p.y, simd.mul_f32s(self.shear_y, p.z)),
            z: simd.mul_f32s(self.shear_z, p.z),
        }
    }
}

impl HitLanes {
    #[inline(always)]
    fn hit(&self, triangles: &[EmitterTriangle], lane: usize) -> Option<Hit> {
        let shape = triangles.get(usize::try_from(self.triangle[lane] as i32).ok()?)?;
        Some(Hit {
            t: self.t[lane],
            geometry: shape.geometry,
            primitive: shape.primitive,
            u: self.u[lane],
            v: self.v[lane],
            geometric_normal: shape.normal,
            instance: None,
        })
    }
}
