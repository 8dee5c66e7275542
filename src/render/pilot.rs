//! The pilot of the optimal and variance-aware heuristics: `pilot_spp` samples per pixel, on
//! streams of their own and not in the image, whose statistics set each pixel's weights. Any
//! render of the frame (a part, a resumed one, any thread count) finds the same weights.

use rayon::prelude::*;

use crate::integrator::{film_sample_start, Integrator, PilotStatistics, PixelWeights, RayCounts};
use crate::integrator::{Solution, Wave, WAVE_LANES};
use crate::process::cancel::Cancel;
use crate::scene::camera::{Camera, Crop};
use crate::scene::Scene;
use crate::simd::Isa;

/// Set in a pilot sample's stream index, above every pixel sample's index (< 2²⁴).
const PILOT_STREAM: u64 = 1 << 31;

/// What a pilot found, for `--stats`.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PilotReport {
    pub spp: u32,
    /// Pixels with a shaded point, whose weights the pilot set.
    pub pixels: u64,
    /// Of those, the ones whose system was near-singular and kept balance weights.
    pub fallback_pixels: u64,
    pub seconds: f64,
}

/// Every pixel's weights, row-major.
#[derive(Debug, Clone)]
pub struct WeightImage {
    width: usize,
    weights: Vec<PixelWeights>,
}

impl WeightImage {
    pub fn at(&self, x: u32, y: u32) -> PixelWeights {
        self.weights[y as usize * self.width + x as usize]
    }
}

/// Pixels each side whose pilot statistics a pixel's weights pool (3 × 3 measured best of
/// radii 0–4 on veach-mis): one pixel's few samples rarely see a technique's rare large values.
const POOL_RADIUS: i64 = 1;

/// Runs the pilot on the current thread pool, its rows under `isa`; `None` if cancelled.
pub fn run_pilot(
    scene: &Scene,
    integrator: &Integrator,
    isa: Isa,
    cancel: &Cancel,
) -> Option<(WeightImage, PilotReport, RayCounts)> {
    let start = std::time::Instant::now();
    let window = measured_window(&scene.camera);
    let rows: Option<Vec<(Vec<PilotStatistics>, RayCounts)>> = (window.y..window.y + window.height)
        .into_par_iter()
        .map_init(PilotBuffers::default, |buffers, film_y| {
            if cancel.is_cancelled() {
                return None;
            }
            let film_xs = window.x..window.x + window.width;
            Some(isa.run(PilotRow { scene, integrator, film_y, film_xs, buffers }))
        })
        .collect();
    let mut rays = RayCounts::default();
    let mut statistics = Vec::with_capacity(window.width as usize * window.height as usize);
    for (row, row_rays) in rows? {
        statistics.extend(row);
        rays.add(&row_rays);
    }
    let grid = Grid { width: window.width as i64, height: window.height as i64, statistics: &statistics };
    let crop = scene.camera.crop();
    // The rendered pixels' places in the measured window.
    let in_window = |pixel: usize| {
        let (x, y) = (pixel as u32 % crop.width, pixel as u32 / crop.width);
        ((y + crop.y - window.y) * window.width + x + crop.x - window.x) as usize
    };
    let solved: Vec<(PixelWeights, Solution)> = (0..crop.width as usize * crop.height as usize)
        .into_par_iter()
        .map(|pixel| match statistics[in_window(pixel)].is_empty() {
            true => (PixelWeights::BALANCE, Solution::Unused),
            false => integrator.pixel_weights(&grid.pooled(in_window(pixel))),
        })
        .collect();
    let mut report = PilotReport { spp: integrator.settings.pilot_spp, ..PilotReport::default() };
    for (_, solution) in &solved {
        report.pixels += (*solution != Solution::Unused) as u64;
        report.fallback_pixels += (*solution == Solution::Fallback) as u64;
    }
    report.seconds = start.elapsed().as_secs_f64();
    let weights = solved.into_iter().map(|(weights, _)| weights).collect();
    Some((WeightImage { width: crop.width as usize, weights }, report, rays))
}

/// The film pixels the pilot measures: the rendered window and `POOL_RADIUS` around it, inside
/// the film, so that a crop's pixels pool exactly what the whole film's pixels there pool.
fn measured_window(camera: &Camera) -> Crop {
    let (crop, radius) = (camera.crop(), POOL_RADIUS as u32);
    let (x, y) = (crop.x.saturating_sub(radius), crop.y.saturating_sub(radius));
    let right = (crop.x + crop.width).saturating_add(radius).min(camera.film_width());
    let bottom = (crop.y + crop.height).saturating_add(radius).min(camera.film_height());
    Crop { x, y, width: right - x, height: bottom - y }
}

/// The pilot statistics of a window of the film, row-major.
struct Grid<'a> {
    width: i64,
    height: i64,
    statistics: &'a [PilotStatistics],
}

impl Grid<'_> {
    /// The sum over the pixels within `POOL_RADIUS` of pixel `index`, inside the window.
    fn pooled(&self, index: usize) -> PilotStatistics {
        let (x, y) = (index as i64 % self.width, index as i64 / self.width);
        let mut sum = PilotStatistics::default();
        for near_y in (y - POOL_RADIUS).max(0)..=(y + POOL_RADIUS).min(self.height - 1) {
            for near_x in (x - POOL_RADIUS).max(0)..=(x + POOL_RADIUS).min(self.width - 1) {
                sum += &self.statistics[(near_y * self.width + near_x) as usize];
            }
        }
        sum
    }
}

/// A render thread's pilot wave and its lanes' statistics, kept from row to row.
#[derive(Default)]
struct PilotBuffers {
    wave: Wave,
    lane_statistics: Vec<PilotStatistics>,
}

/// One row of the pilot: its pixels' samples in waves, lanes pixel by pixel and each pixel's
/// samples in order, so that each pixel adds its samples' statistics in order. Compiled once
/// per instruction-set level, as the tiles are.
struct PilotRow<'b, 'a> {
    scene: &'a Scene,
    integrator: &'a Integrator,
    film_y: u32,
    film_xs: std::ops::Range<u32>,
    buffers: &'b mut PilotBuffers,
}

impl pulp::WithSimd for PilotRow<'_, '_> {
    type Output = (Vec<PilotStatistics>, RayCounts);

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        let PilotRow { scene, integrator, film_y, film_xs, buffers } = self;
        let spp = integrator.settings.pilot_spp;
        let mut rays = RayCounts::default();
        let mut row = vec![PilotStatistics::default(); film_xs.len()];
        let lanes = (film_xs.start as u64 * spp as u64)..(film_xs.end as u64 * spp as u64);
        let mut wave_start = lanes.start;
        while wave_start < lanes.end {
            let wave_lanes = wave_start..(wave_start + WAVE_LANES as u64).min(lanes.end);
            let wave = &mut buffers.wave;
            wave.clear();
            for lane in wave_lanes.clone() {
                let (film_x, sample) = ((lane / spp as u64) as u32, lane % spp as u64);
                let start =
                    film_sample_start(scene, &integrator.samples, film_x, film_y, PILOT_STREAM | sample);
                wave.push(start.film_pixel, start.sampler, PixelWeights::BALANCE, true);
            }
            integrator.pilot_wave(simd, scene, wave, &mut rays, &mut buffers.lane_statistics);
            for (lane, statistics) in wave_lanes.clone().zip(&buffers.lane_statistics) {
                row[(lane / spp as u64) as usize - film_xs.start as usize] += statistics;
            }
            wave_start = wave_lanes.end;
        }
        (row, rays)
    }
}
