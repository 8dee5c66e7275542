//! `[[material]]` sections and OBJ's MTL materials, as the renderer's materials.

use std::sync::Arc;

use glam::Vec3;
use toml::Spanned;

use super::super::file::{DistributionName, MaterialKind, MaterialSection, Triple};
use super::super::{MaterialTexture, Opacity, SurfaceMaterial};
use super::{span_of, Loader, SceneError};
use crate::bsdf::{
    ColorSlot, ComplexIor, Dielectric, Diffuse, Distribution, Material, Microfacet, Plastic, RoughConductor,
    RoughDielectric, RoughPlastic, SmoothConductor, Ward,
};
use crate::math::color::Rgb;
use crate::math::limits::{self, OutOfRange};
use crate::texture::PlacedTexture;

/// Used by meshes with neither a `material` key nor an MTL material (as pbrt and Mitsuba do).
pub const DEFAULT_ALBEDO: f32 = 0.5;

/// The keys each kind must have, and those it may have (with Mitsuba's defaults).
fn keys_of(kind: MaterialKind) -> (&'static [&'static str], &'static [&'static str]) {
    use MaterialKind::*;
    match kind {
        Diffuse => (&["albedo"], &[]),
        Ward => (&["diffuse", "specular", "alpha"], &[]),
        Ggx => (&["reflectance", "alpha"], &[]),
        Conductor => (&[], &["reflectance", "eta", "k"]),
        RoughConductor => (&["alpha"], &["reflectance", "eta", "k", "distribution"]),
        Plastic => (&[], &["diffuse", "specular", "ior", "nonlinear"]),
        RoughPlastic => (&["alpha"], &["diffuse", "specular", "ior", "nonlinear", "distribution"]),
        Dielectric | ThinDielectric => (&[], &["reflectance", "transmittance", "ior"]),
        RoughDielectric => (&["alpha"], &["reflectance", "transmittance", "ior", "distribution"]),
    }
}

/// Mitsuba's defaults: polypropylene (1.49) for a plastic's coat, BK7 glass (1.5046) for a
/// dielectric, both over air (1.000277).
const PLASTIC_IOR: f32 = 1.49 / 1.000277;
const GLASS_IOR: f32 = 1.5046 / 1.000277;

