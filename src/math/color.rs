//! Linear RGB radiance and reflectance, as `glam::Vec3`.

use glam::Vec3;

pub type Rgb = Vec3;

/// Rec. 709 luminance of a linear RGB value.
pub fn luminance(color: Rgb) -> f32 {
    color.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}
