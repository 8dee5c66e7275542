//! `<bsdf>`: a shape's BSDF found (in place, by reference, in a two-sided wrapper) and
//! written once as a `[[material]]` (`material_sections.rs`).

use std::collections::HashMap;
use std::fmt::Write;

use super::document::Element;
use super::material_sections::material_section;
use super::scene_text::{at, SceneText};
use super::values::Properties;
use super::ImportError;

/// Said of every emissive shape: Mitsuba's reflect light through their BSDF.
pub(super) const EMITTERS_REFLECT_NOTHING: &str =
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

/// The dielectrics, two-sided in Mitsuba by nature (inside and outside differ).
fn transmits(bsdf: &Element) -> bool {
    matches!(bsdf.attribute("type"), Some("dielectric" | "thindielectric" | "roughdielectric"))
}

impl SceneText {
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
        let key = format!("{}:{}", bsdf.file.display(), bsdf.line);
        if let Some(name) = self.material_ids.get(&key) {
            return Ok(name.clone());
        }
        let (inner, two_sided) = match bsdf.attribute("type") {
            Some("twosided") => {
                if bsdf.children.iter().filter(|c| is_bsdf(c, objects)).count() != 1 {
                    let message = "<bsdf type=\"twosided\"> must hold one <bsdf>: veach's materials are alike on both sides";
                    return Err(bsdf.error(message));
                }
                let wrapper = Properties::of(bsdf)?;
                let inner = wrapper.object(|o| is_bsdf(o, objects)).expect("counted above");
                wrapper.all_taken()?;
                let inner = resolve(inner, objects, "bsdf")?;
                if transmits(inner) {
                    let message = "a twosided wrapper around a BSDF that transmits: Mitsuba refuses it";
                    return Err(bsdf.error(message));
                }
                (inner, true)
            }
            _ => (bsdf, false),
        };
        let name = format!("m{}", self.material_ids.len());
        let mut section = material_section(inner, &name, &mut |t| self.texture(t, objects))?;
        if !two_sided && !transmits(inner) {
            section += "one_sided = true\n";
        }
        if section.contains("_texture = ") {
            self.textured_materials.insert(name.clone());
        }
        let _ = write!(self.materials, "\n{}{section}", at(bsdf));
        self.material_ids.insert(key, name.clone());
        Ok(name)
    }

    fn diffuse_default(&mut self, shape: &Element) -> String {
        let key = "default".to_string();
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
