//! A wave's pixel samplers drawn together: each lane gives its own `PixelSampler`'s values bit
//! for bit, but a draw runs over every lane at once, branch-free, as one vectorized loop. The
//! lanes of a wave draw in step (every shading lane draws once per stage), so one draw count
//! serves them all; a lane that is done keeps drawing values nobody reads.

use glam::Vec2;

use super::pixel_sampler::{sobol_pair, PixelSampler};
use super::rng::{output, step};
use super::sobol::unit_float;
use super::technique_values::TechniqueValues;

/// Every lane's stream, field by field: Sobol keys and mirrored indices, or PCG states and
/// increments, whichever the wave's sampler is.
#[derive(Debug, Default)]
pub struct LaneSamplers {
    sobol_keys: Vec<u64>,
    sobol_mirrored_indices: Vec<u32>,
    pcg_states: Vec<u64>,
    pcg_increments: Vec<u64>,
    /// The draws each lane has made.
    draws: u32,
}

impl LaneSamplers {
    pub fn clear(&mut self) {
        self.sobol_keys.clear();
        self.sobol_mirrored_indices.clear();
        self.pcg_states.clear();
        self.pcg_increments.clear();
        self.draws = 0;
    }

    /// Adds a lane that has drawn nothing yet; all lanes of a wave come from one sampler.
    #[inline(always)]
    pub fn push(&mut self, sampler: PixelSampler) {
        match sampler {
            PixelSampler::Independent(rng) => {
                self.pcg_states.push(rng.state);
                self.pcg_increments.push(rng.increment);
            }
            PixelSampler::Sobol(stream) => {
                debug_assert_eq!(stream.draw, 0, "a lane starts with the wave");
                self.sobol_keys.push(stream.key);
                self.sobol_mirrored_indices.push(stream.mirrored_index);
            }
        }
        debug_assert!(self.sobol_keys.is_empty() || self.pcg_states.is_empty(), "one sampler a wave");
    }

    /// Each lane's next 2D value, as `PixelSampler::next_vec2`.
    #[inline(always)]
    pub fn next_vec2s(&mut self, values: &mut Vec<Vec2>) {
        self.next_values(values, |pair| pair, |pcg| Vec2::from(next_pcg::<2>(pcg.0, pcg.1)));
    }

    /// Each lane's next value, as `PixelSampler::next_f32`.
    #[inline(always)]
    pub fn next_f32s(&mut self, values: &mut Vec<f32>) {
        self.next_values(values, |pair| pair.x, |pcg| next_pcg::<1>(pcg.0, pcg.1)[0]);
    }

    /// Each lane's next technique values, as `PixelSampler::next_technique_values`.
    #[inline(always)]
    pub fn next_technique_values(&mut self, values: &mut Vec<TechniqueValues>) {
        self.next_values(values, TechniqueValues::Pair, |pcg| TechniqueValues::Three(next_pcg(pcg.0, pcg.1)));
    }

    /// One draw of every lane, as `from_sobol` reads a Sobol pair or `from_pcg` steps a PCG
    /// lane. Plain loops over the lanes' fields, inlined (std's `extend` would be compiled for
    /// the baseline ISA alone), so that the draw runs as vectors.
    #[inline(always)]
    fn next_values<T: Copy>(
        &mut self,
        values: &mut Vec<T>,
        from_sobol: impl Fn(Vec2) -> T,
        from_pcg: impl Fn((&mut u64, u64)) -> T,
    ) {
        let draw = self.draws;
        self.draws += 1;
        values.clear();
        values.resize(self.sobol_keys.len() + self.pcg_states.len(), from_sobol(Vec2::ZERO));
        let (sobol_values, pcg_values) = values.split_at_mut(self.sobol_keys.len());
        let sobol = self.sobol_keys.iter().zip(&self.sobol_mirrored_indices);
        for (value, (&key, &mirrored_index)) in sobol_values.iter_mut().zip(sobol) {
            *value = from_sobol(sobol_pair(key, mirrored_index, draw));
        }
        let pcg = self.pcg_states.iter_mut().zip(&self.pcg_increments);
        for (value, (state, &increment)) in pcg_values.iter_mut().zip(pcg) {
            *value = from_pcg((state, increment));
        }
    }
}

