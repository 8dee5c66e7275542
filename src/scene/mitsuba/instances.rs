//! `<shape type="shapegroup">` and `<shape type="instance">`: a group's shapes become named
//! meshes that `[[instance]]` sections place once per instance; as in Mitsuba, a group is drawn
//! only through its instances.

use std::collections::HashMap;
use std::fmt::Write;

use glam::Mat4;

use super::document::Element;
use super::scene_text::{at, toml_string, SceneText, ShapeGroup};
use super::values::Properties;
use super::ImportError;

impl ShapeGroup {
    /// The group's meshes and one `[[instance]]` per mesh with every placement; nothing when
    /// no instance places it.
    pub(super) fn text(&self) -> String {
        if self.placements.is_empty() {
            return String::new();
        }
        let mut text = self.meshes.clone();
        let transforms: Vec<String> = self
            .placements
            .iter()
            .map(|(origin, m)| {
                let rows = m.transpose().to_cols_array().map(|v| format!("{v:?}")).join(", ");
                format!("    {origin}    {{ matrix = [{rows}] }},\n")
            })
            .collect();
        for name in &self.mesh_names {
            let _ = write!(
                text,
                "\n[[instance]]\nmesh = {}\ntransforms = [\n{}]\n",
                toml_string(name),
                transforms.concat()
            );
        }
        text
    }
}

impl SceneText {
    /// Converts a group where it stands or where an instance first names it, whichever comes first.
    pub(super) fn shape_group(
        &mut self,
        element: &Element,
        objects: &HashMap<&str, &Element>,
    ) -> Result<(), ImportError> {
        let id = element
            .attribute("id")
            .ok_or_else(|| element.error("a shapegroup needs an id for instances to name"))?;
        if self.groups.iter().any(|g| g.id == id) {
            return Ok(());
        }
        // The group's meshes are written apart, to be drawn only if an instance places them.
        let outside = std::mem::take(&mut self.meshes);
        let mesh_names = self.group_meshes(element, id, objects);
        let meshes = std::mem::replace(&mut self.meshes, outside);
        let group =
            ShapeGroup { id: id.to_string(), meshes, mesh_names: mesh_names?, placements: Vec::new() };
        if group.mesh_names.is_empty() {
            return Err(element.error("an empty shapegroup"));
        }
        self.groups.push(group);
        Ok(())
    }

    /// The group's shapes as meshes named `ID/0`, `ID/1`, ..., written to `self.meshes`.
    fn group_meshes(
        &mut self,
        element: &Element,
        id: &str,
        objects: &HashMap<&str, &Element>,
    ) -> Result<Vec<String>, ImportError> {
        let mut names = Vec::new();
        for child in &element.children {
            if child.tag != "shape" {
                let message =
                    format!("{} inside a shapegroup: not imported (a group holds shapes)", child.describe());
                return Err(child.error(message));
            }
            let name = format!("{id}/{}", names.len());
            self.surface(child, objects, Some(&name))?;
            names.push(name);
        }
        Ok(names)
    }

    pub(super) fn instance(
        &mut self,
        element: &Element,
        objects: &HashMap<&str, &Element>,
    ) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        let reference = properties.object(|o| o.tag == "ref");
        let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        properties.all_taken()?;
        let reference =
            reference.ok_or_else(|| element.error("an instance needs a <ref id> to its shapegroup"))?;
        let id = reference.attribute("id").unwrap_or_default();
        let group = objects
            .get(id)
            .filter(|o| o.tag == "shape" && o.attribute("type") == Some("shapegroup"))
            .ok_or_else(|| reference.error(format!("<ref id=\"{id}\"> names no shapegroup of the scene")))?;
        self.shape_group(group, objects)?;
        if to_world.determinant().abs() < 1e-12 || !to_world.is_finite() {
            return Err(element.error("an instance's to_world must be finite and not flatten its group"));
        }
        let index = self.groups.iter().position(|g| g.id == id).expect("converted above");
        self.groups[index].placements.push((at(element), to_world));
        Ok(())
    }

    /// Says which groups no instance places.
    pub(super) fn note_unplaced_groups(&mut self, objects: &HashMap<&str, &Element>) {
        let unplaced: Vec<String> =
            self.groups.iter().filter(|g| g.placements.is_empty()).map(|g| g.id.clone()).collect();
        for id in unplaced {
            if let Some(group) = objects.get(id.as_str()) {
                self.note(
                    group,
                    format!("shapegroup {id:?} has no instance: nothing of it is drawn, as in Mitsuba"),
                );
            }
        }
    }
}
