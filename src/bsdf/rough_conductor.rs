//! Rough conductor: f = R · F(ωo·h) · D(h) G(ωo, ωi, h) / (4 cosθi cosθo), with GGX or Beckmann
//! D, Smith's G, and F a conductor's Fresnel term (or 1, Mitsuba's `material = "none"`).

use glam::Vec3;

use super::fresnel::{self, ComplexIor};
use super::microfacet::{reflect, Microfacet};
use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub struct RoughConductor {
    pub reflectance: Rgb,
    /// `None`: every microfacet reflects all light (F = 1).
    pub ior: Option<ComplexIor>,
    pub microfacet: Microfacet,
}

impl RoughConductor {
    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let half = (wo + wi).normalize();
        let fresnel = self.ior.map_or(Rgb::ONE, |ior| fresnel::conductor(wo.dot(half), ior));
        let microfacet = &self.microfacet;
        self.reflectance * fresnel * (microfacet.density(half) * microfacet.shadowing(wo, wi, half))
            / (4.0 * wi.z * wo.z)
    }

    /// The normal's density carried to ωi: p(h) / (4 |ωo·h|).
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let half = (wo + wi).normalize();
        self.microfacet.normal_pdf(wo, half) / (4.0 * wo.dot(half).abs())
    }

    #[inline(always)]
    pub fn sample(&self, wo: Vec3, u: glam::Vec2) -> Vec3 {
        reflect(wo, self.microfacet.sample_normal(wo, u))
    }
}
