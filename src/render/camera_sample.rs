//! The camera ray of one pixel sample, and the values it goes on drawing.

use crate::math::ray::Ray;
use crate::sampling::{PixelSampler, Sampler};
use crate::scene::Scene;

/// A pixel sample's camera ray and the sampler it goes on drawing from.
pub struct CameraSample {
    pub ray: Ray,
    pub sampler: PixelSampler,
}

/// Sample `sample` of pixel (x, y) (a pixel sample's index, or a pilot's with its flag): its
/// values come from the sampler, the seed, the pixel and the index alone. The first 2D value
/// jitters the film position.
pub fn camera_sample(
    scene: &Scene,
    sampler: Sampler,
    seed: u64,
    x: u32,
    y: u32,
    sample: u64,
) -> CameraSample {
    let pixel = y as u64 * scene.camera.width() as u64 + x as u64;
    let mut sampler = PixelSampler::new(sampler, seed, pixel, sample);
    let film_position = glam::Vec2::new(x as f32, y as f32) + sampler.next_vec2();
    CameraSample { ray: scene.camera.ray(film_position), sampler }
}
