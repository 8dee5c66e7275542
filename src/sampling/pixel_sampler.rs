//! The values one pixel sample draws, dimension after dimension, from the stream its
//! `SampleSource` gave it.

use glam::Vec2;

use super::rng::{mix64, Rng};
use super::sobol::{scrambled_first, scrambled_second, shuffle_mirrored_index, unit_float};
use super::technique_values::{BsdfValues, LightValues, TechniqueValues};

/// One pixel sample's values.
#[derive(Debug, Clone)]
pub enum PixelSampler {
    Independent(Rng),
    Sobol(SobolStream),
}

/// Point `index` of a Sobol sequence whose scrambles `key` picks; `draw` counts the draws so far.
#[derive(Debug, Clone)]
pub struct SobolStream {
    pub(super) key: u64,
    pub(super) mirrored_index: u32,
    pub(super) draw: u32,
}

impl PixelSampler {
    #[inline(always)]
    pub fn next_f32(&mut self) -> f32 {
        match self {
            PixelSampler::Independent(rng) => rng.next_f32(),
            PixelSampler::Sobol(stream) => {
                let draw = stream.draw;
                stream.draw += 1;
                sobol_pair(stream.key, stream.mirrored_index, draw).x
            }
        }
    }

    /// The values of one technique's draw, before they are read as a light's or a BSDF's.
    #[inline(always)]
    pub fn next_technique_values(&mut self) -> TechniqueValues {
        match self {
            PixelSampler::Independent(rng) => {
                TechniqueValues::Three([rng.next_f32(), rng.next_f32(), rng.next_f32()])
            }
            PixelSampler::Sobol(_) => TechniqueValues::Pair(self.next_vec2()),
        }
    }

    #[inline(always)]
    pub fn next_light_values(&mut self) -> LightValues {
        self.next_technique_values().light()
    }

    #[inline(always)]
    pub fn next_bsdf_values(&mut self) -> BsdfValues {
        self.next_technique_values().bsdf()
    }

    #[inline(always)]
    pub fn next_vec2(&mut self) -> Vec2 {
        match self {
            PixelSampler::Independent(rng) => rng.next_vec2(),
            PixelSampler::Sobol(stream) => {
                let draw = stream.draw;
                stream.draw += 1;
                sobol_pair(stream.key, stream.mirrored_index, draw)
            }
        }
    }
}

impl SobolStream {
    pub(super) fn new(key: u64, index: u32) -> Self {
        SobolStream { key, mirrored_index: index.reverse_bits(), draw: 0 }
    }
}

/// Draw `draw` of the Sobol point that (`key`, `mirrored_index`) name, hashed from the key
/// and the draw's number. Its sample index is shuffled by a nested scramble of the index's
/// bits: unshuffled, every draw of a sample would take the same point, and two draws'
/// scrambled points would be correlated bit for bit. The shuffle maps each aligned block of
/// 2^k indices onto another, so the first 2^k samples of each draw are still a (0, k, 2)-net.
/// The two hashes are apart so that they run at once. Branch-free, so lanes draw it as vectors.
#[inline(always)]
pub(super) fn sobol_pair(key: u64, mirrored_index: u32, draw: u32) -> Vec2 {
    let salted = key ^ (draw as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let index_seed = (mix64(salted ^ 0xd1b5_4a32_d192_ed03) >> 32) as u32;
    let index = shuffle_mirrored_index(mirrored_index, index_seed);
    let scramble = mix64(salted);
    let x = scrambled_first(index, scramble as u32);
    let y = scrambled_second(index, (scramble >> 32) as u32);
    Vec2::new(unit_float(x), unit_float(y))
}