impl Loader<'_> {
    pub(super) fn add_material(&mut self, section: &Spanned<MaterialSection>) -> Result<(), SceneError> {
        let m = section.get_ref();
        let name = m.name.clone();
        if self.material_names.contains(&name) {
            return Err(self.error_at(section.span(), format!("material {name:?} is defined twice")));
        }
        self.check_material_keys(section)?;
        let textures = self.material_textures(section)?;
        let bsdf = self.material(m, &textures)?;
        let one_sided = m.one_sided.as_ref().is_some_and(|o| *o.get_ref());
        if one_sided && bsdf.transmits() {
            let span = m.one_sided.as_ref().map_or(section.span(), Spanned::span);
            return Err(self.error_at(
                span,
                "a dielectric has two sides by nature: `one_sided` is for reflecting materials",
            ));
        }
        let what = format!("a {} material", format!("{:?}", m.kind).to_lowercase());
        let mut placed = Vec::new();
        for texture in textures {
            if !bsdf.clone().set_color(texture.slot, Rgb::ZERO) {
                let message = format!("`{}_texture` is not a key of {what}", texture.key);
                return Err(self.error_at(texture.span, message));
            }
            placed.push(MaterialTexture { slot: texture.slot, texture: texture.texture });
        }
        let opacity = self.opacity(m)?;
        let built = SurfaceMaterial { bsdf, one_sided, textures: placed, opacity };
        self.material_names.push(name);
        self.materials.push(built);
        Ok(())
    }

    fn check_material_keys(&self, section: &Spanned<MaterialSection>) -> Result<(), SceneError> {
        let m = section.get_ref();
        // (key, its value's span, its texture's span): a colour's texture stands for it.
        let keys = [
            ("albedo", span_of(&m.albedo), span_of(&m.albedo_texture)),
            ("diffuse", span_of(&m.diffuse), span_of(&m.diffuse_texture)),
            ("specular", span_of(&m.specular), span_of(&m.specular_texture)),
            ("reflectance", span_of(&m.reflectance), span_of(&m.reflectance_texture)),
            ("transmittance", span_of(&m.transmittance), None),
            ("alpha", span_of(&m.alpha), None),
            ("distribution", span_of(&m.distribution), None),
            ("eta", span_of(&m.eta), None),
            ("k", span_of(&m.k), None),
            ("ior", span_of(&m.ior), None),
            ("nonlinear", span_of(&m.nonlinear), None),
        ];
        let (needed, optional) = keys_of(m.kind);
        let what = format!("a {} material", format!("{:?}", m.kind).to_lowercase());
        for (key, value, texture) in keys {
            let known = needed.contains(&key) || optional.contains(&key);
            if needed.contains(&key) && value.is_none() && texture.is_none() {
                return Err(self.error_at(section.span(), format!("{what} needs `{key}`")));
            }
            if let (false, Some(span)) = (known, value.clone()) {
                return Err(self.error_at(span, format!("`{key}` is not a key of {what}")));
            }
            if let (false, Some(span)) = (known, texture) {
                return Err(self.error_at(span, format!("`{key}_texture` is not a key of {what}")));
            }
        }
        if m.eta.is_some() != m.k.is_some() {
            return Err(self.error_at(section.span(), format!("{what} takes `eta` and `k` together")));
        }
        Ok(())
    }

    /// `opacity` or `opacity_texture`; none when the material is opaque everywhere.
    fn opacity(&self, m: &MaterialSection) -> Result<Option<Opacity>, SceneError> {
        match (&m.opacity, &m.opacity_texture) {
            (Some(_), Some(name)) => {
                Err(self.error_at(name.span(), "give `opacity` or `opacity_texture`, not both"))
            }
            (Some(value), None) => match *value.get_ref() {
                1.0 => Ok(None),
                opacity if (0.0..1.0).contains(&opacity) => Ok(Some(Opacity::Constant(opacity))),
                opacity => {
                    Err(self.error_at(value.span(), format!("opacity must be in [0, 1], not {opacity}")))
                }
            },
            (None, Some(name)) => match self.textures.iter().find(|(n, _)| n == name.get_ref()) {
                Some((_, texture)) => Ok(Some(Opacity::Texture(texture.clone()))),
                None => {
                    Err(self.error_at(name.span(), format!("texture {:?} does not exist", name.get_ref())))
                }
            },
            (None, None) => Ok(None),
        }
    }

    /// The `*_texture` keys, each a `[[texture]]` defined above; its key's colour may not also
    /// be given.
    fn material_textures(&self, section: &Spanned<MaterialSection>) -> Result<Vec<NamedTexture>, SceneError> {
        let m = section.get_ref();
        let keys = [
            ("albedo", ColorSlot::Reflectance, &m.albedo_texture, m.albedo.is_some()),
            ("reflectance", ColorSlot::Reflectance, &m.reflectance_texture, m.reflectance.is_some()),
            ("diffuse", ColorSlot::Diffuse, &m.diffuse_texture, m.diffuse.is_some()),
            ("specular", ColorSlot::Specular, &m.specular_texture, m.specular.is_some()),
        ];
        let mut textures = Vec::new();
        for (key, slot, name, colour_given) in keys {
            let Some(name) = name else { continue };
            if colour_given {
                return Err(self.error_at(name.span(), format!("give `{key}` or `{key}_texture`, not both")));
            }
            let Some((_, texture)) = self.textures.iter().find(|(n, _)| n == name.get_ref()) else {
                return Err(
                    self.error_at(name.span(), format!("texture {:?} does not exist", name.get_ref()))
                );
            };
            textures.push(NamedTexture { key, slot, texture: texture.clone(), span: name.span() });
        }
        Ok(textures)
    }

    fn material(&self, m: &MaterialSection, textures: &[NamedTexture]) -> Result<Material, SceneError> {
        // A textured colour's mean stands for it wherever a material weighs its lobes.
        let color = |value: &Option<Spanned<Triple>>, absent: f32, what: &str| match textures
            .iter()
            .find(|t| t.key == what)
        {
            Some(texture) => Ok(texture.texture.mean()),
            None => self.checked(value, Triple([absent; 3]), |c| limits::color(c.0, what)),
        };
        let alpha = || self.checked(&m.alpha, 1.0, limits::roughness);
        let microfacet = || -> Result<Microfacet, SceneError> {
            let distribution = match m.distribution.as_ref().map(|d| *d.get_ref()) {
                Some(DistributionName::Ggx) => Distribution::Ggx,
                Some(DistributionName::Beckmann) | None => Distribution::Beckmann,
            };
            Ok(Microfacet { distribution, alpha: alpha()? })
        };
        let ior = |absent: f32| self.checked(&m.ior, absent, index_of_refraction);
        let nonlinear = m.nonlinear.as_ref().is_some_and(|n| *n.get_ref());
        Ok(match m.kind {
            MaterialKind::Diffuse => Material::Diffuse(Diffuse { albedo: color(&m.albedo, 0.0, "albedo")? }),
            MaterialKind::Ward => Material::Ward(Ward {
                diffuse: color(&m.diffuse, 0.0, "diffuse")?,
                specular: color(&m.specular, 0.0, "specular")?,
                alpha: alpha()?,
            }),
            MaterialKind::Ggx => Material::RoughConductor(RoughConductor {
                reflectance: color(&m.reflectance, 0.0, "reflectance")?,
                ior: None,
                microfacet: Microfacet { distribution: Distribution::Ggx, alpha: alpha()? },
            }),
            MaterialKind::Conductor => Material::SmoothConductor(SmoothConductor {
                reflectance: color(&m.reflectance, 1.0, "reflectance")?,
                ior: self.complex_ior(m)?,
            }),
            MaterialKind::RoughConductor => Material::RoughConductor(RoughConductor {
                reflectance: color(&m.reflectance, 1.0, "reflectance")?,
                ior: self.complex_ior(m)?,
                microfacet: microfacet()?,
            }),
            MaterialKind::Plastic => Material::Plastic(Plastic::new(
                color(&m.diffuse, 0.5, "diffuse")?,
                color(&m.specular, 1.0, "specular")?,
                ior(PLASTIC_IOR)?,
                nonlinear,
            )),
            MaterialKind::RoughPlastic => Material::RoughPlastic(RoughPlastic::new(
                color(&m.diffuse, 0.5, "diffuse")?,
                color(&m.specular, 1.0, "specular")?,
                self.checked(&m.ior, PLASTIC_IOR, coat_index)?,
                nonlinear,
                microfacet()?,
            )),
            MaterialKind::Dielectric | MaterialKind::ThinDielectric => Material::Dielectric(Dielectric {
                eta: ior(GLASS_IOR)?,
                reflectance: color(&m.reflectance, 1.0, "reflectance")?,
                transmittance: color(&m.transmittance, 1.0, "transmittance")?,
                thin: m.kind == MaterialKind::ThinDielectric,
            }),
            MaterialKind::RoughDielectric => Material::RoughDielectric(RoughDielectric {
                eta: ior(GLASS_IOR)?,
                reflectance: color(&m.reflectance, 1.0, "reflectance")?,
                transmittance: color(&m.transmittance, 1.0, "transmittance")?,
                microfacet: microfacet()?,
            }),
        })
    }

    /// `eta` and `k`, or `None` (no Fresnel term: every facet reflects all light).
    fn complex_ior(&self, m: &MaterialSection) -> Result<Option<ComplexIor>, SceneError> {
        let (Some(eta), Some(k)) = (&m.eta, &m.k) else {
            return Ok(None);
        };
        let part = |value: &Spanned<Triple>, what: &str| {
            limits::color(value.get_ref().0, what).map_err(self.line_error(value.span()))
        };
        Ok(Some(ComplexIor { eta: part(eta, "eta")?, k: part(k, "k")? }))
    }
}

