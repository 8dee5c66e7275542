//! Scene errors: one line naming the file and, where known, the line.

use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

impl SceneError {
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        SceneError { path: path.to_path_buf(), line: None, message: message.into() }
    }

    pub fn at_line(path: &Path, line: usize, message: impl Into<String>) -> Self {
        SceneError { line: Some(line), ..SceneError::new(path, message) }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let message = crate::files::input::one_line(&self.message);
        match self.line {
            Some(line) => write!(f, "{}:{line}: {message}", self.path.display()),
            None => write!(f, "{}: {message}", self.path.display()),
        }
    }
}

impl std::error::Error for SceneError {}

impl From<crate::mesh::MeshError> for SceneError {
    fn from(e: crate::mesh::MeshError) -> Self {
        SceneError { path: e.path, line: e.line, message: e.message }
    }
}

/// 1-based line of a byte offset in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}
