//! Output files, written together: regular files go to temporaries beside their targets and
//! are renamed into place only once all of them are written, so a run's outputs appear all
//! together or not at all. An existing file that is not a regular one (/dev/null, a FIFO) is
//! written in place, never replaced.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::process::temporaries;

/// Outputs being written; dropped before `commit`, it removes its temporaries.
#[derive(Default)]
pub struct Outputs {
    staged: Vec<Staged>,
}

struct Staged {
    temporary: PathBuf,
    target: PathBuf,
}

impl Outputs {
    pub fn new() -> Self {
        Outputs::default()
    }

    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()> {
        self.write_with(path, |out| out.write_all(bytes))
    }

    /// Runs `write` on the file that becomes `path`.
    pub fn write_with(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> io::Result<()> {
        if is_special_file(path) {
            let mut out = BufWriter::new(OpenOptions::new().write(true).open(path)?);
            write(&mut out)?;
            return out.into_inner().map_err(|e| e.into_error())?.sync_all().or_else(ignore_unsupported);
        }
        let (temporary, file) = create_temporary(path)?;
        self.staged.push(Staged { temporary, target: path.to_path_buf() });
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        out.into_inner().map_err(|e| e.into_error())?.sync_all()
    }

    /// Renames every temporary onto its target.
    pub fn commit(mut self) -> io::Result<()> {
        for staged in std::mem::take(&mut self.staged) {
            let renamed = std::fs::rename(&staged.temporary, &staged.target);
            if renamed.is_err() {
                let _ = std::fs::remove_file(&staged.temporary);
            }
            temporaries::unregister(&staged.temporary);
            renamed?;
        }
        Ok(())
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for staged in &self.staged {
            let _ = std::fs::remove_file(&staged.temporary);
            temporaries::unregister(&staged.temporary);
        }
    }
}

/// Devices and FIFOs cannot be synced; what was written has reached them.
fn ignore_unsupported(error: io::Error) -> io::Result<()> {
    match error.raw_os_error() {
        Some(22) => Ok(()), // EINVAL: fsync on a special file
        _ => Err(error),
    }
}

/// An existing file that is not a regular file or a directory: a device, a FIFO, a socket.
pub fn is_special_file(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Writes one file as `Outputs` does.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let mut outputs = Outputs::new();
    outputs.write_with(path, write)?;
    outputs.commit()
}

/// A new file `dir/.name.PID.N.tmp` beside `path` (same file system, so the rename is
/// atomic), created exclusively: processes sharing a folder never share a temporary.
fn create_temporary(path: &Path) -> io::Result<(PathBuf, File)> {
    static CREATED: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    loop {
        let number = CREATED.fetch_add(1, Ordering::Relaxed);
        let temporary = path.with_file_name(format!(".{name}.{}.{number}.tmp", std::process::id()));
        // Registered first: a signal between the creation and the registration leaves nothing.
        temporaries::register(&temporary);
        match OpenOptions::new().write(true).create_new(true).open(&temporary) {
            Ok(file) => return Ok((temporary, file)),
            Err(error) => {
                temporaries::unregister(&temporary);
                if error.kind() != io::ErrorKind::AlreadyExists {
                    return Err(error);
                }
            }
        }
    }
}

/// Removes the temporaries that processes now gone (killed before they could clean up) left for
/// `path`, so that the next run that writes it leaves its folder clean; a live process's stay.
pub fn remove_stale_temporaries(path: &Path) {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else { return };
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let Ok(entries) = std::fs::read_dir(folder) else { return };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let entry_name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = entry_name.strip_prefix(&prefix).and_then(|r| r.strip_suffix(".tmp")) else {
            continue;
        };
        let Some((pid, number)) = rest.split_once('.') else { continue };
        let (Ok(pid), Ok(_)) = (pid.parse::<u32>(), number.parse::<u64>()) else { continue };
        let gone = pid != std::process::id() && !Path::new("/proc").join(pid.to_string()).exists();
        if gone {
            let _ = remove_regular_file(&entry.path());
        }
    }
}

/// Removes `path` if it is a regular file: a device, FIFO or folder named as an output is
/// never unlinked, whoever runs veach.
pub fn remove_regular_file(path: &Path) -> io::Result<()> {
    match std::fs::metadata(path) {
        Ok(metadata) if metadata.is_file() => std::fs::remove_file(path),
        Ok(_) => Ok(()),
        Err(error) if error.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(error) => Err(error),
    }
}

/// Why an output cannot be written; callers name the file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotWritable {
    #[error("is a directory")]
    Directory,
    #[error("its folder {} does not exist", .0.display())]
    NoFolder(PathBuf),
}

/// Whether `path` can be written, checked before any work: not a folder, and in one.
pub fn check_writable(path: &Path) -> Result<(), NotWritable> {
    if path.is_dir() {
        return Err(NotWritable::Directory);
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(NotWritable::NoFolder(parent.to_path_buf()));
    }
    Ok(())
}

/// Whether two paths name the same file: the same inode if both exist, else the same
/// absolute path once the folder's links are resolved.
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        return ma.dev() == mb.dev() && ma.ino() == mb.ino();
    }
    let resolved = |p: &Path| -> Option<PathBuf> {
        let parent = p.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        Some(std::fs::canonicalize(parent).ok()?.join(p.file_name()?))
    };
    resolved(a).is_some() && resolved(a) == resolved(b)
}

/// An output named as one of the files a command reads.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: is an input of {of}, not an output", input.display())]
pub struct OutputIsInput {
    pub input: PathBuf,
    /// What reads it: "the scene", "the merge", "the conversion".
    pub of: &'static str,
}

/// Every output is a file other than each input (devices and FIFOs excepted: they are written
/// in place and read by nobody). Shared by every command that writes files.
pub fn check_not_inputs<'a>(
    outputs: impl IntoIterator<Item = &'a Path>,
    inputs: &[PathBuf],
    of: &'static str,
) -> Result<(), OutputIsInput> {
    for output in outputs.into_iter().filter(|o| !is_special_file(o)) {
        if let Some(input) = inputs.iter().find(|input| same_file(output, input)) {
            return Err(OutputIsInput { input: input.clone(), of });
        }
    }
    Ok(())
}

/// A folder that a command fills with files of its own must hold none of its inputs.
pub fn check_folder_holds_no_inputs(
    folder: &Path,
    inputs: &[PathBuf],
    of: &'static str,
) -> Result<(), OutputIsInput> {
    let holds = |input: &&PathBuf| {
        let parent = input.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        same_file(parent, folder)
    };
    match inputs.iter().find(holds) {
        Some(input) => Err(OutputIsInput { input: input.clone(), of }),
        None => Ok(()),
    }
}
