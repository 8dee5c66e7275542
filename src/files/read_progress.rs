//! A progress bar over reading and parsing a large mesh file, on a terminal only.

use std::io::{IsTerminal, Read};
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};

use super::input::InputError;

/// Files smaller than this load in well under a second: no bar.
const MIN_BYTES: u64 = 100_000_000;
/// Bytes read between two updates of the bar.
const READ_BLOCK: usize = 16 << 20;

/// Counts a file's bytes twice: once read, once parsed.
pub struct LoadProgress {
    bar: ProgressBar,
}

impl LoadProgress {
    /// A bar for `path` when it holds more than 100 MB and stderr is a terminal; else hidden.
    pub fn new(path: &Path, bytes: u64) -> Self {
        if bytes < MIN_BYTES || !std::io::stderr().is_terminal() {
            return LoadProgress { bar: ProgressBar::hidden() };
        }
        let bar = ProgressBar::new(2 * bytes);
        if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed}") {
            bar.set_style(style);
        }
        bar.set_message(format!("loading {}", path.display()));
        LoadProgress { bar }
    }

    /// `bytes` more of the file parsed.
    pub fn parsed(&self, bytes: usize) {
        self.bar.inc(bytes as u64);
    }

    /// The regular file at `path`, read in blocks that move the bar.
    pub fn read(path: &Path) -> Result<(Vec<u8>, LoadProgress), InputError> {
        super::input::check_regular_file(path)?;
        let mut file = std::fs::File::open(path)?;
        let size = file.metadata()?.len();
        let progress = LoadProgress::new(path, size);
        let mut bytes = Vec::with_capacity(size as usize);
        loop {
            let mut block = (&mut file).take(READ_BLOCK as u64);
            let read = block.read_to_end(&mut bytes)?;
            if read == 0 {
                return Ok((bytes, progress));
            }
            progress.parsed(read);
        }
    }
}

impl Drop for LoadProgress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
