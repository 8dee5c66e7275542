//! The `--stats` JSON record of one render.

use std::path::Path;

use serde::Serialize;

use crate::integrator::RayCounts;
use crate::render::RenderResult;
use crate::scene::Scene;
use crate::settings::RenderSettings;

#[derive(Debug, Clone, Serialize)]
pub struct RenderStats {
    pub scene: String,
    pub triangles: usize,
    pub method: crate::integrator::Method,
    pub heuristic: crate::integrator::HeuristicName,
    pub light_samples: u32,
    pub bsdf_samples: u32,
    pub triangle_sampling: crate::light::TriangleSampling,
    pub light_selection: crate::light::LightSelection,
    pub compensation: bool,
    pub seed: u64,
    pub threads: usize,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub passes: u32,
    pub seconds: f64,
    pub rays: RayCounts,
    pub rays_total: u64,
    pub samples_per_second: f64,
    pub rays_per_second: f64,
}

impl RenderStats {
    pub fn new(scene: &Scene, settings: &RenderSettings, threads: usize, result: &RenderResult) -> Self {
        let samples = result.film.samples as f64 * result.film.width as f64 * result.film.height as f64;
        let seconds = result.seconds.max(1e-9);
        RenderStats {
            scene: scene.path.display().to_string(),
            triangles: scene.triangle_count,
            method: settings.estimator.method,
            heuristic: settings.heuristic_name,
            light_samples: settings.estimator.counts.light,
            bsdf_samples: settings.estimator.counts.bsdf,
            triangle_sampling: settings.triangle_sampling,
            light_selection: settings.light_selection,
            compensation: settings.compensation,
            seed: settings.seed,
            threads,
            width: result.film.width,
            height: result.film.height,
            spp: result.film.samples,
            passes: result.passes,
            seconds: result.seconds,
            rays: result.rays,
            rays_total: result.rays.total(),
            samples_per_second: samples / seconds,
            rays_per_second: result.rays.total() as f64 / seconds,
        }
    }

    /// The one summary line printed after a render.
    pub fn summary(&self, output: &Path) -> String {
        format!(
            "{}: {}x{}, {} spp ({}/{}, {}+{}), {} threads: {:.2} s, {:.3} Msamples/s, {:.2} Mrays/s -> {}",
            self.scene,
            self.width,
            self.height,
            self.spp,
            format!("{:?}", self.method).to_lowercase(),
            format!("{:?}", self.heuristic).to_lowercase(),
            self.light_samples,
            self.bsdf_samples,
            self.threads,
            self.seconds,
            self.samples_per_second / 1e6,
            self.rays_per_second / 1e6,
            output.display()
        )
    }
}
