//! The reference image a comparison measures against: rendered once with the most robust
//! configuration and cached beside the report with the settings that made it, or given.

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::configuration::Configuration;
use super::CompareError;
use crate::files::content_hash::hex;
use crate::files::image_file::{read_exr, write_exr};
use crate::files::outputs::write_atomically;
use crate::render::RenderControl;
use crate::scene::{LoadedScene, Origin};

/// Configuration and seed of rendered references.
pub const REFERENCE_CONFIGURATION: &str = "mis:power";
const REFERENCE_SEED: u64 = 0x5eed_f4ef;

#[derive(Debug, Clone)]
pub enum ReferenceSource {
    /// Render (or reuse the cached render) at this many samples per pixel.
    Render { spp: u32 },
    /// An EXR of the scene's film size, e.g. from another renderer.
    Given(PathBuf),
}

/// What made a reference; a cached one is reused only when all of it matches.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReferenceInfo {
    pub source: String,
    pub scene_hash: String,
    pub width: u32,
    pub height: u32,
    pub spp: Option<u32>,
    pub configuration: Option<String>,
}

pub struct Reference {
    pub info: ReferenceInfo,
    pub pixels: Vec<Vec3>,
}

/// The hash of every file the scene was made from: any change makes a new reference.
fn scene_hash(inputs: &[PathBuf]) -> Result<String, CompareError> {
    Ok(hex(crate::session::identity::scene_hash(inputs)?))
}

/// The rendered reference, cached in the report folder.
const RENDERED_FILE: &str = "reference.exr";

pub fn obtain(
    loaded: &LoadedScene,
    source: &ReferenceSource,
    report_dir: &Path,
    control: RenderControl,
) -> Result<Reference, CompareError> {
    let reference = match source {
        ReferenceSource::Given(path) => {
            let (width, height, pixels) =
                read_exr(path).map_err(|e| CompareError::Message(format!("{}: {e}", path.display())))?;
            let info = ReferenceInfo {
                source: path.display().to_string(),
                scene_hash: scene_hash(&loaded.scene.inputs)?,
                width,
                height,
                spp: None,
                configuration: None,
            };
            Reference { info, pixels }
        }
        ReferenceSource::Render { spp } => render_cached(loaded, *spp, report_dir, control)?,
    };
    if let Some(index) = reference.pixels.iter().position(|p| !p.is_finite()) {
        let width = reference.info.width.max(1) as usize;
        let file = match source {
            ReferenceSource::Given(path) => path.clone(),
            ReferenceSource::Render { .. } => report_dir.join(RENDERED_FILE),
        };
        return Err(CompareError::Message(format!(
            "{}: reference pixel ({}, {}) is {}, not a finite radiance",
            file.display(),
            index % width,
            index / width,
            reference.pixels[index]
        )));
    }
    Ok(reference)
}

fn render_cached(
    loaded: &LoadedScene,
    spp: u32,
    report_dir: &Path,
    control: RenderControl,
) -> Result<Reference, CompareError> {
    let (image_path, info_path) = (report_dir.join(RENDERED_FILE), report_dir.join("reference.json"));
    let configuration =
        Configuration::parse(REFERENCE_CONFIGURATION).map_err(|e| CompareError::Message(e.0))?;
    let mut overrides = configuration.overrides(REFERENCE_SEED);
    overrides.spp = Some(spp);
    let origin = Origin::Configuration(REFERENCE_CONFIGURATION.into());
    let settings = loaded.settings.resolve(&overrides, &origin)?;
    let scene = &loaded.scene;
    let info = ReferenceInfo {
        source: "rendered".into(),
        scene_hash: scene_hash(&scene.inputs)?,
        width: scene.camera.width(),
        height: scene.camera.height(),
        spp: Some(spp),
        configuration: Some(REFERENCE_CONFIGURATION.into()),
    };
    let cached: Option<ReferenceInfo> =
        std::fs::read_to_string(&info_path).ok().and_then(|text| serde_json::from_str(&text).ok());
    if cached.as_ref() == Some(&info) {
        // A cached image of another size (replaced by hand) is stale: the render replaces it.
        if let Ok((width, height, pixels)) = read_exr(&image_path) {
            if (width, height) == (info.width, info.height) {
                return Ok(Reference { info, pixels });
            }
        }
    }
    let result = super::render(scene, settings, control)?;
    let pixels = result.film.means();
    write_exr(&image_path, info.width, info.height, &pixels).map_err(|e| CompareError::io(&image_path, e))?;
    let json = serde_json::to_string_pretty(&info).map_err(|e| CompareError::Message(e.to_string()))?;
    write_atomically(&info_path, |out| std::io::Write::write_all(out, json.as_bytes()))
        .map_err(|e| CompareError::io(&info_path, e))?;
    Ok(Reference { info, pixels })
}
