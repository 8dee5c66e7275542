//! `veach render`: one scene to OUT.exr, OUT.png and optional stats; or samples A..B of it to a
//! part of the frame; stopped and resumed through checkpoints.

use std::path::{Path, PathBuf};
use std::time::Duration;
use veach::{
    check_not_inputs, is_special_file, read_checkpoint, remove_stale_temporaries, CheckpointOptions, Isa,
    LoadOptions, Origin, OutputFiles, RenderControl, RenderSection, SamplePlan, Session, SessionOptions,
    Start,
};

use anyhow::bail;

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
    #[command(flatten)]
    pub mitsuba: super::import::MitsubaArgs,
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

/// The files a render writes, and the checkpoint it may save.
struct OutputPaths {
    files: OutputFiles,
    checkpoint: Option<PathBuf>,
}

impl OutputPaths {
    fn new(args: &RenderArgs) -> anyhow::Result<Self> {
        let resumable = &args.resumable;
        let (exr, png) = match &resumable.partial {
            Some(_) => (None, None),
            None => image_paths(args.output.clone().unwrap_or_else(|| args.scene.with_extension("exr")))?,
        };
        let files = OutputFiles { exr, png, part: resumable.partial.clone(), stats: args.stats.clone() };
        let paths = OutputPaths { files, checkpoint: resumable.checkpoint.clone() };
        check_outputs(&paths.all().collect::<Vec<_>>())?;
        Ok(paths)
    }

    fn all(&self) -> impl Iterator<Item = &Path> {
        self.files.all().chain(self.checkpoint.as_deref())
    }
}

/// The EXR and PNG an output name stands for.
pub fn image_paths(output: PathBuf) -> anyhow::Result<(Option<PathBuf>, Option<PathBuf>)> {
    veach::check_writable(&output).map_err(|m| anyhow::anyhow!("{}: {m}", output.display()))?;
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
        veach::check_writable(path).map_err(|m| anyhow::anyhow!("{}: {m}", path.display()))?;
    }
    for (i, a) in all.iter().enumerate() {
        if all[i + 1..].iter().any(|b| veach::same_file(a, b)) {
            bail!("{}: named for two outputs", a.display());
        }
    }
    Ok(())
}

pub fn render(args: RenderArgs) -> anyhow::Result<()> {
    let paths = OutputPaths::new(&args)?;
    check_not_inputs(paths.all(), std::slice::from_ref(&args.scene), "the scene")?;
    let budget = time_budget(&args)?;
    let checkpoint_every = seconds_flag("--checkpoint-every", args.resumable.checkpoint_every)?;
    let threads = super::thread_count(args.threads)?;
    // A bad checkpoint fails before the scene is loaded.
    let resumed = args.resumable.resume.as_deref().map(read_checkpoint).transpose()?;
    let progress = super::progress_bars::terminal();
    let load_options = LoadOptions { bvh: args.settings.bvh, progress: progress.clone() };
    let (loaded, direct_only) = super::import::load(&args.scene, &args.mitsuba, &load_options)?;
    let scene = &loaded.scene;
    check_not_inputs(paths.all(), &scene.inputs, "the scene")?;
    let settings = loaded.settings.resolve(&args.settings, &Origin::CommandLine)?;
    // What a killed run of this render left, its checkpoint's temporaries above all.
    paths.all().chain(args.resumable.resume.as_deref()).for_each(remove_stale_temporaries);
    let plan = match args.resumable.samples.clone() {
        Some(range) => SamplePlan::samples(&settings, range)?,
        None => SamplePlan::whole(&settings, budget.is_some()),
    };
    let start = match (resumed, &args.resumable.resume) {
        (Some(saved), Some(path)) => Start::Resume { path: path.clone(), saved: Box::new(saved) },
        _ => Start::Fresh,
    };
    let options = SessionOptions {
        plan: Some(plan),
        control: RenderControl {
            threads,
            time_budget: budget,
            progress,
            cancel: super::interrupt::token(),
            isa: Isa::selected(),
        },
        start,
        checkpoint: paths.checkpoint.clone().map(|path| CheckpointOptions { path, every: checkpoint_every }),
        part: paths.files.part.is_some(),
        scene_hash: None,
    };
    let mut rendered = Session::new(scene, settings, options)?.run()?;
    rendered.stats.direct_only = direct_only;
    rendered.write(&paths.files)?;
    let files = &paths.files;
    let shown = files.exr.as_deref().or(files.part.as_deref()).unwrap_or(Path::new("-"));
    println!("{}", rendered.stats.summary(shown));
    Ok(())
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
