//! Smooth conductor: a mirror reflecting R · F(cos θo) of the light, all of it into one
//! direction (a delta lobe that only BSDF sampling finds).

use glam::Vec3;

use super::fresnel::{self, ComplexIor};
use super::DeltaLobe;
use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub struct SmoothConductor {
    pub reflectance: Rgb,
    /// `None`: a perfect mirror (F = 1).
    pub ior: Option<ComplexIor>,
}

impl SmoothConductor {
    #[inline(always)]
    pub fn sample(&self, wo: Vec3) -> DeltaLobe {
        let fresnel = self.ior.map_or(Rgb::ONE, |ior| fresnel::conductor(wo.z, ior));
        DeltaLobe { wi: Vec3::new(-wo.x, -wo.y, wo.z), weight: self.reflectance * fresnel, probability: 1.0 }
    }
}
