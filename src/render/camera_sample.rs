//! The camera ray of one pixel sample, and the values it goes on drawing.

use crate::math::ray::Ray;
use crate::sampling::{PixelSampler, SampleSource};
use crate::scene::Scene;

/// A pixel sample's camera ray and the sampler it goes on drawing from.
pub struct CameraSample {
    pub ray: Ray,
    pub sampler: PixelSampler,
}

/// Sample `sample` of pixel (x, y) (a pixel sample's index, or a pilot's with its flag): its
/// values come from the source, the film pixel and the index alone, so that a crop renders its
/// window of the film exactly. The first 2D value jitters the film position.
#[inline(always)]
pub fn camera_sample(scene: &Scene, source: &SampleSource, x: u32, y: u32, sample: u64) -> CameraSample {
    let (film_x, film_y) = scene.camera.film_pixel(x, y);
    let mut sampler = source.pixel(film_x, film_y, scene.camera.film_width(), sample);
    let film_position = glam::Vec2::new(film_x as f32, film_y as f32) + sampler.next_vec2();
    CameraSample { ray: scene.camera.ray(film_position), sampler }
}
