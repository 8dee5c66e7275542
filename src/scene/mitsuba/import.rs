//! A Mitsuba 3 scene's elements as a veach scene file: each element that maps exactly becomes
//! its section, each that does not is refused with its file and line. What maps but renders a
//! little differently (a reconstruction filter, a one-sided BSDF) is said in a note.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::document::{self, Element};
use super::scene_text::SceneText;
use super::ImportError;

/// How to import: `-D NAME=VALUE` parameters, and whether a path-traced scene may be rendered
/// as its direct illumination.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    pub defines: Vec<(String, String)>,
    pub direct_only: bool,
}

/// The veach scene file, the Mitsuba files it came from, and what the user should know.
#[derive(Debug, Clone)]
pub struct Imported {
    pub toml: String,
    pub inputs: Vec<PathBuf>,
    pub notes: Vec<String>,
    /// A path-traced scene rendered as its direct illumination (`--direct-only`).
    pub direct_only: bool,
}

/// Imports `path`; file names in the scene file are written relative to `scene_folder`, the
/// folder the scene file will be read from.
pub fn import_scene(
    path: &Path,
    options: &ImportOptions,
    scene_folder: &Path,
) -> Result<Imported, ImportError> {
    let document = document::read(path, &options.defines)?;
    let folder_of =
        |p: &Path| p.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
    let scene_folder = match scene_folder.as_os_str().is_empty() {
        true => PathBuf::from("."),
        false => scene_folder.to_path_buf(),
    };
    let search_paths = document.search_paths.clone();
    let mut scene = SceneText { folder: folder_of(path), scene_folder, search_paths, ..Default::default() };
    let objects: HashMap<&str, &Element> =
        document.elements.iter().filter_map(|e| Some((e.attribute("id")?, e))).collect();
    let (mut sensors, mut integrators) = (0, 0);
    for element in &document.elements {
        match element.tag.as_str() {
            "integrator" if integrators == 0 => {
                integrators += 1;
                scene.integrator(element, options)?
            }
            "integrator" => {
                return Err(element.error("a second <integrator>: a scene has one, as in Mitsuba"))
            }
            "sensor" if sensors == 0 => {
                sensors += 1;
                scene.sensor(element)?
            }
            "sensor" => return Err(element.error("a second <sensor>: veach renders one camera")),
            "shape" => scene.shape(element, &objects)?,
            // An area emitter with an id is defined here, used where a shape refers to it.
            "emitter" if element.attribute("type") == Some("area") && element.attribute("id").is_some() => {}
            "emitter" => scene.emitter(element)?,
            // Defined here, used where an object refers to them.
            "bsdf" | "texture" | "sampler" | "film" | "rfilter" if element.attribute("id").is_some() => {}
            _ => {
                return Err(
                    element.error(format!("{}: not imported (veach has no equivalent)", element.describe()))
                )
            }
        }
    }
    scene.note_unplaced_groups(&objects);
    if integrators == 0 {
        let message =
            "no <integrator>: Mitsuba's default is a path tracer; veach renders the direct illumination";
        scene.notes.push(format!("{}:1: {message}", path.display()));
    }
    if sensors == 0 {
        return Err(ImportError {
            file: path.to_path_buf(),
            line: 1,
            message: "the scene has no <sensor>".into(),
        });
    }
    Ok(Imported {
        toml: scene.text(path),
        inputs: document.files,
        notes: scene.notes,
        direct_only: scene.direct_only,
    })
}
