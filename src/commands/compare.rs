//! `veach compare`: configurations on a ladder of budgets, measured against a reference.

use std::path::PathBuf;

use anyhow::Context;

#[derive(clap::Args)]
pub struct CompareArgs {
    pub scene: PathBuf,
    /// Report folder (made if missing); the reference is cached here too.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Configurations: METHOD[:HEURISTIC][:NL+NB][@TRIANGLE_SAMPLING], comma-separated.
    #[arg(long, default_value = veach::compare::configuration::DEFAULT_CONFIGURATIONS)]
    pub methods: String,
    /// Equal-time ladder: runs of 1/8, 1/4, 1/2 and all of this many seconds.
    #[arg(long, conflicts_with = "spp")]
    pub time: Option<f64>,
    /// Equal-sample ladder instead, e.g. 1,4,16,64.
    #[arg(long, value_delimiter = ',')]
    pub spp: Option<Vec<u32>>,
    /// Independent runs (seeds) per configuration and budget.
    #[arg(long, default_value_t = 3)]
    pub runs: usize,
    /// Measure against this EXR instead of rendering a reference.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Samples per pixel of the rendered reference (mis:power).
    #[arg(long, default_value_t = 4096)]
    pub reference_spp: u32,
    /// Render threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
}

pub fn compare(args: CompareArgs) -> anyhow::Result<()> {
    use veach::compare::{self, Budget, CompareOptions, Configuration, ReferenceSource};
    let configurations = Configuration::parse_list(&args.methods).map_err(anyhow::Error::msg)?;
    let budgets = match (args.time, &args.spp) {
        (_, Some(list)) if list.is_empty() || list.contains(&0) => {
            anyhow::bail!("--spp needs counts of at least 1")
        }
        (_, Some(list)) => list.iter().map(|&spp| Budget::Spp(spp)).collect(),
        (Some(seconds), None) if !(seconds.is_finite() && seconds > 0.0) => {
            anyhow::bail!("--time must be a positive number of seconds, not {seconds}")
        }
        (seconds, None) => compare::time_ladder(seconds.unwrap_or(10.0)),
    };
    let reference = match args.reference {
        Some(path) => ReferenceSource::Given(path),
        None => ReferenceSource::Render { spp: args.reference_spp.max(1) },
    };
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("{}: cannot create", args.output.display()))?;
    let options = CompareOptions {
        configurations,
        budgets,
        runs: args.runs.max(1),
        threads: args.threads.unwrap_or(0),
        reference,
    };
    let comparison = compare::compare(&args.scene, &options, &args.output)?;
    let slugs: Vec<String> = options.configurations.iter().map(Configuration::slug).collect();
    compare::report::write_report(&comparison, &args.output, &slugs)?;
    for result in &comparison.results {
        if let Some(last) = result.budgets.last() {
            println!(
                "{:<24} relMSE {:.3e} [{:.2e} – {:.2e}]  {:.2} s  {:.0} spp  efficiency {:.3e}",
                result.label,
                last.relmse.mean,
                last.relmse.min,
                last.relmse.max,
                last.seconds.mean,
                last.spp.mean,
                last.efficiency.mean
            );
        }
    }
    println!("report: {}", args.output.join("index.html").display());
    Ok(())
}
