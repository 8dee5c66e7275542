//! Which values pixel samples draw (`Sampler`: independent PCG32 numbers, or Owen-scrambled
//! Sobol points per pixel or over the film in Z order), and the sampler as a render runs it
//! (`SampleSource`). A value is a pure function of (seed, spp, pixel, sample index,
//! dimension), so renders are exact for any thread count, pass split or part.

use super::pixel_sampler::{PixelSampler, SobolStream};
use super::rng::{mix64, Rng};

/// Which values pixel samples draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampler {
    /// Independent uniform numbers (PCG32), one stream per pixel sample.
    Independent,
    /// Sobol points of each pixel, every 1D or 2D draw its own pair of dimensions: the sample
    /// index shuffled and the point Owen-scrambled per (pixel, draw), as pbrt-v4's padded Sobol
    /// but with a shuffle that keeps every power-of-two prefix of samples stratified.
    Sobol,
    /// One Sobol sequence over the whole film, pixels in Morton order (Ahmed & Wonka 2020, as
    /// pbrt-v4's ZSobol): neighbouring pixels' samples are stratified together, so the error is
    /// blue noise. Laid out for the render's spp; samples beyond it start a fresh scramble.
    Zsobol,
}

/// The sampler as a render runs it: its kind, the seed and the spp its points are laid out for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleSource {
    sampler: Sampler,
    seed: u64,
    /// log2 of the spp rounded up to a power of two: the bits of a Z-order index a pixel's
    /// samples take.
    sample_bits: u32,
}

impl SampleSource {
    pub fn new(sampler: Sampler, seed: u64, spp: u32) -> Self {
        SampleSource { sampler, seed, sample_bits: (spp.max(1) as u64).next_power_of_two().trailing_zeros() }
    }

    /// The spp the points are laid out for, where that changes them: under `zsobol`, the spp
    /// rounded up to a power of two. Samples of one layout never mix with another's.
    pub fn layout_spp(&self) -> Option<u64> {
        (self.sampler == Sampler::Zsobol).then_some(1 << self.sample_bits)
    }

    /// The values of sample `sample` of pixel (x, y) of a film `width` wide. `sample` may carry
    /// flags above its index (the pilot's); they pick other points, never the image's.
    #[inline(always)]
    pub fn pixel(&self, x: u32, y: u32, width: u32, sample: u64) -> PixelSampler {
        let pixel = y as u64 * width as u64 + x as u64;
        match self.sampler {
            Sampler::Independent => PixelSampler::Independent(Rng::new(self.seed, (pixel << 32) | sample)),
            // Past 2^32 samples of a pixel the index wraps, and a fresh scramble begins.
            Sampler::Sobol => PixelSampler::Sobol(SobolStream::new(
                mix64(self.seed ^ mix64(pixel.wrapping_add(0x5851_f42d_4c95_7f2d)) ^ mix64(sample >> 32)),
                sample as u32,
            )),
            Sampler::Zsobol => {
                let epoch = sample >> self.sample_bits;
                let within = sample & ((1 << self.sample_bits) - 1);
                let z_index = (morton(x, y) << self.sample_bits) | within;
                // The index's bits above 32 and the epoch pick the scramble; the sequence's 32
                // bits of resolution cannot tell those points apart.
                let block = mix64((z_index >> 32) ^ mix64(epoch.wrapping_add(0x2545_f491_4f6c_dd1d)));
                PixelSampler::Sobol(SobolStream::new(mix64(self.seed ^ block), z_index as u32))
            }
        }
    }
}

