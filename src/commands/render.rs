//! `veach render`: one scene to OUT.exr, OUT.png and optional stats; or samples A..B of it to a
//! part of the frame; stopped and resumed through checkpoints.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Context};

use veach::files::outputs::{is_special_file, Outputs};
use veach::integrator::Integrator;
use veach::render::accumulation::Accumulation;
use veach::render::{render_plan, RenderControl, RenderError, RenderResult, SamplePlan};
use veach::scene::{Origin, Scene};
use veach::session::checkpoint::CheckpointWriter;
use veach::session::identity::RenderIdentity;
use veach::session::saved_render::{FilmFile, FilmKind};
use veach::session::stats::RenderStats;
use veach::settings::{RenderSection, RenderSettings};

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
    #[command(flatten)]
    pub resumable: ResumableArgs,
}

/// Checkpoints and parts of a frame.
#[derive(clap::Args, Default)]
pub struct ResumableArgs {
    /// Save the render's sums here after every pass and when stopped by SIGINT or SIGTERM
    /// (removed once the image is written)
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Save checkpoints at most this often, in seconds [default: after every pass]
    #[arg(long, allow_negative_numbers = true)]
    pub checkpoint_every: Option<f64>,
    /// Continue the render saved in this checkpoint (same scene files and settings; --spp may grow)
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// Render only pixel samples A to B-1 of every pixel, A a multiple of --samples-per-pass,
    /// into --partial
    #[arg(long, value_name = "A..B", value_parser = parse_sample_range)]
    pub samples: Option<std::ops::Range<u32>>,
    /// The part of the frame that --samples renders, for veach merge (no EXR or PNG is written)
    #[arg(long, value_name = "PART.vpart")]
    pub partial: Option<PathBuf>,
}

fn parse_sample_range(text: &str) -> Result<std::ops::Range<u32>, String> {
    let (start, end) = text.split_once("..").ok_or("expected A..B, such as 0..64")?;
    let number = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("{s:?} is not a sample index"));
    let (start, end) = (number(start)?, number(end)?);
    if start >= end {
        return Err(format!("{start}..{end} is empty: B must be greater than A"));
    }
    Ok(start..end)
}

/// The files a render writes.
struct OutputPaths {
    exr: Option<PathBuf>,
    png: Option<PathBuf>,
    partial: Option<PathBuf>,
    stats: Option<PathBuf>,
    checkpoint: Option<PathBuf>,
}

impl OutputPaths {
    fn new(args: &RenderArgs) -> anyhow::Result<Self> {
        let resumable = &args.resumable;
        let (exr, png) = match &resumable.partial {
            Some(_) => (None, None),
            None => image_paths(args.output.clone().unwrap_or_else(|| args.scene.with_extension("exr")))?,
        };
        let paths = OutputPaths {
            exr,
            png,
            partial: resumable.partial.clone(),
            stats: args.stats.clone(),
            checkpoint: resumable.checkpoint.clone(),
        };
        check_outputs(&paths.all().collect::<Vec<_>>())?;
        Ok(paths)
    }

    fn all(&self) -> impl Iterator<Item = &Path> {
        [&self.exr, &self.png, &self.partial, &self.stats, &self.checkpoint]
            .into_iter()
            .flatten()
            .map(PathBuf::as_path)
    }
}

/// The EXR and PNG an output name stands for.
pub fn image_paths(output: PathBuf) -> anyhow::Result<(Option<PathBuf>, Option<PathBuf>)> {
    veach::files::outputs::check_writable(&output)
        .map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
    let extension = output.extension().map(|e| e.to_string_lossy().to_lowercase());
    Ok(match extension.as_deref() {
        _ if is_special_file(&output) => (Some(output), None),
        Some("exr") => (Some(output.clone()), Some(output.with_extension("png"))),
        Some("png") => (Some(output.with_extension("exr")), Some(output)),
        _ => bail!("{}: the output must be named .exr or .png", output.display()),
    })
}

