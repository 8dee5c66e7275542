//! Ctrl-C and SIGTERM: long loops (render tiles, mesh writing) see the request and stop
//! cleanly; temporary files are removed; a process that does not stop within a grace period
//! is ended by the handler itself, after removing them.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// How long a stop request may take (a checkpoint of a large film being written) before the
/// handler ends the process itself.
const GRACE: Duration = Duration::from_secs(10);
/// The shell's exit status for a process ended by SIGINT.
pub const EXIT_CODE: i32 = 130;

/// Installs the handler for SIGINT, SIGTERM and SIGHUP (once per process).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        REQUESTED.store(true, Ordering::SeqCst);
        std::thread::sleep(GRACE);
        remove_temporaries();
        eprintln!("veach: interrupted");
        std::process::exit(EXIT_CODE);
    });
}

/// Whether a stop was asked for; loops check it and return `Interrupted`.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// An error for code that stopped because of a request.
pub fn interrupted() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted")
}

/// Files to delete if the process is ended while they exist.
pub fn register_temporary(path: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.push(path.to_path_buf());
    }
}

pub fn unregister_temporary(path: &Path) {
    if let Ok(mut list) = TEMPORARIES.lock() {
        list.retain(|p| p != path);
    }
}

fn remove_temporaries() {
    if let Ok(list) = TEMPORARIES.lock() {
        for path in list.iter() {
            let _ = std::fs::remove_file(path);
        }
    }
}
