//! The lane-order contract, in one place. A wave holds a block of pixels times one aligned
//! run of consecutive samples of each: lanes go row by row, pixel by pixel, and each pixel's
//! run of samples in order. So every 16 consecutive lanes are one pixel's run (or a row of
//! pixels' shorter runs), traced as one coherent camera packet; runs are aligned to the passes
//! and to the frame (`aligned_run`), so that neither a pass split, nor a sample range, nor a
//! thread count changes which camera rays share a packet; and each pixel adds its samples in
//! order.

use std::ops::Range;

use super::sample_start::{sample_start, SampleStart};
use super::Wave;
use crate::integrator::PixelWeights;
use crate::math::color::Rgb;
use crate::sampling::SampleSource;
use crate::scene::Scene;

/// The most consecutive samples of one pixel a wave holds: one coherent camera packet, Embree's
/// widest, whose rays start from one pixel and share the BVH nodes they visit (renders of 1 M
/// and 10 M triangles take 0.94 and 0.82 of the time of one sample per pixel per wave).
pub const WAVE_RUN: u32 = 16;

/// Lanes per wave: enough for full packets, few enough that a wave's buffers stay in cache.
pub const WAVE_LANES: u32 = 256;

/// A rectangle of pixels of the rendered image: columns `x0..x1` of rows `y0..y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelBlock {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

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

/// The largest power-of-two block side whose pixels times `run` samples fit in a wave.
pub fn block_side(run: u32, tile_side: u32) -> u32 {
    let mut side = tile_side;
    while side > 1 && side * side * run > WAVE_LANES {
        side /= 2;
    }
    side
}

impl Wave {
    /// One lane per (pixel of `block`, sample of `run`), in the contract's order; the samples
    /// outside `kept` only fill their camera packet.
    #[inline(always)]
    pub fn fill(
        &mut self,
        scene: &Scene,
        source: &SampleSource,
        block: &PixelBlock,
        run: Range<u32>,
        kept: Range<u32>,
        weights: impl Fn(u32, u32) -> PixelWeights,
    ) {
        self.clear();
        for y in block.y0..block.y1 {
            for x in block.x0..block.x1 {
                let pixel_weights = weights(x, y);
                for sample in run.clone() {
                    let SampleStart { film_pixel, sampler } =
                        sample_start(scene, source, x, y, sample as u64);
                    self.push(film_pixel, sampler, pixel_weights, kept.contains(&sample));
                }
            }
        }
    }

    /// Hands each kept lane's value to `add` with its pixel, in lane order: each pixel takes
    /// the next `run_length` lanes.
    #[inline(always)]
    pub fn add_to(&self, block: &PixelBlock, run_length: usize, mut add: impl FnMut(u32, u32, Rgb)) {
        let lanes = &self.lanes;
        let mut runs = lanes.values.chunks(run_length).zip(lanes.kept.chunks(run_length));
        for y in block.y0..block.y1 {
            for (x, (values, kept)) in (block.x0..block.x1).zip(runs.by_ref()) {
                for (&value, _) in values.iter().zip(kept).filter(|(_, &kept)| kept) {
                    add(x, y, value);
                }
            }
        }
    }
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

    #[test]
    fn blocks_fill_a_wave_without_passing_it() {
        assert_eq!([1, 2, 4, 16].map(|run| block_side(run, 16)), [16, 8, 8, 4]);
        assert_eq!(block_side(16, 2), 2, "a block stays inside its tile");
    }
}
