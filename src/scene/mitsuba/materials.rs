//! `<bsdf>`: a shape's BSDF found (in place, by reference, in a two-sided wrapper) and
//! written once as a `[[material]]` (`material_sections.rs`).

use std::collections::HashMap;
use std::fmt::Write;

use glam::Vec3;

use super::document::Element;
use super::material_sections::material_section;
use super::scene_text::{at, SceneText};
use super::values::Properties;
use super::ImportError;

/// Said of an emissive shape whose BSDF is not black: Mitsuba's reflect light through it.
const EMITTERS_REFLECT_NOTHING: &str =
    "an emitter reflects nothing in veach; in Mitsuba it also reflects through its BSDF (by default diffuse 0.5)";

/// A BSDF given in place or by reference: any reference but to an emitter, which a shape may
/// also hold (`resolve` refuses one that names nothing, or something else).
pub(super) fn is_bsdf(object: &Element, objects: &HashMap<&str, &Element>) -> bool {
    object.tag == "bsdf"
        || (object.tag == "ref" && referenced(object, objects).is_none_or(|o| o.tag != "emitter"))
}

/// The top-level object a `<ref id>` names.
pub(super) fn referenced<'a>(
    reference: &Element,
    objects: &HashMap<&str, &'a Element>,
) -> Option<&'a Element> {
    objects.get(reference.attribute("id").unwrap_or_default()).copied()
}

/// The object itself: `given`, or the top-level `<tag id>` it refers to.
pub(super) fn resolve<'a>(
    given: &'a Element,
    objects: &HashMap<&str, &'a Element>,
    tag: &str,
) -> Result<&'a Element, ImportError> {
    if given.tag != "ref" {
        return Ok(given);
    }
    let id = given.attribute("id").unwrap_or_default();
    match referenced(given, objects) {
        Some(object) if object.tag == tag => Ok(object),
        Some(object) => {
            Err(given.error(format!("<ref id=\"{id}\"> names a <{}>, not a <{tag}>", object.tag)))
        }
        None => Err(given.error(format!("<ref id=\"{id}\"> names no object of the scene"))),
    }
}

/// Said of every mask: Mitsuba's `direct` sees through one along BSDF samples only.
const MASKS_CUT_OUT: &str = "a mask cuts its surface out for every ray in veach, shadow rays included; \
     Mitsuba's direct integrator shades it black there and lets it cast a solid shadow";

/// The one BSDF a `twosided` or `mask` wrapper holds.
fn held_bsdf<'a>(
    wrapper: &'a Element,
    objects: &HashMap<&str, &'a Element>,
    kind: &str,
) -> Result<&'a Element, ImportError> {
    let mut held = wrapper.children.iter().filter(|c| is_bsdf(c, objects));
    match (held.next(), held.next()) {
        (Some(inner), None) => resolve(inner, objects, "bsdf"),
        _ if kind == "twosided" => Err(wrapper.error(
            "<bsdf type=\"twosided\"> must hold one <bsdf>: veach's materials are alike on both sides",
        )),
        _ => Err(wrapper.error(format!("<bsdf type=\"{kind}\"> must hold one <bsdf>"))),
    }
}

/// The dielectrics, two-sided in Mitsuba by nature (inside and outside differ).
fn transmits(bsdf: &Element) -> bool {
    matches!(bsdf.attribute("type"), Some("dielectric" | "thindielectric" | "roughdielectric"))
}

/// Whether a BSDF is a black `diffuse` (perhaps two-sided), as exporters give emitters.
fn is_black(given: &Element, objects: &HashMap<&str, &Element>) -> Result<bool, ImportError> {
    let mut bsdf = resolve(given, objects, "bsdf")?;
    if bsdf.attribute("type") == Some("twosided") {
        bsdf = held_bsdf(bsdf, objects, "twosided")?;
    }
    if bsdf.attribute("type") != Some("diffuse") {
        return Ok(false);
    }
    let properties = Properties::of(bsdf)?;
    Ok(properties.texture("reflectance").is_none()
        && properties.color("reflectance", Vec3::ONE)? == Vec3::ZERO)
}

