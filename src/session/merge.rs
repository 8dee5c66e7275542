//! Parts of one frame added in sample order, to the bits one render of all their samples gives
//! when every part starts on one of its passes.

use std::path::PathBuf;

use super::identity::RenderIdentity;
use super::output_files::OutputFiles;
use super::saved_render::{SavedKind, SavedRender, SavedRenderError};
use super::session_error::SessionError;
use crate::files::outputs::Outputs;
use crate::render::accumulation::Accumulation;
use crate::render::film::Film;

/// A part of a frame and the file it came from, for messages.
pub struct Part {
    pub path: PathBuf,
    pub file: SavedRender,
}

pub struct Merged {
    pub identity: RenderIdentity,
    pub film: Film,
    pub accumulation_seconds: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error(transparent)]
    Read(#[from] SavedRenderError),
    #[error("no parts to merge")]
    NoParts,
    #[error("{}: is a checkpoint, not a finished part (resume it first)", .0.display())]
    Checkpoint(PathBuf),
    #[error("{}: is a part of another render than {}: {}", part.display(), first.display(), differences.join("; "))]
    OtherRender { part: PathBuf, first: PathBuf, differences: Vec<String> },
    #[error("samples {covered}..{start} are in no part (the next part is {})", next.display())]
    Gap { covered: u32, start: u32, next: PathBuf },
    #[error("{} and {} both hold samples {start}..{end}", part.display(), other.display())]
    Overlap { part: PathBuf, other: PathBuf, start: u32, end: u32 },
}

/// Reads the part files, each checked whole.
pub fn read_parts(paths: &[PathBuf]) -> Result<Vec<Part>, MergeError> {
    let read = |path: &PathBuf| SavedRender::read(path).map(|file| Part { path: path.clone(), file });
    Ok(paths.iter().map(read).collect::<Result<Vec<_>, _>>()?)
}

/// Parts that come from one render and tile its samples 0..N, added in sample order.
pub fn merge_parts(mut parts: Vec<Part>) -> Result<Merged, MergeError> {
    let first = parts.first().ok_or(MergeError::NoParts)?;
    let identity = first.file.identity.clone();
    for part in &parts {
        if part.file.kind != SavedKind::Partial {
            return Err(MergeError::Checkpoint(part.path.clone()));
        }
        let differences = identity.differences(&part.file.identity);
        if !differences.is_empty() {
            return Err(MergeError::OtherRender {
                part: part.path.clone(),
                first: first.path.clone(),
                differences,
            });
        }
    }
    parts.sort_by_key(|p| p.file.accumulation.start);
    check_tiling(&parts)?;
    let layers = parts.iter().flat_map(|p| p.file.accumulation.layers.iter());
    let mut film = Film::new(identity.width, identity.height);
    layers.for_each(|layer| film.add_film(layer));
    let accumulation_seconds = parts.iter().map(|p| p.file.accumulation.seconds).sum();
    Ok(Merged { identity, film, accumulation_seconds })
}

/// The parts, in sample order, cover 0..N with no gap and no overlap.
fn check_tiling(parts: &[Part]) -> Result<(), MergeError> {
    let mut covered = 0;
    for (index, part) in parts.iter().enumerate() {
        let Accumulation { start, end, .. } = part.file.accumulation;
        if start > covered {
            return Err(MergeError::Gap { covered, start, next: part.path.clone() });
        }
        if start < covered {
            let (part, other) = (part.path.clone(), parts[index - 1].path.clone());
            return Err(MergeError::Overlap { part, other, start, end: covered.min(end) });
        }
        covered = end;
    }
    Ok(())
}

impl Merged {
    /// Writes the merged image and, when given, its stats, all at once.
    pub fn write(&self, files: &OutputFiles, stats: Option<&serde_json::Value>) -> Result<(), SessionError> {
        let mut outputs = Outputs::new();
        files.stage_image(&mut outputs, &self.film)?;
        if let (Some(path), Some(stats)) = (&files.stats, stats) {
            let cannot = |cause| SessionError::Write { path: path.clone(), cause };
            let json = serde_json::to_string_pretty(stats).map_err(|e| cannot(e.into()))?;
            outputs.write(path, json.as_bytes()).map_err(cannot)?;
        }
        outputs.commit().map_err(SessionError::Commit)
    }
}
