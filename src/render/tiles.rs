//! One tile of the image, in waves of pixel samples traced together (the packet path) or one
//! pixel sample at a time (the scalar path: the same wave, one lane wide, each ray alone).

use std::ops::Range;

use super::film::PixelSums;
use super::pilot::WeightImage;
use crate::integrator::{aligned_run, block_side, run_length, Integrator, PixelBlock, PixelWeights};
use crate::integrator::{RayCounts, RayMix, Wave};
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
fn render_tile<S: pulp::Simd>(simd: S, kernel: TileKernel) -> Option<(Vec<PixelSums>, RayCounts)> {
    let TileKernel { scene, integrator, weights, tile, samples, wave, cancel } = kernel;
    let mut rays = RayCounts::default();
    let mut sums = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
    for y in tile.y0..tile.y1 {
        for x in tile.x0..tile.x1 {
            if cancel.is_cancelled() {
                return None;
            }
            let mut pixel_sums = PixelSums::default();
            let pixel = PixelBlock { x0: x, y0: y, x1: x + 1, y1: y + 1 };
            for sample in samples.clone() {
                let one = sample..sample + 1;
                wave.fill(scene, &integrator.samples, &pixel, one.clone(), one, pixel_weights(weights));
                integrator.radiance_wave(simd, scene, wave, &mut rays);
                pixel_sums.add(wave.values()[0]);
            }
            sums.push(pixel_sums);
        }
    }
    Some((sums, rays))
}

/// Each pixel's MIS parameters: its pilot's, or balance without one.
#[inline(always)]
fn pixel_weights(weights: Option<&WeightImage>) -> impl Fn(u32, u32) -> PixelWeights + '_ {
    move |x, y| weights.map_or(PixelWeights::BALANCE, |image| image.at(x, y))
}

/// One tile of one pass, as `Isa::run` compiles it once per instruction-set level.
pub struct TileKernel<'t, 'w, 'a> {
    pub scene: &'a Scene,
    pub integrator: &'a Integrator,
    pub weights: Option<&'t WeightImage>,
    pub tile: &'t Tile,
    pub samples: Range<u32>,
    pub wave: &'w mut Wave,
    pub cancel: &'t Cancel,
}

impl pulp::WithSimd for TileKernel<'_, '_, '_> {
    type Output = Option<(Vec<PixelSums>, RayCounts)>;

    /// Inlined into each level's target-feature function, as is all it calls.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        match self.integrator.settings.packets {
            true => render_tile_packets(simd, self),
            false => render_tile(simd, self),
        }
    }
}

/// Every ray one pass of the packet path traces, tile by tile in render order, on this thread.
pub fn record_rays(scene: &Scene, settings: RenderSettings) -> RayMix {
    let integrator = &Integrator::new(scene, settings);
    let mut wave = Wave::recording();
    for tile in tiles(scene.camera.width(), scene.camera.height()) {
        let samples = 0..integrator.settings.spp;
        let cancel = &Cancel::default();
        let kernel =
            TileKernel { scene, integrator, weights: None, tile: &tile, samples, wave: &mut wave, cancel };
        let _ = render_tile_packets(pulp::Scalar::new(), kernel);
    }
    wave.recorded().cloned().unwrap_or_default()
}

/// The tile in waves of a square block of pixels times one aligned run of samples of each;
/// every pixel still adds its samples in order. A pass that ends inside a run (a sample range's
/// end) traces the whole run's camera rays and shades its own samples only.
#[inline(always)]
fn render_tile_packets<S: pulp::Simd>(simd: S, kernel: TileKernel) -> Option<(Vec<PixelSums>, RayCounts)> {
    let TileKernel { scene, integrator, weights, tile, samples, wave, cancel } = kernel;
    let spp = integrator.settings.spp;
    let run_length = run_length(integrator.settings.samples_per_pass);
    let block = block_side(run_length.min(spp), TILE);
    let tile_width = tile.x1 - tile.x0;
    let mut rays = RayCounts::default();
    let mut sums = vec![PixelSums::default(); (tile_width * (tile.y1 - tile.y0)) as usize];
    for block_y in (tile.y0..tile.y1).step_by(block as usize) {
        for block_x in (tile.x0..tile.x1).step_by(block as usize) {
            let pixels = PixelBlock {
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
                wave.fill(scene, &integrator.samples, &pixels, run.clone(), kept, pixel_weights(weights));
                integrator.radiance_wave(simd, scene, wave, &mut rays);
                wave.add_to(&pixels, run.len(), |x, y, value| {
                    sums[((y - tile.y0) * tile_width + x - tile.x0) as usize].add(value)
                });
                run_start = run.end;
            }
        }
    }
    Some((sums, rays))
}
