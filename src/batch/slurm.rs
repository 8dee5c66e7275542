//! `veach batch --slurm-script`: an sbatch script whose job array runs one shard per task,
//! asking Slurm for SIGTERM ahead of the time limit so that the running job saves its checkpoint.

use std::path::Path;

pub struct SlurmOptions {
    /// Array tasks, one shard each.
    pub tasks: u32,
    /// Slurm's time limit per task, as sbatch takes it: `90`, `1:30:00`, `2-00:00:00`.
    pub time: String,
    pub cpus_per_task: u32,
    /// How long before the time limit SIGTERM comes.
    pub signal_seconds: u32,
}

/// `text` in single quotes for a POSIX shell.
fn quoted(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// Whether sbatch would read `time` as a time limit (digits with `:` and `-` between them).
pub fn valid_time(time: &str) -> bool {
    !time.is_empty()
        && time.chars().all(|c| c.is_ascii_digit() || c == ':' || c == '-')
        && time.split([':', '-']).all(|field| !field.is_empty())
}

/// The script; `veach`, `job_file` and `out_dir` should be absolute, as tasks may start elsewhere,
/// and `out_dir` without white space (sbatch reads `#SBATCH` lines unquoted).
pub fn slurm_script(veach: &Path, job_file: &Path, out_dir: &Path, options: &SlurmOptions) -> String {
    let out = out_dir.display().to_string();
    let log = format!("{out}/slurm-%A_%a.log");
    let command = [
        format!(
            "exec {} batch {}",
            quoted(&veach.display().to_string()),
            quoted(&job_file.display().to_string())
        ),
        format!("-o {}", quoted(&out)),
        format!("--shard \"$SLURM_ARRAY_TASK_ID/{}\"", options.tasks),
        format!("--threads {}", options.cpus_per_task),
    ]
    .join(" ");
    format!(
        "#!/bin/sh\n\
         # {tasks} array tasks, each rendering shard $SLURM_ARRAY_TASK_ID of {tasks} of the job file.\n\
         # Submit with sbatch; submitting again renders only what is missing.\n\
         #SBATCH --job-name=veach-batch\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --time={time}\n\
         # SIGTERM to veach itself (exec) {signal} s before the limit: it saves its checkpoint and stops.\n\
         #SBATCH --signal=B:TERM@{signal}\n\
         #SBATCH --output={log}\n\
         {command}\n",
        tasks = options.tasks,
        last = options.tasks - 1,
        cpus = options.cpus_per_task,
        time = options.time,
        signal = options.signal_seconds,
    )
}