/// A PCG lane's next `N` numbers in [0, 1), as `Rng::next_f32` gives them one by one.
#[inline(always)]
fn next_pcg<const N: usize>(state: &mut u64, increment: u64) -> [f32; N] {
    std::array::from_fn(|_| {
        let old = *state;
        *state = step(old, increment);
        unit_float(output(old))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{SampleSource, Sampler};

    /// Twelve lanes drawn together give each lane's own stream, value for value, through a
    /// stage sequence of every kind of draw.
    #[test]
    fn lanes_draw_what_each_pixel_sampler_draws() {
        for sampler in [Sampler::Independent, Sampler::Sobol, Sampler::Zsobol] {
            let source = SampleSource::new(sampler, 0x5eed, 64);
            let starts: Vec<(u32, u32, u64)> =
                (0..12).map(|lane| (lane % 5, lane / 5 + 3, 7 * lane as u64)).collect();
            let mut singles: Vec<PixelSampler> =
                starts.iter().map(|&(x, y, sample)| source.pixel(x, y, 40, sample)).collect();
            let mut lanes = LaneSamplers::default();
            singles.iter().for_each(|single| lanes.push(single.clone()));
            let (mut pairs, mut numbers, mut techniques) = (Vec::new(), Vec::new(), Vec::new());
            for stage in 0..5 {
                match stage % 3 {
                    0 => {
                        lanes.next_vec2s(&mut pairs);
                        let expected: Vec<Vec2> = singles.iter_mut().map(|s| s.next_vec2()).collect();
                        assert_eq!(pairs, expected, "{sampler:?}, stage {stage}");
                    }
                    1 => {
                        lanes.next_f32s(&mut numbers);
                        let expected: Vec<f32> = singles.iter_mut().map(|s| s.next_f32()).collect();
                        assert_eq!(numbers, expected, "{sampler:?}, stage {stage}");
                    }
                    _ => {
                        lanes.next_technique_values(&mut techniques);
                        let expected: Vec<TechniqueValues> =
                            singles.iter_mut().map(|s| s.next_technique_values()).collect();
                        assert_eq!(techniques, expected, "{sampler:?}, stage {stage}");
                    }
                }
            }
        }
    }

    /// Independent numbers give a light its choice and then its point, a BSDF its direction
    /// and then its lobe; Sobol points give both one pair.
    #[test]
    fn technique_values_are_read_in_the_order_they_are_drawn() {
        use crate::sampling::{BsdfValues, LightValues, LobeValue, PointValues};
        let independent = SampleSource::new(Sampler::Independent, 3, 16);
        let (mut lane, mut numbers) = (independent.pixel(1, 2, 8, 5), independent.pixel(1, 2, 8, 5));
        let mut next = || numbers.next_f32();
        let (select, x, y) = (next(), next(), next());
        let light = LightValues { select, point: PointValues::Drawn(Vec2::new(x, y)) };
        assert_eq!(lane.next_light_values(), light);
        let (x, y, lobe) = (next(), next(), next());
        let bsdf = BsdfValues { direction: Vec2::new(x, y), lobe: LobeValue::Drawn(lobe) };
        assert_eq!(lane.next_bsdf_values(), bsdf);

        let sobol = SampleSource::new(Sampler::Sobol, 3, 16);
        let (mut lane, mut pairs) = (sobol.pixel(1, 2, 8, 5), sobol.pixel(1, 2, 8, 5));
        let pair = pairs.next_vec2();
        let light = LightValues { select: pair.x, point: PointValues::SharedWithChoice { y: pair.y } };
        assert_eq!(lane.next_light_values(), light);
        let bsdf = BsdfValues { direction: pairs.next_vec2(), lobe: LobeValue::SharedWithDirection };
        assert_eq!(lane.next_bsdf_values(), bsdf);
    }
}
