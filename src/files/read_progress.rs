//! Progress over reading and parsing a mesh file, reported to the caller's reporter.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::input::InputError;
use crate::process::progress::{Progress, ProgressReporter};

/// Bytes read between two reports.
const READ_BLOCK: usize = 16 << 20;

/// Counts a file's bytes twice: once read, once parsed (from any thread).
pub struct LoadProgress<'a> {
    reporter: &'a ProgressReporter,
    file: PathBuf,
    total: u64,
    done: AtomicU64,
}

impl<'a> LoadProgress<'a> {
    pub fn new(reporter: &'a ProgressReporter, path: &Path, bytes: u64) -> Self {
        LoadProgress { reporter, file: path.to_path_buf(), total: 2 * bytes, done: AtomicU64::new(0) }
    }

    /// `bytes` more of the file read or parsed.
    pub fn parsed(&self, bytes: usize) {
        let done = self.done.fetch_add(bytes as u64, Ordering::Relaxed) + bytes as u64;
        self.reporter.report(Progress::Loading { file: &self.file, done, total: self.total });
    }

    /// The regular file at `path`, read in blocks that are reported as they come.
    pub fn read(path: &Path, reporter: &'a ProgressReporter) -> Result<(Vec<u8>, Self), InputError> {
        super::input::check_regular_file(path)?;
        let mut file = std::fs::File::open(path)?;
        let size = file.metadata()?.len();
        let progress = LoadProgress::new(reporter, path, size);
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

impl Drop for LoadProgress<'_> {
    fn drop(&mut self) {
        self.reporter.report(Progress::Finished);
    }
}
