//! Rough dielectric interface (Walter et al. 2007; Mitsuba's `roughdielectric`): microfacets
//! that reflect F and refract 1 − F. Reflection: F D G / (4 |cosθi cosθo|); transmission:
//! (1 − F) D G |ωo·m| |ωi·m| / (|cosθi cosθo| (ωo·m + η ωi·m)²), radiance scaled by (ηi/ηt)².
//! A sample picks reflection with the macro surface's F(cos θo), so that the lobe can share
//! the direction's two numbers; a refraction that the drawn facet reflects totally is lost.

use glam::Vec3;

use super::choose_lobe;
use super::fresnel;
use super::microfacet::{reflect, Microfacet};
use crate::math::color::Rgb;
use crate::sampling::BsdfValues;

#[derive(Debug, Clone, PartialEq)]
pub struct RoughDielectric {
    /// η_inside / η_outside.
    pub eta: f32,
    pub reflectance: Rgb,
    pub transmittance: Rgb,
    pub microfacet: Microfacet,
}

/// The microfacet normal that takes ωo to ωi, in the upper hemisphere, and the index ratio
/// η = η(ωi's side) / η(ωo's side); `None` where no facet does.
struct Facet {
    normal: Vec3,
    eta: f32,
    reflects: bool,
}

impl RoughDielectric {
    #[inline(always)]
    fn facet(&self, wo: Vec3, wi: Vec3) -> Option<Facet> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let reflects = wo.z * wi.z > 0.0;
        let eta = if wo.z > 0.0 { self.eta } else { 1.0 / self.eta };
        let normal = (wo + wi * if reflects { 1.0 } else { eta }).normalize();
        let normal = if normal.z < 0.0 { -normal } else { normal };
        // Each direction must see the facet from its own side of the macro surface.
        let sides_agree = wo.dot(normal) * wo.z > 0.0 && wi.dot(normal) * wi.z > 0.0;
        (sides_agree && normal.is_finite()).then_some(Facet { normal, eta, reflects })
    }

    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some(Facet { normal: m, eta, reflects }) = self.facet(wo, wi) else {
            return Rgb::ZERO;
        };
        let microfacet = &self.microfacet;
        let dg = microfacet.density(m) * microfacet.shadowing(wo, wi, m);
        let f = fresnel::dielectric(wo.dot(m), self.eta).reflectance;
        let cosines = (wo.z * wi.z).abs();
        if reflects {
            return self.reflectance * (f * dg / (4.0 * cosines));
        }
        let (o_m, i_m) = (wo.dot(m), wi.dot(m));
        let denominator = o_m + eta * i_m;
        // (1 − F) D G η² |ωo·m ωi·m| / (…)² carried to radiance by 1/η²: the η² cancel.
        self.transmittance * ((1.0 - f) * dg * (o_m * i_m).abs() / (cosines * denominator * denominator))
    }

    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some(Facet { normal: m, eta, reflects }) = self.facet(wo, wi) else {
            return 0.0;
        };
        let p_reflect = self.reflect_probability(wo);
        let wo_upper = if wo.z < 0.0 { -wo } else { wo };
        let normal_pdf = self.microfacet.normal_pdf(wo_upper, m);
        if reflects {
            return p_reflect * normal_pdf / (4.0 * wi.dot(m).abs());
        }
        let i_m = wi.dot(m);
        let denominator = wo.dot(m) + eta * i_m;
        (1.0 - p_reflect) * normal_pdf * (eta * eta * i_m).abs() / (denominator * denominator)
    }

    #[inline(always)]
    fn reflect_probability(&self, wo: Vec3) -> f32 {
        fresnel::dielectric(wo.z, self.eta).reflectance
    }

    /// A direction on either side (`None` when a refraction meets total internal reflection
    /// at its facet, or a direction leaves on the wrong side): the lobe first, then a facet.
    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Option<Vec3> {
        let (reflects, u) = choose_lobe(values, self.reflect_probability(wo));
        let wo_upper = if wo.z < 0.0 { -wo } else { wo };
        let m = self.microfacet.sample_normal(wo_upper, u);
        if reflects {
            let wi = reflect(wo, m);
            return (wi.z * wo.z > 0.0).then_some(wi);
        }
        let f = fresnel::dielectric(wo.dot(m), self.eta);
        let wi = m * (wo.dot(m) * f.eta_ratio + f.cos_transmitted) - wo * f.eta_ratio;
        (f.reflectance < 1.0 && wi.z * wo.z < 0.0).then_some(wi)
    }
}
