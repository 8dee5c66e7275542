//! `veach batch`: the jobs of a job file, each scene loaded once for all the jobs that render it;
//! jobs already done are skipped, a failed job does not stop the others, and `--shard K/N`
//! takes one of N disjoint shares of the jobs.

mod job_file;
mod job_run;
mod record;
mod results_log;
mod slurm;

use std::path::{Path, PathBuf};

pub use job_file::{read_job_file, Job, JobFileError, JobKind, MAX_PARTS};
pub use record::{FileHashes, JobRecord, RECORD_FILE};
pub use results_log::{ResultLine, Status, RESULTS_FILE};
pub use slurm::{slurm_script, valid_time, SlurmOptions};

use crate::scene::Scene;
use crate::settings::Bvh;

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
}

/// Runs this shard's jobs, then every merge whose parts are all done.
pub fn run(
    jobs: &[Job],
    job_file: &Path,
    options: &BatchOptions,
    report: &mut dyn FnMut(&JobOutcome, usize, usize),
) -> Vec<JobOutcome> {
    let renders: Vec<&Job> = jobs.iter().filter(|j| !matches!(j.kind, JobKind::Merge { .. })).collect();
    let mine: Vec<&Job> =
        renders.iter().enumerate().filter(|(i, _)| options.shard.takes(*i)).map(|(_, j)| *j).collect();
    let merges: Vec<&Job> = jobs.iter().filter(|j| matches!(j.kind, JobKind::Merge { .. })).collect();
    let total = mine.len() + merges.len();
    let mut hashes = FileHashes::default();
    let mut outcomes = Vec::new();
    let mut finish = |outcome: JobOutcome, outcomes: &mut Vec<JobOutcome>| {
        report(&outcome, outcomes.len() + 1, total);
        outcomes.push(outcome);
    };
    let (done, to_render): (Vec<&Job>, Vec<&Job>) =
        mine.iter().partition(|j| record::done(j, &folder(options, j), &mut hashes).is_some());
    done.iter()
        .for_each(|j| finish(JobOutcome { name: j.name.clone(), status: Outcome::Skipped }, &mut outcomes));
    for group in by_scene(&to_render) {
        if crate::interrupt::requested() {
            break;
        }
        let loaded = Scene::load_with_bvh(&group.scene, group.bvh);
        let scene_hash = loaded
            .as_ref()
            .map_err(|e| e.to_string())
            .and_then(|l| crate::render_identity::scene_hash(&l.scene.inputs));
        for job in group.jobs {
            if crate::interrupt::requested() {
                break;
            }
            let rendered = match (&loaded, &scene_hash) {
                (Ok(loaded), Ok(hash)) => {
                    job_run::render_job(job, loaded, *hash, job_file, options, &mut hashes)
                }
                (Err(e), _) => Err(e.to_string()),
                (_, Err(e)) => Err(e.clone()),
            };
            let status = rendered.unwrap_or_else(|message| job_run::failed(job, message, options));
            let interrupted = status == Outcome::Interrupted;
            finish(JobOutcome { name: job.name.clone(), status }, &mut outcomes);
            if interrupted {
                return outcomes;
            }
        }
    }
    for job in merges {
        if crate::interrupt::requested() {
            break;
        }
        let status = match record::done(job, &folder(options, job), &mut hashes) {
            Some(_) => Outcome::Skipped,
            None => job_run::merge_job(job, jobs, options, &mut hashes),
        };
        finish(JobOutcome { name: job.name.clone(), status }, &mut outcomes);
    }
    outcomes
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
