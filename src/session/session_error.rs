//! Why a render session ended without its outputs: stopped by its token (with what became of
//! its checkpoint), or failed.

use std::path::PathBuf;

use super::checkpoint::CheckpointError;
use super::identity::IdentityError;
use crate::render::RenderError;

/// A render stopped by its token, and what became of its checkpoint.
#[derive(Debug)]
pub struct Stopped {
    pub start: u32,
    pub end: u32,
    pub passes: u32,
    pub seconds: f64,
    pub checkpoint: CheckpointState,
}

#[derive(Debug)]
pub enum CheckpointState {
    /// The session saves no checkpoints.
    None,
    Saved(PathBuf),
    Failed(CheckpointError),
}

impl std::fmt::Display for Stopped {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match &self.checkpoint {
            CheckpointState::None => write!(f, "interrupted"),
            CheckpointState::Saved(_) if self.passes == 0 => {
                write!(f, "interrupted before the first pass ended; no checkpoint written")
            }
            CheckpointState::Saved(path) => write!(
                f,
                "interrupted; samples {}..{} saved in {} (continue with --resume)",
                self.start,
                self.end,
                path.display()
            ),
            CheckpointState::Failed(error) => write!(f, "interrupted; {error}"),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("{0}")]
    Stopped(Box<Stopped>),
    #[error(transparent)]
    Identity(#[from] IdentityError),
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    #[error("{}: cannot write: {cause}", path.display())]
    Write { path: PathBuf, cause: std::io::Error },
    #[error("cannot move the outputs into place: {0}")]
    Commit(std::io::Error),
}
