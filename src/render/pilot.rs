//! The pilot of the optimal and variance-aware heuristics: `pilot_spp` samples per pixel, on
//! streams of their own and not in the image, whose statistics set each pixel's weights. Any
//! render of the frame (a part, a resumed one, any thread count) finds the same weights.

use rayon::prelude::*;

use super::camera_sample::{camera_sample, CameraSample};
use crate::integrator::{Integrator, PilotStatistics, PixelWeights, RayCounts, Solution};
use crate::process::cancel::Cancel;
use crate::scene::camera::{Camera, Crop};
use crate::scene::Scene;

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

/// Runs the pilot on the current thread pool; `None` if cancelled.
pub fn run_pilot(
    scene: &Scene,
    integrator: &Integrator,
    cancel: &Cancel,
) -> Option<(WeightImage, PilotReport, RayCounts)> {
    let start = std::time::Instant::now();
    let window = measured_window(&scene.camera);
    let rows: Option<Vec<(Vec<PilotStatistics>, RayCounts)>> = (window.y..window.y + window.height)
        .into_par_iter()
        .map(|film_y| {
            if cancel.is_cancelled() {
                return None;
            }
            let mut rays = RayCounts::default();
            let film_xs = window.x..window.x + window.width;
            let row =
                film_xs.map(|film_x| pilot_pixel(scene, integrator, film_x, film_y, &mut rays)).collect();
            Some((row, rays))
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

fn pilot_pixel(
    scene: &Scene,
    integrator: &Integrator,
    film_x: u32,
    film_y: u32,
    rays: &mut RayCounts,
) -> PilotStatistics {
    let mut statistics = PilotStatistics::default();
    for sample in 0..integrator.settings.pilot_spp {
        let stream = PILOT_STREAM | sample as u64;
        let CameraSample { ray, mut sampler } =
            camera_sample(scene, &integrator.samples, film_x, film_y, stream);
        integrator.pilot_sample(scene, &ray, &mut sampler, rays, &mut statistics);
    }
    statistics
}
