//! The MIS direct-illumination estimator and its weighting heuristics. Read it in this order:
//! `direct.rs` (what a camera ray's first hit gives, then the weights of light and BSDF
//! samples), `technique.rs` (the two techniques at a shading point), `shading_points.rs` (a
//! wave's shading points as arrays), `wave/` (the loop that draws every sample and traces its
//! rays, for the render and the pilot alike); then `adaptive_weights.rs` for the optimal and
//! variance-aware weights.

mod adaptive_weights;
mod direct;
mod heuristic;
mod ray_counts;
mod shading_points;
mod technique;
mod wave;

pub use adaptive_weights::{PilotStatistics, PixelWeights, Solution};
pub use direct::Estimator;
pub use heuristic::Heuristic;
// The names the estimator is chosen by, where users of the integrator look for them.
use crate::settings::{Method, SampleCounts};
pub use ray_counts::RayCounts;
pub use wave::{aligned_run, block_side, film_sample_start, run_length, PixelBlock, RayMix, Wave};
pub use wave::{WAVE_LANES, WAVE_RUN};

use crate::light::SamplingMode;
use crate::light_selection::LightSampler;
use crate::sampling::SampleSource;
use crate::scene::Scene;
use crate::settings::RenderSettings;

/// How a scene is rendered: the estimator, the light sampler and the pixel samples' source,
/// built from the settings over one scene's emitters (as pbrt-v4's integrators build their
/// light samplers).
#[derive(Debug, Clone)]
pub struct Integrator {
    pub settings: RenderSettings,
    pub estimator: Estimator,
    pub lights: LightSampler,
    pub samples: SampleSource,
}

impl Integrator {
    pub fn new(scene: &Scene, settings: RenderSettings) -> Self {
        let heuristic = Heuristic::new(settings.heuristic, settings.power, settings.cutoff);
        let estimator =
            Estimator::new(settings.method, heuristic, settings.light_samples, settings.bsdf_samples);
        let mode =
            SamplingMode { triangles: settings.triangle_sampling, compensated: settings.compensates() };
        let lights = LightSampler::new(&scene.emitters, settings.light_selection, mode);
        let samples = SampleSource::new(settings.sampler, settings.seed, settings.spp);
        Integrator { settings, estimator, lights, samples }
    }

    /// Whether the weights need a pilot: an adaptive heuristic with both techniques sampled.
    pub fn uses_pilot(&self) -> bool {
        let counts = self.estimator.counts;
        let mis = self.estimator.method == Method::Mis;
        mis && self.estimator.heuristic.is_adaptive() && counts.light > 0 && counts.bsdf > 0
    }

    /// A pixel's weights from its pilot.
    pub fn pixel_weights(&self, statistics: &PilotStatistics) -> (PixelWeights, Solution) {
        match self.estimator.heuristic {
            Heuristic::Optimal => statistics.optimal(),
            _ => statistics.variance_aware(),
        }
    }
}
