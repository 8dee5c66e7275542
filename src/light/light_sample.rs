//! What light sampling returns, and how emitters draw their samples.

use glam::Vec3;

use crate::math::color::Rgb;

/// A direction toward a point on an emitter, as seen from a shading point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightSample {
    /// Unit direction from the shading point toward the light.
    pub direction: Vec3,
    /// Distance to the sampled point along `direction`; infinite for the environment.
    pub distance: f32,
    /// Radiance arriving along `direction` (for a point light: intensity / distance²).
    pub radiance: Rgb,
    /// Density per steradian of this emitter's sampler; 1 for a delta light.
    pub pdf_solid_angle: f32,
    pub is_delta: bool,
    /// Bound on the rounding error of the sampled point, so that shadow rays stop short of it.
    pub point_error: f32,
}

/// How emitters draw their samples: chosen by the integrator, passed with every call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SamplingMode {
    pub triangles: TriangleSampling,
    /// MIS compensation of the environment (Karlík et al. 2019).
    pub compensated: bool,
}

/// How a triangle light picks its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TriangleSampling {
    /// Uniform in area; the pdf is converted to solid angle, ‖x − y‖² / (A cos θy).
    #[default]
    Area,
    /// Uniform in the solid angle the triangle subtends.
    SolidAngle,
}
