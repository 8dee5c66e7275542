//! A scene file's `[render]` table: how the file would have itself rendered, checked when the
//! file is loaded and applied, with the command line's or a configuration's overrides, by
//! whoever renders it.

use std::path::{Path, PathBuf};

use toml::Spanned;

use super::error::line_of;
use super::SceneError;
use crate::settings::{InvalidSetting, RenderSection, RenderSettings};

/// Where the overrides of a scene file's settings come from, for messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    CommandLine,
    /// A configuration of `veach compare`, by its label.
    Configuration(String),
    /// A job of `veach batch`: the job file, the line of the job and its name.
    Job {
        file: PathBuf,
        line: usize,
        name: String,
    },
}

impl Origin {
    fn blame(&self, error: &InvalidSetting) -> String {
        match self {
            Origin::CommandLine => format!("{} {}", error.flag(), error.message),
            Origin::Configuration(label) => {
                format!("configuration {label:?}: {} {}", error.key, error.message)
            }
            Origin::Job { file, line, name } => {
                format!("{}:{line}: job {name}: {} {}", file.display(), error.key, error.message)
            }
        }
    }
}

/// A render setting refused, blamed on where it came from: the overrides' origin, or the
/// scene file and its line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SettingsError {
    #[error("{}", origin.blame(error))]
    Given { origin: Origin, error: InvalidSetting },
    #[error(transparent)]
    InFile(SceneError),
}

/// A scene file's `[render]` table, checked, with the line of each key for messages.
#[derive(Debug, Clone, Default)]
pub struct FileSettings {
    pub path: PathBuf,
    pub section: RenderSection,
    key_lines: Vec<(&'static str, usize)>,
}

impl FileSettings {
    pub fn new(path: &Path, text: &str, table: Option<&Spanned<RenderSection>>) -> Result<Self, SceneError> {
        let Some(table) = table else {
            return Ok(FileSettings { path: path.to_path_buf(), ..Default::default() });
        };
        let section = *table.get_ref();
        let span = table.span();
        let start_line = line_of(text, span.start);
        // The table's lines: from its header to the next header (its span may cover less).
        let table_lines: Vec<&str> = text[span.start.min(text.len())..]
            .lines()
            .enumerate()
            .take_while(|(index, line)| *index == 0 || !line.trim_start().starts_with('['))
            .map(|(_, line)| line)
            .collect();
        let key_line = |key: &str| {
            let offset = table_lines.iter().position(|line| {
                line.trim_start().strip_prefix(key).is_some_and(|rest| rest.trim_start().starts_with('='))
            });
            start_line + offset.unwrap_or(0)
        };
        let key_lines = section.keys_set().into_iter().map(|key| (key, key_line(key))).collect();
        let settings = FileSettings { path: path.to_path_buf(), section, key_lines };
        section.check().map_err(|e| settings.blame(&e))?;
        Ok(settings)
    }

    /// The file's settings overridden by `overrides`, with the defaults filled in; a bad value
    /// is blamed on where it came from: `origin`, or the file and line.
    pub fn resolve(
        &self,
        overrides: &RenderSection,
        origin: &Origin,
    ) -> Result<RenderSettings, SettingsError> {
        let given = |error| SettingsError::Given { origin: origin.clone(), error };
        overrides.check().map_err(given)?;
        RenderSettings::new(&self.section.overridden_by(overrides)).map_err(|e| {
            if overrides.keys_set().contains(&e.key) {
                given(e)
            } else {
                SettingsError::InFile(self.blame(&e))
            }
        })
    }

    fn blame(&self, e: &InvalidSetting) -> SceneError {
        let message = format!("{} {}", e.key, e.message);
        match self.key_lines.iter().find(|(key, _)| *key == e.key) {
            Some(&(_, line)) => SceneError::at_line(&self.path, line, message),
            None => SceneError::new(&self.path, message),
        }
    }
}
