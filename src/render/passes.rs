//! Rendering: rayon over 16 × 16 tiles, in passes of `spp` samples per pixel. The random
//! stream of every (pixel, sample index) comes from the seed, so any thread count gives the
//! same image.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::accumulation::Accumulation;
use super::film::{Film, PixelSums};
use super::pilot::{run_pilot, PilotReport};
use super::sample_plan::SamplePlan;
use super::tiles::{tiles, TileKernel};
use crate::integrator::{Integrator, RayCounts, Wave};
use crate::process::cancel::Cancel;
use crate::process::progress::{Progress, ProgressReporter};
use crate::scene::Scene;
use crate::simd::Isa;
use crate::tracer::thread_pool;

/// How long to render and whom to tell how it goes.
#[derive(Debug, Clone, Default)]
pub struct RenderControl {
    /// 0: one thread per core.
    pub threads: usize,
    /// Keep rendering passes while another pass fits in this budget.
    pub time_budget: Option<Duration>,
    /// Told of the pilot and of every tile of every pass.
    pub progress: ProgressReporter,
    /// Asked to stop: the render ends within a pixel and returns what its passes took.
    pub cancel: Cancel,
    /// The instruction set the tile kernels run with; the image is the same at every level.
    pub isa: Isa,
}

#[derive(Debug, Clone)]
pub struct RenderResult {
    pub film: Film,
    pub seconds: f64,
    pub rays: RayCounts,
    pub passes: u32,
    pub pilot: Option<PilotReport>,
}

impl RenderResult {
    pub fn new(accumulation: &Accumulation, width: u32, height: u32) -> Self {
        RenderResult {
            film: accumulation.film().unwrap_or_else(|| Film::new(width, height)),
            seconds: accumulation.seconds,
            rays: accumulation.rays,
            passes: accumulation.passes,
            pilot: accumulation.pilot,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("cannot start the render threads: {0}")]
    Threads(rayon::ThreadPoolBuildError),
    /// Stopped by a request; what the passes before it had taken.
    #[error("interrupted")]
    Interrupted(Box<Accumulation>),
    /// What the caller does after each pass (saving a checkpoint) failed.
    #[error("{0}")]
    AfterPass(Box<dyn std::error::Error + Send + Sync>),
}

impl From<rayon::ThreadPoolBuildError> for RenderError {
    fn from(error: rayon::ThreadPoolBuildError) -> Self {
        RenderError::Threads(error)
    }
}

/// Renders what `accumulation` lacks of `plan`, calling `after_pass` once each pass is added;
/// however it ends, the progress reporter hears `Finished`.
pub fn render_plan<E: std::error::Error + Send + Sync + 'static>(
    scene: &Scene,
    integrator: &Integrator,
    control: &RenderControl,
    plan: SamplePlan,
    accumulation: Accumulation,
    after_pass: impl FnMut(&Accumulation) -> Result<(), E>,
) -> Result<Accumulation, RenderError> {
    let result = render_passes(scene, integrator, control, plan, accumulation, after_pass);
    control.progress.report(Progress::Finished);
    result
}

fn render_passes<E: std::error::Error + Send + Sync + 'static>(
    scene: &Scene,
    integrator: &Integrator,
    control: &RenderControl,
    plan: SamplePlan,
    mut accumulation: Accumulation,
    mut after_pass: impl FnMut(&Accumulation) -> Result<(), E>,
) -> Result<Accumulation, RenderError> {
    let pool = thread_pool(control.threads)?;
    let cancel = &control.cancel;
    let (width, height) = (scene.camera.width(), scene.camera.height());
    let tiles = tiles(width, height);
    let progress = &control.progress;
    let start = Instant::now();
    let resumed_seconds = accumulation.seconds;
    let weights = match integrator.uses_pilot() {
        true => {
            progress.report(Progress::Pilot);
            let pilot = pool.install(|| run_pilot(scene, integrator, control.isa, &control.cancel));
            let Some((weights, report, rays)) = pilot else {
                return Err(RenderError::Interrupted(Box::new(accumulation)));
            };
            accumulation.rays.add(&rays);
            accumulation.pilot = Some(report);
            Some(weights)
        }
        false => None,
    };
    let weights = weights.as_ref();
    let mut passes_here = 0;
    while let Some(samples) = plan.pass_after(accumulation.end) {
        if passes_here > 0 && !next_pass_fits(control.time_budget, start.elapsed(), passes_here) {
            break;
        }
        let pass = accumulation.passes + 1;
        progress.report(Progress::Pass { pass, done: 0, tiles: tiles.len() });
        let tiles_done = AtomicUsize::new(0);
        let results: Option<Vec<(Vec<PixelSums>, RayCounts)>> = pool.install(|| {
            tiles
                .par_iter()
                .map_init(Wave::new, |wave, tile| {
                    let samples = samples.clone();
                    let kernel = TileKernel { scene, integrator, weights, tile, samples, wave, cancel };
                    let result = control.isa.run(kernel);
                    let done = tiles_done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress.report(Progress::Pass { pass, done, tiles: tiles.len() });
                    result
                })
                .collect()
        });
        let Some(results) = results else {
            return Err(RenderError::Interrupted(Box::new(accumulation)));
        };
        let film = accumulation.next_pass(width, height, samples.len() as u32);
        for (tile, (sums, _)) in tiles.iter().zip(&results) {
            let pixels = (tile.y0..tile.y1).flat_map(|y| (tile.x0..tile.x1).map(move |x| (x, y)));
            pixels.zip(sums).for_each(|((x, y), s)| film.add(x, y, s));
        }
        results.iter().for_each(|(_, tile_rays)| accumulation.rays.add(tile_rays));
        accumulation.seconds = resumed_seconds + start.elapsed().as_secs_f64();
        passes_here += 1;
        after_pass(&accumulation).map_err(|e| RenderError::AfterPass(Box::new(e)))?;
    }
    Ok(accumulation)
}

/// Without a budget every pass fits; with one, another fits if a pass of the mean time does.
fn next_pass_fits(budget: Option<Duration>, elapsed: Duration, passes: u32) -> bool {
    budget.is_none_or(|budget| elapsed + elapsed / passes <= budget)
}
