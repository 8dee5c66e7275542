//! The MIS direct-illumination estimator and its weighting heuristics.

mod direct;
mod heuristic;
mod technique;
mod wavefront;

pub use direct::Estimator;
pub use heuristic::Heuristic;
// The names the estimator is chosen by, where users of the integrator look for them.
pub use crate::settings::{HeuristicName, Method, SampleCounts};
pub use technique::{PendingBsdf, PendingLight, RayCounts, ShadingPoint, TechniqueSample};
pub use wavefront::{RayMix, Wave};

use crate::color::Rgb;
use crate::embree::Ray;
use crate::light::{LightSampler, SamplingMode};
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::settings::RenderSettings;

/// How a scene is rendered: the estimator and the light sampler, built from the settings
/// over one scene's emitters (as pbrt-v4's integrators build their light samplers).
#[derive(Debug, Clone)]
pub struct Integrator {
    pub settings: RenderSettings,
    pub estimator: Estimator,
    pub lights: LightSampler,
}

impl Integrator {
    pub fn new(scene: &Scene, settings: RenderSettings) -> Self {
        let heuristic = Heuristic::new(settings.heuristic, settings.power, settings.cutoff);
        let estimator =
            Estimator::new(settings.method, heuristic, settings.light_samples, settings.bsdf_samples);
        let mode =
            SamplingMode { triangles: settings.triangle_sampling, compensated: settings.compensates() };
        let lights = LightSampler::new(&scene.emitters, settings.light_selection, mode);
        Integrator { settings, estimator, lights }
    }

    /// Radiance arriving along a camera ray.
    pub fn radiance(&self, scene: &Scene, ray: &Ray, rng: &mut Rng, rays: &mut RayCounts) -> Rgb {
        self.estimator.radiance(scene, &self.lights, ray, rng, rays)
    }
}
