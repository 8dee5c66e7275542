//! Render settings: the scene file's `[render]` table, overridden by the command line.

use crate::integrator::{
    Estimator, Heuristic, HeuristicName, Method, DEFAULT_CUTOFF_ALPHA, DEFAULT_POWER_BETA,
};
use crate::light::{LightSelection, TriangleSampling};
use crate::scene::file::RenderSection;

#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// Pixel samples per pass.
    pub spp: u32,
    pub estimator: Estimator,
    pub heuristic_name: HeuristicName,
    pub seed: u64,
    pub triangle_sampling: TriangleSampling,
    pub light_selection: LightSelection,
    /// Compensate the environment's sampling (Karlík et al. 2019); only while BSDF sampling
    /// is used too, since compensated sampling never draws the map's dimmer parts.
    pub compensation: bool,
}

impl RenderSection {
    /// Each key of `overrides` that is set replaces this one's.
    pub fn overridden_by(&self, overrides: &RenderSection) -> RenderSection {
        RenderSection {
            spp: overrides.spp.or(self.spp),
            light_samples: overrides.light_samples.or(self.light_samples),
            bsdf_samples: overrides.bsdf_samples.or(self.bsdf_samples),
            method: overrides.method.or(self.method),
            heuristic: overrides.heuristic.or(self.heuristic),
            power: overrides.power.or(self.power),
            cutoff: overrides.cutoff.or(self.cutoff),
            seed: overrides.seed.or(self.seed),
            triangle_sampling: overrides.triangle_sampling.or(self.triangle_sampling),
            light_selection: overrides.light_selection.or(self.light_selection),
            compensation: overrides.compensation.or(self.compensation),
        }
    }
}

impl RenderSettings {
    /// Fills in the defaults (64 spp, 1 + 1 samples, MIS with the power heuristic, β = 2).
    pub fn from_section(section: &RenderSection) -> Result<Self, String> {
        let spp = section.spp.unwrap_or(64);
        let light_samples = section.light_samples.unwrap_or(1);
        let bsdf_samples = section.bsdf_samples.unwrap_or(1);
        let method = section.method.unwrap_or(Method::Mis);
        let heuristic_name = section.heuristic.unwrap_or(HeuristicName::Power);
        let power = section.power.unwrap_or(DEFAULT_POWER_BETA);
        let cutoff = section.cutoff.unwrap_or(DEFAULT_CUTOFF_ALPHA);
        if spp == 0 {
            return Err("spp must be at least 1".into());
        }
        let counts = method.sample_counts(light_samples, bsdf_samples);
        if counts.light + counts.bsdf == 0 {
            return Err(format!("method {method:?} needs at least one sample (light_samples = {light_samples}, bsdf_samples = {bsdf_samples})").to_lowercase());
        }
        if !(power.is_finite() && power > 0.0) {
            return Err(format!("power must be positive, not {power}"));
        }
        if !(cutoff.is_finite() && (0.0..=1.0).contains(&cutoff)) {
            return Err(format!("cutoff must be in [0, 1], not {cutoff}"));
        }
        let heuristic = Heuristic::new(heuristic_name, power, cutoff);
        Ok(RenderSettings {
            spp,
            estimator: Estimator::new(method, heuristic, light_samples, bsdf_samples),
            heuristic_name,
            seed: section.seed.unwrap_or(0),
            triangle_sampling: section.triangle_sampling.unwrap_or_default(),
            light_selection: section.light_selection.unwrap_or_default(),
            compensation: section.compensation.unwrap_or(true) && counts.bsdf > 0,
        })
    }
}
