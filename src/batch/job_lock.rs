//! A job's folder locked while one process renders or merges it, so that shards sharing an
//! output folder (or the same shard started twice) never do one job twice at once. The lock
//! is `flock` on `NAME/job.lock`, an empty file that stays (NFS emulates `flock` with write
//! locks, which need a file open for writing, so not the folder itself); the kernel drops the
//! lock when the process dies.

use std::fs::{File, TryLockError};
use std::path::Path;

/// Held while the job is being done; dropping it unlocks the folder.
pub struct JobLock {
    _folder: File,
}

impl JobLock {
    /// Removes the temporaries a killed process left in the folder: while the lock is held, no
    /// other process writes there.
    pub fn remove_stale_temporaries(&self, folder: &Path) {
        let Ok(entries) = std::fs::read_dir(folder) else { return };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".tmp") {
                let _ = crate::files::outputs::remove_regular_file(&entry.path());
            }
        }
    }

    /// Creates the folder if need be and locks it, or `None` if another process holds it.
    pub fn try_acquire(folder: &Path) -> std::io::Result<Option<JobLock>> {
        let file = open(folder)?;
        match file.try_lock() {
            Ok(()) => Ok(Some(JobLock { _folder: file })),
            Err(TryLockError::WouldBlock) => Ok(None),
            Err(TryLockError::Error(error)) => Err(error),
        }
    }

    /// Creates the folder if need be and waits until it is locked.
    pub fn acquire(folder: &Path) -> std::io::Result<JobLock> {
        let file = open(folder)?;
        file.lock()?;
        Ok(JobLock { _folder: file })
    }
}

/// The lock file in a job's folder.
pub const LOCK_FILE: &str = "job.lock";

fn open(folder: &Path) -> std::io::Result<File> {
    std::fs::create_dir_all(folder)?;
    std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(folder.join(LOCK_FILE))
}
