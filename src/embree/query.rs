//! Ray queries on a committed scene: single rays, packets of 8 or 16, and batches.
//!
//! Tracing does no error checks: the inputs were validated when the scene was built.

use glam::Vec3;

use super::ray::{hit_from_parts, hit_from_single, raw_ray, raw_ray_hit, RawHitLane, RAY_MASK};
use super::scene::Scene;
use super::sys;
use crate::math::ray::{Hit, Ray};

/// Whether a packet's rays start near one another and point alike, as camera rays of
/// neighbouring pixels do: Embree then traverses the packet together.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coherence {
    Coherent,
    Incoherent,
}

impl Coherence {
    fn flag(self) -> i32 {
        match self {
            Coherence::Coherent => 1,
            Coherence::Incoherent => 0,
        }
    }
}

/// The lane count of a packet layout, read off the type of one of its fields.
const fn lanes<T, const N: usize>(_field: fn(&T) -> &[f32; N]) -> usize {
    N
}

/// Embree's per-lane validity flags, aligned for the widest packet.
#[repr(C, align(64))]
struct ValidMask([i32; 16]);

impl ValidMask {
    fn new(active: &[bool]) -> Self {
        let mut mask = ValidMask([0; 16]);
        for (lane, &on) in active.iter().enumerate() {
            mask.0[lane] = if on { -1 } else { 0 };
        }
        mask
    }
}

/// One of Embree's struct-of-arrays packet layouts.
trait Packet {
    const WIDTH: usize;
    type RayHit: Default;
    type Ray: Default;
    fn set_ray(packet: &mut Self::Ray, lane: usize, ray: &Ray);
    fn ray_of(packet: &mut Self::RayHit) -> &mut Self::Ray;
    fn hit(packet: &Self::RayHit, lane: usize) -> Option<Hit>;
    fn occluded(packet: &Self::Ray, lane: usize) -> bool;
    fn intersect(scene: &Scene, valid: &ValidMask, packet: &mut Self::RayHit, coherence: Coherence);
    fn occlude(scene: &Scene, valid: &ValidMask, packet: &mut Self::Ray, coherence: Coherence);
}

macro_rules! packet_layout {
    ($name:ident, $ray_hit:ty, $ray:ty, $intersect:ident, $occluded:ident) => {
        struct $name;

        impl Packet for $name {
            const WIDTH: usize = lanes(|packet: &$ray| &packet.org_x);
            type RayHit = $ray_hit;
            type Ray = $ray;

            fn set_ray(packet: &mut $ray, lane: usize, ray: &Ray) {
                packet.org_x[lane] = ray.origin.x;
                packet.org_y[lane] = ray.origin.y;
                packet.org_z[lane] = ray.origin.z;
                packet.tnear[lane] = ray.tnear;
                packet.dir_x[lane] = ray.direction.x;
                packet.dir_y[lane] = ray.direction.y;
                packet.dir_z[lane] = ray.direction.z;
                packet.time[lane] = 0.0;
                packet.tfar[lane] = ray.tfar;
                packet.mask[lane] = RAY_MASK;
            }

            fn ray_of(packet: &mut $ray_hit) -> &mut $ray {
                packet.hit.geomID = [sys::INVALID_GEOMETRY_ID; _];
                packet.hit.instID = [[sys::INVALID_GEOMETRY_ID; _]];
                &mut packet.ray
            }

            fn hit(packet: &$ray_hit, lane: usize) -> Option<Hit> {
                let hit = &packet.hit;
                hit_from_parts(
                    packet.ray.tfar[lane],
                    RawHitLane {
                        geometry: hit.geomID[lane],
                        instance: hit.instID[0][lane],
                        primitive: hit.primID[lane],
                        u: hit.u[lane],
                        v: hit.v[lane],
                        normal: Vec3::new(hit.Ng_x[lane], hit.Ng_y[lane], hit.Ng_z[lane]),
                    },
                )
            }

            fn occluded(packet: &$ray, lane: usize) -> bool {
                packet.tfar[lane] == f32::NEG_INFINITY
            }

            fn intersect(scene: &Scene, valid: &ValidMask, packet: &mut $ray_hit, coherence: Coherence) {
                // SAFETY: the scene is committed and immutable; `valid` is 64-byte aligned and
                // `packet` is a properly aligned packet of the width the function expects.
                unsafe { sys::$intersect(valid.0.as_ptr(), scene.raw(), packet, coherence.flag()) }
            }

            fn occlude(scene: &Scene, valid: &ValidMask, packet: &mut $ray, coherence: Coherence) {
                // SAFETY: as for `intersect`.
                unsafe { sys::$occluded(valid.0.as_ptr(), scene.raw(), packet, coherence.flag()) }
            }
        }
    };
}

