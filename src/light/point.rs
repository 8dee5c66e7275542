//! A point light of given intensity (W/sr): a delta in direction, found only by light sampling.

use glam::Vec3;
use std::f32::consts::PI;

use super::light_sample::LightSample;
use crate::math::color::{luminance, Rgb};

#[derive(Debug, Clone, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Rgb,
}

impl PointLight {
    #[inline(always)]
    pub fn sample(&self, reference: Vec3) -> Option<LightSample> {
        let offset = self.position - reference;
        let distance2 = offset.length_squared();
        if distance2 <= 0.0 {
            return None;
        }
        let distance = distance2.sqrt();
        Some(LightSample {
            direction: offset / distance,
            distance,
            radiance: self.intensity / distance2,
            pdf_solid_angle: 1.0,
            is_delta: true,
            point_error: 0.0,
        })
    }

    pub fn power(&self) -> f32 {
        4.0 * PI * luminance(self.intensity)
    }
}
