//! `veach compare`: configurations on a ladder of budgets, measured against a reference.

use std::path::PathBuf;

use anyhow::Context;

use veach::MAX_SPP;

#[derive(clap::Args)]
pub struct CompareArgs {
    pub scene: PathBuf,
    /// Report folder (made if missing); the reference is cached here too.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Configurations: METHOD[:HEURISTIC][:NL+NB][@TRIANGLE_SAMPLING][#LIGHT_SELECTION], comma-separated.
    #[arg(long, default_value = veach::compare::DEFAULT_CONFIGURATIONS)]
    pub methods: String,
    /// Equal-time ladder: runs of 1/8, 1/4, 1/2 and all of this many seconds.
    #[arg(long, conflicts_with = "spp", allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Equal-sample ladder instead, e.g. 1,4,16,64.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub spp: Option<Vec<u32>>,
    /// Independent runs (seeds) per configuration and budget, 1 to 1000.
    #[arg(long, default_value_t = 3, allow_negative_numbers = true)]
    pub runs: usize,
    /// Measure against this EXR instead of rendering a reference.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Samples per pixel of the rendered reference (mis:power).
    #[arg(long, default_value_t = 4096, allow_negative_numbers = true)]
    pub reference_spp: u32,
    /// Render threads, at most 4 per core (default: one per core).
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
}

pub fn compare(args: CompareArgs) -> anyhow::Result<()> {
    use veach::compare::{self, Budget, CompareOptions, Configuration, ReferenceSource};
    let configurations = Configuration::parse_list(&args.methods).map_err(anyhow::Error::msg)?;
    let budgets = match (args.time, &args.spp) {
        (_, Some(list)) if list.is_empty() || list.iter().any(|&n| !(1..=MAX_SPP).contains(&n)) => {
            anyhow::bail!("--spp needs counts between 1 and {MAX_SPP}")
        }
        (_, Some(list)) => list.iter().map(|&spp| Budget::Spp(spp)).collect(),
        (Some(seconds), None) if !(seconds.is_finite() && seconds > 0.0 && seconds < 1e9) => {
            anyhow::bail!("--time must be a positive number of seconds below 1e9, not {seconds}")
        }
        (seconds, None) => compare::time_ladder(seconds.unwrap_or(10.0)),
    };
    if !(1..=1000).contains(&args.runs) {
        anyhow::bail!("--runs must be between 1 and 1000, not {}", args.runs);
    }
    let reference = match args.reference {
        Some(path) => ReferenceSource::Given(path),
        None if !(1..=MAX_SPP).contains(&args.reference_spp) => {
            anyhow::bail!("--reference-spp must be between 1 and {MAX_SPP}, not {}", args.reference_spp)
        }
        None => ReferenceSource::Render { spp: args.reference_spp },
    };
    let threads = super::thread_count(args.threads)?;
    let cancel = super::interrupt::token();
    let options = CompareOptions { configurations, budgets, runs: args.runs, threads, reference, cancel };
    let created = !args.output.exists();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("{}: cannot create", args.output.display()))?;
    let result = run(&args.scene, &options, &args.output);
    if result.is_err() && created {
        // A failed comparison leaves nothing behind in a folder it made.
        let _ = std::fs::remove_dir_all(&args.output);
    }
    result
}

fn run(
    scene: &std::path::Path,
    options: &veach::compare::CompareOptions,
    output: &std::path::Path,
) -> anyhow::Result<()> {
    use veach::compare::{self, Configuration};
    let import = veach::ImportOptions::default();
    let (loaded, _) = veach::load_scene_file(scene, &Default::default(), &import)?;
    veach::check_folder_holds_no_inputs(output, &loaded.scene.inputs, "the scene").map_err(|error| {
        anyhow::anyhow!("{error}: the report folder {} is written over", output.display())
    })?;
    let comparison = compare::compare(&loaded, options, output)?;
    let slugs: Vec<String> = options.configurations.iter().map(Configuration::slug).collect();
    compare::write_report(&comparison, output, &slugs)?;
    for result in &comparison.results {
        if let Some(last) = result.budgets.last() {
            let slope = result.error_slope.map_or(String::new(), |s| format!("  slope {s:.2}"));
            println!(
                "{:<24} relMSE {:.3e} [{:.2e} – {:.2e}]  {:.2} s  {:.0} spp  efficiency {:.3e}{slope}",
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
    println!("report: {}", output.join("index.html").display());
    Ok(())
}