packet_layout!(Packet8, sys::RTCRayHit8, sys::RTCRay8, veach_intersect8, veach_occluded8);
packet_layout!(Packet16, sys::RTCRayHit16, sys::RTCRay16, veach_intersect16, veach_occluded16);

/// Whether Embree traces 16-wide packets natively here: its AVX-512 kernels need these
/// extensions; elsewhere it splits a 16-wide packet and 8 lanes are faster (`bench-rays`).
fn traces_16_wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        has!("avx512f") && has!("avx512cd") && has!("avx512dq") && has!("avx512bw") && has!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

impl Scene {
    /// The closest hit along `ray` within `[tnear, tfar]`.
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut ray_hit = raw_ray_hit(ray);
        // SAFETY: the scene is committed and immutable; ray_hit is a valid RTCRayHit.
        unsafe { sys::veach_intersect1(self.raw(), &mut ray_hit) };
        hit_from_single(&ray_hit)
    }

    /// Whether anything blocks `ray` within `[tnear, tfar]`.
    pub fn occluded(&self, ray: &Ray) -> bool {
        let mut raw = raw_ray(ray);
        // SAFETY: the scene is committed and immutable; raw is a valid RTCRay.
        unsafe { sys::veach_occluded1(self.raw(), &mut raw) };
        raw.tfar == f32::NEG_INFINITY
    }

    /// Closest hits for 8 rays; inactive lanes give `None`.
    pub fn intersect8(&self, rays: &[Ray; 8], active: &[bool; 8], coherence: Coherence) -> [Option<Hit>; 8] {
        let mut hits = [None; 8];
        intersect_packet::<Packet8>(self, rays, active, &mut hits, coherence);
        hits
    }

    /// Occlusion for 8 rays; inactive lanes give `false`.
    pub fn occluded8(&self, rays: &[Ray; 8], active: &[bool; 8], coherence: Coherence) -> [bool; 8] {
        let mut occluded = [false; 8];
        occluded_packet::<Packet8>(self, rays, active, &mut occluded, coherence);
        occluded
    }

    /// Closest hits for 16 rays; inactive lanes give `None`.
    pub fn intersect16(
        &self,
        rays: &[Ray; 16],
        active: &[bool; 16],
        coherence: Coherence,
    ) -> [Option<Hit>; 16] {
        let mut hits = [None; 16];
        intersect_packet::<Packet16>(self, rays, active, &mut hits, coherence);
        hits
    }

    /// Occlusion for 16 rays; inactive lanes give `false`.
    pub fn occluded16(&self, rays: &[Ray; 16], active: &[bool; 16], coherence: Coherence) -> [bool; 16] {
        let mut occluded = [false; 16];
        occluded_packet::<Packet16>(self, rays, active, &mut occluded, coherence);
        occluded
    }

    /// Closest hits for a stream of single rays (Embree 3's stream API); `false`, with `hits`
    /// untouched, on an Embree without one. For measurement: it allocates its ray buffer.
    pub fn intersect_stream(&self, rays: &[Ray], hits: &mut [Option<Hit>]) -> bool {
        assert_eq!(rays.len(), hits.len(), "one hit slot per ray");
        let mut raw: Vec<sys::RTCRayHit> = rays.iter().map(raw_ray_hit).collect();
        let count = u32::try_from(raw.len()).expect("a stream of at most 2³² rays");
        // SAFETY: the scene is committed and immutable; raw holds `count` valid RTCRayHits.
        if unsafe { sys::veach_intersect_stream(self.raw(), raw.as_mut_ptr(), count) } == 0 {
            return false;
        }
        for (hit, answered) in hits.iter_mut().zip(&raw) {
            *hit = hit_from_single(answered);
        }
        true
    }

    /// Occlusion for a stream of single rays; `false` on an Embree without a stream API.
    pub fn occluded_stream(&self, rays: &[Ray], occluded: &mut [bool]) -> bool {
        assert_eq!(rays.len(), occluded.len(), "one result slot per ray");
        let mut raw: Vec<sys::RTCRay> = rays.iter().map(raw_ray).collect();
        let count = u32::try_from(raw.len()).expect("a stream of at most 2³² rays");
        // SAFETY: the scene is committed and immutable; raw holds `count` valid RTCRays.
        if unsafe { sys::veach_occluded_stream(self.raw(), raw.as_mut_ptr(), count) } == 0 {
            return false;
        }
        for (out, answered) in occluded.iter_mut().zip(&raw) {
            *out = answered.tfar == f32::NEG_INFINITY;
        }
        true
    }

    /// Closest hits for any number of rays: coherent ones in packets of 16, others in the
    /// widest packets Embree traces natively on this CPU.
    pub fn intersect_batch(&self, rays: &[Ray], hits: &mut [Option<Hit>], coherence: Coherence) {
        assert_eq!(rays.len(), hits.len(), "one hit slot per ray");
        match coherence == Coherence::Coherent || traces_16_wide() {
            true => intersect_all::<Packet16>(self, rays, hits, coherence),
            false => intersect_all::<Packet8>(self, rays, hits, coherence),
        }
    }

    /// Occlusion for any number of rays, in packets as `intersect_batch` traces them.
    pub fn occluded_batch(&self, rays: &[Ray], occluded: &mut [bool], coherence: Coherence) {
        assert_eq!(rays.len(), occluded.len(), "one result slot per ray");
        match coherence == Coherence::Coherent || traces_16_wide() {
            true => occluded_all::<Packet16>(self, rays, occluded, coherence),
            false => occluded_all::<Packet8>(self, rays, occluded, coherence),
        }
    }
}

