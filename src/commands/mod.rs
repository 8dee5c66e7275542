//! One file per subcommand: its arguments and what it does.

pub mod batch;
pub mod bench_rays;
pub mod compare;
pub mod convert;
pub mod gen_mesh;
pub mod gen_sky;
pub mod import;
pub mod interrupt;
pub mod merge;
pub mod metrics;
pub mod progress_bars;
pub mod render;

/// `--threads`: at least 1 and at most 4 per core; one per core when not given.
pub fn thread_count(threads: Option<usize>) -> anyhow::Result<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match threads {
        None => Ok(cores),
        Some(n) if (1..=4 * cores).contains(&n) => Ok(n),
        Some(n) => anyhow::bail!("--threads must be between 1 and {} (4 per core) here, not {n}", 4 * cores),
    }
}
