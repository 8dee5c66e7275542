//! A spot light: a point light whose intensity falls off inside a cone, as Mitsuba's `spot`.

use glam::Vec3;
use std::f32::consts::PI;

use super::light_sample::LightSample;
use super::point::PointLight;
use crate::math::color::{luminance, Rgb};

#[derive(Debug, Clone, PartialEq)]
pub struct SpotLight {
    /// Where it is, and its intensity (W/sr) inside the central beam.
    pub point: PointLight,
    /// Unit vector along the cone's axis, the way the light travels.
    pub axis: Vec3,
    cutoff: f32,
    cos_cutoff: f32,
    cos_beam: f32,
    /// 1 / (cutoff − beam width): the linear ramp in angle between the beam and the cutoff.
    inv_transition: f32,
}

impl SpotLight {
    /// Angles in radians, with 0 ≤ `beam_width` ≤ `cutoff` ≤ π (checked by the loader).
    pub fn new(position: Vec3, axis: Vec3, intensity: Rgb, cutoff: f32, beam_width: f32) -> Self {
        SpotLight {
            point: PointLight { position, intensity },
            axis: axis.normalize(),
            cutoff,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam_width.cos(),
            inv_transition: 1.0 / (cutoff - beam_width),
        }
    }

    /// The share of the intensity sent at angle θ from the axis: 1 in the beam, 0 past the
    /// cutoff, linear in θ between.
    #[inline(always)]
    pub fn falloff(&self, cos_theta: f32) -> f32 {
        if cos_theta <= self.cos_cutoff {
            0.0
        } else if cos_theta >= self.cos_beam {
            1.0
        } else {
            (self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) * self.inv_transition
        }
    }

    #[inline(always)]
    pub fn sample(&self, reference: Vec3) -> Option<LightSample> {
        let sample = self.point.sample(reference)?;
        let falloff = self.falloff(-sample.direction.dot(self.axis));
        (falloff > 0.0).then(|| LightSample { radiance: sample.radiance * falloff, ..sample })
    }

    /// Power for light selection: the ramp taken as halfway between beam and cutoff.
    pub fn power(&self) -> f32 {
        2.0 * PI * (1.0 - 0.5 * (self.cos_beam + self.cos_cutoff)) * luminance(self.point.intensity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spot() -> SpotLight {
        SpotLight::new(Vec3::ZERO, Vec3::Z, Rgb::ONE, 20f32.to_radians(), 15f32.to_radians())
    }

    #[test]
    fn falloff_is_one_in_the_beam_zero_past_the_cutoff_and_linear_in_angle_between() {
        let light = spot();
        assert_eq!(light.falloff(1.0), 1.0);
        assert_eq!(light.falloff(14.9f32.to_radians().cos()), 1.0);
        assert_eq!(light.falloff(20.1f32.to_radians().cos()), 0.0);
        assert!((light.falloff(17.5f32.to_radians().cos()) - 0.5).abs() < 1e-4);
        assert!((light.falloff(19f32.to_radians().cos()) - 0.2).abs() < 1e-4);
    }

    #[test]
    fn a_sample_behind_the_spot_carries_no_light() {
        let light = spot();
        assert!(light.sample(Vec3::new(0.0, 0.0, -1.0)).is_none());
        let ahead = light.sample(Vec3::new(0.0, 0.0, 2.0)).unwrap();
        assert_eq!(ahead.radiance, Rgb::splat(0.25));
        assert_eq!(ahead.direction, -Vec3::Z);
    }
}
