//! Smooth plastic: a diffuse base under a smooth dielectric coat (Mitsuba's `plastic`). The
//! coat's mirror lobe reflects F(cos θo); the base's light enters and leaves through the coat,
//! f = ρ / (1 − F̄int) · (1 − F(θo)) (1 − F(θi)) / (η² π), with F̄int the coat's internal
//! diffuse reflectance (`nonlinear`: ρ / (1 − ρ F̄int)).

use glam::Vec3;
use std::f32::consts::FRAC_1_PI;

use super::fresnel;
use super::{choose_lobe, DeltaLobe, Sampled};
use crate::math::color::Rgb;
use crate::sampling::{warp, BsdfValues};

#[derive(Debug, Clone, PartialEq)]
pub struct Plastic {
    specular: Rgb,
    /// η_inside / η_outside of the coat.
    eta: f32,
    /// The base's albedo after the coat's internal reflections.
    base: Rgb,
    /// The share of samples the coat's lobe would take if F were 1.
    specular_weight: f32,
    /// The coat's internal diffuse reflectance F̄int, and whether the base's albedo enters it.
    internal: f32,
    nonlinear: bool,
}

impl Plastic {
    pub fn new(diffuse: Rgb, specular: Rgb, eta: f32, nonlinear: bool) -> Self {
        let internal = fresnel::diffuse_reflectance(1.0 / eta);
        let base = base_albedo(diffuse, internal, nonlinear);
        Plastic {
            specular,
            eta,
            base,
            specular_weight: specular_weight(diffuse, specular),
            internal,
            nonlinear,
        }
    }

    /// A texture's value at a point: the lobes keep the weights of the texture's mean, as
    /// Mitsuba's do.
    pub fn set_diffuse(&mut self, diffuse: Rgb) {
        self.base = base_albedo(diffuse, self.internal, self.nonlinear);
    }

    pub fn set_specular(&mut self, specular: Rgb) {
        self.specular = specular;
    }

    /// The probability of the mirror lobe for ωo.
    #[inline(always)]
    fn specular_probability(&self, fresnel_o: f32) -> f32 {
        lobe_probability(fresnel_o, self.specular_weight)
    }

    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let fresnel_o = fresnel::dielectric(wo.z, self.eta).reflectance;
        let fresnel_i = fresnel::dielectric(wi.z, self.eta).reflectance;
        self.base * ((1.0 - fresnel_o) * (1.0 - fresnel_i) * FRAC_1_PI / (self.eta * self.eta))
    }

    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let fresnel_o = fresnel::dielectric(wo.z, self.eta).reflectance;
        (1.0 - self.specular_probability(fresnel_o)) * wi.z * FRAC_1_PI
    }

    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Sampled {
        let fresnel_o = fresnel::dielectric(wo.z, self.eta).reflectance;
        let p_specular = self.specular_probability(fresnel_o);
        let (specular, u) = choose_lobe(values, p_specular);
        if specular {
            Sampled::Delta(DeltaLobe {
                wi: Vec3::new(-wo.x, -wo.y, wo.z),
                weight: self.specular * fresnel_o,
                probability: p_specular,
            })
        } else {
            Sampled::Direction(warp::cosine_hemisphere(u).direction)
        }
    }
}

/// The base's albedo seen through the coat: ρ / (1 − F̄int), or ρ / (1 − ρ F̄int) (`nonlinear`).
pub(super) fn base_albedo(diffuse: Rgb, internal: f32, nonlinear: bool) -> Rgb {
    if nonlinear {
        diffuse / (Rgb::ONE - diffuse * internal)
    } else {
        diffuse / (1.0 - internal)
    }
}

/// Mitsuba's weighting of a coat's lobe against the base: the mean specular reflectance's share.
pub(super) fn specular_weight(diffuse: Rgb, specular: Rgb) -> f32 {
    let (d, s) = (diffuse.element_sum() / 3.0, specular.element_sum() / 3.0);
    if d + s > 0.0 {
        s / (d + s)
    } else {
        0.5
    }
}

/// The coat lobe's probability when the coat reflects `reflected` of the light: its share
/// of both lobes' weighted expectations.
#[inline(always)]
pub(super) fn lobe_probability(reflected: f32, specular_weight: f32) -> f32 {
    let specular = reflected * specular_weight;
    let diffuse = (1.0 - reflected) * (1.0 - specular_weight);
    specular / (specular + diffuse)
}
