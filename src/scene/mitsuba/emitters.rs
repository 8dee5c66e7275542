//! `<emitter>` outside shapes: point, spot and directional lights and the environment
//! (constant or a map).

use std::fmt::Write;

use glam::{Mat3, Mat4, Vec3};

use super::document::Element;
use super::scene_text::{at, toml_string, triple, SceneText};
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
            Some("spot") => self.spot(element, &properties)?,
            Some("directional") => self.directional(element, &properties)?,
            Some("constant") => {
                let radiance = properties.color("radiance", Vec3::ONE)?;
                properties.all_taken()?;
                self.one_environment(element)?;
                let _ = write!(
                    self.environment,
                    "\n{}[environment]\nradiance = {}\n",
                    at(element),
                    triple(radiance)
                );
            }
            Some("envmap") => self.envmap(element, &properties)?,
            _ => {
                return Err(element.error(format!(
                    "{}: not imported (veach's emitters: area on shapes, point, spot, directional, constant, envmap)",
                    element.describe()
                )))
            }
        }
        Ok(())
    }

    /// A spot at `to_world`'s origin, along its z axis.
    fn spot(&mut self, element: &Element, properties: &Properties) -> Result<(), ImportError> {
        if let Some(texture) = properties.texture("texture") {
            return Err(texture.error("a spot light's texture: not imported (veach's spots are untextured)"));
        }
        let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let intensity = properties.color("intensity", Vec3::ONE)?;
        let cutoff = properties.number("cutoff_angle", 20.0)?;
        let beam = properties.number("beam_width", 0.75 * cutoff)?;
        properties.all_taken()?;
        let _ = write!(
            self.lights,
            "\n{}[[light]]\ntype = \"spot\"\nposition = {}\ndirection = {}\nintensity = {}\ncutoff_angle = {:?}\nbeam_width = {:?}\n",
            at(element),
            triple(to_world.transform_point3(Vec3::ZERO)),
            triple(to_world.transform_vector3(Vec3::Z)),
            triple(intensity),
            cutoff as f32,
            beam as f32
        );
        Ok(())
    }

    /// Light travelling along `direction`, or along `to_world`'s z axis (Mitsuba takes one).
    fn directional(&mut self, element: &Element, properties: &Properties) -> Result<(), ImportError> {
        let direction = match (properties.triple("direction")?, properties.transform("to_world")?) {
            (Some(_), Some(_)) => {
                return Err(element.error("a directional emitter takes `direction` or `to_world`, not both"))
            }
            (Some(direction), None) => direction,
            (None, to_world) => to_world.unwrap_or(Mat4::IDENTITY).transform_vector3(Vec3::Z),
        };
        let irradiance = properties.color("irradiance", Vec3::ONE)?;
        properties.all_taken()?;
        let _ = write!(
            self.lights,
            "\n{}[[light]]\ntype = \"directional\"\ndirection = {}\nirradiance = {}\n",
            at(element),
            triple(direction),
            triple(irradiance)
        );
        Ok(())
    }

    fn one_environment(&self, element: &Element) -> Result<(), ImportError> {
        match self.environment.is_empty() {
            true => Ok(()),
            false => Err(element.error("a second environment emitter: veach has one environment")),
        }
    }

    /// A lat-long OpenEXR or RGBE map, read bilinearly as Mitsuba does, turned by the rotation part of
    /// `to_world` (Mitsuba turns directions only, so a translation changes nothing).
    fn envmap(&mut self, element: &Element, properties: &Properties) -> Result<(), ImportError> {
        let file = properties
            .text("filename")?
            .ok_or_else(|| element.error("<emitter type=\"envmap\"> needs a filename"))?;
        let lowercase = file.to_ascii_lowercase();
        if !lowercase.ends_with(".exr") && !lowercase.ends_with(".hdr") {
            return Err(element.error(format!(
                "envmap {file:?}: veach reads environment maps from OpenEXR and RGBE (.hdr) files only"
            )));
        }
        let scale = properties.number("scale", 1.0)?;
        if !(0.0..=crate::math::limits::MAX_RADIANCE as f64).contains(&scale) {
            let limit = crate::math::limits::MAX_RADIANCE;
            return Err(element.error(format!("the envmap's scale must be in [0, {limit:e}], not {scale}")));
        }
        let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let compensation = properties.boolean("mis_compensation", false)?;
        properties.all_taken()?;
        self.one_environment(element)?;
        let rotation = Mat3::from_mat4(to_world);
        if !crate::scene::transform::is_rotation(rotation) {
            return Err(element.error(
                "an envmap's to_world must be a rotation: veach cannot scale or shear its environment",
            ));
        }
        let _ = writeln!(self.render, "compensation = {compensation}");
        let rows = Mat4::from_mat3(rotation).transpose().to_cols_array().map(|v| format!("{v:?}")).join(", ");
        let _ = write!(
            self.environment,
            "\n{}[environment]\nfile = {}\nscale = {:?}\ninterpolation = \"bilinear\"\ntransform = {{ matrix = [{rows}] }}\n",
            at(element),
            toml_string(&self.relative(&file)),
            scale as f32
        );
        Ok(())
    }
}
