//! `veach compare`: renders a scene with several configurations at a ladder of budgets, several
//! runs each, and measures every image against a reference.

mod charts;
mod configuration;
mod images;
mod reference;
mod report;

use std::path::{Path, PathBuf};
use std::time::Duration;

use glam::Vec3;
use serde::Serialize;

use crate::math::color::luminance;
use crate::measure::{image_error, ImageError};
use crate::process::cancel::Cancel;
use crate::render::{RenderControl, RenderResult};
use crate::scene::{LoadedScene, Origin, Scene, SceneError, SettingsError};
use crate::session::identity::IdentityError;
use crate::session::{Session, SessionError, SessionOptions};
use crate::settings::RenderSettings;
pub use configuration::{Configuration, ConfigurationError, DEFAULT_CONFIGURATIONS};
pub use reference::{Reference, ReferenceInfo, ReferenceSource, REFERENCE_CONFIGURATION};
pub use report::write_report;

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Identity(#[from] IdentityError),
    #[error("{}: {cause}", path.display())]
    Io { path: PathBuf, cause: std::io::Error },
    /// The reference does not fit the scene, or a chart or sheet cannot be drawn.
    #[error("{0}")]
    Message(String),
}

impl CompareError {
    pub fn io(path: &Path, cause: std::io::Error) -> Self {
        CompareError::Io { path: path.to_path_buf(), cause }
    }
}

/// One render of the scene with `settings`: the session's single flow, no checkpoints.
fn render(
    scene: &Scene,
    settings: RenderSettings,
    control: RenderControl,
) -> Result<RenderResult, CompareError> {
    let options = SessionOptions { control, ..Default::default() };
    Ok(Session::new(scene, settings, options)?.run()?.result)
}

/// How much one run may spend: wall time (rendering 1-spp passes until it is spent) or samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Budget {
    Seconds(f64),
    Spp(u32),
}

/// The equal-time ladder: 1/8, 1/4, 1/2 and all of `seconds`.
pub fn time_ladder(seconds: f64) -> Vec<Budget> {
    [0.125, 0.25, 0.5, 1.0].iter().map(|f| Budget::Seconds(f * seconds)).collect()
}

#[derive(Debug, Clone)]
pub struct CompareOptions {
    pub configurations: Vec<Configuration>,
    pub budgets: Vec<Budget>,
    pub runs: usize,
    pub threads: usize,
    pub reference: ReferenceSource,
    /// Asked to stop: the running render ends within a pixel, and the comparison fails.
    pub cancel: Cancel,
}

impl CompareOptions {
    /// How every render of the comparison runs, but for its time budget.
    fn control(&self) -> RenderControl {
        RenderControl { threads: self.threads, cancel: self.cancel.clone(), ..Default::default() }
    }
}

/// One render of one configuration at one budget.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    pub seed: u64,
    pub seconds: f64,
    pub spp: u32,
    #[serde(flatten)]
    pub error: ImageError,
    /// Mean over pixels of the estimated variance of each pixel's value (luminance).
    pub pixel_variance: f64,
    /// 1 / (relMSE × seconds).
    pub efficiency: f64,
}

