//! `veach batch`: the jobs of a job file into an output folder, resumably, one shard of them, or
//! an sbatch script that spreads the shards over a Slurm job array.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Context};
use indicatif::ProgressBar;

use veach::batch::{
    read_job_file, run, slurm_script, BatchOptions, JobOutcome, Outcome, Shard, SlurmOptions, Status,
};

#[derive(clap::Args)]
pub struct BatchArgs {
    /// The job file: [defaults], [[job]] and [[grid]] tables
    pub jobs: PathBuf,
    /// The output folder: NAME/ per job, and results.jsonl
    #[arg(short, long)]
    pub output: PathBuf,
    /// Render only shard K of N (K from 0), a fixed share of the jobs
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Render threads, at most 4 per core [default: one per core]
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Save the running job's checkpoint this often, in seconds (and when stopped)
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub checkpoint_every: f64,
    /// Print an sbatch script running the shards as a Slurm job array instead of rendering
    #[arg(long)]
    pub slurm_script: bool,
    /// Array tasks of the script (shards) [default: one per rendering job, at most 64]
    #[arg(long, requires = "slurm_script")]
    pub tasks: Option<u32>,
    /// Time limit per task, as sbatch takes it
    #[arg(long, default_value = "1:00:00", requires = "slurm_script")]
    pub time: String,
    /// CPUs per task (and render threads)
    #[arg(long, default_value_t = 2, requires = "slurm_script")]
    pub cpus_per_task: u32,
    /// SIGTERM this many seconds before the time limit
    #[arg(long, default_value_t = 120, requires = "slurm_script")]
    pub signal_seconds: u32,
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    let (index, count) = text.split_once('/').ok_or("expected K/N, such as 0/4")?;
    let number = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("{s:?} is not a number"));
    let (index, count) = (number(index)?, number(count)?);
    if count == 0 || index >= count {
        return Err(format!("{index}/{count}: K must be below N, and N at least 1 (shards are 0 to N-1)"));
    }
    Ok(Shard { index, count })
}

pub fn batch(args: BatchArgs) -> anyhow::Result<()> {
    let jobs = read_job_file(&args.jobs)?;
    if args.output.exists() && !args.output.is_dir() {
        bail!("{}: is not a folder", args.output.display());
    }
    if args.slurm_script {
        refuse_white_space(&std::path::absolute(&args.output).unwrap_or_else(|_| args.output.clone()))?;
    }
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("{}: cannot create the folder", args.output.display()))?;
    if args.slurm_script {
        let renders = jobs.iter().filter(|j| !matches!(j.kind, veach::batch::JobKind::Merge { .. })).count();
        return print_slurm_script(&args, renders);
    }
    warn_of_torn_lines(&args.output);
    let every = args.checkpoint_every;
    if !(every.is_finite() && every > 0.0 && every < 1e9) {
        bail!("--checkpoint-every must be a positive number of seconds below 1e9, not {every}");
    }
    let options = BatchOptions {
        out_dir: args.output.clone(),
        shard: args.shard.unwrap_or(Shard::WHOLE),
        threads: super::thread_count(args.threads)?,
        checkpoint_every: Duration::from_secs_f64(every),
        cancel: super::interrupt::token(),
    };
    let bar = progress_bar(jobs.len());
    let mut report = |outcome: &JobOutcome, done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        let line = format!("[{done}/{total}] {}: {}", outcome.name, describe(&outcome.status));
        match bar.is_hidden() {
            true => eprintln!("batch: {line}"),
            false => bar.println(line),
        }
    };
    let report = run(&jobs, &args.jobs, &options, &mut report);
    let outcomes = &report.outcomes;
    bar.finish_and_clear();
    let count = |wanted: fn(&Outcome) -> bool| outcomes.iter().filter(|o| wanted(&o.status)).count();
    let failed = count(|s| matches!(s, Outcome::Failed(_)));
    println!(
        "batch: {} jobs: {} rendered, {} merged, {} skipped (done), {} waiting for parts, {} left to another process, {failed} failed; {} scene loads -> {}",
        outcomes.len(),
        count(|s| matches!(s, Outcome::Done(Status::Rendered, _))),
        count(|s| matches!(s, Outcome::Done(Status::Merged, _))),
        count(|s| *s == Outcome::Skipped),
        count(|s| *s == Outcome::Waiting),
        count(|s| *s == Outcome::Busy),
        report.scene_loads,
        args.output.display()
    );
    if super::interrupt::requested() || outcomes.iter().any(|o| o.status == Outcome::Interrupted) {
        bail!("interrupted; the running job's checkpoint is saved, and the same command continues it");
    }
    if failed > 0 {
        bail!(
            "{failed} of {} jobs failed (see {})",
            outcomes.len(),
            args.output.join(veach::batch::RESULTS_FILE).display()
        );
    }
    Ok(())
}

fn describe(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Done(Status::Merged, seconds) => format!("merged in {seconds:.2} s"),
        Outcome::Done(_, seconds) => format!("rendered in {seconds:.2} s"),
        Outcome::Skipped => "done before, skipped".into(),
        Outcome::Waiting => "waits for parts that other shards render".into(),
        Outcome::Failed(message) => format!("failed: {message}"),
        Outcome::Interrupted => "stopped; checkpoint saved".into(),
        Outcome::Busy => "another process is rendering it".into(),
    }
}

fn progress_bar(jobs: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    super::progress_bars::bar("batch [{bar:40}] {pos}/{len} jobs {elapsed}", jobs as u64)
}

fn print_slurm_script(args: &BatchArgs, jobs: usize) -> anyhow::Result<()> {
    if !veach::batch::valid_time(&args.time) {
        bail!("--time {:?}: not a Slurm time limit (minutes, MM:SS, HH:MM:SS or D-HH:MM:SS)", args.time);
    }
    let tasks = args.tasks.unwrap_or(jobs.clamp(1, 64) as u32);
    if !(1..=10_000).contains(&tasks) {
        bail!("--tasks must be between 1 and 10000, not {tasks}");
    }
    if args.cpus_per_task == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    let absolute = |path: &PathBuf| {
        std::fs::canonicalize(path).with_context(|| format!("{}: cannot resolve", path.display()))
    };
    let out_dir = absolute(&args.output)?;
    refuse_white_space(&out_dir)?;
    let veach = std::env::current_exe().context("cannot find this veach's own path")?;
    let options = SlurmOptions {
        tasks,
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        signal_seconds: args.signal_seconds,
    };
    print!("{}", slurm_script(&veach, &absolute(&args.jobs)?, &out_dir, &options));
    Ok(())
}

/// Checked before the folder is made too, so that a refused folder is not left behind.
fn refuse_white_space(out_dir: &std::path::Path) -> anyhow::Result<()> {
    if out_dir.to_string_lossy().chars().any(char::is_whitespace) {
        bail!("{}: sbatch cannot take an output folder with white space in its path", out_dir.display());
    }
    Ok(())
}

/// A log line cut short by a killed writer is kept (appends start on a line of their own); the
/// user hears of it once per run, for whatever reads the log.
fn warn_of_torn_lines(out_dir: &std::path::Path) {
    match veach::batch::read_results_log(out_dir) {
        Ok(log) if !log.torn_lines.is_empty() => {
            let numbers: Vec<String> = log.torn_lines.iter().map(usize::to_string).collect();
            let lines = if numbers.len() == 1 { "line" } else { "lines" };
            eprintln!(
                "batch: {}: {lines} {} cut short by a killed writer; the other lines are whole records",
                out_dir.join(veach::batch::RESULTS_FILE).display(),
                numbers.join(", ")
            )
        }
        _ => {}
    }
}
