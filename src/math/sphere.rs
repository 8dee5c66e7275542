//! A sphere by its centre and radius.

use glam::Vec3;

/// A sphere light's shape, traced as a sphere primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
}
