//! One job of a batch: a frame or a part rendered from a loaded scene, resumed from its
//! checkpoint if a stopped batch left one; or a merge of a frame's parts.

use std::path::{Path, PathBuf};

use super::record::{self, FileHashes};
use super::results_log::{self, ResultLine, Status};
use super::{folder, BatchOptions, Job, JobKind, Outcome};
use crate::files::outputs::{stage_image, Outputs};
use crate::integrator::Integrator;
use crate::render::accumulation::Accumulation;
use crate::render::{render_plan, RenderControl, RenderError, RenderResult, SamplePlan};
use crate::scene::{LoadedScene, Origin};
use crate::session::checkpoint::{resume, CheckpointWriter};
use crate::session::identity::RenderIdentity;
use crate::session::saved_render::{FilmFile, FilmKind};
use crate::session::stats::RenderStats;
use crate::settings::RenderSettings;

const CHECKPOINT_FILE: &str = "checkpoint.vckpt";
const PART_FILE: &str = "part.vpart";
const IMAGE_FILE: &str = "image.exr";
const PREVIEW_FILE: &str = "image.png";
const STATS_FILE: &str = "stats.json";

/// Records a failed job in `results.jsonl`.
pub fn failed(job: &Job, message: String, options: &BatchOptions) -> Outcome {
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
) -> Result<Outcome, String> {
    let dir = folder(options, job);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let origin = Origin::Job { file: job_file.to_path_buf(), line: job.line, name: job.name.clone() };
    let settings = loaded.settings.resolve(&job.overrides, &origin)?;
    let plan = plan(job, &settings)?;
    let scene = &loaded.scene;
    let integrator = Integrator::new(scene, settings);
    let identity = RenderIdentity::with_scene_hash(scene, &settings, scene_hash)?;
    let checkpoint = dir.join(CHECKPOINT_FILE);
    let start = match checkpoint.exists() {
        // A checkpoint of another version of the job is started over.
        true => resume(&checkpoint, &identity, &plan).unwrap_or_else(|_| Accumulation::new(plan.start)),
        false => Accumulation::new(plan.start),
    };
    let mut writer = CheckpointWriter::new(&checkpoint, identity.clone(), Some(options.checkpoint_every));
    let control = RenderControl { threads: options.threads, time_budget: None, progress_bar: false };
    let accumulation = match render_plan(scene, &integrator, &control, plan, start, |a| writer.after_pass(a))
    {
        Err(RenderError::Interrupted(saved)) => return stopped(job, &settings, &mut writer, &saved, options),
        other => other.map_err(|e| e.to_string())?,
    };
    let result = RenderResult::new(&accumulation, scene.camera.width(), scene.camera.height());
    let stats = RenderStats::new(scene, &integrator, options.threads, &result);
    let mut outputs = Outputs::new();
    let cannot = |path: PathBuf| move |e: std::io::Error| format!("{}: cannot write: {e}", path.display());
    match job.kind {
        JobKind::Part { .. } => {
            let part = FilmFile { kind: FilmKind::Partial, identity, accumulation };
            let bytes = part.to_bytes().map_err(cannot(dir.join(PART_FILE)))?;
            outputs.write(&dir.join(PART_FILE), &bytes).map_err(cannot(dir.join(PART_FILE)))?;
            hashes.forget(&dir.join(PART_FILE));
        }
        _ => stage_image(&mut outputs, &result.film, &dir.join(IMAGE_FILE), Some(&dir.join(PREVIEW_FILE)))
            .map_err(cannot(dir.join(IMAGE_FILE)))?,
    }
    let json = serde_json::to_string_pretty(&stats).map_err(|e| e.to_string())?;
    outputs.write(&dir.join(STATS_FILE), json.as_bytes()).map_err(cannot(dir.join(STATS_FILE)))?;
    outputs.commit().map_err(cannot(dir.clone()))?;
    writer.remove()?;
    let record = record::record(job, &scene.inputs, hashes)?;
    record::write(&record, &dir).map_err(cannot(dir.join(record::RECORD_FILE)))?;
    let line = ResultLine {
        name: job.name.clone(),
        hash: record.hash,
        status: Status::Rendered,
        settings: serde_json::to_value(settings).unwrap_or_default(),
        seconds: stats.seconds,
        samples_per_second: stats.samples_per_second,
        error: None,
    };
    results_log::append(&options.out_dir, &line)?;
    Ok(Outcome::Done(Status::Rendered, stats.seconds))
}

