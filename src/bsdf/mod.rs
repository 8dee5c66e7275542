//! Materials: each evaluates f(ωo, ωi), samples ωi and gives the pdf of ωi, in a local frame
//! whose z axis is the shading normal. The reflecting materials are two-sided; the
//! dielectrics tell inside (below) from outside. Delta lobes (mirrors, smooth interfaces) are
//! reached by sampling alone: `eval` and `pdf` leave them out.

mod dielectric;
mod diffuse;
mod fresnel;
mod microfacet;
mod plastic;
mod rough_coat;
mod rough_conductor;
mod rough_dielectric;
mod rough_plastic;
mod smooth_conductor;
mod ward;

pub use dielectric::Dielectric;
pub use diffuse::Diffuse;
pub use fresnel::ComplexIor;
pub use microfacet::{Distribution, Microfacet};
pub use plastic::Plastic;
pub use rough_conductor::RoughConductor;
pub use rough_dielectric::RoughDielectric;
pub use rough_plastic::RoughPlastic;
pub use smooth_conductor::SmoothConductor;
pub use ward::Ward;

use glam::{Vec2, Vec3};

use crate::math::color::Rgb;
use crate::math::float_error::ONE_BELOW;
use crate::sampling::{BsdfValues, LobeValue};

/// A sampled incident direction with the BSDF value and density that go with it. For a delta
/// lobe, `f` is the share of light it carries (f |cos θi| / δ) and `pdf_solid_angle` the
/// probability of having chosen it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfSample {
    pub wi: Vec3,
    pub f: Rgb,
    pub pdf_solid_angle: f32,
    pub delta: bool,
}

/// One direction of a delta lobe: the light it carries, and the probability it was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaLobe {
    pub wi: Vec3,
    pub weight: Rgb,
    pub probability: f32,
}

/// What a material's sampler draws: a direction of its smooth lobes (value and density are
/// then `eval`'s and `pdf`'s), or a delta lobe's.
pub enum Sampled {
    Direction(Vec3),
    Delta(DeltaLobe),
}

/// `Material::kind` of a diffuse material, whose BSDF samples a wave draws as vectors.
pub const DIFFUSE_KIND: usize = 0;

/// How many kinds `Material::kind` tells apart.
pub const MATERIAL_KINDS: usize = 8;

#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    Diffuse(Diffuse),
    Ward(Ward),
    RoughConductor(RoughConductor),
    SmoothConductor(SmoothConductor),
    Plastic(Plastic),
    RoughPlastic(RoughPlastic),
    Dielectric(Dielectric),
    RoughDielectric(RoughDielectric),
}

/// A colour parameter of a material that a texture can vary over the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorSlot {
    /// A diffuse material's albedo; a conductor's or dielectric's specular reflectance.
    Reflectance,
    /// The diffuse part of a plastic or of Ward's model.
    Diffuse,
    /// The specular part of a plastic or of Ward's model.
    Specular,
}

