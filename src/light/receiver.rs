//! The shading point a light is chosen and sampled for, and what light selection derives
//! from it alone.

use glam::Vec3;

use super::importance::WIDTH;

/// Where a light sample is taken from: the shading point and its normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Receiver {
    pub point: Vec3,
    /// Toward the side the surface reflects light from; zero for no surface (every side).
    pub normal: Vec3,
}

/// A receiver with what light selection computes from it alone: built once per shading point
/// (`LightSampler::context`) and shared by its light samples and by the light-sampling
/// densities of its BSDF samples, each of which would otherwise evaluate the same importances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightContext {
    pub receiver: Receiver,
    /// The light BVH root's child probabilities from the receiver; `None` without a tree or
    /// where no child has importance.
    pub(super) root: Option<[f32; WIDTH]>,
}
