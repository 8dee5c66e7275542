//! Mitsuba 3 scene files (`<scene version="2.x">` or `"3.x"`) as veach scene files: what maps
//! exactly is imported, what does not is refused with its file, line and element.

mod document;
mod emitters;
mod import;
mod instances;
mod integrator;
mod material_sections;
mod materials;
mod named_materials;
mod numbers;
mod scene_file;
mod scene_text;
mod sensor;
mod shapes;
mod spectra;
mod textures;
mod to_world;
mod values;

use std::path::PathBuf;

pub use import::{import_scene, ImportOptions, Imported};
pub use scene_file::{is_mitsuba, load_scene_file};

/// An element that cannot be imported, or a file that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
// One line whatever the message quotes (an XML parser's message, an attribute with a newline).
#[error("{}", crate::files::input::one_line(&format!("{}:{}: {}", .file.display(), .line, .message)))]
pub struct ImportError {
    pub file: PathBuf,
    pub line: usize,
    pub message: String,
}
