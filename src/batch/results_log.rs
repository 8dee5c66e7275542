//! `OUT_DIR/results.jsonl`: one line per job a batch ran, appended under a file lock in one
//! write, so that shards sharing the folder add whole lines; and read back, a line cut short by
//! a killed writer told apart from the whole records around it.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub const RESULTS_FILE: &str = "results.jsonl";

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Rendered,
    Merged,
    Failed,
    Interrupted,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultLine {
    pub name: String,
    /// Empty when the job failed before its inputs were known.
    pub hash: String,
    pub status: Status,
    /// As resolved for the render, or the job's overrides when it failed before.
    pub settings: serde_json::Value,
    pub seconds: f64,
    pub samples_per_second: f64,
    pub error: Option<String>,
}

/// `results.jsonl` could not be appended to.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot append: {cause}", path.display())]
pub struct LogError {
    pub path: PathBuf,
    pub cause: std::io::Error,
}

pub fn append(out_dir: &Path, line: &ResultLine) -> Result<(), LogError> {
    let path = out_dir.join(RESULTS_FILE);
    let cannot = |cause: std::io::Error| LogError { path: path.clone(), cause };
    let mut text = serde_json::to_string(line).map_err(|e| cannot(e.into()))?;
    text.push('\n');
    let mut file =
        std::fs::OpenOptions::new().read(true).create(true).append(true).open(&path).map_err(cannot)?;
    file.lock().map_err(cannot)?;
    if !ends_a_line(&mut file).map_err(cannot)? {
        // A writer killed mid-line left a fragment: it ends there, and this record is whole.
        text.insert(0, '\n');
    }
    file.write_all(text.as_bytes()).map_err(cannot)?;
    file.sync_data().map_err(cannot)
}

/// Whether the file is empty or its last byte ends a line.
fn ends_a_line(file: &mut std::fs::File) -> std::io::Result<bool> {
    use std::io::{Read, Seek, SeekFrom};
    if file.metadata()?.len() == 0 {
        return Ok(true);
    }
    file.seek(SeekFrom::End(-1))?;
    let mut last = [0u8];
    file.read_exact(&mut last)?;
    Ok(last[0] == b'\n')
}

/// What `results.jsonl` holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ResultsLog {
    pub records: Vec<ResultLine>,
    /// The (1-based) numbers of the lines that are not a record: cut short by a killed writer.
    pub torn_lines: Vec<usize>,
}

/// The records of a log's text, each line on its own.
pub fn parse(text: &[u8]) -> ResultsLog {
    let mut log = ResultsLog::default();
    let lines = text.strip_suffix(b"\n").unwrap_or(text);
    for (index, line) in lines.split(|&byte| byte == b'\n').enumerate().filter(|_| !text.is_empty()) {
        match serde_json::from_slice(line) {
            Ok(record) => log.records.push(record),
            Err(_) => log.torn_lines.push(index + 1),
        }
    }
    log
}

/// The output folder's log; none yet is an empty one.
pub fn read(out_dir: &Path) -> Result<ResultsLog, LogError> {
    let path = out_dir.join(RESULTS_FILE);
    match crate::files::input::read_regular_file(&path) {
        Ok(bytes) => Ok(parse(&bytes)),
        Err(crate::files::input::InputError::Read(cause)) if cause.kind() == std::io::ErrorKind::NotFound => {
            Ok(ResultsLog::default())
        }
        Err(error) => Err(LogError { path, cause: std::io::Error::other(error.to_string()) }),
    }
}
