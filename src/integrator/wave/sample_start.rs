//! The start of one pixel sample: its film pixel and its sampler, before its camera ray is drawn.

use glam::Vec2;

use crate::sampling::{PixelSampler, SampleSource};
use crate::scene::Scene;

/// A pixel sample before its first draw: the corner of its film pixel and its sampler.
pub struct SampleStart {
    pub film_pixel: Vec2,
    pub sampler: PixelSampler,
}

/// Sample `sample` of pixel (x, y) of the rendered image (a pixel sample's index, or a pilot's
/// with its flag): its values come from the source, the film pixel and the index alone, so that
/// a crop renders its window of the film exactly.
#[inline(always)]
pub fn sample_start(scene: &Scene, source: &SampleSource, x: u32, y: u32, sample: u64) -> SampleStart {
    let (film_x, film_y) = scene.camera.film_pixel(x, y);
    film_sample_start(scene, source, film_x, film_y, sample)
}

#[inline(always)]
pub fn film_sample_start(
    scene: &Scene,
    source: &SampleSource,
    film_x: u32,
    film_y: u32,
    sample: u64,
) -> SampleStart {
    let sampler = source.pixel(film_x, film_y, scene.camera.film_width(), sample);
    SampleStart { film_pixel: Vec2::new(film_x as f32, film_y as f32), sampler }
}
