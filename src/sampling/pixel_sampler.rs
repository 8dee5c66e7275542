//! The values one pixel sample draws, dimension after dimension: independent PCG32 numbers, or
//! padded Owen-scrambled Sobol points. Either way a value is a pure function of (seed, pixel,
//! sample index, dimension), so renders are exact for any thread count, pass split or part.

use glam::Vec2;

use super::rng::{mix64, Rng};
use super::sobol::{owen_scramble, sobol_bits, unit_float};

/// Which values pixel samples draw.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Sampler {
    /// Independent uniform numbers (PCG32), one stream per pixel sample.
    #[default]
    Independent,
    /// Sobol points of each pixel, every 1D or 2D draw its own pair of dimensions: the sample
    /// index shuffled and the point Owen-scrambled per (pixel, draw), as pbrt-v4's padded Sobol
    /// but with a shuffle that keeps every power-of-two prefix of samples stratified.
    Sobol,
}

/// One pixel sample's values.
#[derive(Debug, Clone)]
pub enum PixelSampler {
    Independent(Rng),
    Sobol(SobolStream),
}

/// Point `index` of the pixel's Sobol points; `dimension` counts the values drawn so far.
#[derive(Debug, Clone)]
pub struct SobolStream {
    pixel_seed: u64,
    index: u32,
    dimension: u32,
}

impl PixelSampler {
    /// The values of sample `sample` of pixel `pixel`. `sample` may carry flags above its
    /// index (the pilot's); they pick other points of the pixel's sequence, never the image's.
    pub fn new(sampler: Sampler, seed: u64, pixel: u64, sample: u64) -> Self {
        match sampler {
            Sampler::Independent => PixelSampler::Independent(Rng::new(seed, (pixel << 32) | sample)),
            Sampler::Sobol => PixelSampler::Sobol(SobolStream {
                pixel_seed: mix64(seed ^ mix64(pixel.wrapping_add(0x5851_f42d_4c95_7f2d))),
                index: sample as u32,
                dimension: 0,
            }),
        }
    }

    pub fn next_f32(&mut self) -> f32 {
        match self {
            PixelSampler::Independent(rng) => rng.next_f32(),
            PixelSampler::Sobol(stream) => {
                let draw = stream.next_draw();
                unit_float(owen_scramble(sobol_bits(draw.index, 0), draw.scramble as u32))
            }
        }
    }

    pub fn next_vec2(&mut self) -> Vec2 {
        match self {
            PixelSampler::Independent(rng) => rng.next_vec2(),
            PixelSampler::Sobol(stream) => {
                let draw = stream.next_draw();
                let x = owen_scramble(sobol_bits(draw.index, 0), draw.scramble as u32);
                let y = owen_scramble(sobol_bits(draw.index, 1), (draw.scramble >> 32) as u32);
                Vec2::new(unit_float(x), unit_float(y))
            }
        }
    }
}

/// One draw's point of the sequence and the scrambles of its two dimensions.
struct Draw {
    index: u32,
    scramble: u64,
}

impl SobolStream {
    /// The next draw, hashed from the pixel and the draw's number. Its sample index is shuffled
    /// by a nested scramble of the index's bits: unshuffled, every draw of a sample would take
    /// the same point, and two draws' scrambled points would be correlated bit for bit. The
    /// shuffle maps each aligned block of 2^k indices onto another, so the first 2^k samples of
    /// each draw are still a (0, k, 2)-net.
    fn next_draw(&mut self) -> Draw {
        let hash = mix64(self.pixel_seed ^ (self.dimension as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        self.dimension += 1;
        let index = owen_scramble(self.index, (mix64(hash) >> 32) as u32);
        Draw { index, scramble: hash }
    }
}
