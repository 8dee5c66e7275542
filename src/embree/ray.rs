//! Rays in Embree's layout, and the hits it returns in ours.

use glam::Vec3;

use super::sys;
use crate::math::ray::{GeometryId, Hit, Ray};

/// Every ray carries this mask and every geometry accepts it.
pub const RAY_MASK: u32 = u32::MAX;

pub(crate) fn raw_ray(ray: &Ray) -> sys::RTCRay {
    sys::RTCRay {
        org_x: ray.origin.x,
        org_y: ray.origin.y,
        org_z: ray.origin.z,
        tnear: ray.tnear,
        dir_x: ray.direction.x,
        dir_y: ray.direction.y,
        dir_z: ray.direction.z,
        time: 0.0,
        tfar: ray.tfar,
        mask: RAY_MASK,
        id: 0,
        flags: 0,
    }
}

pub(crate) fn raw_ray_hit(ray: &Ray) -> sys::RTCRayHit {
    let mut ray_hit = sys::RTCRayHit { ray: raw_ray(ray), ..Default::default() };
    ray_hit.hit.geomID = sys::INVALID_GEOMETRY_ID;
    ray_hit.hit.primID = sys::INVALID_GEOMETRY_ID;
    ray_hit.hit.instID = [sys::INVALID_GEOMETRY_ID];
    ray_hit
}

/// The hit in an answered ray, if Embree found one.
pub(crate) fn hit_from_parts(tfar: f32, hit: RawHitLane) -> Option<Hit> {
    if hit.geometry == sys::INVALID_GEOMETRY_ID {
        return None;
    }
    Some(Hit {
        t: tfar,
        geometry: GeometryId(hit.geometry),
        primitive: hit.primitive,
        u: hit.u,
        v: hit.v,
        geometric_normal: hit.normal.normalize(),
        instance: (hit.instance != sys::INVALID_GEOMETRY_ID).then_some(GeometryId(hit.instance)),
    })
}

/// One lane of Embree's hit record, whatever the packet width.
pub(crate) struct RawHitLane {
    pub geometry: u32,
    pub instance: u32,
    pub primitive: u32,
    pub u: f32,
    pub v: f32,
    pub normal: Vec3,
}

pub(crate) fn hit_from_single(ray_hit: &sys::RTCRayHit) -> Option<Hit> {
    let hit = &ray_hit.hit;
    hit_from_parts(
        ray_hit.ray.tfar,
        RawHitLane {
            geometry: hit.geomID,
            instance: hit.instID[0],
            primitive: hit.primID,
            u: hit.u,
            v: hit.v,
            normal: Vec3::new(hit.Ng_x, hit.Ng_y, hit.Ng_z),
        },
    )
}
