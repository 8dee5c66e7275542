//! Materials: each evaluates f(ωo, ωi), samples ωi and gives the pdf of ωi, in a local frame
//! whose z axis is the shading normal. All are two-sided and reflect only.

mod diffuse;
mod ggx;
mod ward;

pub use diffuse::Diffuse;
pub use ggx::Ggx;
pub use ward::Ward;

use glam::Vec3;

use crate::math::color::Rgb;
use crate::sampling::BsdfValues;

/// A sampled incident direction with the BSDF value and density that go with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfSample {
    pub wi: Vec3,
    pub f: Rgb,
    pub pdf_solid_angle: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    Diffuse(Diffuse),
    Ward(Ward),
    Ggx(Ggx),
}

/// Mirrors a direction into the upper hemisphere when ωo is below it (two-sidedness).
fn to_upper(w: Vec3, flip: bool) -> Vec3 {
    if flip {
        Vec3::new(w.x, w.y, -w.z)
    } else {
        w
    }
}

/// Both directions mirrored so that ωo is in the upper hemisphere; `None` when they lie on
/// opposite sides (these materials transmit nothing).
fn upper_pair(wo: Vec3, wi: Vec3) -> Option<(Vec3, Vec3)> {
    if wo.z * wi.z <= 0.0 {
        return None;
    }
    let flip = wo.z < 0.0;
    Some((to_upper(wo, flip), to_upper(wi, flip)))
}

impl Material {
    /// f(ωo, ωi); zero unless both directions are on the same side of the surface.
    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let Some((wo, wi)) = upper_pair(wo, wi) else {
            return Rgb::ZERO;
        };
        match self {
            Material::Diffuse(m) => m.eval(wo, wi),
            Material::Ward(m) => m.eval(wo, wi),
            Material::Ggx(m) => m.eval(wo, wi),
        }
    }

    /// Density (per steradian) with which `sample` returns ωi.
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let Some((wo, wi)) = upper_pair(wo, wi) else {
            return 0.0;
        };
        match self {
            Material::Diffuse(m) => m.pdf(wo, wi),
            Material::Ward(m) => m.pdf(wo, wi),
            Material::Ggx(m) => m.pdf(wo, wi),
        }
    }

    /// Draws ωi from two uniform numbers (and a third to choose a lobe); `None` when the
    /// drawn direction falls below the surface (that mass is what the pdf does not cover).
    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let flip = wo.z < 0.0;
        let wo_upper = to_upper(wo, flip);
        let wi_upper = match self {
            Material::Diffuse(m) => m.sample(values.direction),
            Material::Ward(m) => m.sample(wo_upper, values),
            Material::Ggx(m) => m.sample(wo_upper, values.direction),
        };
        if wi_upper.z <= 0.0 {
            return None;
        }
        let wi = to_upper(wi_upper, flip);
        let pdf_solid_angle = self.pdf(wo, wi);
        (pdf_solid_angle > 0.0).then(|| BsdfSample { wi, f: self.eval(wo, wi), pdf_solid_angle })
    }
}
