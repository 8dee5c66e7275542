//! How a light sample picks its emitter (by power or uniformly) and samples it: the light
//! sampler the integrator builds from the render settings over the scene's emitters.

use glam::{Vec2, Vec3};

use super::{Emitter, LightSample, SamplingMode};
use crate::sampling::Discrete;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum LightSelection {
    /// In proportion to each emitter's power.
    #[default]
    Power,
    Uniform,
}

/// A light sample with the emitter it came from; its pdf includes the selection probability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectedLight {
    pub emitter: usize,
    pub sample: LightSample,
}

#[derive(Debug, Clone)]
pub struct LightSampler {
    /// Over the emitters' indices; `None` without emitters.
    selection: Option<Discrete>,
    pub mode: SamplingMode,
}

impl LightSampler {
    pub fn new(emitters: &[Emitter], selection: LightSelection, mode: SamplingMode) -> Self {
        let weights: Vec<f64> = emitters
            .iter()
            .map(|e| match selection {
                LightSelection::Power => e.power() as f64,
                LightSelection::Uniform => 1.0,
            })
            .collect();
        LightSampler { selection: Discrete::new(&weights), mode }
    }

    /// `emitters` are the ones the sampler was built over.
    pub fn sample(
        &self,
        emitters: &[Emitter],
        reference: Vec3,
        u_select: f32,
        u: Vec2,
    ) -> Option<SelectedLight> {
        let chosen = self.selection.as_ref()?.sample(u_select);
        let mut sample = emitters[chosen.index].sample(reference, u, self.mode)?;
        // For a delta light (pdf 1) this leaves the discrete probability of choosing it.
        sample.pdf_solid_angle *= chosen.probability;
        Some(SelectedLight { emitter: chosen.index, sample })
    }

    /// p_light of a direction from `reference` that reached `emitters[emitter]` at `point`.
    pub fn pdf_solid_angle(
        &self,
        emitters: &[Emitter],
        emitter: usize,
        reference: Vec3,
        direction: Vec3,
        point: Vec3,
    ) -> f32 {
        let Some(selection) = &self.selection else {
            return 0.0;
        };
        selection.probability(emitter)
            * emitters[emitter].pdf_solid_angle(reference, direction, point, self.mode)
    }
}