/// The samples a job takes: all of `spp`, or its part's whole passes of them.
fn plan(job: &Job, settings: &RenderSettings) -> Result<SamplePlan, String> {
    let JobKind::Part { index, of } = job.kind else {
        return Ok(SamplePlan::whole(settings, false));
    };
    let per_pass = settings.samples_per_pass;
    let passes = settings.spp.div_ceil(per_pass) as u64;
    if passes < of as u64 {
        return Err(format!(
            "{} spp in passes of {per_pass} make {passes} passes, too few for {of} parts",
            settings.spp
        ));
    }
    let pass_at = |part: u32| (part as u64 * passes / of as u64) as u32;
    let start = pass_at(index) * per_pass;
    let end = (pass_at(index + 1).saturating_mul(per_pass)).min(settings.spp);
    Ok(SamplePlan { start, end, per_pass })
}

/// A stop request during a job: its checkpoint is saved, and the batch ends.
fn stopped(
    job: &Job,
    settings: &RenderSettings,
    writer: &mut CheckpointWriter,
    saved: &Accumulation,
    options: &BatchOptions,
) -> Result<Outcome, String> {
    let saving = writer.write(saved);
    let line = ResultLine {
        name: job.name.clone(),
        hash: String::new(),
        status: Status::Interrupted,
        settings: serde_json::to_value(settings).unwrap_or_default(),
        seconds: saved.seconds,
        samples_per_second: 0.0,
        error: Some(format!("stopped after samples {}..{}", saved.start, saved.end)),
    };
    results_log::append(&options.out_dir, &line)?;
    saving.map(|()| Outcome::Interrupted)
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
    merge_files(job, &files, options, hashes).unwrap_or_else(|m| failed(job, m, options))
}

fn merge_files(
    job: &Job,
    files: &[PathBuf],
    options: &BatchOptions,
    hashes: &mut FileHashes,
) -> Result<Outcome, String> {
    let started = std::time::Instant::now();
    let parts = files
        .iter()
        .map(|path| FilmFile::read(path).map(|file| crate::session::merge::Part { path: path.clone(), file }))
        .collect::<Result<Vec<_>, String>>()?;
    let merged = crate::session::merge::merge(parts)?;
    let dir = folder(options, job);
    let cannot = |path: PathBuf| move |e: std::io::Error| format!("{}: cannot write: {e}", path.display());
    let mut outputs = Outputs::new();
    stage_image(&mut outputs, &merged.film, &dir.join(IMAGE_FILE), Some(&dir.join(PREVIEW_FILE)))
        .map_err(cannot(dir.join(IMAGE_FILE)))?;
    let stats = serde_json::json!({
        "scene": merged.identity.scene,
        "parts": files.len(),
        "spp": merged.film.samples,
        "width": merged.film.width,
        "height": merged.film.height,
        "render_seconds": merged.accumulation_seconds,
        "settings": merged.identity.settings,
    });
    let json = serde_json::to_string_pretty(&stats).map_err(|e| e.to_string())?;
    outputs.write(&dir.join(STATS_FILE), json.as_bytes()).map_err(cannot(dir.join(STATS_FILE)))?;
    outputs.commit().map_err(cannot(dir.clone()))?;
    let record = record::record(job, files, hashes)?;
    record::write(&record, &dir).map_err(cannot(dir.join(record::RECORD_FILE)))?;
    let seconds = started.elapsed().as_secs_f64();
    let line = ResultLine {
        name: job.name.clone(),
        hash: record.hash,
        status: Status::Merged,
        settings: serde_json::Value::Object(merged.identity.settings),
        seconds,
        samples_per_second: 0.0,
        error: None,
    };
    results_log::append(&options.out_dir, &line)?;
    Ok(Outcome::Done(Status::Merged, seconds))
}