/// Every output can be written, and no file is named for two.
pub fn check_outputs(all: &[&Path]) -> anyhow::Result<()> {
    for path in all {
        veach::files::outputs::check_writable(path)
            .map_err(|m| anyhow::anyhow!("{}: {m}", path.display()))?;
    }
    for (i, a) in all.iter().enumerate() {
        if all[i + 1..].iter().any(|b| veach::files::outputs::same_file(a, b)) {
            bail!("{}: named for two outputs", a.display());
        }
    }
    Ok(())
}

/// Outputs must not overwrite what the scene was made from.
pub fn check_against_inputs<'a>(
    outputs: impl Iterator<Item = &'a Path>,
    inputs: &[PathBuf],
) -> anyhow::Result<()> {
    for output in outputs.filter(|o| !is_special_file(o)) {
        if let Some(input) = inputs.iter().find(|input| veach::files::outputs::same_file(output, input)) {
            bail!("{}: is an input of the scene, not an output", input.display());
        }
    }
    Ok(())
}

pub fn render(args: RenderArgs) -> anyhow::Result<()> {
    use std::io::IsTerminal;
    let paths = OutputPaths::new(&args)?;
    check_against_inputs(paths.all(), std::slice::from_ref(&args.scene))?;
    let budget = time_budget(&args)?;
    let checkpoint_every = seconds_flag("--checkpoint-every", args.resumable.checkpoint_every)?;
    let threads = super::thread_count(args.threads)?;
    let resumed =
        args.resumable.resume.as_deref().map(veach::session::checkpoint::read_checkpoint).transpose();
    let resumed = resumed.map_err(anyhow::Error::msg)?;
    let loaded = Scene::load_with_bvh(&args.scene, args.settings.bvh)?;
    let scene = &loaded.scene;
    check_against_inputs(paths.all(), &scene.inputs)?;
    let settings =
        loaded.settings.resolve(&args.settings, &Origin::CommandLine).map_err(anyhow::Error::msg)?;
    let plan = sample_plan(&settings, args.resumable.samples.clone(), budget)?;
    let integrator = Integrator::new(scene, settings);
    let control =
        RenderControl { threads, time_budget: budget, progress_bar: std::io::stderr().is_terminal() };
    let Resumption { start, mut writer, identity } =
        resumption(&args.resumable, resumed, scene, &settings, &plan, checkpoint_every)?;
    let after_pass = |a: &Accumulation| writer.as_mut().map_or(Ok(()), |w| w.after_pass(a));
    let accumulation = match render_plan(scene, &integrator, &control, plan, start, after_pass) {
        Err(RenderError::Interrupted(saved)) => return Err(stopped(writer.as_mut(), &saved)),
        other => other?,
    };
    let result = RenderResult::new(&accumulation, scene.camera.width(), scene.camera.height());
    let stats = RenderStats::new(scene, &integrator, threads, &result);
    let part = identity.map(|identity| FilmFile { kind: FilmKind::Partial, identity, accumulation });
    write_outputs(&paths, &result, &stats, part)?;
    if let Some(writer) = &writer {
        writer.remove().map_err(anyhow::Error::msg)?;
    }
    let shown = paths.exr.as_deref().or(paths.partial.as_deref()).unwrap_or(Path::new("-"));
    println!("{}", stats.summary(shown));
    Ok(())
}

/// Where a render starts (from a checkpoint's sums, or from none), who saves its checkpoints,
/// and the identity its checkpoints and part carry.
struct Resumption {
    start: Accumulation,
    writer: Option<CheckpointWriter>,
    identity: Option<RenderIdentity>,
}

fn resumption(
    resumable: &ResumableArgs,
    resumed: Option<FilmFile>,
    scene: &Scene,
    settings: &RenderSettings,
    plan: &SamplePlan,
    checkpoint_every: Option<Duration>,
) -> anyhow::Result<Resumption> {
    let needs_identity = resumable.checkpoint.is_some() || resumed.is_some() || resumable.partial.is_some();
    let identity = needs_identity
        .then(|| RenderIdentity::new(scene, settings))
        .transpose()
        .map_err(anyhow::Error::msg)?;
    let start = match (resumed, &resumable.resume, &identity) {
        (Some(file), Some(path), Some(identity)) => {
            veach::session::checkpoint::continue_from(file, path, identity, plan)
                .map_err(anyhow::Error::msg)?
        }
        _ => Accumulation::new(plan.start),
    };
    let writer = match (&resumable.checkpoint, &identity) {
        (Some(path), Some(identity)) => Some(CheckpointWriter::new(path, identity.clone(), checkpoint_every)),
        _ => None,
    };
    Ok(Resumption { start, writer, identity })
}

