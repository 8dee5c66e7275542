//! The camera ray of one pixel sample, and the random stream it draws from.

use crate::math::ray::Ray;
use crate::sampling::Rng;
use crate::scene::Scene;

/// A pixel sample's camera ray and the random stream it goes on drawing from.
pub struct CameraSample {
    pub ray: Ray,
    pub rng: Rng,
}

/// Sample `sample` of pixel (x, y) (a pixel sample's index, or a pilot's with its flag): its
/// stream comes from the seed, the pixel and the index alone.
pub fn camera_sample(scene: &Scene, seed: u64, x: u32, y: u32, sample: u64) -> CameraSample {
    let pixel = y as u64 * scene.camera.width() as u64 + x as u64;
    let mut rng = Rng::new(seed, (pixel << 32) | sample);
    let film_position = glam::Vec2::new(x as f32, y as f32) + rng.next_vec2();
    CameraSample { ray: scene.camera.ray(film_position), rng }
}
