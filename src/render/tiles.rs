//! One tile of the image, in waves of pixel samples traced together (the packet path) or one
//! pixel sample at a time (the scalar path: the same wave, one lane wide, each ray alone).

use std::ops::Range;

use super::camera_sample::{sample_start, SampleStart};
use super::film::PixelSums;
use super::pilot::WeightImage;
use crate::integrator::{Integrator, PixelWeights, RayCounts, RayMix, Wave, WAVE_RUN};
use crate::process::cancel::Cancel;
use crate::scene::Scene;
use crate::settings::RenderSettings;

/// Tiles are squares of this many pixels a side.
pub const TILE: u32 = 16;

/// A rectangle of pixels: columns `x0..x1` of rows `y0..y1`.
pub struct Tile {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

pub fn tiles(width: u32, height: u32) -> Vec<Tile> {
    let mut tiles = Vec::new();
    for y0 in (0..height).step_by(TILE as usize) {
        for x0 in (0..width).step_by(TILE as usize) {
            tiles.push(Tile { x0, y0, x1: (x0 + TILE).min(width), y1: (y0 + TILE).min(height) });
        }
    }
    tiles
}

/// The scalar path: pixel by pixel, each sample a wave of one lane, so each ray is traced alone.
#[inline(always)]
pub fn render_tile<'a>(
    scene: &'a Scene,
    integrator: &'a Integrator,
    weights: Option<&WeightImage>,
    tile: &Tile,
    samples: Range<u32>,
    wave: &mut Wave<'a>,
    cancel: &Cancel,
) -> Option<(Vec<PixelSums>, RayCounts)> {
    let mut rays = RayCounts::default();
    let mut sums = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            if cancel.is_cancelled() {
                return None;
            }
            let pixel_weights = weights.map_or(PixelWeights::BALANCE, |image| image.at(x, y));
            let mut pixel_sums = PixelSums::default();
            for sample in samples.clone() {
                wave.clear();
                push_sample(scene, integrator, (x, y), sample, pixel_weights, true, wave);
                integrator.radiance_wave(scene, wave, &mut rays);
                let value = wave.values()[0].as_dvec3();
                pixel_sums.sum += value;
                pixel_sums.sum_squares += value * value;
            }
            sums.push(pixel_sums);
        }
    }
    Some((sums, rays))
}

/// One tile of one pass, as `Isa::run` compiles it once per instruction-set level.
pub struct TileKernel<'t, 'w, 'a> {
    pub scene: &'a Scene,
    pub integrator: &'a Integrator,
    pub weights: Option<&'t WeightImage>,
    pub tile: &'t Tile,
    pub samples: Range<u32>,
    pub wave: &'w mut Wave<'a>,
    pub cancel: &'t Cancel,
}

impl pulp::WithSimd for TileKernel<'_, '_, '_> {
    type Output = Option<(Vec<PixelSums>, RayCounts)>;

    /// Inlined into each level's target-feature function, as is all it calls.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _level: S) -> Self::Output {
        let TileKernel { scene, integrator, weights, tile, samples, wave, cancel } = self;
        match integrator.settings.packets {
            true => render_tile_packets(scene, integrator, weights, tile, samples, wave, cancel),
            false => render_tile(scene, integrator, weights, tile, samples, wave, cancel),
        }
    }
}

/// Every ray one pass of the packet path traces, tile by tile in render order, on this thread.
pub fn record_rays(scene: &Scene, settings: RenderSettings) -> RayMix {
    let integrator = &Integrator::new(scene, settings);
    let mut wave = Wave::recording();
    for tile in tiles(scene.camera.width(), scene.camera.height()) {
        let samples = 0..integrator.settings.spp;
        let _ = render_tile_packets(scene, integrator, None, &tile, samples, &mut wave, &Cancel::default());
    }
    wave.recorded().cloned().unwrap_or_default()
}

/// Lanes per wave: enough for full packets, few enough that a wave's buffers stay in cache.
const WAVE_LANES: u32 = 256;

/// How many consecutive samples of a pixel a wave holds: the largest power of two up to
/// `WAVE_RUN` that divides the passes, so that no pass starts inside a run.
pub fn run_length(samples_per_pass: u32) -> u32 {
    WAVE_RUN.min(1 << samples_per_pass.max(1).trailing_zeros())
}

/// The run of samples that `sample` is traced with: runs end at every multiple of `run_length`
/// and of `spp` (the passes of a budgeted render), so that neither a pass split nor a sample
/// range changes which camera rays share a packet.
pub fn aligned_run(sample: u32, spp: u32, run_length: u32) -> Range<u32> {
    let (sample, run, frame) = (sample as u64, run_length.max(1) as u64, spp.max(1) as u64);
    let start = (sample / run * run).max(sample / frame * frame);
    let end = (sample / run * run + run).min(sample / frame * frame + frame);
    start as u32..end.min(u32::MAX as u64) as u32
}