/// Mean and spread (smallest, largest) of one figure over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub mean: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(values: impl Iterator<Item = f64> + Clone) -> Self {
        let n = values.clone().count().max(1) as f64;
        Spread {
            mean: values.clone().sum::<f64>() / n,
            min: values.clone().fold(f64::INFINITY, f64::min),
            max: values.fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct BudgetResult {
    pub budget: Budget,
    pub runs: Vec<Run>,
    pub relmse: Spread,
    pub seconds: Spread,
    pub spp: Spread,
    pub efficiency: Spread,
}

#[derive(Debug, Clone, Serialize)]
pub struct ConfigurationResult {
    pub label: String,
    pub budgets: Vec<BudgetResult>,
    /// The fitted slope of log(mean relMSE) against log(mean spp) over the budgets.
    pub error_slope: Option<f64>,
    /// The first run's image at the largest budget.
    #[serde(skip)]
    pub image: Vec<Vec3>,
}

pub struct Comparison {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub reference: Reference,
    pub results: Vec<ConfigurationResult>,
}

/// Runs every configuration at every budget `runs` times on one loaded scene (one Embree
/// build for all of them); `report_dir` holds the reference cache. Every configuration's
/// settings are checked before anything is rendered.
pub fn compare(
    loaded: &LoadedScene,
    options: &CompareOptions,
    report_dir: &Path,
) -> Result<Comparison, CompareError> {
    for configuration in &options.configurations {
        for &budget in &options.budgets {
            run_settings(loaded, configuration, budget, 0)?;
        }
    }
    let reference = reference::obtain(loaded, &options.reference, report_dir, options.control())?;
    let mut results = Vec::new();
    for configuration in &options.configurations {
        results.push(compare_one(loaded, configuration, options, &reference)?);
    }
    Ok(Comparison {
        scene: loaded.scene.path.display().to_string(),
        width: reference.info.width,
        height: reference.info.height,
        reference,
        results,
    })
}

fn compare_one(
    loaded: &LoadedScene,
    configuration: &Configuration,
    options: &CompareOptions,
    reference: &Reference,
) -> Result<ConfigurationResult, CompareError> {
    let mut budgets = Vec::new();
    let mut image = Vec::new();
    for (budget_index, &budget) in options.budgets.iter().enumerate() {
        let mut runs = Vec::new();
        for run_index in 0..options.runs {
            let seed = 1 + (budget_index * 1000 + run_index) as u64;
            let (run, pixels) =
                render_run(loaded, configuration, budget, seed, options.control(), reference)?;
            if run_index == 0 {
                image = pixels;
            }
            runs.push(run);
        }
        budgets.push(BudgetResult {
            budget,
            relmse: Spread::of(runs.iter().map(|r| r.error.relmse)),
            seconds: Spread::of(runs.iter().map(|r| r.seconds)),
            spp: Spread::of(runs.iter().map(|r| r.spp as f64)),
            efficiency: Spread::of(runs.iter().map(|r| r.efficiency)),
            runs,
        });
    }
    let points: Vec<(f64, f64)> = budgets.iter().map(|b| (b.spp.mean, b.relmse.mean)).collect();
    let error_slope = crate::measure::log_log_slope(&points);
    Ok(ConfigurationResult { label: configuration.label.clone(), budgets, error_slope, image })
}

/// The scene file's settings with the configuration's, the budget's spp and the seed.
fn run_settings(
    loaded: &LoadedScene,
    configuration: &Configuration,
    budget: Budget,
    seed: u64,
) -> Result<RenderSettings, CompareError> {
    let mut overrides = configuration.overrides(seed);
    overrides.spp = Some(match budget {
        Budget::Seconds(_) => 1,
        Budget::Spp(spp) => spp,
    });
    let origin = Origin::Configuration(configuration.label.clone());
    Ok(loaded.settings.resolve(&overrides, &origin)?)
}

fn render_run(
    loaded: &LoadedScene,
    configuration: &Configuration,
    budget: Budget,
    seed: u64,
    control: RenderControl,
    reference: &Reference,
) -> Result<(Run, Vec<Vec3>), CompareError> {
    let scene = &loaded.scene;
    let settings = run_settings(loaded, configuration, budget, seed)?;
    let time_budget = match budget {
        Budget::Seconds(seconds) => Some(Duration::from_secs_f64(seconds)),
        Budget::Spp(_) => None,
    };
    let control = RenderControl { time_budget, ..control };
    let result = render(scene, settings, control)?;
    let pixels = result.film.means();
    let film = &result.film;
    let error =
        image_error(&pixels, film.width, &reference.pixels, reference.info.width).ok_or_else(|| {
            CompareError::Message(format!(
                "{}: the film is {} x {}, the reference {} x {}",
                scene.path.display(),
                film.width,
                film.height,
                reference.info.width,
                reference.info.height
            ))
        })?;
    let samples = film.samples.max(1) as f64;
    let pixel_variance = (0..film.height)
        .flat_map(|y| (0..film.width).map(move |x| (x, y)))
        .map(|(x, y)| luminance(film.sample_variance(x, y)) as f64 / samples)
        .sum::<f64>()
        / (film.width * film.height) as f64;
    let run = Run {
        seed,
        seconds: result.seconds,
        spp: film.samples,
        error,
        pixel_variance,
        efficiency: 1.0 / (error.relmse * result.seconds).max(1e-300),
    };
    Ok((run, pixels))
}
