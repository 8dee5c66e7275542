//! A wave's lanes, field by field: stages read and write the fields they need, and no record
//! of a whole lane is ever moved.

use glam::Vec2;

use crate::integrator::PixelWeights;
use crate::math::color::Rgb;
use crate::sampling::{LaneSamplers, PixelSampler};

#[derive(Default)]
pub struct Lanes {
    pub samplers: LaneSamplers,
    /// The film pixel's corner, which the first 2D value jitters.
    pub film_pixels: Vec<Vec2>,
    /// Whether the lane is one of the pass's samples; the others fill a camera packet only.
    pub kept: Vec<bool>,
    /// The MIS parameters of each lane's pixel.
    pub weights: Vec<PixelWeights>,
    pub values: Vec<Rgb>,
}

impl Lanes {
    pub fn clear(&mut self) {
        self.samplers.clear();
        self.film_pixels.clear();
        self.kept.clear();
        self.weights.clear();
        self.values.clear();
    }

    #[inline(always)]
    pub fn push(&mut self, film_pixel: Vec2, sampler: PixelSampler, weights: PixelWeights, kept: bool) {
        self.samplers.push(sampler);
        self.film_pixels.push(film_pixel);
        self.weights.push(weights);
        self.kept.push(kept);
    }

    #[inline(always)]
    pub fn len(&self) -> usize {
        self.kept.len()
    }
}
