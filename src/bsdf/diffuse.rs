//! Lambertian reflection, f = albedo / π, with cosine-weighted sampling.

use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

use crate::math::color::Rgb;
use crate::sampling::warp;

#[derive(Debug, Clone, PartialEq)]
pub struct Diffuse {
    pub albedo: Rgb,
}

impl Diffuse {
    #[inline(always)]
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        self.albedo * FRAC_1_PI
    }

    #[inline(always)]
    pub fn pdf(&self, _wo: Vec3, wi: Vec3) -> f32 {
        wi.z * FRAC_1_PI
    }

    #[inline(always)]
    pub fn sample(&self, u: Vec2) -> Vec3 {
        warp::cosine_hemisphere(u).direction
    }
}
