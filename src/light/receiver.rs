//! The shading point a light is chosen and sampled for.

use glam::Vec3;

/// Where a light sample is taken from: the shading point and its normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Receiver {
    pub point: Vec3,
    /// Toward the side the surface reflects light from; zero for no surface (every side).
    pub normal: Vec3,
}