/// x's and y's bits interleaved, x's lowest first.
fn morton(x: u32, y: u32) -> u64 {
    let spread = |v: u32| {
        let mut v = v as u64;
        v = (v | v << 16) & 0x0000_ffff_0000_ffff;
        v = (v | v << 8) & 0x00ff_00ff_00ff_00ff;
        v = (v | v << 4) & 0x0f0f_0f0f_0f0f_0f0f;
        v = (v | v << 2) & 0x3333_3333_3333_3333;
        (v | v << 1) & 0x5555_5555_5555_5555
    };
    spread(x) | spread(y) << 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::sobol::is_zero_two_net;

    const LOW_DISCREPANCY: [Sampler; 2] = [Sampler::Sobol, Sampler::Zsobol];

    /// The first `count` draws of every sample of pixel (x, y), as 24-bit integers.
    fn draws(
        source: &SampleSource,
        x: u32,
        y: u32,
        samples: std::ops::Range<u64>,
        count: usize,
    ) -> Vec<Vec<(u32, u32)>> {
        let bits = |v: f32| ((v * (1u32 << 24) as f32) as u32) << 8;
        samples
            .map(|sample| {
                let mut sampler = source.pixel(x, y, 64, sample);
                (0..count).map(|_| sampler.next_vec2()).map(|v| (bits(v.x), bits(v.y))).collect()
            })
            .collect()
    }

    #[test]
    fn every_power_of_two_prefix_of_every_draw_is_a_net() {
        for sampler in LOW_DISCREPANCY {
            let source = SampleSource::new(sampler, 7, 1024);
            let samples = draws(&source, 5, 9, 0..256, 4);
            for draw in 0..4 {
                for size in [1, 2, 16, 64, 256] {
                    let points: Vec<(u32, u32)> = samples[..size].iter().map(|s| s[draw]).collect();
                    assert!(is_zero_two_net(&points), "{sampler:?}: draw {draw}, {size} samples");
                }
            }
        }
    }

    /// Pearson's correlation of two draws' x over a pixel's samples: near 0, unless they collide.
    #[test]
    fn the_draws_of_a_sample_are_uncorrelated() {
        for sampler in LOW_DISCREPANCY {
            let source = SampleSource::new(sampler, 3, 4096);
            let samples = draws(&source, 1, 2, 0..4096, 5);
            for (a, b) in [(0, 1), (1, 2), (1, 4), (2, 3)] {
                let pairs: Vec<(f64, f64)> = samples.iter().map(|s| (s[a].0 as f64, s[b].0 as f64)).collect();
                let n = pairs.len() as f64;
                let (ma, mb) =
                    (pairs.iter().map(|p| p.0).sum::<f64>() / n, pairs.iter().map(|p| p.1).sum::<f64>() / n);
                let cov: f64 = pairs.iter().map(|p| (p.0 - ma) * (p.1 - mb)).sum();
                let va: f64 = pairs.iter().map(|p| (p.0 - ma).powi(2)).sum();
                let vb: f64 = pairs.iter().map(|p| (p.1 - mb).powi(2)).sum();
                let r = cov / (va * vb).sqrt();
                assert!(r.abs() < 4.0 / n.sqrt(), "{sampler:?}: draws {a} and {b} correlate, r = {r:.3}");
            }
        }
    }

    /// One sample per pixel: the four pixels of each aligned 2 × 2 block put their film
    /// jitter in four different quadrants (the blue noise of Z order); padded points need not.
    #[test]
    fn zsobol_stratifies_each_two_by_two_block_of_pixels_together() {
        let source = SampleSource::new(Sampler::Zsobol, 11, 1);
        for (bx, by) in [(0, 0), (2, 0), (6, 10), (30, 12)] {
            let mut quadrants: Vec<u32> = [(0, 0), (1, 0), (0, 1), (1, 1)]
                .iter()
                .map(|&(dx, dy)| {
                    let u = source.pixel(bx + dx, by + dy, 64, 0).next_vec2();
                    (u.x >= 0.5) as u32 * 2 + (u.y >= 0.5) as u32
                })
                .collect();
            quadrants.sort_unstable();
            assert_eq!(quadrants, [0, 1, 2, 3], "block at ({bx}, {by})");
        }
    }

    /// Past its period (2^32 samples for padded points, the spp for Z order) a sampler starts
    /// a fresh scramble: new points, not the first ones again.
    #[test]
    fn samples_past_the_period_are_new_points() {
        for (sampler, period) in [(Sampler::Sobol, 1u64 << 32), (Sampler::Zsobol, 64)] {
            let source = SampleSource::new(sampler, 5, 64);
            let first = draws(&source, 3, 4, 0..64, 2);
            let next = draws(&source, 3, 4, period..period + 64, 2);
            assert!(first.iter().zip(&next).all(|(a, b)| a != b), "{sampler:?}");
            let points: Vec<(u32, u32)> = next.iter().map(|s| s[1]).collect();
            assert!(is_zero_two_net(&points), "{sampler:?}: the next period is stratified too");
        }
    }
}
