//! A directional light: parallel light of given irradiance from one direction, at infinity.

use glam::Vec3;
use std::f32::consts::PI;

use super::light_sample::LightSample;
use crate::math::color::{luminance, Rgb};

#[derive(Debug, Clone, PartialEq)]
pub struct DirectionalLight {
    /// Unit vector the way the light travels.
    pub direction: Vec3,
    /// Irradiance (W/m²) on a surface facing the light.
    pub irradiance: Rgb,
    /// Radius of the scene's bounding sphere, for the power that reaches it.
    pub scene_radius: f32,
}

impl DirectionalLight {
    #[inline(always)]
    pub fn sample(&self) -> LightSample {
        LightSample {
            direction: -self.direction,
            distance: f32::INFINITY,
            radiance: self.irradiance,
            pdf_solid_angle: 1.0,
            is_delta: true,
            point_error: 0.0,
        }
    }

    /// Power through the scene's bounding disc.
    pub fn power(&self) -> f32 {
        PI * self.scene_radius * self.scene_radius * luminance(self.irradiance)
    }
}
