//! A material's opacity (Mitsuba's `mask`): where it is below 1 the surface is cut out, for
//! camera, shadow and BSDF rays alike, with probability 1 − opacity. A hash of the ray decides,
//! so that images stay a pure function of their inputs. Scenes without one trace as before.

use std::sync::Arc;

use super::{Scene, SurfacePoint};
use crate::math::color::luminance;
use crate::math::ray::{Hit, Ray};
use crate::texture::PlacedTexture;

/// More surfaces seen through (cut out or hidden) than this along one ray count as a wall.
pub const MAX_SEE_THROUGH: usize = 256;

#[derive(Debug, Clone, PartialEq)]
pub enum Opacity {
    Constant(f32),
    /// The luminance of a texture's colour, as Mitsuba reads an opacity.
    Texture(Arc<PlacedTexture>),
}

impl Opacity {
    pub fn at(&self, uv: glam::Vec2) -> f32 {
        match self {
            Opacity::Constant(opacity) => *opacity,
            Opacity::Texture(texture) => luminance(texture.eval(uv)).clamp(0.0, 1.0),
        }
    }
}

impl Scene {
    /// Whether `ray` passes through the surface it hit at `point`: a masked material whose
    /// opacity there is below the ray's own uniform number.
    #[inline(always)]
    pub fn cuts_out(&self, ray: &Ray, hit: &Hit, point: &SurfacePoint) -> bool {
        if !self.masked {
            return false;
        }
        let Some(opacity) = point.material.and_then(|m| self.materials[m].opacity.as_ref()) else {
            return false;
        };
        let opacity = opacity.at(self.texture_coordinates(hit));
        opacity < 1.0 && ray_uniform(ray, hit) >= opacity
    }

    /// The same ray, continued from just past the surface it hit.
    pub fn continued(&self, ray: &Ray, hit: &Hit, point: &SurfacePoint) -> Ray {
        let origin = self.spawn_origin(point, ray.direction);
        Ray::segment(origin, ray.direction, 0.0, ray.tfar - hit.t)
    }

    /// Whether anything blocks `ray`, past the cut-out parts of masked surfaces.
    #[inline(always)]
    pub fn occluded(&self, ray: &Ray) -> bool {
        if !self.masked {
            return self.tracer.occluded(ray);
        }
        let mut ray = *ray;
        for _ in 0..MAX_SEE_THROUGH {
            let Some(hit) = self.tracer.intersect(&ray) else {
                return false;
            };
            let point = self.surface(&ray, &hit);
            if !self.cuts_out(&ray, &hit, &point) {
                return true;
            }
            ray = self.continued(&ray, &hit, &point);
        }
        true
    }

    /// `occluded` for many rays: Embree's packets unless the scene has masks.
    #[inline(always)]
    pub fn occluded_batch<S: pulp::Simd>(&self, simd: S, rays: &[Ray], occluded: &mut [bool]) {
        if !self.masked {
            return self.tracer.occluded_batch(simd, rays, occluded);
        }
        for (ray, blocked) in rays.iter().zip(occluded) {
            *blocked = self.occluded(ray);
        }
    }
}

/// A number in [0, 1) that is a pure function of the ray and the primitive it hit.
fn ray_uniform(ray: &Ray, hit: &Hit) -> f32 {
    let words = [
        ray.origin.x.to_bits(),
        ray.origin.y.to_bits(),
        ray.origin.z.to_bits(),
        ray.direction.x.to_bits(),
        ray.direction.y.to_bits(),
        ray.direction.z.to_bits(),
        hit.geometry.0,
        hit.primitive,
    ];
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    for word in words {
        state = mix(state ^ word as u64);
    }
    (state >> 40) as f32 / (1u64 << 24) as f32
}

/// SplitMix64's finaliser.
fn mix(mut x: u64) -> u64 {
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}
