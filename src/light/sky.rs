//! A procedural lat-long sky for environment lighting without downloads: a gradient sky, a
//! darker ground and a small sun thousands of times brighter than the sky.

use glam::{Vec2, Vec3};

use super::environment::uv_to_direction;
use super::environment_map::{EnvironmentMap, Interpolation};
use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub struct SkyOptions {
    /// Map width in texels; the height is half of it.
    pub width: usize,
    /// Sun elevation above the horizon and azimuth (from −z toward +x), degrees.
    pub sun_elevation: f32,
    pub sun_azimuth: f32,
    /// Angular diameter of the sun disc, degrees.
    pub sun_size: f32,
    pub sun_radiance: f32,
}

impl Default for SkyOptions {
    fn default() -> Self {
        SkyOptions {
            width: 512,
            sun_elevation: 35.0,
            sun_azimuth: 60.0,
            sun_size: 3.0,
            sun_radiance: 20_000.0,
        }
    }
}

const ZENITH: Rgb = Vec3::new(0.25, 0.45, 0.95);
const HORIZON: Rgb = Vec3::new(0.95, 0.95, 1.0);
const GROUND: Rgb = Vec3::new(0.18, 0.16, 0.14);
/// Sub-samples per texel side, so that the sun disc's edge texels get their share.
const SUPERSAMPLING: usize = 4;

impl SkyOptions {
    pub fn sun_direction(&self) -> Vec3 {
        let elevation = self.sun_elevation.to_radians();
        let azimuth = self.sun_azimuth.to_radians();
        Vec3::new(elevation.cos() * azimuth.sin(), elevation.sin(), -elevation.cos() * azimuth.cos())
    }

    fn radiance(&self, direction: Vec3) -> Rgb {
        let cos_sun = (self.sun_size.to_radians() / 2.0).cos();
        if direction.dot(self.sun_direction()) >= cos_sun {
            return Rgb::splat(self.sun_radiance);
        }
        if direction.y < 0.0 {
            return GROUND;
        }
        HORIZON.lerp(ZENITH, direction.y.sqrt())
    }

    pub fn map(&self) -> EnvironmentMap {
        let (width, height) = (self.width.max(2), (self.width / 2).max(1));
        let mut texels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                // In f64, so that a texel inside the sun is the sun's radiance exactly.
                let mut sum = glam::DVec3::ZERO;
                for sy in 0..SUPERSAMPLING {
                    for sx in 0..SUPERSAMPLING {
                        let offset = (Vec2::new(sx as f32, sy as f32) + 0.5) / SUPERSAMPLING as f32;
                        let uv =
                            (Vec2::new(x as f32, y as f32) + offset) / Vec2::new(width as f32, height as f32);
                        sum += self.radiance(uv_to_direction(uv)).as_dvec3();
                    }
                }
                texels.push((sum / (SUPERSAMPLING * SUPERSAMPLING) as f64).as_vec3());
            }
        }
        EnvironmentMap { width, height, texels, interpolation: Interpolation::Nearest }
    }
}
