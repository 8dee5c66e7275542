//! One Mitsuba BSDF's parameters as a `[[material]]` section: diffuse, the conductors, the
//! plastics and the dielectrics, with Mitsuba's defaults written out.

use std::fmt::Write;

use glam::Vec3;

use super::document::Element;
use super::named_materials::{conductor_names, index_names, named_conductor, named_index};
use super::scene_text::triple;
use super::spectra::SpectrumKind;
use super::values::Properties;
use super::ImportError;

/// Mitsuba clamps a microfacet roughness to this.
const MIN_ALPHA: f64 = 1e-4;

/// `texture` writes a texture's `[[texture]]` and gives its name.
pub(super) fn material_section(
    bsdf: &Element,
    name: &str,
    texture: &mut dyn FnMut(&Element) -> Result<String, ImportError>,
) -> Result<String, ImportError> {
    let properties = Properties::of(bsdf)?;
    let kind = bsdf.attribute("type").unwrap_or_default();
    let mut section = format!("[[material]]\nname = \"{name}\"\ntype = \"{kind}\"\n");
    let mut key = |key: &str, value: String| {
        let _ = writeln!(section, "{key} = {value}");
    };
    let color = |name: &str, default: f32| properties.color(name, Vec3::splat(default)).map(triple);
    // A colour or its texture: (`key` or `key_texture`, value).
    let mut textured =
        |name: &str, key: &'static str, default: f32| -> Result<(String, String), ImportError> {
            match properties.texture(name) {
                Some(given) => Ok((format!("{key}_texture"), format!("\"{}\"", texture(given)?))),
                None => Ok((key.to_string(), color(name, default)?)),
            }
        };
    match kind {
        "diffuse" => {
            let (albedo, value) = textured("reflectance", "albedo", 0.5)?;
            section = format!("[[material]]\nname = \"{name}\"\ntype = \"diffuse\"\n{albedo} = {value}\n");
        }
        "conductor" | "roughconductor" => {
            let (reflectance, value) = textured("specular_reflectance", "reflectance", 1.0)?;
            key(&reflectance, value);
            if let Some((eta, k)) = complex_ior(bsdf, &properties)? {
                key("eta", triple(eta));
                key("k", triple(k));
            }
            if kind == "roughconductor" {
                microfacet(bsdf, &properties, &mut key)?;
            }
        }
        "plastic" | "roughplastic" => {
            let (diffuse, value) = textured("diffuse_reflectance", "diffuse", 0.5)?;
            key(&diffuse, value);
            let (specular, value) = textured("specular_reflectance", "specular", 1.0)?;
            key(&specular, value);
            key("ior", format!("{:?}", relative_index(bsdf, &properties, "polypropylene")?));
            key("nonlinear", properties.boolean("nonlinear", false)?.to_string());
            if kind == "roughplastic" {
                microfacet(bsdf, &properties, &mut key)?;
            }
        }
        "dielectric" | "thindielectric" | "roughdielectric" => {
            key("reflectance", color("specular_reflectance", 1.0)?);
            key("transmittance", color("specular_transmittance", 1.0)?);
            key("ior", format!("{:?}", relative_index(bsdf, &properties, "bk7")?));
            if kind == "roughdielectric" {
                microfacet(bsdf, &properties, &mut key)?;
            }
        }
        _ => {
            return Err(bsdf.error(format!(
                "{}: not imported (veach's materials: diffuse, conductor, roughconductor, plastic, \
                 roughplastic, dielectric, thindielectric, roughdielectric)",
                bsdf.describe()
            )))
        }
    }
    properties.all_taken()?;
    Ok(section)
}

/// `distribution` (Beckmann by default) and an isotropic `alpha` (0.1 by default).
fn microfacet(
    bsdf: &Element,
    properties: &Properties,
    key: &mut impl FnMut(&str, String),
) -> Result<(), ImportError> {
    let distribution = properties.text("distribution")?.unwrap_or_else(|| "beckmann".into()).to_lowercase();
    if distribution != "ggx" && distribution != "beckmann" {
        return Err(bsdf.error(format!("distribution {distribution:?} is neither \"beckmann\" nor \"ggx\"")));
    }
    let given = |name| properties.has(name);
    let alpha = match (given("alpha"), given("alpha_u") || given("alpha_v")) {
        (true, true) => {
            return Err(bsdf.error("give either alpha or alpha_u and alpha_v, as Mitsuba requires"))
        }
        (false, true) if !(given("alpha_u") && given("alpha_v")) => {
            return Err(bsdf.error("alpha_u and alpha_v must be given together, as Mitsuba requires"))
        }
        (false, true) => {
            let (u, v) = (properties.number("alpha_u", 0.1)?, properties.number("alpha_v", 0.1)?);
            if u != v {
                return Err(bsdf.error("alpha_u ≠ alpha_v: veach's microfacet materials are isotropic"));
            }
            u
        }
        _ => properties.number("alpha", 0.1)?,
    };
    properties.boolean("sample_visible", true)?;
    key("distribution", format!("\"{distribution}\""));
    key("alpha", format!("{:?}", alpha.max(MIN_ALPHA) as f32));
    Ok(())
}

/// `eta` and `k` given, or a named `material` (`None`: Mitsuba's "none", a perfect reflector).
fn complex_ior(bsdf: &Element, properties: &Properties) -> Result<Option<(Vec3, Vec3)>, ImportError> {
    let material = properties.text("material")?.unwrap_or_else(|| "none".into());
    if properties.has("eta") || properties.has("k") || material == "none" {
        if material != "none" {
            return Err(bsdf.error("give either eta and k or material, as Mitsuba requires"));
        }
        if !properties.has("eta") && !properties.has("k") {
            return Ok(None);
        }
        let eta = properties.color_as("eta", Vec3::ZERO, SpectrumKind::Unbounded)?;
        let k = properties.color_as("k", Vec3::ONE, SpectrumKind::Unbounded)?;
        return Ok(Some((eta, k)));
    }
    named_conductor(&material).map(Some).ok_or_else(|| {
        let names: Vec<&str> = conductor_names().filter(|name| !name.ends_with("_palik")).collect();
        let names = names.join(", ");
        bsdf.error(format!(
            "no conductor named {material:?}; Mitsuba's are {names}, and _palik forms such as Cu_palik"
        ))
    })
}

/// int_ior / ext_ior, each a number or one of Mitsuba's named media.
fn relative_index(bsdf: &Element, properties: &Properties, interior: &str) -> Result<f32, ImportError> {
    let index = |name: &str, default: &str| -> Result<f64, ImportError> {
        if let Ok(Some(text)) = properties.text(name) {
            return named_index(&text).map(f64::from).ok_or_else(|| {
                let names: Vec<&str> = index_names().collect();
                bsdf.error(format!("{name} {text:?} names no medium; Mitsuba's are {}", names.join(", ")))
            });
        }
        let default = named_index(default).expect("Mitsuba's defaults are named") as f64;
        properties.number(name, default)
    };
    let (int_ior, ext_ior) = (index("int_ior", interior)?, index("ext_ior", "air")?);
    if !(int_ior > 0.0 && ext_ior > 0.0) {
        return Err(bsdf.error("int_ior and ext_ior must be positive"));
    }
    Ok((int_ior / ext_ior) as f32)
}
