//! `veach batch`: the jobs of a job file, each scene loaded once for all the jobs that render it;
//! jobs already done are skipped, a failed job does not stop the others, and `--shard K/N`
//! takes one of N disjoint shares of the jobs.

mod job_error;
mod job_file;
mod job_lock;
mod job_run;
mod record;
mod results_log;
mod slurm;

use std::path::{Path, PathBuf};

pub use job_error::JobError;
pub use job_file::{read_job_file, Job, JobFileError, JobKind, MAX_PARTS};
pub use record::{FileHashes, JobRecord, RECORD_FILE};
pub use results_log::{parse as parse_results_log, read as read_results_log};
pub use results_log::{ResultLine, ResultsLog, Status, RESULTS_FILE};
pub use slurm::{slurm_script, valid_time, SlurmOptions};

use crate::process::cancel::Cancel;
use crate::session::identity::scene_hash;
use crate::tracer::Bvh;

/// Share `index` of `count` (0-based, as Slurm numbers array tasks): the jobs whose position
/// among the rendering jobs of the file, modulo `count`, is `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// The rendering jobs (frames and parts) of this shard; merges are any shard's.
    pub fn takes(&self, position: usize) -> bool {
        position % self.count as usize == self.index as usize
    }
}

pub struct BatchOptions {
    pub out_dir: PathBuf,
    pub shard: Shard,
    pub threads: usize,
    /// How often a job's checkpoint is saved (and always when the batch is stopped).
    pub checkpoint_every: std::time::Duration,
    /// Asked to stop: the running job saves its checkpoint and the batch ends.
    pub cancel: Cancel,
}

/// What became of one job.
#[derive(Debug, Clone)]
pub struct JobOutcome {
    pub name: String,
    pub status: Outcome,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Done(Status, f64),
    Skipped,
    /// A merge whose parts are not all rendered yet (other shards may render them).
    Waiting,
    Failed(String),
    Interrupted,
    /// Being rendered by another process sharing the folder at the same time.
    Busy,
}

/// What a batch did: each job's outcome, and how many scene files it loaded (each scene is
/// loaded once for all the jobs that render it with one BVH setting).
#[derive(Debug, Clone, Default)]
pub struct BatchReport {
    pub outcomes: Vec<JobOutcome>,
    pub scene_loads: usize,
}

/// Runs this shard's jobs, then every merge whose parts are all done.
pub fn run(
    jobs: &[Job],
    job_file: &Path,
    options: &BatchOptions,
    report: &mut dyn FnMut(&JobOutcome, usize, usize),
) -> BatchReport {
    let (renders, merges): (Vec<&Job>, Vec<&Job>) =
        jobs.iter().partition(|j| !matches!(j.kind, JobKind::Merge { .. }));
    let mine: Vec<&Job> =
        renders.iter().enumerate().filter(|(i, _)| options.shard.takes(*i)).map(|(_, j)| *j).collect();
    let mut progress =
        Progress { outcomes: Vec::new(), total: mine.len() + merges.len(), scene_loads: 0, report };
    let mut hashes = FileHashes::default();
    let (done, to_render): (Vec<&Job>, Vec<&Job>) =
        mine.iter().partition(|j| record::done(j, &folder(options, j), &mut hashes).is_some());
    done.iter().for_each(|j| progress.finish(j, Outcome::Skipped));
    for group in by_scene(&to_render) {
        if !render_group(&group, job_file, options, &mut hashes, &mut progress) {
            return progress.finished();
        }
    }
    for job in merges.iter().take_while(|_| !options.cancel.is_cancelled()) {
        // A merge waits for another process merging the same frame, then finds it done.
        let status =
            locked(job, options, &mut hashes, true, |hashes| job_run::merge_job(job, jobs, options, hashes));
        progress.finish(job, status);
    }
    progress.finished()
}

/// The outcomes so far, each reported as it comes.
struct Progress<'a> {
    outcomes: Vec<JobOutcome>,
    total: usize,
    scene_loads: usize,
    report: &'a mut dyn FnMut(&JobOutcome, usize, usize),
}

