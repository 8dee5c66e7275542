//! `<texture>`: checkerboard and bitmap textures, written once each as a `[[texture]]`.

use std::collections::HashMap;
use std::fmt::Write;

use glam::Vec3;

use super::document::Element;
use super::materials::resolve;
use super::scene_text::{at, toml_string, triple, SceneText};
use super::values::Properties;
use super::ImportError;

impl SceneText {
    /// The `[[texture]]` name for `given` (a `<texture>` or a `<ref>` to one).
    pub(super) fn texture(
        &mut self,
        given: &Element,
        objects: &HashMap<&str, &Element>,
    ) -> Result<String, ImportError> {
        let texture = resolve(given, objects, "texture")?;
        let key = texture.position;
        if let Some(name) = self.texture_ids.get(&key) {
            return Ok(name.clone());
        }
        let name = format!("t{}", self.texture_ids.len());
        let properties = Properties::of(texture)?;
        let mut section = format!("[[texture]]\nname = \"{name}\"\n");
        match texture.attribute("type") {
            Some("checkerboard") => {
                section += "type = \"checkerboard\"\n";
                let _ =
                    writeln!(section, "color0 = {}", triple(properties.color("color0", Vec3::splat(0.4))?));
                let _ =
                    writeln!(section, "color1 = {}", triple(properties.color("color1", Vec3::splat(0.2))?));
            }
            Some("bitmap") => {
                let file = properties
                    .text("filename")?
                    .ok_or_else(|| texture.error("<texture type=\"bitmap\"> needs a filename"))?;
                let _ = write!(section, "type = \"bitmap\"\nfile = {}\n", toml_string(&self.relative(&file)));
                let filter = properties.text("filter_type")?.unwrap_or_else(|| "bilinear".into());
                if filter != "bilinear" && filter != "nearest" {
                    return Err(texture
                        .error(format!("filter_type {filter:?} is neither \"bilinear\" nor \"nearest\"")));
                }
                let wrap = properties.text("wrap_mode")?.unwrap_or_else(|| "repeat".into());
                if !["repeat", "mirror", "clamp"].contains(&wrap.as_str()) {
                    return Err(texture.error(format!("wrap_mode {wrap:?} is not repeat, mirror or clamp")));
                }
                let raw = properties.boolean("raw", false)?;
                let _ = write!(section, "filter = \"{filter}\"\nwrap = \"{wrap}\"\nraw = {raw}\n");
            }
            _ => {
                let message =
                    format!("{}: not imported (veach's textures: checkerboard, bitmap)", texture.describe());
                return Err(texture.error(message));
            }
        }
        if let Some(m) = properties.transform("to_uv")? {
            // The plane part of Mitsuba's 4 × 4: u' = m00 u + m01 v + m03, v' = m10 u + m11 v + m13.
            let rows = [m.x_axis.x, m.y_axis.x, m.w_axis.x, m.x_axis.y, m.y_axis.y, m.w_axis.y];
            let _ = writeln!(section, "to_uv = [{}]", rows.map(|x| format!("{x:?}")).join(", "));
        }
        properties.all_taken()?;
        let _ = write!(self.textures, "\n{}{section}", at(texture));
        self.texture_ids.insert(key, name.clone());
        Ok(name)
    }
}
