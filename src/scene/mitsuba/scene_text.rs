//! The veach scene file an import writes, section by section as the elements come, and the
//! helpers every element's conversion writes it with.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

use glam::Vec3;

use super::document::Element;

#[derive(Default)]
pub(super) struct SceneText {
    pub(super) folder: PathBuf,
    pub(super) scene_folder: PathBuf,
    pub(super) camera: String,
    pub(super) spp: u32,
    /// `[render]` keys after `spp`.
    pub(super) render: String,
    pub(super) textures: String,
    /// The name written for each `<texture>`, by its position in the document.
    pub(super) texture_ids: HashMap<usize, String>,
    pub(super) materials: String,
    /// The name written for each `<bsdf>`, by its position in the document.
    pub(super) material_ids: HashMap<usize, String>,
    /// The materials that take a colour from a texture.
    pub(super) textured_materials: std::collections::HashSet<String>,
    pub(super) meshes: String,
    pub(super) groups: Vec<ShapeGroup>,
    pub(super) lights: String,
    pub(super) environment: String,
    pub(super) notes: Vec<String>,
    pub(super) direct_only: bool,
    /// The `<path>` folders searched for the files the scene names, newest first.
    pub(super) search_paths: Vec<PathBuf>,
}

/// A TOML basic string.
pub(super) fn toml_string(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

pub(super) fn triple(v: Vec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

pub(super) fn at(element: &Element) -> String {
    // A file name may hold a newline: a comment must stay one line.
    format!("# from {}:{}\n", element.file.display().to_string().escape_debug(), element.line)
}

impl SceneText {
    pub(super) fn text(&self, path: &Path) -> String {
        let mut text =
            format!("# Imported from the Mitsuba 3 scene {}.\n", path.display().to_string().escape_debug());
        let _ = write!(text, "{}\n[render]\nspp = {}\n{}", self.camera, self.spp, self.render);
        text.push_str(&self.textures);
        text.push_str(&self.materials);
        text.push_str(&self.meshes);
        self.groups.iter().for_each(|group| text.push_str(&group.text()));
        text.push_str(&self.lights);
        text.push_str(&self.environment);
        text
    }

    pub(super) fn note(&mut self, element: &Element, message: String) {
        self.notes.push(format!("{}:{}: {message}", element.file.display(), element.line));
    }

    /// A file named in the Mitsuba scene, as the veach scene file names it.
    pub(super) fn relative(&self, file: &str) -> String {
        let full = super::document::resolve(&self.search_paths, &[&self.folder], file);
        let beside = full == self.folder.join(file);
        if beside && crate::files::outputs::same_file(&self.folder, &self.scene_folder) {
            return file.to_string();
        }
        std::path::absolute(&full).unwrap_or(full).display().to_string()
    }
}

/// A shapegroup's meshes (their sections, written but held back) and where its instances go.
#[derive(Default)]
pub(super) struct ShapeGroup {
    pub(super) id: String,
    pub(super) meshes: String,
    pub(super) mesh_names: Vec<String>,
    /// Each instance's transform, with the line it came from.
    pub(super) placements: Vec<(String, glam::Mat4)>,
}
