//! `OUT_DIR/NAME/job.json`, written after a job's other outputs: the job's hash, the files it
//! was made from and the files it wrote. A job is done when its record exists, the hash,
//! computed again from the job file and those input files' contents now, is the same, and every
//! output is still there with the size and hash it was written with.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::job_error::JobError;
use super::job_file::Job;
use crate::files::content_hash::{hash_bytes, hash_file, hex, ContentHasher};

pub const RECORD_FILE: &str = "job.json";

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobRecord {
    pub name: String,
    pub hash: String,
    pub inputs: Vec<InputRecord>,
    pub outputs: Vec<OutputRecord>,
}

/// A file the job wrote into its folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputRecord {
    pub file: String,
    pub size: u64,
    pub hash: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputRecord {
    pub path: PathBuf,
    pub hash: String,
}

/// Hashes of files' contents, each file read once per batch.
#[derive(Default)]
pub struct FileHashes {
    known: HashMap<PathBuf, u64>,
}

impl FileHashes {
    pub fn hash(&mut self, path: &Path) -> Result<u64, JobError> {
        if let Some(&hash) = self.known.get(path) {
            return Ok(hash);
        }
        let hash = hash_file(path).map_err(|cause| JobError::Input { path: path.to_path_buf(), cause })?;
        self.known.insert(path.to_path_buf(), hash);
        Ok(hash)
    }

    /// Forgets a file that this batch itself rewrote.
    pub fn forget(&mut self, path: &Path) {
        self.known.remove(path);
    }
}

/// What the job file says of a job, and the version of veach that renders it.
fn definition_hash(job: &Job) -> u64 {
    let definition = serde_json::json!({
        "veach": env!("CARGO_PKG_VERSION"),
        "scene": job.scene,
        "render": job.overrides,
        "kind": job.kind,
    });
    hash_bytes(definition.to_string().as_bytes())
}

/// The job's record for these inputs and the `outputs` it wrote into `folder`.
pub fn record(
    job: &Job,
    inputs: &[PathBuf],
    folder: &Path,
    outputs: &[&str],
    hashes: &mut FileHashes,
) -> Result<JobRecord, JobError> {
    let written = outputs
        .iter()
        .map(|file| {
            output_record(&folder.join(file))
                .map_err(|cause| JobError::Input { path: folder.join(file), cause })
        })
        .collect::<Result<_, _>>()?;
    Ok(JobRecord { outputs: written, ..inputs_record(job, inputs, hashes)? })
}

/// The job's name and hash, and its inputs' hashes.
fn inputs_record(job: &Job, inputs: &[PathBuf], hashes: &mut FileHashes) -> Result<JobRecord, JobError> {
    let mut hasher = ContentHasher::new();
    hasher.update(&definition_hash(job).to_le_bytes());
    let mut records = Vec::new();
    for input in inputs {
        let hash = hashes.hash(input)?;
        hasher.update(&hash.to_le_bytes());
        records.push(InputRecord { path: input.clone(), hash: hex(hash) });
    }
    Ok(JobRecord { name: job.name.clone(), hash: hex(hasher.finish()), inputs: records, outputs: Vec::new() })
}

fn output_record(path: &Path) -> Result<OutputRecord, crate::files::input::InputError> {
    let file = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let size = std::fs::metadata(path)?.len();
    Ok(OutputRecord { file, size, hash: hex(hash_file(path)?) })
}

/// The job's record if it is done: written for the same job, from files that have not changed,
/// and its outputs still as it wrote them.
pub fn done(job: &Job, folder: &Path, hashes: &mut FileHashes) -> Option<JobRecord> {
    let text = std::fs::read_to_string(folder.join(RECORD_FILE)).ok()?;
    let saved: JobRecord = serde_json::from_str(&text).ok()?;
    let inputs: Vec<PathBuf> = saved.inputs.iter().map(|i| i.path.clone()).collect();
    let now = inputs_record(job, &inputs, hashes).ok()?;
    let same_inputs = now.hash == saved.hash && now.name == saved.name && now.inputs == saved.inputs;
    let intact =
        |output: &OutputRecord| output_record(&folder.join(&output.file)).is_ok_and(|o| o == *output);
    (same_inputs && saved.outputs.iter().all(intact)).then_some(saved)
}

pub fn write(record: &JobRecord, folder: &Path) -> std::io::Result<()> {
    use std::io::Write;
    let json = serde_json::to_string_pretty(record)?;
    crate::files::outputs::write_atomically(&folder.join(RECORD_FILE), |out| out.write_all(json.as_bytes()))
}
