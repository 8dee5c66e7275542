//! An emitter of any kind: sampling toward it, its density, its radiance and its power.

use glam::{Vec2, Vec3};

use super::directional::DirectionalLight;
use super::environment::EnvironmentLight;
use super::light_bounds::LightBounds;
use super::light_sample::{LightSample, SamplingMode};
use super::point::PointLight;
use super::sphere::SphereLight;
use super::spot::SpotLight;
use super::triangle::TriangleLight;
use crate::math::color::Rgb;

#[derive(Debug, Clone, PartialEq)]
pub enum Emitter {
    Triangle(TriangleLight),
    Sphere(SphereLight),
    Point(PointLight),
    Spot(SpotLight),
    Directional(DirectionalLight),
    Environment(EnvironmentLight),
}

impl Emitter {
    #[inline(always)]
    pub fn sample(&self, reference: Vec3, u: Vec2, mode: SamplingMode) -> Option<LightSample> {
        match self {
            Emitter::Triangle(light) => light.sample(reference, u, mode.triangles),
            Emitter::Sphere(light) => light.sample(reference, u),
            Emitter::Point(light) => light.sample(reference),
            Emitter::Spot(light) => light.sample(reference),
            Emitter::Directional(light) => Some(light.sample()),
            Emitter::Environment(light) => light.sample(u, mode.compensated),
        }
    }

    /// Density with which `sample` would produce `direction`, which reaches the emitter at
    /// `point` (ignored by the environment, which is reached at infinity).
    #[inline(always)]
    pub fn pdf_solid_angle(&self, reference: Vec3, direction: Vec3, point: Vec3, mode: SamplingMode) -> f32 {
        match self {
            Emitter::Triangle(light) => light.pdf_solid_angle(reference, direction, point, mode.triangles),
            Emitter::Sphere(light) => light.pdf_solid_angle(reference),
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) => 0.0,
            Emitter::Environment(light) => light.pdf_solid_angle(direction, mode.compensated),
        }
    }

    /// Where it is and which way it emits, for the light BVH; `None` for delta lights and the
    /// environment, which are chosen beside it.
    pub fn light_bounds(&self) -> Option<LightBounds> {
        match self {
            Emitter::Triangle(light) => Some(light.light_bounds()),
            Emitter::Sphere(light) => Some(light.light_bounds()),
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) | Emitter::Environment(_) => None,
        }
    }

    /// Bound on the rounding error of a point on the emitter (zero for delta lights and the environment).
    pub fn point_error(&self) -> f32 {
        match self {
            Emitter::Triangle(light) => light.point_error(),
            Emitter::Sphere(light) => light.point_error(),
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) | Emitter::Environment(_) => 0.0,
        }
    }

    /// Radiance leaving the emitter toward −`direction` when a ray along `direction` hits it
    /// at `point` (ignored by the environment).
    #[inline(always)]
    pub fn radiance(&self, point: Vec3, direction: Vec3) -> Rgb {
        match self {
            Emitter::Triangle(light) => light.radiance(direction),
            Emitter::Sphere(light) => light.radiance(point, direction),
            Emitter::Point(_) | Emitter::Spot(_) | Emitter::Directional(_) => Rgb::ZERO,
            Emitter::Environment(light) => light.radiance(direction),
        }
    }

    /// Emitted power in luminance units, for selecting lights in proportion to it.
    pub fn power(&self) -> f32 {
        match self {
            Emitter::Triangle(light) => light.power(),
            Emitter::Sphere(light) => light.power(),
            Emitter::Point(light) => light.power(),
            Emitter::Spot(light) => light.power(),
            Emitter::Directional(light) => light.power(),
            Emitter::Environment(light) => light.power(),
        }
    }
}
