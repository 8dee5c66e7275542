//! The files a finished render writes: its image (EXR and PNG preview) or its part of the
//! frame, and its stats.

use std::path::{Path, PathBuf};

use super::session_error::SessionError;
use crate::files::image_file::{exr_bytes, png_bytes};
use crate::files::outputs::Outputs;
use crate::render::film::Film;

/// Each one optional: a part of a frame is written instead of the image.
#[derive(Debug, Clone, Default)]
pub struct OutputFiles {
    pub exr: Option<PathBuf>,
    pub png: Option<PathBuf>,
    pub part: Option<PathBuf>,
    pub stats: Option<PathBuf>,
}

impl OutputFiles {
    /// Every file named, for the checks that they can be written and collide with nothing.
    pub fn all(&self) -> impl Iterator<Item = &Path> {
        [&self.exr, &self.png, &self.part, &self.stats].into_iter().flatten().map(PathBuf::as_path)
    }

    /// Stages the film's means as the EXR and, if one is named, the PNG preview.
    pub fn stage_image(&self, outputs: &mut Outputs, film: &Film) -> Result<(), SessionError> {
        let Some(exr) = &self.exr else {
            return Ok(());
        };
        let cannot = |cause| SessionError::Write { path: exr.clone(), cause };
        let pixels = film.means();
        outputs.write(exr, &exr_bytes(film.width, film.height, &pixels).map_err(cannot)?).map_err(cannot)?;
        if let Some(png) = &self.png {
            outputs
                .write(png, &png_bytes(film.width, film.height, &pixels).map_err(cannot)?)
                .map_err(cannot)?;
        }
        Ok(())
    }
}
