//! Batches that share one output folder at once (shards of a Slurm array, or the same shard
//! started twice), and batches killed at random moments and run again: every job is rendered
//! or merged once, no temporary is left, and the images are those of one uninterrupted batch.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::batch_files::{results, small_scene};
use crate::support::common::{scratch, stderr};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Six frames of `spp` samples and two frames of 3 and 4 times as many split into 3 and 4
/// parts, in passes of 4 samples (checkpoints fall between them).
fn job_file(dir: &Path, width: u32, height: u32, spp: u32) -> PathBuf {
    let mis = small_scene("veach-mis", dir, width, height);
    let env = small_scene("env-spheres", dir, width, height);
    let text = format!(
        "[defaults]\nspp = {spp}\nsamples_per_pass = 4\n\n\
         [[grid]]\nscenes = {{ mis = \"{mis}\", env = \"{env}\" }}\nrender = {{ seed = [0, 1, 2] }}\n\n\
         [[job]]\nname = \"split-mis\"\nscene = \"{mis}\"\nrender = {{ spp = {three} }}\nparts = 3\n\n\
         [[job]]\nname = \"split-env\"\nscene = \"{env}\"\nrender = {{ spp = {four} }}\nparts = 4\n",
        mis = path(&mis),
        env = path(&env),
        three = 3 * spp,
        four = 4 * spp
    );
    let jobs = dir.join("jobs.toml");
    std::fs::write(&jobs, text).unwrap();
    jobs
}

const FRAMES: [&str; 8] = ["env-0", "env-1", "env-2", "mis-0", "mis-1", "mis-2", "split-mis", "split-env"];

fn spawn_batch(jobs: &Path, out: &Path, extra: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_veach"))
        .args([&["batch", path(jobs), "-o", path(out), "--threads", "1"], extra].concat())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn run_at_once(jobs: &Path, out: &Path, shards: &[&str]) {
    let children: Vec<Child> = shards
        .iter()
        .map(|shard| match *shard {
            "" => spawn_batch(jobs, out, &[]),
            shard => spawn_batch(jobs, out, &["--shard", shard]),
        })
        .collect();
    for child in children {
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{}", stderr(&output));
    }
}

/// Every file under `dir` whose name starts with a dot: temporaries left behind.
fn hidden_files(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            found.extend(hidden_files(&path));
        } else if entry.file_name().to_string_lossy().starts_with('.') {
            found.push(path);
        }
    }
    found
}

/// How many times the log says each job was rendered or merged.
fn done_counts(out: &Path) -> BTreeMap<String, usize> {
    let mut counts = BTreeMap::new();
    for line in results(out).iter().filter(|l| l["status"] == "rendered" || l["status"] == "merged") {
        *counts.entry(line["name"].as_str().unwrap().to_string()).or_insert(0) += 1;
    }
    counts
}

fn images(out: &Path) -> Vec<Vec<u8>> {
    FRAMES.iter().map(|name| std::fs::read(out.join(name).join("image.exr")).unwrap()).collect()
}

fn uninterrupted(dir: &Path, jobs: &Path) -> PathBuf {
    let whole = dir.join("whole");
    run_at_once(jobs, &whole, &[""]);
    whole
}

#[test]
fn shards_at_once_in_one_folder_do_every_job_once() {
    let dir = scratch("shards-at-once");
    let jobs = job_file(&dir, 20, 14, 16);
    let whole = uninterrupted(&dir, &jobs);
    let expected = done_counts(&whole);
    assert_eq!(expected.len(), 6 + 2 + 3 + 4, "frames, merges and parts");
    for round in 0..3 {
        for shards in [&["0/2", "1/2"][..], &["0/4", "1/4", "2/4", "3/4"], &["", ""]] {
            let out = dir.join(format!("out-{round}-{}", shards.len()));
            run_at_once(&jobs, &out, shards);
            assert_eq!(done_counts(&out), expected, "each job once ({shards:?}, round {round})");
            assert_eq!(hidden_files(&out), Vec::<PathBuf>::new(), "no temporary is left");
            assert!(images(&out) == images(&whole), "the images of one batch ({shards:?})");
        }
    }
}

/// A small deterministic generator for the kill times.
fn next_fraction(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// The log's done records, each once: a job killed between its log line and its record is
/// rendered again, to the same hash. A merge's hash covers its parts' bytes, render times
/// included, so merges are compared by name.
fn done_records(out: &Path) -> BTreeSet<String> {
    let record = |l: &serde_json::Value| match l["status"].as_str() {
        Some("merged") => format!("{} merged", l["name"]),
        _ => format!("{} rendered {}", l["name"], l["hash"]),
    };
    results(out).iter().filter(|l| l["status"] == "rendered" || l["status"] == "merged").map(record).collect()
}

#[test]
fn a_batch_killed_at_random_moments_and_run_again_ends_as_one_uninterrupted_run() {
    let dir = scratch("killed-batch");
    // Long enough (about a second on one thread) for kills in the middle of jobs and merges.
    let jobs = job_file(&dir, 40, 30, 64);
    let started = Instant::now();
    let whole = uninterrupted(&dir, &jobs);
    let full = started.elapsed();
    let out = dir.join("out");
    let mut state = 7;
    let mut runs_that_finished_jobs = 0;
    for _ in 0..24 {
        let before = results(&out).len();
        let mut child = spawn_batch(&jobs, &out, &["--checkpoint-every", "0.01"]);
        let moment = full.mul_f64(0.15 * next_fraction(&mut state));
        std::thread::sleep(moment.min(Duration::from_secs(5)));
        let _ = child.kill();
        child.wait().unwrap();
        runs_that_finished_jobs += usize::from(results(&out).len() > before);
    }
    assert!(runs_that_finished_jobs >= 3, "the kills are spread over the batch: {runs_that_finished_jobs}");
    run_at_once(&jobs, &out, &[""]);
    assert!(images(&out) == images(&whole), "the images of an uninterrupted batch");
    assert_eq!(done_records(&out), done_records(&whole), "the log's done jobs, with their hashes");
    assert_eq!(hidden_files(&out), Vec::<PathBuf>::new(), "no temporary is left");
}
