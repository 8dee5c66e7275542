//! Smooth dielectric interfaces (Mitsuba's `dielectric` and `thindielectric`): a mirror lobe
//! with F and a transmitted lobe with 1 − F, both delta, chosen by F. A thick interface
//! refracts (radiance scaled by (ηi/ηt)²); a thin sheet passes light straight through, with
//! the sheet's two faces' reflections summed, R = 2F / (1 + F).

use glam::Vec3;

use super::fresnel;
use super::{choose_lobe, DeltaLobe};
use crate::math::color::Rgb;
use crate::sampling::BsdfValues;

#[derive(Debug, Clone, PartialEq)]
pub struct Dielectric {
    /// η_inside / η_outside.
    pub eta: f32,
    pub reflectance: Rgb,
    pub transmittance: Rgb,
    /// A sheet with two faces close together, not the boundary of a solid.
    pub thin: bool,
}

impl Dielectric {
    /// ωo may be on either side: below the surface is inside the solid.
    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> DeltaLobe {
        let chosen = |p: f32| choose_lobe(values, p).0;
        let mirrored = Vec3::new(-wo.x, -wo.y, wo.z);
        if self.thin {
            let f = fresnel::dielectric(wo.z.abs(), self.eta).reflectance;
            let reflected = 2.0 * f / (1.0 + f);
            return if chosen(reflected) {
                DeltaLobe { wi: mirrored, weight: self.reflectance * reflected, probability: reflected }
            } else {
                let transmitted = 1.0 - reflected;
                DeltaLobe { wi: -wo, weight: self.transmittance * transmitted, probability: transmitted }
            };
        }
        let f = fresnel::dielectric(wo.z, self.eta);
        if chosen(f.reflectance) {
            return DeltaLobe {
                wi: mirrored,
                weight: self.reflectance * f.reflectance,
                probability: f.reflectance,
            };
        }
        let transmitted = 1.0 - f.reflectance;
        let eta_ratio = f.eta_ratio;
        DeltaLobe {
            wi: Vec3::new(-eta_ratio * wo.x, -eta_ratio * wo.y, f.cos_transmitted),
            weight: self.transmittance * (transmitted * eta_ratio * eta_ratio),
            probability: transmitted,
        }
    }
}
