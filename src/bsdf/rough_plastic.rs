//! Rough plastic: a diffuse base under a rough dielectric coat (Mitsuba's `roughplastic`).
//! The coat reflects as a microfacet dielectric, F(ωo·h) D G / (4 cosθi cosθo); the base's
//! light passes the coat twice, f = ρ / (1 − R̄int) · T(θo) T(θi) / (η² π), with T and R̄int
//! from the coat's tables.

use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

use super::fresnel;
use super::microfacet::{reflect, Microfacet};
use super::plastic::{base_albedo, lobe_probability, specular_weight};
use super::rough_coat::RoughCoat;
use super::{choose_lobe, Sampled};
use crate::math::color::Rgb;
use crate::sampling::{warp, BsdfValues};

#[derive(Debug, Clone, PartialEq)]
pub struct RoughPlastic {
    specular: Rgb,
    eta: f32,
    microfacet: Microfacet,
    coat: RoughCoat,
    /// The base's albedo after the coat's internal reflections.
    base: Rgb,
    specular_weight: f32,
    nonlinear: bool,
}

impl RoughPlastic {
    pub fn new(diffuse: Rgb, specular: Rgb, eta: f32, nonlinear: bool, microfacet: Microfacet) -> Self {
        let coat = RoughCoat::new(&microfacet, eta);
        let base = base_albedo(diffuse, coat.internal_reflectance, nonlinear);
        let specular_weight = specular_weight(diffuse, specular);
        RoughPlastic { specular, eta, microfacet, coat, base, specular_weight, nonlinear }
    }

    /// A texture's value at a point: the lobes keep the weights of the texture's mean.
    pub fn set_diffuse(&mut self, diffuse: Rgb) {
        self.base = base_albedo(diffuse, self.coat.internal_reflectance, self.nonlinear);
    }

    pub fn set_specular(&mut self, specular: Rgb) {
        self.specular = specular;
    }

    #[inline(always)]
    fn specular_probability(&self, wo: Vec3) -> f32 {
        lobe_probability(1.0 - self.coat.transmittance(wo.z), self.specular_weight)
    }

    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let half = (wo + wi).normalize();
        let microfacet = &self.microfacet;
        let coat = fresnel::dielectric(wo.dot(half), self.eta).reflectance
            * microfacet.density(half)
            * microfacet.shadowing(wo, wi, half)
            / (4.0 * wo.z * wi.z);
        let through = self.coat.transmittance(wo.z) * self.coat.transmittance(wi.z);
        self.specular * coat + self.base * (through * FRAC_1_PI / (self.eta * self.eta))
    }

    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let half = (wo + wi).normalize();
        let p_specular = self.specular_probability(wo);
        let specular = self.microfacet.normal_pdf(wo, half) / (4.0 * wo.dot(half).abs());
        p_specular * specular + (1.0 - p_specular) * wi.z * FRAC_1_PI
    }

    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Sampled {
        let (specular, u) = choose_lobe(values, self.specular_probability(wo));
        Sampled::Direction(if specular {
            reflect(wo, self.microfacet.sample_normal(wo, u))
        } else {
            warp::cosine_hemisphere(u).direction
        })
    }
}
