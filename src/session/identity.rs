//! What a render's samples depend on: the scene's files (by content) and the settings. A
//! checkpoint or a part of a frame carries it, so that it is only ever resumed or merged with
//! samples of the same render.

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::files::content_hash::{hash_file, hex, ContentHasher};
use crate::files::input::{one_line, InputError};
use crate::sampling::SampleSource;
use crate::scene::Scene;
use crate::settings::RenderSettings;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RenderIdentity {
    pub scene: String,
    /// Of every file the scene was made from, in load order.
    pub scene_hash: String,
    /// The `-D` values of a Mitsuba scene (none in files from before they were recorded).
    #[serde(default)]
    pub parameters: BTreeMap<String, String>,
    /// Every setting, as `--stats` writes them.
    pub settings: serde_json::Map<String, serde_json::Value>,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, thiserror::Error)]
pub enum IdentityError {
    #[error("{}: {cause}", path.display())]
    Input { path: PathBuf, cause: InputError },
    #[error("the settings cannot be recorded: {0}")]
    Settings(String),
}

/// The hash of the contents of a scene's files, in load order.
pub fn scene_hash(inputs: &[PathBuf]) -> Result<u64, IdentityError> {
    let mut hasher = ContentHasher::new();
    for input in inputs {
        let hash = hash_file(input).map_err(|cause| IdentityError::Input { path: input.clone(), cause })?;
        hasher.update(&hash.to_le_bytes());
    }
    Ok(hasher.finish())
}

/// How many samples a render takes does not change the samples themselves...
const SAMPLE_COUNT_KEY: &str = "spp";
/// ...except through the layout of Z-ordered points, which it records apart.
const LAYOUT_KEY: &str = "zsobol_layout_spp";

impl RenderIdentity {
    pub fn new(scene: &Scene, settings: &RenderSettings) -> Result<Self, IdentityError> {
        Self::with_scene_hash(scene, settings, scene_hash(&scene.inputs)?)
    }

    /// As `new`, with the hash of the scene's files already known.
    pub fn with_scene_hash(
        scene: &Scene,
        settings: &RenderSettings,
        scene_hash: u64,
    ) -> Result<Self, IdentityError> {
        let mut table = match serde_json::to_value(settings) {
            Ok(serde_json::Value::Object(table)) => table,
            Ok(_) => return Err(IdentityError::Settings("they are not a table".into())),
            Err(error) => return Err(IdentityError::Settings(error.to_string())),
        };
        let source = SampleSource::new(settings.sampler, settings.seed, settings.spp);
        if let Some(layout) = source.layout_spp() {
            table.insert(LAYOUT_KEY.to_string(), layout.into());
        }
        Ok(RenderIdentity {
            scene: scene.path.display().to_string(),
            scene_hash: hex(scene_hash),
            parameters: scene.parameters.clone(),
            settings: table,
            width: scene.camera.width(),
            height: scene.camera.height(),
        })
    }

    /// What differs from `other`, as phrases for a message; empty when the samples are the same.
    pub fn differences(&self, other: &RenderIdentity) -> Vec<String> {
        let mut differences = Vec::new();
        if self.scene_hash != other.scene_hash {
            let (then, now) = (one_line(&self.scene), one_line(&other.scene));
            differences.push(format!("the scene's files differ ({then} then, {now} now)"));
        }
        differences.extend(parameter_differences(&self.parameters, &other.parameters));
        if (self.width, self.height) != (other.width, other.height) {
            differences.push(format!(
                "the image is {}x{}, not {}x{}",
                self.width, self.height, other.width, other.height
            ));
        }
        // Both ways: a key one side lacks (a file from before the key existed) is a difference.
        let keys: BTreeSet<&String> = self.settings.keys().chain(other.settings.keys()).collect();
        for key in keys.into_iter().filter(|&key| key != SAMPLE_COUNT_KEY) {
            let missing = serde_json::Value::String("not set".to_string());
            let then = self.settings.get(key).unwrap_or(&missing);
            let now = other.settings.get(key).unwrap_or(&missing);
            if then != now {
                differences.push(format!("{} = {then}, not {now}", one_line(key)));
            }
        }
        differences
    }
}

/// Each `-D` that differs, as "-D c=0.9 then, c=0.05 now".
fn parameter_differences(then: &BTreeMap<String, String>, now: &BTreeMap<String, String>) -> Vec<String> {
    let given = |values: &BTreeMap<String, String>, name: &str| match values.get(name) {
        Some(value) => one_line(&format!("{name}={value}")),
        None => format!("{} unset", one_line(name)),
    };
    let names: BTreeSet<&String> = then.keys().chain(now.keys()).collect();
    names
        .into_iter()
        .filter(|&name| then.get(name) != now.get(name))
        .map(|name| format!("-D {} then, {} now", given(then, name), given(now, name)))
        .collect()
}
