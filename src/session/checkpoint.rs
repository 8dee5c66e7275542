//! `--checkpoint` and `--resume`: a render's sums saved after its passes, and a render
//! continued from them to the same bits as if it had never stopped.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::identity::RenderIdentity;
use super::saved_render::{SavedKind, SavedRender, SavedRenderError};
use crate::render::accumulation::Accumulation;
use crate::render::SamplePlan;

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{}: cannot write the checkpoint: {cause}", path.display())]
    Write { path: PathBuf, cause: std::io::Error },
    #[error("{}: cannot remove the finished checkpoint: {cause}", path.display())]
    Remove { path: PathBuf, cause: std::io::Error },
    #[error(transparent)]
    Read(#[from] SavedRenderError),
    #[error("{}: cannot resume: {why}", path.display())]
    Refused { path: PathBuf, why: String },
}

/// Writes a render's checkpoints: after every pass, or after the first pass that ends at
/// least `every` after the last write.
pub struct CheckpointWriter {
    pub path: PathBuf,
    identity: RenderIdentity,
    every: Option<Duration>,
    last_write: Instant,
    written_end: Option<u32>,
}

impl CheckpointWriter {
    pub fn new(path: &Path, identity: RenderIdentity, every: Option<Duration>) -> Self {
        CheckpointWriter {
            path: path.to_path_buf(),
            identity,
            every,
            last_write: Instant::now(),
            written_end: None,
        }
    }

    pub fn after_pass(&mut self, accumulation: &Accumulation) -> Result<(), CheckpointError> {
        match self.every {
            Some(every) if self.last_write.elapsed() < every => Ok(()),
            _ => self.write(accumulation),
        }
    }

    /// Writes `accumulation` unless the file already holds it.
    pub fn write(&mut self, accumulation: &Accumulation) -> Result<(), CheckpointError> {
        if self.written_end == Some(accumulation.end) || accumulation.passes == 0 {
            return Ok(());
        }
        let file = SavedRender {
            kind: SavedKind::Checkpoint,
            identity: self.identity.clone(),
            accumulation: accumulation.clone(),
        };
        file.write(&self.path).map_err(|cause| CheckpointError::Write { path: self.path.clone(), cause })?;
        self.written_end = Some(accumulation.end);
        self.last_write = Instant::now();
        Ok(())
    }

    /// Removes the checkpoint once the render's outputs are written.
    pub fn remove(&self) -> Result<(), CheckpointError> {
        crate::files::outputs::remove_regular_file(&self.path)
            .map_err(|cause| CheckpointError::Remove { path: self.path.clone(), cause })
    }
}

/// A checkpoint file, read before the scene is loaded so that a bad one fails at once.
pub fn read_checkpoint(path: &Path) -> Result<SavedRender, CheckpointError> {
    let file = SavedRender::read(path)?;
    if file.kind != SavedKind::Checkpoint {
        let why = "it is a part of a frame, not a checkpoint (merge it with veach merge)".into();
        return Err(CheckpointError::Refused { path: path.to_path_buf(), why });
    }
    Ok(file)
}

/// The sums of a checkpoint of the same render as `identity` and `plan`, or why it is not one.
pub fn resume(
    path: &Path,
    identity: &RenderIdentity,
    plan: &SamplePlan,
) -> Result<Accumulation, CheckpointError> {
    continue_from(read_checkpoint(path)?, path, identity, plan)
}

/// `file`'s sums if it is a checkpoint of the render of `identity` and `plan`.
pub fn continue_from(
    file: SavedRender,
    path: &Path,
    identity: &RenderIdentity,
    plan: &SamplePlan,
) -> Result<Accumulation, CheckpointError> {
    let refuse = |why: String| Err(CheckpointError::Refused { path: path.to_path_buf(), why });
    let differences = file.identity.differences(identity);
    if !differences.is_empty() {
        return refuse(format!("it was made from another render: {}", differences.join("; ")));
    }
    let saved = &file.accumulation;
    if saved.start != plan.start {
        return refuse(format!(
            "it holds samples from {}, this render starts at {}",
            saved.start, plan.start
        ));
    }
    if saved.end > plan.end {
        let (held, asked) = (saved.end - saved.start, plan.end - plan.start);
        return refuse(format!("it holds {held} samples per pixel, more than the {asked} asked for"));
    }
    Ok(file.accumulation)
}
