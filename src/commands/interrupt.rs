//! Ctrl-C, SIGTERM and SIGHUP: the one stop token of this process is cancelled, so that the
//! running render or write stops cleanly; a command that does not stop within a grace period
//! is ended by the handler itself, after removing its temporary files.

use std::sync::OnceLock;
use std::time::Duration;

use veach::Cancel;

/// How long a stop request may take (a checkpoint of a large film being written) before the
/// handler ends the process itself.
const GRACE: Duration = Duration::from_secs(10);
/// The shell's exit status for a process ended by SIGINT.
pub const EXIT_CODE: i32 = 130;

static STOP: OnceLock<Cancel> = OnceLock::new();

/// The token the signals cancel; every command passes it to the work it starts.
pub fn token() -> Cancel {
    STOP.get_or_init(Cancel::new).clone()
}

/// Installs the handler (once per process).
pub fn install() {
    let stop = token();
    let _ = ctrlc::set_handler(move || {
        stop.cancel();
        std::thread::sleep(GRACE);
        veach::remove_all_temporaries();
        eprintln!("veach: interrupted");
        std::process::exit(EXIT_CODE);
    });
}

pub fn requested() -> bool {
    token().is_cancelled()
}
