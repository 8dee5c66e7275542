//! One job of a batch: a frame or a part rendered from a loaded scene, resumed from its
//! checkpoint if a stopped batch left one; or a merge of a frame's parts.

use std::path::{Path, PathBuf};

use super::job_error::JobError;
use super::record::{self, FileHashes, JobRecord};
use super::results_log::{self, ResultLine, Status};
use super::{folder, BatchOptions, Job, JobKind, Outcome};
use crate::render::{RenderControl, SamplePlan};
use crate::scene::{LoadedScene, Origin};
use crate::session::merge::read_parts;
use crate::session::{
    CheckpointOptions, CheckpointState, OutputFiles, Session, SessionError, SessionOptions, Start, Stopped,
};
use crate::settings::RenderSettings;

const CHECKPOINT_FILE: &str = "checkpoint.vckpt";
const PART_FILE: &str = "part.vpart";
const IMAGE_FILE: &str = "image.exr";
const PREVIEW_FILE: &str = "image.png";
const STATS_FILE: &str = "stats.json";

/// Records a failed job in `results.jsonl`.
pub fn failed(job: &Job, error: JobError, options: &BatchOptions) -> Outcome {
    let message = error.to_string();
    let settings = serde_json::to_value(job.overrides).unwrap_or_default();
    let line = ResultLine {
        name: job.name.clone(),
        hash: String::new(),
        status: Status::Failed,
        settings,
        seconds: 0.0,
        samples_per_second: 0.0,
        error: Some(message.clone()),
    };
    match results_log::append(&options.out_dir, &line) {
        Ok(()) => Outcome::Failed(message),
        Err(log_error) => Outcome::Failed(format!("{message}; {log_error}")),
    }
}

/// Renders a frame or a part; an error is the job's failure, for `failed`.
pub fn render_job(
    job: &Job,
    loaded: &LoadedScene,
    scene_hash: u64,
    job_file: &Path,
    options: &BatchOptions,
    hashes: &mut FileHashes,
) -> Result<Outcome, JobError> {
    let dir = folder(options, job);
    std::fs::create_dir_all(&dir).map_err(|cause| JobError::CreateDir { path: dir.clone(), cause })?;
    let read: Vec<PathBuf> = loaded.scene.inputs.iter().cloned().chain([job_file.to_path_buf()]).collect();
    let outputs = [
        CHECKPOINT_FILE,
        PART_FILE,
        IMAGE_FILE,
        PREVIEW_FILE,
        STATS_FILE,
        record::RECORD_FILE,
        super::job_lock::LOCK_FILE,
    ];
    crate::files::outputs::check_not_inputs(
        outputs.map(|file| dir.join(file)).iter().map(PathBuf::as_path),
        &read,
        "the job",
    )?;
    let origin = Origin::Job { file: job_file.to_path_buf(), line: job.line, name: job.name.clone() };
    let settings = loaded.settings.resolve(&job.overrides, &origin)?;
    let plan = match job.kind {
        JobKind::Part { index, of } => SamplePlan::part(&settings, index, of)?,
        _ => SamplePlan::whole(&settings, false),
    };
    let checkpoint = dir.join(CHECKPOINT_FILE);
    let session_options = SessionOptions {
        plan: Some(plan),
        control: RenderControl {
            threads: options.threads,
            cancel: options.cancel.clone(),
            ..Default::default()
        },
        start: Start::ResumeIfThere(checkpoint.clone()),
        checkpoint: Some(CheckpointOptions { path: checkpoint, every: Some(options.checkpoint_every) }),
        part: matches!(job.kind, JobKind::Part { .. }),
        scene_hash: Some(scene_hash),
    };
    let session = Session::new(&loaded.scene, settings, session_options)?;
    let rendered = match session.run() {
        Err(SessionError::Stopped(stopped)) => return stopped_job(job, &settings, &stopped, options),
        other => other?,
    };
    let files = match job.kind {
        JobKind::Part { .. } => OutputFiles { part: Some(dir.join(PART_FILE)), ..Default::default() },
        _ => OutputFiles {
            exr: Some(dir.join(IMAGE_FILE)),
            png: Some(dir.join(PREVIEW_FILE)),
            ..Default::default()
        },
    };
    rendered.write(&OutputFiles { stats: Some(dir.join(STATS_FILE)), ..files })?;
    hashes.forget(&dir.join(PART_FILE));
    let written: &[&str] = match job.kind {
        JobKind::Part { .. } => &[PART_FILE, STATS_FILE],
        _ => &[IMAGE_FILE, PREVIEW_FILE, STATS_FILE],
    };
    let record = record::record(job, &loaded.scene.inputs, &dir, written, hashes)?;
    let stats = &rendered.stats;
    let line = ResultLine {
        name: job.name.clone(),
        hash: record.hash.clone(),
        status: Status::Rendered,
        settings: serde_json::to_value(settings).unwrap_or_default(),
        seconds: stats.seconds,
        samples_per_second: stats.samples_per_second,
        error: None,
    };
    finish(&record, &dir, &line, options)?;
    Ok(Outcome::Done(Status::Rendered, stats.seconds))
}

