//! Rendering: rayon over 16 × 16 tiles, in passes of `spp` samples per pixel. The random
//! stream of every (pixel, sample index) comes from the seed, so any thread count gives the
//! same image.

use std::ops::Range;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::embree::tracing_thread_pool;
use crate::integrator::{Integrator, PixelWeights, RayCounts, RayMix, Wave};
use crate::math::ray::Ray;
use crate::render::accumulation::Accumulation;
use crate::render::film::{Film, PixelSums};
use crate::render::pilot::{run_pilot, PilotReport, WeightImage};
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::settings::RenderSettings;

const TILE: u32 = 16;

/// How long to render and what to show while doing it.
#[derive(Debug, Clone, Default)]
pub struct RenderControl {
    /// 0: one thread per core.
    pub threads: usize,
    /// Keep rendering passes while another pass fits in this budget.
    pub time_budget: Option<Duration>,
    pub progress_bar: bool,
}

/// Which pixel samples a render takes and in which passes: samples `start..end` of every pixel,
/// in passes that begin at multiples of `per_pass` (the first and last may be shorter).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SamplePlan {
    pub start: u32,
    pub end: u32,
    pub per_pass: u32,
}

impl SamplePlan {
    /// All of `spp` in passes of `samples_per_pass`; with a time budget, passes of `spp` until it
    /// is spent.
    pub fn whole(settings: &RenderSettings, budgeted: bool) -> Self {
        match budgeted {
            true => SamplePlan { start: 0, end: u32::MAX, per_pass: settings.spp },
            false => SamplePlan { start: 0, end: settings.spp, per_pass: settings.samples_per_pass },
        }
    }