impl Progress<'_> {
    fn finish(&mut self, job: &Job, status: Outcome) {
        let outcome = JobOutcome { name: job.name.clone(), status };
        (self.report)(&outcome, self.outcomes.len() + 1, self.total);
        self.outcomes.push(outcome);
    }

    fn finished(self) -> BatchReport {
        BatchReport { outcomes: self.outcomes, scene_loads: self.scene_loads }
    }
}

/// Loads a scene once and renders its jobs; false once the batch is asked to stop.
fn render_group(
    group: &SceneGroup,
    job_file: &Path,
    options: &BatchOptions,
    hashes: &mut FileHashes,
    progress: &mut Progress,
) -> bool {
    if options.cancel.is_cancelled() {
        return false;
    }
    // One failure for every job of the group: the scene, or the hash of its files.
    progress.scene_loads += 1;
    let import = crate::scene::mitsuba::ImportOptions::default();
    let prepared = match crate::scene::mitsuba::load_scene_file(
        &group.scene,
        &crate::scene::LoadOptions { bvh: group.bvh, ..Default::default() },
        &import,
    ) {
        Ok((loaded, _)) => {
            scene_hash(&loaded.scene.inputs).map(|hash| (loaded, hash)).map_err(|e| e.to_string())
        }
        Err(error) => Err(error.to_string()),
    };
    for job in &group.jobs {
        if options.cancel.is_cancelled() {
            return false;
        }
        let status = locked(job, options, hashes, false, |hashes| {
            let rendered = match &prepared {
                Ok((loaded, hash)) => job_run::render_job(job, loaded, *hash, job_file, options, hashes),
                Err(message) => Err(JobError::SceneUnavailable(message.clone())),
            };
            rendered.unwrap_or_else(|error| job_run::failed(job, error, options))
        });
        let stopped = status == Outcome::Interrupted;
        progress.finish(job, status);
        if stopped {
            return false;
        }
    }
    true
}

/// Does `job` holding its folder's lock, unless it is done by then; if another process holds
/// the lock, waits for it or (`wait` false) leaves the job to that process.
fn locked(
    job: &Job,
    options: &BatchOptions,
    hashes: &mut FileHashes,
    wait: bool,
    work: impl FnOnce(&mut FileHashes) -> Outcome,
) -> Outcome {
    let dir = folder(options, job);
    let lock = match wait {
        true => job_lock::JobLock::acquire(&dir).map(Some),
        false => job_lock::JobLock::try_acquire(&dir),
    };
    match lock {
        Err(error) => job_run::failed(job, error, options),
        Ok(None) => Outcome::Busy,
        Ok(Some(held)) => {
            held.remove_stale_temporaries(&dir);
            match record::done(job, &dir, hashes) {
                Some(_) => Outcome::Skipped,
                None => work(hashes),
            }
        }
    }
}

/// `OUT_DIR/NAME`.
fn folder(options: &BatchOptions, job: &Job) -> PathBuf {
    options.out_dir.join(&job.name)
}

/// Jobs that render one scene, loaded once for all of them.
struct SceneGroup<'a> {
    scene: PathBuf,
    /// A load-time setting: jobs that build the BVH otherwise load the scene again.
    bvh: Option<Bvh>,
    jobs: Vec<&'a Job>,
}

/// The jobs grouped by the scene they load, in first-use order.
fn by_scene<'a>(jobs: &[&'a Job]) -> Vec<SceneGroup<'a>> {
    let mut groups: Vec<SceneGroup<'a>> = Vec::new();
    for job in jobs {
        match groups.iter_mut().find(|g| g.scene == job.scene && g.bvh == job.overrides.bvh) {
            Some(group) => group.jobs.push(job),
            None => {
                groups.push(SceneGroup { scene: job.scene.clone(), bvh: job.overrides.bvh, jobs: vec![job] })
            }
        }
    }
    groups
}
