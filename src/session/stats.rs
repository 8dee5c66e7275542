//! The `--stats` JSON record of one render: the settings it used and what it measured.

use std::path::Path;

use serde::Serialize;

use crate::integrator::{Integrator, RayCounts};
use crate::render::pilot::PilotReport;
use crate::render::{RenderControl, RenderResult};
use crate::scene::{LoadReport, Scene};
use crate::settings::{value_name, RenderSettings};
use crate::simd::{cpu_model, Isa};

#[derive(Debug, Clone, Serialize)]
pub struct RenderStats {
    pub scene: String,
    pub triangles: usize,
    /// As given, with the defaults filled in.
    pub settings: RenderSettings,
    /// Samples of each technique per pixel sample, once the method has dropped unused ones.
    pub light_samples: u32,
    pub bsdf_samples: u32,
    /// Whether the environment's sampling was compensated (only while BSDF sampling is used).
    pub compensated: bool,
    pub threads: usize,
    /// The instruction-set level the tile kernels ran with (`x86-64`, `x86-64-v3`, `x86-64-v4`).
    pub kernels: &'static str,
    /// The highest level this CPU has, and its model name.
    pub cpu_level: &'static str,
    pub cpu_model: String,
    pub width: u32,
    pub height: u32,
    /// Pixel samples in all passes.
    pub spp: u32,
    pub passes: u32,
    pub seconds: f64,
    pub rays: RayCounts,
    pub rays_total: u64,
    pub samples_per_second: f64,
    pub rays_per_second: f64,
    /// Reading the scene's files and building its BVHs, before the render.
    pub load: LoadReport,
    /// Building the light selection (the light BVH with `light_selection = "bvh"`).
    pub light_selection_seconds: f64,
    /// The pilot of the optimal and variance-aware weights: its samples, pixels and fallbacks.
    pub mis_pilot: Option<PilotReport>,
    /// The process's peak resident memory, loading included (Linux only).
    pub peak_memory_bytes: Option<u64>,
    /// A path-traced Mitsuba scene rendered as its direct illumination (`--direct-only`).
    pub direct_only: bool,
}

impl RenderStats {
    pub fn new(
        scene: &Scene,
        integrator: &Integrator,
        control: &RenderControl,
        result: &RenderResult,
    ) -> Self {
        let samples = result.film.samples as f64 * result.film.width as f64 * result.film.height as f64;
        let seconds = result.seconds.max(1e-9);
        RenderStats {
            scene: scene.path.display().to_string(),
            triangles: scene.triangle_count,
            settings: integrator.settings,
            light_samples: integrator.estimator.counts.light,
            bsdf_samples: integrator.estimator.counts.bsdf,
            compensated: integrator.lights.mode.compensated && scene.environment.is_some(),
            threads: control.threads,
            kernels: control.isa.name(),
            cpu_level: Isa::detected().name(),
            cpu_model: cpu_model(),
            width: result.film.width,
            height: result.film.height,
            spp: result.film.samples,
            passes: result.passes,
            seconds: result.seconds,
            rays: result.rays,
            rays_total: result.rays.total(),
            samples_per_second: samples / seconds,
            rays_per_second: result.rays.total() as f64 / seconds,
            load: scene.load,
            light_selection_seconds: integrator.lights.build_seconds,
            mis_pilot: result.pilot,
            peak_memory_bytes: crate::process::memory::peak_resident_bytes(),
            direct_only: false,
        }
    }

    /// The one summary line printed after a render.
    pub fn summary(&self, output: &Path) -> String {
        format!(
            "{}: {}x{}, {} spp ({}/{}, {}+{}, {}), {} threads, {}: {:.2} s, {:.3} Msamples/s, {:.2} Mrays/s; load {:.2} s + build {:.2} s, peak {} -> {}",
            self.scene,
            self.width,
            self.height,
            self.spp,
            value_name(self.settings.method),
            value_name(self.settings.heuristic),
            self.light_samples,
            self.bsdf_samples,
            value_name(self.settings.sampler),
            self.threads,
            self.kernels,
            self.seconds,
            self.samples_per_second / 1e6,
            self.rays_per_second / 1e6,
            self.load.read_seconds,
            self.load.build_seconds,
            self.peak_memory_bytes.map_or("unknown".to_string(), |b| format!("{:.0} MB", b as f64 / 1e6)),
            output.display()
        ) + if self.direct_only { "; the direct illumination of a path-traced scene (--direct-only)" } else { "" }
    }
}
