//! `<emitter>` outside shapes: point lights and the environment.

use std::fmt::Write;

use glam::{Mat4, Vec3};

use super::convert::{at, triple, SceneText};
use super::document::Element;
use super::values::Properties;
use super::ImportError;

impl SceneText {
    pub(super) fn emitter(&mut self, element: &Element) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        match element.attribute("type") {
            Some("point") => {
                let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
                let position = properties.triple("position")?.unwrap_or(Vec3::ZERO);
                let intensity = properties.color("intensity", Vec3::ONE)?;
                properties.all_taken()?;
                let position = to_world.transform_point3(position);
                let _ = write!(
                    self.lights,
                    "\n{}[[light]]\ntype = \"point\"\nposition = {}\nintensity = {}\n",
                    at(element),
                    triple(position),
                    triple(intensity)
                );
            }
            Some("constant") => {
                let radiance = properties.color("radiance", Vec3::ONE)?;
                properties.all_taken()?;
                if !self.environment.is_empty() {
                    return Err(element.error("a second environment emitter: veach has one environment"));
                }
                let _ = write!(
                    self.environment,
                    "\n{}[environment]\nradiance = {}\n",
                    at(element),
                    triple(radiance)
                );
            }
            _ => {
                return Err(element.error(format!(
                    "{}: not imported (veach's emitters: area on shapes, point, constant)",
                    element.describe()
                )))
            }
        }
        Ok(())
    }
}