/// Whether the first of two lobes is sampled, with probability `p`, and the 2D value its
/// direction takes (rescaled within its share when the lobe shares the direction's x).
#[inline(always)]
fn choose_lobe(values: BsdfValues, p: f32) -> (bool, Vec2) {
    let u = values.direction;
    match values.lobe {
        LobeValue::Drawn(u_lobe) => (u_lobe < p, u),
        LobeValue::SharedWithDirection if u.x < p => (true, Vec2::new((u.x / p).min(ONE_BELOW), u.y)),
        LobeValue::SharedWithDirection => {
            (false, Vec2::new(((u.x - p) / (1.0 - p)).clamp(0.0, ONE_BELOW), u.y))
        }
    }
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
/// opposite sides (reflecting materials transmit nothing).
fn upper_pair(wo: Vec3, wi: Vec3) -> Option<(Vec3, Vec3)> {
    if wo.z * wi.z <= 0.0 {
        return None;
    }
    let flip = wo.z < 0.0;
    Some((to_upper(wo, flip), to_upper(wi, flip)))
}

impl Material {
    /// Replaces one colour parameter (a texture's value at a point) in place; false when the
    /// material has no such parameter.
    pub fn set_color(&mut self, slot: ColorSlot, color: Rgb) -> bool {
        match (self, slot) {
            (Material::Diffuse(m), ColorSlot::Reflectance) => m.albedo = color,
            (Material::Ward(m), ColorSlot::Diffuse) => m.diffuse = color,
            (Material::Ward(m), ColorSlot::Specular) => m.specular = color,
            (Material::RoughConductor(m), ColorSlot::Reflectance) => m.reflectance = color,
            (Material::SmoothConductor(m), ColorSlot::Reflectance) => m.reflectance = color,
            (Material::Plastic(m), ColorSlot::Diffuse) => m.set_diffuse(color),
            (Material::Plastic(m), ColorSlot::Specular) => m.set_specular(color),
            (Material::RoughPlastic(m), ColorSlot::Diffuse) => m.set_diffuse(color),
            (Material::RoughPlastic(m), ColorSlot::Specular) => m.set_specular(color),
            _ => return false,
        }
        true
    }

    /// Which of the eight kinds the material is, as a small index (lanes are grouped by it).
    #[inline(always)]
    pub fn kind(&self) -> usize {
        match self {
            Material::Diffuse(_) => DIFFUSE_KIND,
            Material::Ward(_) => 1,
            Material::RoughConductor(_) => 2,
            Material::SmoothConductor(_) => 3,
            Material::Plastic(_) => 4,
            Material::RoughPlastic(_) => 5,
            Material::Dielectric(_) => 6,
            Material::RoughDielectric(_) => 7,
        }
    }

    /// Whether light passes through to the other side.
    #[inline(always)]
    pub fn transmits(&self) -> bool {
        matches!(self, Material::Dielectric(_) | Material::RoughDielectric(_))
    }

    /// Whether any lobe is not a delta: only then can light sampling find it.
    #[inline(always)]
    pub fn has_smooth_lobe(&self) -> bool {
        !matches!(self, Material::SmoothConductor(_) | Material::Dielectric(_))
    }

    /// f(ωo, ωi) of the smooth lobes.
    #[inline(always)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if let Material::RoughDielectric(m) = self {
            return m.eval(wo, wi);
        }
        let Some((wo, wi)) = upper_pair(wo, wi) else {
            return Rgb::ZERO;
        };
        match self {
            Material::Diffuse(m) => m.eval(wo, wi),
            Material::Ward(m) => m.eval(wo, wi),
            Material::RoughConductor(m) => m.eval(wo, wi),
            Material::Plastic(m) => m.eval(wo, wi),
            Material::RoughPlastic(m) => m.eval(wo, wi),
            Material::SmoothConductor(_) | Material::Dielectric(_) | Material::RoughDielectric(_) => {
                Rgb::ZERO
            }
        }
    }

    /// Density (per steradian) with which `sample` returns ωi from a smooth lobe.
    #[inline(always)]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if let Material::RoughDielectric(m) = self {
            return m.pdf(wo, wi);
        }
        let Some((wo, wi)) = upper_pair(wo, wi) else {
            return 0.0;
        };
        match self {
            Material::Diffuse(m) => m.pdf(wo, wi),
            Material::Ward(m) => m.pdf(wo, wi),
            Material::RoughConductor(m) => m.pdf(wo, wi),
            Material::Plastic(m) => m.pdf(wo, wi),
            Material::RoughPlastic(m) => m.pdf(wo, wi),
            Material::SmoothConductor(_) | Material::Dielectric(_) | Material::RoughDielectric(_) => 0.0,
        }
    }

    /// Draws ωi from two uniform numbers (and a third to choose a lobe); `None` when the
    /// drawn direction is one the material does not scatter to (that mass is what the pdf
    /// does not cover).
    #[inline(always)]
    pub fn sample(&self, wo: Vec3, values: BsdfValues) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let sampled = match self {
            Material::Dielectric(m) => Sampled::Delta(m.sample(wo, values)),
            Material::RoughDielectric(m) => Sampled::Direction(m.sample(wo, values)?),
            _ => return self.sample_reflection(wo, values),
        };
        self.finish_sample(wo, sampled)
    }

    /// A two-sided reflecting material's sample, drawn with ωo mirrored above the surface.
    #[inline(always)]
    fn sample_reflection(&self, wo: Vec3, values: BsdfValues) -> Option<BsdfSample> {
        let flip = wo.z < 0.0;
        let wo_upper = to_upper(wo, flip);
        let sampled = match self {
            Material::Diffuse(m) => Sampled::Direction(m.sample(values.direction)),
            Material::Ward(m) => Sampled::Direction(m.sample(wo_upper, values)),
            Material::RoughConductor(m) => Sampled::Direction(m.sample(wo_upper, values.direction)),
            Material::SmoothConductor(m) => Sampled::Delta(m.sample(wo_upper)),
            Material::Plastic(m) => m.sample(wo_upper, values),
            Material::RoughPlastic(m) => m.sample(wo_upper, values),
            Material::Dielectric(_) | Material::RoughDielectric(_) => unreachable!("sampled by `sample`"),
        };
        let sampled = match sampled {
            Sampled::Direction(wi) if wi.z <= 0.0 => return None,
            Sampled::Direction(wi) => Sampled::Direction(to_upper(wi, flip)),
            Sampled::Delta(lobe) => Sampled::Delta(DeltaLobe { wi: to_upper(lobe.wi, flip), ..lobe }),
        };
        self.finish_sample(wo, sampled)
    }

    #[inline(always)]
    fn finish_sample(&self, wo: Vec3, sampled: Sampled) -> Option<BsdfSample> {
        match sampled {
            Sampled::Direction(wi) => {
                let pdf_solid_angle = self.pdf(wo, wi);
                (pdf_solid_angle > 0.0).then(|| BsdfSample {
                    wi,
                    f: self.eval(wo, wi),
                    pdf_solid_angle,
                    delta: false,
                })
            }
            Sampled::Delta(lobe) => (lobe.probability > 0.0).then_some(BsdfSample {
                wi: lobe.wi,
                f: lobe.weight,
                pdf_solid_angle: lobe.probability,
                delta: true,
            }),
        }
    }
}
