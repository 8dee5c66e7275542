//! Any scene file a command is given: a veach scene file, or a Mitsuba 3 one loaded through its
//! import, so that render, batch and compare read both alike.

use std::path::Path;

use super::{import_scene, ImportError, ImportOptions, Imported};
use crate::scene::{LoadOptions, LoadedScene, Scene, SceneError};

/// Whether a scene path names a Mitsuba scene file.
pub fn is_mitsuba(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml"))
}

/// The scene, and its import if it was a Mitsuba scene file.
pub fn load_scene_file(
    path: &Path,
    load: &LoadOptions,
    options: &ImportOptions,
) -> Result<(LoadedScene, Option<Imported>), SceneError> {
    if !is_mitsuba(path) {
        if let Some((name, _)) = options.defines.first() {
            let message = format!(
                "-D {name}=...: parameters belong to Mitsuba XML scenes, and a veach scene file has none"
            );
            return Err(SceneError::new(path, message));
        }
        return Ok((Scene::load_with(path, load)?, None));
    }
    let start = std::time::Instant::now();
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let imported = import_scene(path, options, folder)
        .map_err(|e: ImportError| SceneError::at_line(&e.file, e.line, e.message))?;
    let mut loaded = Scene::load_text(path, &imported.toml, imported.inputs.clone(), load, start)
        .map_err(|error| in_the_xml(error, &imported.toml))?;
    loaded.scene.parameters = options.defines.iter().cloned().collect();
    Ok((loaded, Some(imported)))
}

/// An error at a line of the imported text, told at the Mitsuba element that line came from.
fn in_the_xml(error: SceneError, text: &str) -> SceneError {
    let origin =
        error.line.and_then(|line| text.lines().take(line).filter_map(|l| l.strip_prefix("# from ")).last());
    let located = origin.and_then(|origin| {
        let (file, line) = origin.rsplit_once(':')?;
        Some(SceneError::at_line(Path::new(file), line.parse().ok()?, error.message.clone()))
    });
    located.unwrap_or(error)
}
