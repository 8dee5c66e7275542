//! `veach merge`: parts of one frame added in sample order, to the bits one render of all their
//! samples gives when every part starts on one of its passes.

use std::path::PathBuf;

use crate::render::accumulation::Accumulation;
use crate::render::film::Film;
use crate::session::identity::RenderIdentity;
use crate::session::saved_render::{FilmFile, FilmKind};

/// A part of a frame and the file it came from, for messages.
pub struct Part {
    pub path: PathBuf,
    pub file: FilmFile,
}

pub struct Merged {
    pub identity: RenderIdentity,
    pub film: Film,
    pub accumulation_seconds: f64,
}

/// Parts that come from one render and tile its samples 0..N, added in sample order.
pub fn merge(mut parts: Vec<Part>) -> Result<Merged, String> {
    let first = parts.first().ok_or("no parts to merge")?;
    let identity = first.file.identity.clone();
    for part in &parts {
        let name = part.path.display();
        if part.file.kind != FilmKind::Partial {
            return Err(format!("{name}: is a checkpoint, not a finished part (resume it first)"));
        }
        let differences = identity.differences(&part.file.identity);
        if !differences.is_empty() {
            let other = first.path.display();
            return Err(format!(
                "{name}: is a part of another render than {other}: {}",
                differences.join("; ")
            ));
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
fn check_tiling(parts: &[Part]) -> Result<(), String> {
    let mut covered = 0;
    for (index, part) in parts.iter().enumerate() {
        let Accumulation { start, end, .. } = part.file.accumulation;
        let name = part.path.display();
        if start > covered {
            return Err(format!("samples {covered}..{start} are in no part (the next part is {name})"));
        }
        if start < covered {
            let other = parts[index - 1].path.display();
            return Err(format!("{name} and {other} both hold samples {start}..{}", covered.min(end)));
        }
        covered = end;
    }
    Ok(())
}