    /// The samples of the pass that follows sample `done`, if any are left.
    fn pass_after(&self, done: u32) -> Option<Range<u32>> {
        let end = (done / self.per_pass).checked_add(1)?.saturating_mul(self.per_pass);
        (done < self.end).then(|| done..end.min(self.end))
    }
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

struct Tile {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

fn tiles(width: u32, height: u32) -> Vec<Tile> {
    let mut tiles = Vec::new();
    for y0 in (0..height).step_by(TILE as usize) {
        for x0 in (0..width).step_by(TILE as usize) {
            tiles.push(Tile { x0, y0, x1: (x0 + TILE).min(width), y1: (y0 + TILE).min(height) });
        }
    }
    tiles
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("cannot start the render threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// Stopped by a request; what the passes before it had taken.
    #[error("interrupted")]
    Interrupted(Box<Accumulation>),
    #[error("{0}")]
    AfterPass(String),
}

/// Renders `spp` samples in passes of `samples_per_pass`, or, with a time budget, passes of `spp`
/// samples while another fits.
pub fn render(
    scene: &Scene,
    integrator: &Integrator,
    control: &RenderControl,
) -> Result<RenderResult, RenderError> {
    let plan = SamplePlan::whole(&integrator.settings, control.time_budget.is_some());
    let accumulation = render_plan(scene, integrator, control, plan, Accumulation::new(0), |_| Ok(()))?;
    Ok(RenderResult::new(&accumulation, scene.camera.width(), scene.camera.height()))
}

/// Renders what `accumulation` lacks of `plan`, calling `after_pass` once each pass is added.
pub fn render_plan(
    scene: &Scene,
    integrator: &Integrator,
    control: &RenderControl,
    plan: SamplePlan,
    mut accumulation: Accumulation,
    mut after_pass: impl FnMut(&Accumulation) -> Result<(), String>,
) -> Result<Accumulation, RenderError> {
    let pool = tracing_thread_pool(control.threads)?;
    let (width, height) = (scene.camera.width(), scene.camera.height());
    let tiles = tiles(width, height);
    let bar = progress_bar(control.progress_bar, tiles.len());
    let start = Instant::now();
    let resumed_seconds = accumulation.seconds;
    let weights = match integrator.uses_pilot() {
        true => {
            bar.set_message("pilot");
            let pilot = pool.install(|| run_pilot(scene, integrator));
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
        bar.set_message(format!("pass {}", accumulation.passes + 1));
        bar.set_position(0);
        let results: Option<Vec<(Vec<PixelSums>, RayCounts)>> = pool.install(|| {
            tiles
                .par_iter()
                .map_init(Wave::new, |wave, tile| {
                    let samples = samples.clone();
                    let result = match integrator.settings.packets {
                        true => render_tile_packets(scene, integrator, weights, tile, samples, wave),
                        false => render_tile(scene, integrator, weights, tile, samples),
                    };
                    bar.inc(1);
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
        after_pass(&accumulation).map_err(RenderError::AfterPass)?;
    }
    bar.finish_and_clear();
    Ok(accumulation)
}

/// A pixel sample's camera ray and the random stream it goes on drawing from.
pub struct CameraSample {
    pub ray: Ray,
    pub rng: Rng,
}

/// Sample `sample` of pixel (x, y) (a pixel sample's index, or a pilot's with its flag): its
/// stream comes from the seed, the pixel and the index alone.
pub fn camera_sample(scene: &Scene, seed: u64, x: u32, y: u32, sample: u64) -> CameraSample {
    let pixel = y as u64 * scene.camera.width() as u64 + x as u64;
    let mut rng = Rng::new(seed, (pixel << 32) | sample);
    let film_position = glam::Vec2::new(x as f32, y as f32) + rng.next_vec2();
    CameraSample { ray: scene.camera.ray(film_position), rng }
}

/// Without a budget every pass fits; with one, another fits if a pass of the mean time does.
fn next_pass_fits(budget: Option<Duration>, elapsed: Duration, passes: u32) -> bool {
    budget.is_none_or(|budget| elapsed + elapsed / passes <= budget)
}

fn render_tile(
    scene: &Scene,
    integrator: &Integrator,
    weights: Option<&WeightImage>,
    tile: &Tile,
    samples: Range<u32>,
) -> Option<(Vec<PixelSums>, RayCounts)> {
    let mut rays = RayCounts::default();
    let mut sums = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            if crate::process::interrupt::requested() {
                return None;
            }
            let pixel_weights = weights.map_or(PixelWeights::BALANCE, |image| image.at(x, y));
            let mut pixel_sums = PixelSums::default();
            for sample in samples.clone() {
                let CameraSample { ray, mut rng } =
                    camera_sample(scene, integrator.settings.seed, x, y, sample as u64);
                let value = integrator.radiance(scene, &ray, &pixel_weights, &mut rng, &mut rays).as_dvec3();
                pixel_sums.sum += value;
                pixel_sums.sum_squares += value * value;
            }
            sums.push(pixel_sums);
        }
    }
    Some((sums, rays))
}

/// Every ray one pass of the packet path traces, tile by tile in render order, on this thread.
pub fn record_rays(scene: &Scene, integrator: &Integrator) -> RayMix {
    let mut wave = Wave::recording();
    for tile in tiles(scene.camera.width(), scene.camera.height()) {
        let _ = render_tile_packets(scene, integrator, None, &tile, 0..integrator.settings.spp, &mut wave);
    }
    wave.recorded().cloned().unwrap_or_default()
}

/// Lanes per wave: enough for full packets, few enough that a wave's buffers stay in cache.
const WAVE_LANES: u32 = 256;
/// Consecutive samples of one pixel side by side in a wave, so that each packet's rays start
/// from one pixel and share the BVH nodes they visit (renders of 1 M and 10 M triangles take
/// 0.94 and 0.82 of the time of one sample per pixel per wave).
pub const WAVE_RUN: u32 = 16;

/// The tile in waves of a square block of pixels times a run of consecutive samples of each;
/// every pixel still adds its samples in order.
fn render_tile_packets<'a>(
    scene: &'a Scene,
    integrator: &'a Integrator,
    weights: Option<&WeightImage>,
    tile: &Tile,
    samples: Range<u32>,
    wave: &mut Wave<'a>,
) -> Option<(Vec<PixelSums>, RayCounts)> {
    let (first_sample, end_sample) = (samples.start, samples.end);
    let run = WAVE_RUN.min(samples.len() as u32);
    let block = block_side(run);
    let tile_width = tile.x1 - tile.x0;
    let mut rays = RayCounts::default();
    let mut sums = vec![PixelSums::default(); (tile_width * (tile.y1 - tile.y0)) as usize];
    for block_y in (tile.y0..tile.y1).step_by(block as usize) {
        for block_x in (tile.x0..tile.x1).step_by(block as usize) {
            let pixels = Tile {
                x0: block_x,
                y0: block_y,
                x1: (block_x + block).min(tile.x1),
                y1: (block_y + block).min(tile.y1),
            };
            for run_start in (first_sample..end_sample).step_by(run as usize) {
                if crate::process::interrupt::requested() {
                    return None;
                }
                let samples = run_start..(run_start + run).min(end_sample);
                fill_wave(scene, integrator, weights, &pixels, samples.clone(), wave);
                integrator.radiance_wave(scene, wave, &mut rays);
                add_wave(wave, &pixels, samples.len(), tile, &mut sums);
            }
        }
    }
    Some((sums, rays))
}

/// Adds each lane's value to its pixel's sums: lanes run pixel by pixel, `run_length` apiece.
fn add_wave(wave: &Wave, pixels: &Tile, run_length: usize, tile: &Tile, sums: &mut [PixelSums]) {
    let block_width = pixels.x1 - pixels.x0;
    for (lane, value) in wave.values().enumerate() {
        let in_block = (lane / run_length) as u32;
        let (x, y) = (pixels.x0 + in_block % block_width, pixels.y0 + in_block / block_width);
        let pixel_sums = &mut sums[((y - tile.y0) * (tile.x1 - tile.x0) + (x - tile.x0)) as usize];
        let value = value.as_dvec3();
        pixel_sums.sum += value;
        pixel_sums.sum_squares += value * value;
    }
}

/// The largest power-of-two block side whose pixels times `run` samples fit in a wave.
fn block_side(run: u32) -> u32 {
    let mut side = TILE;
    while side > 1 && side * side * run > WAVE_LANES {
        side /= 2;
    }
    side
}

/// One lane per (pixel, sample) of the block, pixel by pixel, each pixel's samples in order.
fn fill_wave<'a>(
    scene: &'a Scene,
    integrator: &'a Integrator,
    weights: Option<&WeightImage>,
    pixels: &Tile,
    samples: std::ops::Range<u32>,
    wave: &mut Wave<'a>,
) {
    wave.clear();
    for y in pixels.y0..pixels.y1 {
        for x in pixels.x0..pixels.x1 {
            let pixel_weights = weights.map_or(PixelWeights::BALANCE, |image| image.at(x, y));
            for sample in samples.clone() {
                let CameraSample { ray, rng } =
                    camera_sample(scene, integrator.settings.seed, x, y, sample as u64);
                wave.push(ray, rng, pixel_weights);
            }
        }
    }
}

fn progress_bar(visible: bool, tiles: usize) -> ProgressBar {
    if !visible {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(tiles as u64);
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} tiles {elapsed}") {
        bar.set_style(style);
    }
    bar
}