/// A texture named by a material's `{key}_texture`, for one of its colours.
struct NamedTexture {
    key: &'static str,
    slot: ColorSlot,
    texture: Arc<PlacedTexture>,
    span: std::ops::Range<usize>,
}

/// A relative index of refraction: positive and finite.
fn index_of_refraction(value: f32) -> Result<f32, OutOfRange> {
    if value > 0.0 && value.is_finite() && value <= 1e3 {
        Ok(value)
    } else {
        Err(OutOfRange(format!("ior must be in (0, 1000], not {value:?}")))
    }
}

/// A rough coat's index: a coat of the outside's own index would be no coat.
fn coat_index(value: f32) -> Result<f32, OutOfRange> {
    match index_of_refraction(value)? {
        1.0 => Err(OutOfRange("a roughplastic's ior must differ from 1".into())),
        value => Ok(value),
    }
}

/// MTL: `Pr` → GGX (α = Pr²); `Ks` with `Ns` → Ward (α = √(2 / (Ns + 2))); else `Kd` → diffuse.
pub fn material_from_mtl(mtl: &tobj::Material) -> Material {
    let diffuse = mtl.diffuse.map(Vec3::from_array).unwrap_or(Vec3::splat(DEFAULT_ALBEDO));
    let specular = mtl.specular.map(Vec3::from_array).filter(|s| s.max_element() > 0.0);
    let pr = mtl.unknown_param.get("Pr").and_then(|v| v.trim().parse::<f32>().ok());
    if let Some(pr) = pr.filter(|p| *p > 0.0) {
        let alpha = (pr * pr).clamp(1e-4, 1.0);
        return Material::RoughConductor(RoughConductor {
            reflectance: specular.unwrap_or(diffuse),
            ior: None,
            microfacet: Microfacet { distribution: Distribution::Ggx, alpha },
        });
    }
    match (specular, mtl.shininess) {
        (Some(specular), Some(ns)) if ns >= 0.0 => {
            Material::Ward(Ward { diffuse, specular, alpha: (2.0 / (ns + 2.0)).sqrt() })
        }
        _ => Material::Diffuse(Diffuse { albedo: diffuse }),
    }
}
