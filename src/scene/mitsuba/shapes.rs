//! `<shape>`: meshes (files and built-in shapes) and sphere lights; groups and instances are
//! in `instances.rs`.

use std::collections::HashMap;
use std::fmt::Write;

use glam::{Mat4, Vec3};

use super::document::Element;
use super::materials::{referenced, resolve};
use super::scene_text::{at, toml_string, triple, SceneText};
use super::values::Properties;
use super::ImportError;

impl SceneText {
    pub(super) fn shape(
        &mut self,
        element: &Element,
        objects: &HashMap<&str, &Element>,
    ) -> Result<(), ImportError> {
        match element.attribute("type") {
            Some("shapegroup") => self.shape_group(element, objects),
            Some("instance") => self.instance(element, objects),
            _ => self.surface(element, objects, None),
        }
    }

    /// A mesh or a sphere light; inside a shapegroup a mesh named `group_name`, which emits nothing.
    pub(super) fn surface(
        &mut self,
        element: &Element,
        objects: &HashMap<&str, &Element>,
        group_name: Option<&str>,
    ) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        let is_emitter = |o: &Element| {
            o.tag == "emitter"
                || (o.tag == "ref" && referenced(o, objects).is_some_and(|r| r.tag == "emitter"))
        };
        let emitter = properties.object(is_emitter).map(|e| resolve(e, objects, "emitter")).transpose()?;
        let radiance = match emitter {
            Some(emitter) if emitter.attribute("type") == Some("area") => {
                let emitted = Properties::of(emitter)?;
                let radiance = emitted.color("radiance", Vec3::ONE)?;
                emitted.all_taken()?;
                Some(radiance)
            }
            Some(emitter) => {
                return Err(emitter.error(format!(
                    "{} on a shape: not imported (only area emitters are)",
                    emitter.describe()
                )))
            }
            None => None,
        };
        let to_world = properties.transform("to_world")?;
        let kind = element.attribute("type").unwrap_or_default();
        if group_name.is_some() && radiance.is_some() {
            return Err(element.error(
                "an emitter inside a shapegroup: veach's instanced meshes cannot emit (light sampling would need every copy)",
            ));
        }
        if group_name.is_some() && kind == "sphere" {
            return Err(element.error("a sphere inside a shapegroup: veach instances meshes only"));
        }
        if kind == "sphere" {
            return self.sphere(element, &properties, objects, radiance, to_world);
        }
        let source = match kind {
            "obj" | "ply" | "serialized" => {
                let file = properties
                    .text("filename")?
                    .ok_or_else(|| element.error(format!("{} needs a filename", element.describe())))?;
                let source = format!("file = {}", toml_string(&self.relative(&file)));
                if kind != "serialized" {
                    source
                } else {
                    match properties.number("shape_index", 0.0)? {
                        index if (0.0..=u32::MAX as f64).contains(&index) && index.fract() == 0.0 => {
                            format!("{source}\nshape_index = {index}")
                        }
                        index => {
                            return Err(element
                                .error(format!("shape_index must be a whole number from 0, not {index}")))
                        }
                    }
                }
            }
            "rectangle" | "cube" | "disk" => format!("shape = \"{kind}\""),
            _ => {
                return Err(
                    element.error(format!("{}: not imported (veach has no such shape)", element.describe()))
                )
            }
        };
        let face_normals = properties.boolean("face_normals", false)?;
        let flip = properties.boolean("flip_normals", false)?;
        let material = match radiance {
            Some(_) => {
                self.drop_emitter_bsdf(element, &properties, objects)?;
                None
            }
            None => Some(self.material(element, &properties, objects)?),
        };
        properties.all_taken()?;
        let _ = write!(self.meshes, "\n{}[[mesh]]\n{source}\n", at(element));
        if let Some(name) = group_name {
            let _ = writeln!(self.meshes, "name = {}", toml_string(name));
        }
        if let Some(matrix) = to_world {
            let rows = matrix.transpose().to_cols_array().map(|v| format!("{v:?}")).join(", ");
            let _ = writeln!(self.meshes, "transform = {{ matrix = [{rows}] }}");
        }
        match (face_normals, kind) {
            (true, _) => {
                let _ = writeln!(self.meshes, "face_normals = true");
            }
            // Mitsuba computes the vertex normals a mesh file lacks.
            (false, "obj" | "ply" | "serialized") => {
                let _ = writeln!(self.meshes, "compute_normals = true");
            }
            _ => {}
        }
        if flip {
            let _ = writeln!(self.meshes, "flip_normals = true");
        }
        match (material, radiance) {
            (_, Some(radiance)) => {
                let _ = writeln!(self.meshes, "emission = {}", triple(radiance));
            }
            (Some(name), None) => {
                let _ = writeln!(self.meshes, "material = \"{name}\"");
            }
            (None, None) => {}
        }
        Ok(())
    }

    fn sphere(
        &mut self,
        element: &Element,
        properties: &Properties,
        objects: &HashMap<&str, &Element>,
        radiance: Option<Vec3>,
        to_world: Option<Mat4>,
    ) -> Result<(), ImportError> {
        let center = properties.triple("center")?.unwrap_or(Vec3::ZERO);
        let radius = properties.number("radius", 1.0)? as f32;
        if properties.boolean("flip_normals", false)? {
            return Err(element.error("flip_normals on a sphere: veach's spheres face outward"));
        }
        let matrix = to_world.unwrap_or(Mat4::IDENTITY);
        let scale = matrix.transform_vector3(Vec3::X).length();
        let round = [Vec3::Y, Vec3::Z]
            .iter()
            .all(|&axis| (matrix.transform_vector3(axis).length() - scale).abs() <= 1e-5 * scale);
        if !round || matrix.determinant().abs() <= 0.0 {
            return Err(
                element.error("a sphere's to_world must scale every axis alike: veach's spheres are round")
            );
        }
        let center = matrix.transform_point3(center);
        let Some(radiance) = radiance else {
            let material = self.material(element, properties, objects)?;
            if self.textured_materials.contains(&material) {
                return Err(
                    element.error("a textured BSDF on a sphere: veach's spheres have no texture coordinates")
                );
            }
            properties.all_taken()?;
            let _ = write!(
                self.meshes,
                "\n{}[[sphere]]\ncenter = {}\nradius = {:?}\nmaterial = \"{material}\"\n",
                at(element),
                triple(center),
                radius * scale
            );
            return Ok(());
        };
        self.drop_emitter_bsdf(element, properties, objects)?;
        properties.all_taken()?;
        let _ = write!(
            self.lights,
            "\n{}[[light]]\ntype = \"sphere\"\ncenter = {}\nradius = {:?}\nradiance = {}\n",
            at(element),
            triple(center),
            radius * scale,
            triple(radiance)
        );
        Ok(())
    }
}
