//! A job's folder locked while one process renders or merges it, so that shards sharing an
//! output folder (or the same shard started twice) never do one job twice at once. The lock
//! is `flock` on `NAME/job.lock`, an empty file that stays (NFS emulates `flock` with write
//! locks, which need a file open for writing, so not the folder itself); the kernel drops the
//! lock when the process dies.

use std::fs::{File, TryLockError};
use std::path::Path;

use super::job_error::JobError;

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
    pub fn try_acquire(folder: &Path) -> Result<Option<JobLock>, JobError> {
        let file = open(folder)?;
        match file.try_lock() {
            Ok(()) => Ok(Some(JobLock { _folder: file })),
            Err(TryLockError::WouldBlock) => Ok(None),
            Err(TryLockError::Error(cause)) => Err(JobError::Lock { path: folder.join(LOCK_FILE), cause }),
        }
    }

    /// Creates the folder if need be and waits until it is locked.
    pub fn acquire(folder: &Path) -> Result<JobLock, JobError> {
        let file = open(folder)?;
        file.lock().map_err(|cause| JobError::Lock { path: folder.join(LOCK_FILE), cause })?;
        Ok(JobLock { _folder: file })
    }
}

/// The lock file in a job's folder.
pub const LOCK_FILE: &str = "job.lock";

fn open(folder: &Path) -> Result<File, JobError> {
    std::fs::create_dir_all(folder)
        .map_err(|cause| JobError::CreateDir { path: folder.to_path_buf(), cause })?;
    let path = folder.join(LOCK_FILE);
    let lock_error = |cause| JobError::Lock { path: path.clone(), cause };
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(lock_error)?;
    // A FIFO or device opens for writing too, but is no file for processes to lock in common.
    if !file.metadata().map_err(lock_error)?.is_file() {
        return Err(lock_error(std::io::Error::other("it is not a regular file")));
    }
    Ok(file)
}
