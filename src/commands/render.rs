//! `veach render`: one scene to OUT.exr, OUT.png and optional stats.

use std::path::PathBuf;

use anyhow::Context;

use veach::integrator::{HeuristicName, Method};
use veach::light::{LightSelection, TriangleSampling};
use veach::render::{render as render_scene, RenderControl};
use veach::scene::file::RenderSection;
use veach::scene::Scene;
use veach::stats::RenderStats;

#[derive(clap::Args)]
pub struct RenderArgs {
    pub scene: PathBuf,
    /// Output EXR; the PNG preview goes beside it (default: the scene path with .exr).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Pixel samples (per pass, with --time-budget).
    #[arg(long)]
    pub spp: Option<u32>,
    #[arg(long, value_enum)]
    pub method: Option<Method>,
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicName>,
    /// Exponent β of the power heuristic.
    #[arg(long)]
    pub power: Option<f32>,
    /// α of the cutoff heuristic.
    #[arg(long)]
    pub cutoff: Option<f32>,
    /// Light samples per pixel sample (n_l).
    #[arg(long)]
    pub light_samples: Option<u32>,
    /// BSDF samples per pixel sample (n_b).
    #[arg(long)]
    pub bsdf_samples: Option<u32>,
    #[arg(long, value_enum)]
    pub triangle_sampling: Option<TriangleSampling>,
    #[arg(long, value_enum)]
    pub light_selection: Option<LightSelection>,
    /// MIS compensation of environment sampling (only applies while BSDF sampling is used).
    #[arg(long)]
    pub compensation: Option<bool>,
    /// Render threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    #[arg(long)]
    pub seed: Option<u64>,
    /// Render passes of --spp samples while another fits in this many seconds.
    #[arg(long)]
    pub time_budget: Option<f64>,
    /// Write a JSON record of the render here.
    #[arg(long)]
    pub stats: Option<PathBuf>,
}

pub fn render(args: RenderArgs) -> anyhow::Result<()> {
    use std::io::IsTerminal;
    let overrides = RenderSection {
        spp: args.spp,
        light_samples: args.light_samples,
        bsdf_samples: args.bsdf_samples,
        method: args.method,
        heuristic: args.heuristic,
        power: args.power,
        cutoff: args.cutoff,
        seed: args.seed,
        triangle_sampling: args.triangle_sampling,
        light_selection: args.light_selection,
        compensation: args.compensation,
    };
    let scene = Scene::load(&args.scene, &overrides)?;
    let settings = &scene.settings;
    let budget = match args.time_budget {
        Some(seconds) if !(seconds.is_finite() && seconds > 0.0) => {
            anyhow::bail!("--time-budget must be a positive number of seconds, not {seconds}")
        }
        other => other.map(std::time::Duration::from_secs_f64),
    };
    let threads = args.threads.unwrap_or(0);
    let control =
        RenderControl { threads, time_budget: budget, progress_bar: std::io::stderr().is_terminal() };
    let result = render_scene(&scene, settings, &control)?;
    let output = args.output.unwrap_or_else(|| args.scene.with_extension("exr"));
    let pixels = result.film.means();
    let (width, height) = (result.film.width, result.film.height);
    let write_error = |path: &std::path::Path| format!("{}: cannot write", path.display());
    veach::output::write_exr(&output, width, height, &pixels).with_context(|| write_error(&output))?;
    let preview = output.with_extension("png");
    veach::output::write_png(&preview, width, height, &pixels).with_context(|| write_error(&preview))?;
    let used_threads = if threads == 0 { rayon::current_num_threads() } else { threads };
    let stats = RenderStats::new(&scene, settings, used_threads, &result);
    if let Some(path) = &args.stats {
        let json = serde_json::to_string_pretty(&stats)?;
        veach::output::write_atomically(path, |out| std::io::Write::write_all(out, json.as_bytes()))
            .with_context(|| write_error(path))?;
    }
    println!("{}", stats.summary(&output));
    Ok(())
}