fn intersect_all<P: Packet>(scene: &Scene, rays: &[Ray], hits: &mut [Option<Hit>], coherence: Coherence) {
    let active = [true; 16];
    // One packet for every chunk: each call sets its active lanes' rays and every lane's hit.
    let mut packet = P::RayHit::default();
    for (ray_chunk, hit_chunk) in rays.chunks(P::WIDTH).zip(hits.chunks_mut(P::WIDTH)) {
        let active = &active[..ray_chunk.len()];
        trace_packet::<P>(scene, &mut packet, ray_chunk, active, hit_chunk, coherence);
    }
}

fn occluded_all<P: Packet>(scene: &Scene, rays: &[Ray], occluded: &mut [bool], coherence: Coherence) {
    let active = [true; 16];
    let mut packet = P::Ray::default();
    for (ray_chunk, out_chunk) in rays.chunks(P::WIDTH).zip(occluded.chunks_mut(P::WIDTH)) {
        let active = &active[..ray_chunk.len()];
        occlude_packet::<P>(scene, &mut packet, ray_chunk, active, out_chunk, coherence);
    }
}

/// Traces up to one packet of rays; `rays`, `active` and `hits` have the same length.
fn intersect_packet<P: Packet>(
    scene: &Scene,
    rays: &[Ray],
    active: &[bool],
    hits: &mut [Option<Hit>],
    coherence: Coherence,
) {
    trace_packet::<P>(scene, &mut P::RayHit::default(), rays, active, hits, coherence);
}

/// `intersect_packet` in a packet the caller keeps: lanes past `rays` hold stale rays, which
/// the valid mask leaves out.
fn trace_packet<P: Packet>(
    scene: &Scene,
    packet: &mut P::RayHit,
    rays: &[Ray],
    active: &[bool],
    hits: &mut [Option<Hit>],
    coherence: Coherence,
) {
    let ray_lanes = P::ray_of(packet);
    for (lane, ray) in rays.iter().enumerate() {
        P::set_ray(ray_lanes, lane, ray);
    }
    P::intersect(scene, &ValidMask::new(active), packet, coherence);
    for (lane, hit) in hits.iter_mut().enumerate() {
        *hit = if active[lane] { P::hit(packet, lane) } else { None };
    }
}

fn occluded_packet<P: Packet>(
    scene: &Scene,
    rays: &[Ray],
    active: &[bool],
    occluded: &mut [bool],
    coherence: Coherence,
) {
    occlude_packet::<P>(scene, &mut P::Ray::default(), rays, active, occluded, coherence);
}

/// `occluded_packet` in a packet the caller keeps.
fn occlude_packet<P: Packet>(
    scene: &Scene,
    packet: &mut P::Ray,
    rays: &[Ray],
    active: &[bool],
    occluded: &mut [bool],
    coherence: Coherence,
) {
    for (lane, ray) in rays.iter().enumerate() {
        P::set_ray(packet, lane, ray);
    }
    P::occlude(scene, &ValidMask::new(active), packet, coherence);
    for (lane, out) in occluded.iter_mut().enumerate() {
        *out = active[lane] && P::occluded(packet, lane);
    }
}
