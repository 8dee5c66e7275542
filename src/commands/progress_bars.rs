//! The progress bars the command line draws, on a terminal only, from the library's reports:
//! one over a large mesh file being read and parsed, one over the tiles of each pass; and the
//! styled bar that `batch` draws over its jobs too.

use std::io::IsTerminal;
use std::sync::{Arc, Mutex};

use indicatif::{ProgressBar, ProgressStyle};
use veach::{Progress, ProgressReporter};

/// Files smaller than this load in well under a second: no bar.
const MIN_LOADING_BYTES: u64 = 100_000_000;

/// Draws the reports on stderr when it is a terminal; else a reporter that ignores them.
pub fn terminal() -> ProgressReporter {
    if !std::io::stderr().is_terminal() {
        return ProgressReporter::default();
    }
    let shown: Arc<Mutex<Option<ProgressBar>>> = Arc::default();
    ProgressReporter::new(move |progress| {
        let mut shown = shown.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        match progress {
            Progress::Finished => shown.take().iter().for_each(ProgressBar::finish_and_clear),
            Progress::Loading { total, .. } if total < 2 * MIN_LOADING_BYTES => {}
            Progress::Loading { file, done, total } => {
                let bar = shown.get_or_insert_with(|| bar("{msg} [{bar:40}] {percent}% {elapsed}", total));
                bar.set_message(format!("loading {}", file.display()));
                bar.set_position(done);
            }
            Progress::Pilot => shown.get_or_insert_with(tiles_bar).set_message("pilot"),
            Progress::Pass { pass, done, tiles } => {
                let bar = shown.get_or_insert_with(tiles_bar);
                bar.set_message(format!("pass {pass}"));
                bar.set_length(tiles as u64);
                bar.set_position(done as u64);
            }
        }
    })
}

fn tiles_bar() -> ProgressBar {
    bar("{msg} [{bar:40}] {pos}/{len} tiles {elapsed}", 0)
}

/// A bar of `length` steps drawn by the indicatif `template`.
pub fn bar(template: &str, length: u64) -> ProgressBar {
    let bar = ProgressBar::new(length);
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}
