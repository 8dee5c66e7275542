//! `--checkpoint` and `--resume`: a render's sums saved after its passes, and a render
//! continued from them to the same bits as if it had never stopped.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::render::accumulation::Accumulation;
use crate::render::SamplePlan;
use crate::session::identity::RenderIdentity;
use crate::session::saved_render::{FilmFile, FilmKind};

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

    pub fn after_pass(&mut self, accumulation: &Accumulation) -> Result<(), String> {
        match self.every {
            Some(every) if self.last_write.elapsed() < every => Ok(()),
            _ => self.write(accumulation),
        }
    }

    /// Writes `accumulation` unless the file already holds it.
    pub fn write(&mut self, accumulation: &Accumulation) -> Result<(), String> {
        if self.written_end == Some(accumulation.end) || accumulation.passes == 0 {
            return Ok(());
        }
        let file = FilmFile {
            kind: FilmKind::Checkpoint,
            identity: self.identity.clone(),
            accumulation: accumulation.clone(),
        };
        file.write(&self.path)
            .map_err(|e| format!("{}: cannot write the checkpoint: {e}", self.path.display()))?;
        self.written_end = Some(accumulation.end);
        self.last_write = Instant::now();
        Ok(())
    }

    /// Removes the checkpoint once the render's outputs are written.
    pub fn remove(&self) -> Result<(), String> {
        match std::fs::remove_file(&self.path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(format!("{}: cannot remove the finished checkpoint: {e}", self.path.display()))
            }
            _ => Ok(()),
        }
    }
}

/// A checkpoint file, read before the scene is loaded so that a bad one fails at once.
pub fn read_checkpoint(path: &Path) -> Result<FilmFile, String> {
    let file = FilmFile::read(path)?;
    if file.kind != FilmKind::Checkpoint {
        return Err(format!(
            "{}: cannot resume: it is a part of a frame, not a checkpoint (merge it with veach merge)",
            path.display()
        ));
    }
    Ok(file)
}

/// The sums of a checkpoint of the same render as `identity` and `plan`, or why it is not one.
pub fn resume(path: &Path, identity: &RenderIdentity, plan: &SamplePlan) -> Result<Accumulation, String> {
    continue_from(read_checkpoint(path)?, path, identity, plan)
}

/// `file`'s sums if it is a checkpoint of the render of `identity` and `plan`.
pub fn continue_from(
    file: FilmFile,
    path: &Path,
    identity: &RenderIdentity,
    plan: &SamplePlan,
) -> Result<Accumulation, String> {
    let refuse = |why: String| Err(format!("{}: cannot resume: {why}", path.display()));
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