/// The part (with `--partial`) or the image, and the stats, all at once.
fn write_outputs(
    paths: &OutputPaths,
    result: &RenderResult,
    stats: &RenderStats,
    part: Option<FilmFile>,
) -> anyhow::Result<()> {
    let mut outputs = Outputs::new();
    if let (Some(path), Some(part)) = (&paths.partial, part) {
        outputs.write(path, &part.to_bytes()?).with_context(|| write_error(path))?;
    }
    if let Some(exr) = &paths.exr {
        veach::files::outputs::stage_image(&mut outputs, &result.film, exr, paths.png.as_deref())
            .with_context(|| write_error(exr))?;
    }
    if let Some(path) = &paths.stats {
        let json = serde_json::to_string_pretty(stats)?;
        outputs.write(path, json.as_bytes()).with_context(|| write_error(path))?;
    }
    outputs.commit().context("cannot move the outputs into place")
}

pub fn write_error(path: &Path) -> String {
    format!("{}: cannot write", path.display())
}

/// A stop request: the passes finished so far go to the checkpoint, if there is one.
fn stopped(writer: Option<&mut CheckpointWriter>, saved: &Accumulation) -> anyhow::Error {
    let Some(writer) = writer else {
        return anyhow::anyhow!("interrupted");
    };
    match writer.write(saved) {
        Ok(()) if saved.passes == 0 => {
            anyhow::anyhow!("interrupted before the first pass ended; no checkpoint written")
        }
        Ok(()) => anyhow::anyhow!(
            "interrupted; samples {}..{} saved in {} (continue with --resume)",
            saved.start,
            saved.end,
            writer.path.display()
        ),
        Err(message) => anyhow::anyhow!("interrupted; {message}"),
    }
}

fn time_budget(args: &RenderArgs) -> anyhow::Result<Option<Duration>> {
    let budget = seconds_flag("--time-budget", args.time_budget)?;
    let r = &args.resumable;
    let resumable = [
        (r.checkpoint.is_some(), "--checkpoint"),
        (r.resume.is_some(), "--resume"),
        (r.samples.is_some(), "--samples"),
    ];
    if let (Some(_), Some((_, flag))) = (budget, resumable.iter().find(|(set, _)| *set)) {
        bail!("--time-budget cannot be used with {flag}: a budget's sample count is not reproducible");
    }
    if r.samples.is_some() != r.partial.is_some() {
        bail!("--samples and --partial go together: the part's samples are written to the part");
    }
    if r.checkpoint_every.is_some() && r.checkpoint.is_none() {
        bail!("--checkpoint-every needs --checkpoint");
    }
    Ok(budget)
}

/// A positive number of seconds below 1e9 as a duration.
fn seconds_flag(flag: &str, seconds: Option<f64>) -> anyhow::Result<Option<Duration>> {
    match seconds {
        Some(s) if !(s.is_finite() && s > 0.0 && s < 1e9) => {
            bail!("{flag} must be a positive number of seconds below 1e9, not {s}")
        }
        other => Ok(other.map(Duration::from_secs_f64)),
    }
}

/// The samples to take: `--samples`, or all of `spp`; passes of `samples_per_pass`.
fn sample_plan(
    settings: &RenderSettings,
    samples: Option<std::ops::Range<u32>>,
    budget: Option<Duration>,
) -> anyhow::Result<SamplePlan> {
    let Some(range) = samples else {
        return Ok(SamplePlan::whole(settings, budget.is_some()));
    };
    let per_pass = settings.samples_per_pass;
    if range.start % per_pass != 0 {
        bail!("--samples {}..{}: A must be a multiple of samples_per_pass ({per_pass}), so that the parts merge exactly", range.start, range.end);
    }
    if range.end > veach::settings::MAX_SPP {
        bail!("--samples {}..{}: B must be at most {}", range.start, range.end, veach::settings::MAX_SPP);
    }
    Ok(SamplePlan { start: range.start, end: range.end, per_pass })
}
