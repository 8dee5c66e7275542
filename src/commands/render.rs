//! `veach render`: one scene to OUT.exr, OUT.png and optional stats.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};

use veach::integrator::Integrator;
use veach::output::{is_special_file, Outputs};
use veach::render::{render as render_scene, RenderControl};
use veach::scene::Origin;
use veach::scene::Scene;
use veach::settings::RenderSection;
use veach::stats::RenderStats;

#[derive(clap::Args)]
pub struct RenderArgs {
    pub scene: PathBuf,
    /// Output: NAME.exr (the PNG preview goes beside it as NAME.png) or NAME.png (the EXR
    /// beside it); an existing device or FIFO gets the EXR alone, written in place [default:
    /// the scene path with .exr]
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub settings: RenderSection,
    /// Render threads, at most 4 per core [default: one per core]
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Render passes of --spp samples while another fits in this many seconds.
    #[arg(long, allow_negative_numbers = true)]
    pub time_budget: Option<f64>,
    /// Write a JSON record of the render here.
    #[arg(long)]
    pub stats: Option<PathBuf>,
}

/// The files a render writes.
struct OutputPaths {
    exr: PathBuf,
    png: Option<PathBuf>,
    stats: Option<PathBuf>,
}

impl OutputPaths {
    fn new(args: &RenderArgs) -> anyhow::Result<Self> {
        let output = args.output.clone().unwrap_or_else(|| args.scene.with_extension("exr"));
        veach::output::check_writable(&output).map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
        let extension = output.extension().map(|e| e.to_string_lossy().to_lowercase());
        let (exr, png) = match extension.as_deref() {
            _ if is_special_file(&output) => (output, None),
            Some("exr") => (output.clone(), Some(output.with_extension("png"))),
            Some("png") => (output.with_extension("exr"), Some(output)),
            _ => bail!("{}: the output must be named .exr or .png", output.display()),
        };
        let paths = OutputPaths { exr, png, stats: args.stats.clone() };
        for path in paths.all() {
            veach::output::check_writable(path).map_err(|m| anyhow::anyhow!("{}: {m}", path.display()))?;
        }
        let all: Vec<&Path> = paths.all().collect();
        for (i, a) in all.iter().enumerate() {
            if all[i + 1..].iter().any(|b| veach::output::same_file(a, b)) {
                bail!("{}: named for two outputs", a.display());
            }
        }
        Ok(paths)
    }

    fn all(&self) -> impl Iterator<Item = &Path> {
        std::iter::once(self.exr.as_path()).chain(self.png.as_deref()).chain(self.stats.as_deref())
    }

    /// Outputs must not overwrite what the scene was made from.
    fn check_against_inputs(&self, inputs: &[PathBuf]) -> anyhow::Result<()> {
        for output in self.all().filter(|o| !is_special_file(o)) {
            if let Some(input) = inputs.iter().find(|input| veach::output::same_file(output, input)) {
                bail!("{}: is an input of the scene, not an output", input.display());
            }
        }
        Ok(())
    }
}

pub fn render(args: RenderArgs) -> anyhow::Result<()> {
    use std::io::IsTerminal;
    let paths = OutputPaths::new(&args)?;
    paths.check_against_inputs(std::slice::from_ref(&args.scene))?;
    let budget = match args.time_budget {
        Some(seconds) if !(seconds.is_finite() && seconds > 0.0 && seconds < 1e9) => {
            bail!("--time-budget must be a positive number of seconds below 1e9, not {seconds}")
        }
        other => other.map(std::time::Duration::from_secs_f64),
    };
    let threads = super::thread_count(args.threads)?;
    let loaded = Scene::load_with_bvh(&args.scene, args.settings.bvh)?;
    let scene = &loaded.scene;
    paths.check_against_inputs(&scene.inputs)?;
    let settings =
        loaded.settings.resolve(&args.settings, &Origin::CommandLine).map_err(anyhow::Error::msg)?;
    let integrator = Integrator::new(scene, settings);
    let control =
        RenderControl { threads, time_budget: budget, progress_bar: std::io::stderr().is_terminal() };
    let result = render_scene(scene, &integrator, &control)?;
    let pixels = result.film.means();
    let (width, height) = (result.film.width, result.film.height);
    let stats = RenderStats::new(scene, &integrator, threads, &result);
    let mut outputs = Outputs::new();
    let write_error = |path: &Path| format!("{}: cannot write", path.display());
    let exr = veach::output::exr_bytes(width, height, &pixels)?;
    outputs.write(&paths.exr, &exr).with_context(|| write_error(&paths.exr))?;
    if let Some(png) = &paths.png {
        let bytes = veach::output::png_bytes(width, height, &pixels)?;
        outputs.write(png, &bytes).with_context(|| write_error(png))?;
    }
    if let Some(path) = &paths.stats {
        let json = serde_json::to_string_pretty(&stats)?;
        outputs.write(path, json.as_bytes()).with_context(|| write_error(path))?;
    }
    outputs.commit().context("cannot move the outputs into place")?;
    println!("{}", stats.summary(&paths.exr));
    Ok(())
}
