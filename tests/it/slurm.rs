//! `veach batch --slurm-script` on a real Slurm cluster: an array of 4 tasks renders what a local
//! batch renders, bit for bit, and after one task is cancelled midway, submitting again renders
//! only the jobs it left. Ignored by `cargo test`: `scripts/slurm-test run` starts a one-node
//! cluster on this machine and runs them.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::support::batch_files::{images, results, small_scene};
use crate::support::common::{scratch, stderr, veach};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// An 8-job file over one scene, and the script of a 4-task array over it.
fn eight_jobs(dir: &Path, scene: &str, size: u32, render: &str) -> (PathBuf, PathBuf, Vec<String>) {
    let scene = small_scene(scene, dir, size, size);
    let jobs = dir.join("jobs.toml");
    let text = format!(
        "[defaults]\n{render}\n\n[[grid]]\nname = \"job-{{seed}}\"\nscenes = {{ s = \"{}\" }}\nrender = {{ seed = [0, 1, 2, 3, 4, 5, 6, 7] }}\n",
        path(&scene)
    );
    std::fs::write(&jobs, text).unwrap();
    let out = dir.join("out");
    let run = veach(&[
        "batch",
        path(&jobs),
        "-o",
        path(&out),
        "--slurm-script",
        "--tasks",
        "4",
        "--time",
        "5",
        "--cpus-per-task",
        "1",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let script = dir.join("array.sh");
    std::fs::write(&script, &run.stdout).unwrap();
    (jobs, script, (0..8).map(|k| format!("job-{k}")).collect())
}

fn sbatch(args: &[&str]) -> String {
    let run = Command::new("sbatch").args(args).output().expect("sbatch runs (is SLURM_CONF set?)");
    assert!(run.status.success(), "sbatch {args:?}: {}", stderr(&run));
    String::from_utf8_lossy(&run.stdout).trim().to_string()
}

fn local_batch(jobs: &Path, out: &Path) {
    let run = veach(&["batch", path(jobs), "-o", path(out)]);
    assert!(run.status.success(), "{}", stderr(&run));
}

fn rendered(out: &Path) -> Vec<String> {
    results(out)
        .iter()
        .filter(|l| l["status"] == "rendered")
        .map(|l| l["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
#[ignore = "needs a Slurm cluster: scripts/slurm-test run"]
fn an_array_of_four_tasks_renders_what_a_local_batch_renders() {
    let dir = scratch("slurm-array");
    let (jobs, script, names) = eight_jobs(&dir, "veach-mis", 24, "spp = 16");
    sbatch(&["--wait", path(&script)]);
    let out = dir.join("out");
    let mut done = rendered(&out);
    done.sort();
    assert_eq!(done, names, "each job rendered once by the array");
    local_batch(&jobs, &dir.join("local"));
    assert_eq!(
        images(&out, &names),
        images(&dir.join("local"), &names),
        "the array's images are the local batch's"
    );
}

#[test]
#[ignore = "needs a Slurm cluster: scripts/slurm-test run"]
fn a_cancelled_task_is_finished_by_submitting_again_and_nothing_else_reruns() {
    let dir = scratch("slurm-cancel");
    let (jobs, script, names) = eight_jobs(&dir, "cornell-box", 64, "spp = 1024\nsamples_per_pass = 32");
    let out = dir.join("out");
    let array = sbatch(&["--parsable", path(&script)]);
    let array = array.split(';').next().unwrap().to_string();
    // Task 0 renders job-0 then job-4: cancel it once job-0 is done.
    let deadline = Instant::now() + Duration::from_secs(120);
    while !rendered(&out).contains(&"job-0".to_string()) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    let cancel = Command::new("scancel").arg(format!("{array}_0")).status().unwrap();
    assert!(cancel.success());
    while Instant::now() < deadline {
        let queue = Command::new("squeue").args(["-h", "-j", &array]).output().unwrap();
        if queue.stdout.is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let first = rendered(&out);
    assert!(!first.contains(&"job-4".to_string()), "job-4 was cancelled midway: {first:?}");
    assert_eq!(first.len(), 7, "the other tasks rendered their jobs: {first:?}");
    let stopped = results(&out).into_iter().find(|l| l["name"] == "job-4").expect("job-4 has a line");
    assert_eq!(stopped["status"], "interrupted", "SIGTERM from scancel saved job-4's checkpoint");
    assert!(out.join("job-4/checkpoint.vckpt").is_file());

    sbatch(&["--wait", path(&script)]);
    assert_eq!(rendered(&out)[7..], ["job-4".to_string()], "only the missing job reruns");
    local_batch(&jobs, &dir.join("local"));
    assert_eq!(images(&out, &names), images(&dir.join("local"), &names));
}
