//! A spherical emitter, radiating outward, sampled uniformly within its cone of directions.

use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

use super::light_bounds::LightBounds;
use super::light_sample::LightSample;
use crate::math::color::{luminance, Rgb};
use crate::math::frame::Frame;

#[derive(Debug, Clone, PartialEq)]
pub struct SphereLight {
    pub center: Vec3,
    pub radius: f32,
    pub radiance: Rgb,
}

/// The cone the sphere subtends from outside: its axis and 1 − cos θmax.
struct Cone {
    axis: Vec3,
    distance: f32,
    one_minus_cos_max: f32,
}

impl SphereLight {
    /// `None` from inside the sphere: it emits outward, so nothing inside is lit by it.
    #[inline(always)]
    fn cone(&self, reference: Vec3) -> Option<Cone> {
        let offset = self.center - reference;
        let distance2 = offset.length_squared();
        let radius2 = self.radius * self.radius;
        if distance2 <= radius2 {
            return None;
        }
        let sin2_max = radius2 / distance2;
        let cos_max = (1.0 - sin2_max).sqrt();
        let distance = distance2.sqrt();
        Some(Cone {
            axis: offset / distance,
            distance,
            // Written as sin²/(1 + cos) to keep precision for distant, small spheres.
            one_minus_cos_max: sin2_max / (1.0 + cos_max),
        })
    }

    #[inline(always)]
    pub fn sample(&self, reference: Vec3, u: Vec2) -> Option<LightSample> {
        let cone = self.cone(reference)?;
        let one_minus_cos = u.x * cone.one_minus_cos_max;
        let cos_theta = 1.0 - one_minus_cos;
        let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
        let phi = TAU * u.y;
        let local = Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
        let direction = Frame::from_normal(cone.axis).to_world(local).normalize();
        // Nearest intersection of the ray with the sphere.
        let along = cone.distance * cos_theta;
        let across2 = cone.distance * cone.distance * sin_theta * sin_theta;
        let distance = along - (self.radius * self.radius - across2).max(0.0).sqrt();
        Some(LightSample {
            direction,
            distance,
            radiance: self.radiance,
            pdf_solid_angle: 1.0 / (TAU * cone.one_minus_cos_max),
            is_delta: false,
            point_error: self.point_error(),
        })
    }

    /// Emission is outward only: a ray from inside the sphere sees none, as light sampling,
    /// which never samples it from inside, agrees.
    #[inline(always)]
    pub fn radiance(&self, point: Vec3, direction: Vec3) -> Rgb {
        if direction.dot(point - self.center) < 0.0 {
            self.radiance
        } else {
            Rgb::ZERO
        }
    }

    /// Bound on the rounding error of a point on the sphere.
    pub fn point_error(&self) -> f32 {
        crate::math::float_error::gamma(5) * (self.center.abs().max_element() + self.radius)
    }

    #[inline(always)]
    pub fn pdf_solid_angle(&self, reference: Vec3) -> f32 {
        self.cone(reference).map_or(0.0, |cone| 1.0 / (TAU * cone.one_minus_cos_max))
    }

    pub fn power(&self) -> f32 {
        PI * 4.0 * PI * self.radius * self.radius * luminance(self.radiance)
    }

    /// Its normals point every way.
    pub fn light_bounds(&self) -> LightBounds {
        LightBounds {
            min: self.center - Vec3::splat(self.radius),
            max: self.center + Vec3::splat(self.radius),
            axis: Vec3::Z,
            cos_theta_o: -1.0,
            cos_theta_e: 0.0,
            power: self.power(),
        }
    }
}