/// The tile in waves of a square block of pixels times one aligned run of samples of each;
/// every pixel still adds its samples in order. A pass that ends inside a run (a sample range's
/// end) traces the whole run's camera rays and shades its own samples only.
#[inline(always)]
pub fn render_tile_packets<'a>(
    scene: &'a Scene,
    integrator: &'a Integrator,
    weights: Option<&WeightImage>,
    tile: &Tile,
    samples: Range<u32>,
    wave: &mut Wave<'a>,
    cancel: &Cancel,
) -> Option<(Vec<PixelSums>, RayCounts)> {
    let spp = integrator.settings.spp;
    let run_length = run_length(integrator.settings.samples_per_pass);
    let block = block_side(run_length.min(spp));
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
            let mut run_start = aligned_run(samples.start, spp, run_length).start;
            while run_start < samples.end {
                if cancel.is_cancelled() {
                    return None;
                }
                let run = aligned_run(run_start, spp, run_length);
                let kept = run.start.max(samples.start)..run.end.min(samples.end);
                fill_wave(scene, integrator, weights, &pixels, run.clone(), kept, wave);
                integrator.radiance_wave(scene, wave, &mut rays);
                add_wave(wave, &pixels, run.len(), tile, &mut sums);
                run_start = run.end;
            }
        }
    }
    Some((sums, rays))
}

/// Adds each kept lane's value to its pixel's sums: lanes run pixel by pixel, `run_length`
/// apiece, so each pixel takes the next run of lanes in order.
#[inline(always)]
fn add_wave(wave: &Wave, pixels: &Tile, run_length: usize, tile: &Tile, sums: &mut [PixelSums]) {
    let mut runs = wave.values().chunks(run_length).zip(wave.kept().chunks(run_length));
    for y in pixels.y0..pixels.y1 {
        let row = ((y - tile.y0) * (tile.x1 - tile.x0)) as usize;
        let row_sums = &mut sums[row + (pixels.x0 - tile.x0) as usize..row + (pixels.x1 - tile.x0) as usize];
        for (pixel_sums, (values, kept)) in row_sums.iter_mut().zip(runs.by_ref()) {
            for (value, _) in values.iter().zip(kept).filter(|(_, &kept)| kept) {
                let value = value.as_dvec3();
                pixel_sums.sum += value;
                pixel_sums.sum_squares += value * value;
            }
        }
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

/// One lane per (pixel, sample of the run), pixel by pixel, each pixel's samples in order;
/// the samples outside `kept` only fill their camera packet.
#[inline(always)]
fn fill_wave<'a>(
    scene: &'a Scene,
    integrator: &'a Integrator,
    weights: Option<&WeightImage>,
    pixels: &Tile,
    run: Range<u32>,
    kept: Range<u32>,
    wave: &mut Wave<'a>,
) {
    wave.clear();
    for y in pixels.y0..pixels.y1 {
        for x in pixels.x0..pixels.x1 {
            let pixel_weights = weights.map_or(PixelWeights::BALANCE, |image| image.at(x, y));
            for sample in run.clone() {
                push_sample(scene, integrator, (x, y), sample, pixel_weights, kept.contains(&sample), wave);
            }
        }
    }
}

/// Adds sample `sample` of pixel (x, y) to the wave, its camera ray still to be drawn.
#[inline(always)]
fn push_sample(
    scene: &Scene,
    integrator: &Integrator,
    (x, y): (u32, u32),
    sample: u32,
    weights: PixelWeights,
    kept: bool,
    wave: &mut Wave,
) {
    let SampleStart { film_pixel, sampler } = sample_start(scene, &integrator.samples, x, y, sample as u64);
    wave.push(film_pixel, sampler, weights, kept);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_divide_the_passes_and_never_cross_a_run_or_frame_boundary() {
        assert_eq!([1, 2, 5, 8, 12, 16, 20, 48, 64].map(run_length), [1, 2, 1, 8, 4, 16, 4, 16, 16]);
        for per_pass in [1, 5, 12, 16, 20, 48] {
            let length = run_length(per_pass);
            assert_eq!(per_pass % length, 0, "a pass of {per_pass} starts on a run");
            for spp in [1, 3, 5, 16, 20, 40, 100] {
                let mut sample = 0;
                while sample < 3 * spp + 7 {
                    let run = aligned_run(sample, spp, length);
                    let what = format!("spp {spp}, runs of {length}: {run:?}");
                    assert_eq!(run.start, sample, "{what}: runs follow one another");
                    assert!(!run.is_empty() && run.len() as u32 <= length, "{what}");
                    let (first, last) = (run.start, run.end - 1);
                    assert_eq!(first / length, last / length, "{what} crosses a run boundary");
                    assert_eq!(first / spp, last / spp, "{what} crosses a frame");
                    // Every sample of a run names it: a pass that ends inside it traces it whole.
                    assert!(run.clone().all(|s| aligned_run(s, spp, length) == run), "{what}");
                    sample = run.end;
                }
            }
        }
        assert_eq!(aligned_run(u32::MAX - 1, 7, 16).end, u32::MAX, "the last run ends at the last index");
    }
}
