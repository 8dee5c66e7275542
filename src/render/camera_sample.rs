//! The start of one pixel sample: its film pixel and its sampler, and from them its camera ray.

use glam::Vec2;

use crate::math::ray::Ray;
use crate::sampling::{PixelSampler, SampleSource};
use crate::scene::Scene;

/// A pixel sample before its first draw: the corner of its film pixel and its sampler.
pub struct SampleStart {
    pub film_pixel: Vec2,
    pub sampler: PixelSampler,
}

/// A pixel sample's camera ray and the sampler it goes on drawing from.
pub struct CameraSample {
    pub ray: Ray,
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
fn film_sample_start(
    scene: &Scene,
    source: &SampleSource,
    film_x: u32,
    film_y: u32,
    sample: u64,
) -> SampleStart {
    let sampler = source.pixel(film_x, film_y, scene.camera.film_width(), sample);
    SampleStart { film_pixel: Vec2::new(film_x as f32, film_y as f32), sampler }
}

/// The camera ray of sample `sample` of film pixel (film_x, film_y), which may lie outside a
/// crop: the first 2D value places it on the film by the pixel filter (as a wave draws it for all
/// its lanes at once). The filter's weight is left out: the pilot's statistics set MIS
/// parameters only, which no weight of a sample changes.
#[inline(always)]
pub fn camera_sample(
    scene: &Scene,
    source: &SampleSource,
    film_x: u32,
    film_y: u32,
    sample: u64,
) -> CameraSample {
    let SampleStart { film_pixel, mut sampler } = film_sample_start(scene, source, film_x, film_y, sample);
    let film = scene.camera.film_sample(film_pixel, sampler.next_vec2());
    CameraSample { ray: scene.camera.ray(film.position), sampler }
}
