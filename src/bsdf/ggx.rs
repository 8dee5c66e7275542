//! Rough conductor without Fresnel: f = R · D(h) · G1(ωi) G1(ωo) / (4 cosθi cosθo), with the
//! GGX (Trowbridge–Reitz) D, separable Smith G and visible-normal sampling (Heitz 2018).

use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub struct Ggx {
    pub reflectance: Rgb,
    pub alpha: f32,
}

impl Ggx {
    #[inline(always)]
    fn distribution(&self, half: Vec3) -> f32 {
        let alpha2 = self.alpha * self.alpha;
        let denominator = half.z * half.z * (alpha2 - 1.0) + 1.0;
        alpha2 / (PI * denominator * denominator)
    }

    /// Smith's masking for one direction: 1 / (1 + Λ(ω)).
    #[inline(always)]
    fn masking(&self, w: Vec3) -> f32 {
        let cos2 = w.z * w.z;
        let tan2 = (1.0 - cos2).max(0.0) / cos2;
        2.0 / (1.0 + (1.0 + self.alpha * self.alpha * tan2).sqrt())
    }

    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let half = (wo + wi).normalize();
        self.reflectance * (self.distribution(half) * self.masking(wi) * self.masking(wo))
            / (4.0 * wi.z * wo.z)
    }

    /// The visible-normal density carried to ωi: G1(ωo) D(h) / (4 cosθo).
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let half = (wo + wi).normalize();
        self.masking(wo) * self.distribution(half) / (4.0 * wo.z)
    }

    #[inline(always)]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let half = self.sample_visible_normal(wo, u);
        2.0 * wo.dot(half) * half - wo
    }

    #[inline(always)]
    fn sample_visible_normal(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let alpha = self.alpha;
        // Stretch ωo to the hemisphere configuration of a unit-roughness surface.
        let view = Vec3::new(alpha * wo.x, alpha * wo.y, wo.z).normalize();
        let length2 = view.x * view.x + view.y * view.y;
        let t1_axis = if length2 > 0.0 { Vec3::new(-view.y, view.x, 0.0) / length2.sqrt() } else { Vec3::X };
        let t2_axis = view.cross(t1_axis);
        let radius = u.x.sqrt();
        let phi = TAU * u.y;
        let t1 = radius * phi.cos();
        let s = 0.5 * (1.0 + view.z);
        let t2 = (1.0 - s) * (1.0 - t1 * t1).sqrt() + s * radius * phi.sin();
        let normal = t1 * t1_axis + t2 * t2_axis + (1.0 - t1 * t1 - t2 * t2).max(0.0).sqrt() * view;
        Vec3::new(alpha * normal.x, alpha * normal.y, normal.z.max(0.0)).normalize()
    }
}
