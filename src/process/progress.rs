//! What long work reports as it goes, for its caller to show: the library draws nothing
//! itself; the `veach` binary turns these reports into its progress bars.

use std::path::Path;
use std::sync::Arc;

/// One step of a render or of reading a large file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress<'a> {
    /// `done` of `total` units of `file`: each byte counts twice, once read and once parsed.
    Loading { file: &'a Path, done: u64, total: u64 },
    /// The pilot that sets optimal or variance-aware weights has started.
    Pilot,
    /// `done` of `tiles` tiles of pass `pass` (counted from 1) are rendered.
    Pass { pass: u32, done: usize, tiles: usize },
    /// The render or the read is over: whatever showed its progress can go.
    Finished,
}

type Callback = dyn Fn(Progress<'_>) + Send + Sync;

/// Where reports go: a callback called from any thread, once a block or a tile (never per
/// sample), or nowhere.
#[derive(Clone, Default)]
pub struct ProgressReporter {
    callback: Option<Arc<Callback>>,
}

impl ProgressReporter {
    pub fn new(callback: impl Fn(Progress<'_>) + Send + Sync + 'static) -> Self {
        ProgressReporter { callback: Some(Arc::new(callback)) }
    }

    pub fn report(&self, progress: Progress<'_>) {
        if let Some(callback) = &self.callback {
            callback(progress);
        }
    }
}

impl std::fmt::Debug for ProgressReporter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.callback.is_some() {
            "ProgressReporter(callback)"
        } else {
            "ProgressReporter(none)"
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn reports_reach_the_callback_in_order_and_none_goes_nowhere() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let sink = seen.clone();
        let reporter = ProgressReporter::new(move |p| sink.lock().unwrap().push(format!("{p:?}")));
        reporter.report(Progress::Pilot);
        reporter.clone().report(Progress::Pass { pass: 1, done: 2, tiles: 3 });
        ProgressReporter::default().report(Progress::Finished);
        assert_eq!(*seen.lock().unwrap(), ["Pilot", "Pass { pass: 1, done: 2, tiles: 3 }"]);
    }
}