impl SceneText {
    /// An emissive shape's BSDF, dropped (veach's emitters reflect nothing), with a note unless
    /// it is black, when Mitsuba's emitter reflects nothing either.
    pub(super) fn drop_emitter_bsdf(
        &mut self,
        shape: &Element,
        properties: &Properties,
        objects: &HashMap<&str, &Element>,
    ) -> Result<(), ImportError> {
        let black = match properties.object(|o| is_bsdf(o, objects)) {
            Some(given) => is_black(given, objects)?,
            None => false,
        };
        if !black {
            self.note(shape, EMITTERS_REFLECT_NOTHING.into());
        }
        Ok(())
    }

    /// The shape's BSDF (its own, a reference, or Mitsuba's default one-sided diffuse 0.5) as a
    /// material; one-sided unless a `twosided` wrapper holds it.
    pub(super) fn material(
        &mut self,
        shape: &Element,
        properties: &Properties,
        objects: &HashMap<&str, &Element>,
    ) -> Result<String, ImportError> {
        let given = properties.object(|o| is_bsdf(o, objects));
        let bsdf = match given {
            Some(given) => resolve(given, objects, "bsdf")?,
            None => return Ok(self.diffuse_default(shape)),
        };
        let key = bsdf.position;
        if let Some(name) = self.material_ids.get(&key) {
            return Ok(name.clone());
        }
        let (inner, two_sided, opacity) = self.unwrapped(bsdf, objects)?;
        let name = format!("m{}", self.material_ids.len());
        let mut section = material_section(inner, &name, &mut |t| self.texture(t, objects))?;
        if !two_sided && !transmits(inner) {
            section += "one_sided = true\n";
        }
        if let Some(opacity) = opacity {
            section += &opacity;
        }
        if section.contains("_texture = ") {
            self.textured_materials.insert(name.clone());
        }
        let _ = write!(self.materials, "\n{}{section}", at(bsdf));
        self.material_ids.insert(key, name.clone());
        Ok(name)
    }

    /// The BSDF inside `twosided` and `mask` wrappers (at most one of each, in either order),
    /// whether it is two-sided, and the mask's opacity as a `[[material]]` line.
    fn unwrapped<'a>(
        &mut self,
        bsdf: &'a Element,
        objects: &HashMap<&str, &'a Element>,
    ) -> Result<(&'a Element, bool, Option<String>), ImportError> {
        let (mut inner, mut two_sided, mut opacity) = (bsdf, false, None);
        loop {
            match inner.attribute("type") {
                Some("twosided") if !two_sided => {
                    let wrapper = Properties::of(inner)?;
                    wrapper.object(|o| is_bsdf(o, objects));
                    wrapper.all_taken()?;
                    inner = held_bsdf(inner, objects, "twosided")?;
                    if transmits(inner) {
                        let message = "a twosided wrapper around a BSDF that transmits: Mitsuba refuses it";
                        return Err(bsdf.error(message));
                    }
                    two_sided = true;
                }
                Some("mask") if opacity.is_none() => {
                    opacity = Some(self.mask_opacity(inner, objects)?);
                    self.note(inner, MASKS_CUT_OUT.to_string());
                    inner = held_bsdf(inner, objects, "mask")?;
                }
                _ => return Ok((inner, two_sided, opacity)),
            }
        }
    }

    /// A mask's `opacity` (Mitsuba's default 0.5, a number or a texture) as a material line.
    fn mask_opacity(
        &mut self,
        mask: &Element,
        objects: &HashMap<&str, &Element>,
    ) -> Result<String, ImportError> {
        let properties = Properties::of(mask)?;
        let line = match properties.texture("opacity") {
            Some(texture) => format!("opacity_texture = \"{}\"\n", self.texture(texture, objects)?),
            None => match properties.number("opacity", 0.5)? {
                opacity if (0.0..=1.0).contains(&opacity) => format!("opacity = {:?}\n", opacity as f32),
                opacity => return Err(mask.error(format!("opacity must be in [0, 1], not {opacity}"))),
            },
        };
        properties.object(|o| is_bsdf(o, objects));
        properties.all_taken()?;
        Ok(line)
    }

    fn diffuse_default(&mut self, shape: &Element) -> String {
        // No element's position (they count from 1): Mitsuba's default BSDF.
        let key = 0;
        if let Some(name) = self.material_ids.get(&key) {
            return name.clone();
        }
        let name = format!("m{}", self.material_ids.len());
        let _ = write!(
            self.materials,
            "\n{}[[material]]\nname = \"{name}\"\ntype = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\none_sided = true\n",
            at(shape)
        );
        self.material_ids.insert(key, name.clone());
        name
    }
}