/// Logs a finished job, then writes its record: a job the log cannot tell of is not done.
fn finish(record: &JobRecord, dir: &Path, line: &ResultLine, options: &BatchOptions) -> Result<(), JobError> {
    results_log::append(&options.out_dir, line)?;
    record::write(record, dir).map_err(|cause| JobError::Write { path: dir.join(record::RECORD_FILE), cause })
}

/// A stop request during a job: its checkpoint was saved, and the batch ends.
fn stopped_job(
    job: &Job,
    settings: &RenderSettings,
    stopped: &Stopped,
    options: &BatchOptions,
) -> Result<Outcome, JobError> {
    let line = ResultLine {
        name: job.name.clone(),
        hash: String::new(),
        status: Status::Interrupted,
        settings: serde_json::to_value(settings).unwrap_or_default(),
        seconds: stopped.seconds,
        samples_per_second: 0.0,
        error: Some(format!("stopped after samples {}..{}", stopped.start, stopped.end)),
    };
    results_log::append(&options.out_dir, &line)?;
    match &stopped.checkpoint {
        CheckpointState::Failed(error) => Err(JobError::Stopped(error.to_string())),
        _ => Ok(Outcome::Interrupted),
    }
}

/// Merges a frame's parts once every one is done; until then it waits.
pub fn merge_job(job: &Job, jobs: &[Job], options: &BatchOptions, hashes: &mut FileHashes) -> Outcome {
    let parts: Vec<&Job> = jobs
        .iter()
        .filter(|j| {
            matches!(j.kind, JobKind::Part { .. })
                && j.scene == job.scene
                && j.name.starts_with(&format!("{}/part-", job.name))
        })
        .collect();
    if parts.iter().any(|part| record::done(part, &folder(options, part), hashes).is_none()) {
        return Outcome::Waiting;
    }
    let files: Vec<PathBuf> = parts.iter().map(|part| folder(options, part).join(PART_FILE)).collect();
    merge_files(job, &files, options, hashes).unwrap_or_else(|error| failed(job, error, options))
}

fn merge_files(
    job: &Job,
    files: &[PathBuf],
    options: &BatchOptions,
    hashes: &mut FileHashes,
) -> Result<Outcome, JobError> {
    let started = std::time::Instant::now();
    let merged = crate::session::merge::merge_parts(read_parts(files)?)?;
    let dir = folder(options, job);
    let stats = serde_json::json!({
        "scene": merged.identity.scene,
        "parts": files.len(),
        "spp": merged.film.samples,
        "width": merged.film.width,
        "height": merged.film.height,
        "render_seconds": merged.accumulation_seconds,
        "settings": merged.identity.settings,
    });
    let outputs = OutputFiles {
        exr: Some(dir.join(IMAGE_FILE)),
        png: Some(dir.join(PREVIEW_FILE)),
        stats: Some(dir.join(STATS_FILE)),
        part: None,
    };
    merged.write(&outputs, Some(&stats))?;
    let record = record::record(job, files, &dir, &[IMAGE_FILE, PREVIEW_FILE, STATS_FILE], hashes)?;
    let seconds = started.elapsed().as_secs_f64();
    let line = ResultLine {
        name: job.name.clone(),
        hash: record.hash.clone(),
        status: Status::Merged,
        settings: serde_json::Value::Object(merged.identity.settings),
        seconds,
        samples_per_second: 0.0,
        error: None,
    };
    finish(&record, &dir, &line, options)?;
    Ok(Outcome::Done(Status::Merged, seconds))
}
