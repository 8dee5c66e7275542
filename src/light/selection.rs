//! The scene's emitters and how one is chosen per light sample (by power or uniformly).

use glam::{Vec2, Vec3};

use super::{Emitter, LightSample, TriangleSampling};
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
pub struct LightSet {
    pub emitters: Vec<Emitter>,
    /// Index of the environment among `emitters`, if the scene has one.
    pub environment: Option<usize>,
    selection: Option<Discrete>,
    pub triangle_sampling: TriangleSampling,
}

impl LightSet {
    pub fn new(
        emitters: Vec<Emitter>,
        selection: LightSelection,
        triangle_sampling: TriangleSampling,
    ) -> Self {
        let weights: Vec<f64> = emitters
            .iter()
            .map(|e| match selection {
                LightSelection::Power => e.power() as f64,
                LightSelection::Uniform => 1.0,
            })
            .collect();
        LightSet {
            selection: Discrete::new(&weights),
            environment: emitters.iter().position(|e| matches!(e, Emitter::Environment(_))),
            emitters,
            triangle_sampling,
        }
    }

    pub fn sample(&self, reference: Vec3, u_select: f32, u: Vec2) -> Option<SelectedLight> {
        let chosen = self.selection.as_ref()?.sample(u_select);
        let mut sample = self.emitters[chosen.index].sample(reference, u, self.triangle_sampling)?;
        // For a delta light (pdf 1) this leaves the discrete probability of choosing it.
        sample.pdf_solid_angle *= chosen.probability;
        Some(SelectedLight { emitter: chosen.index, sample })
    }

    /// p_light of a direction from `reference` that reached `emitter` at `point`.
    pub fn pdf_solid_angle(&self, emitter: usize, reference: Vec3, direction: Vec3, point: Vec3) -> f32 {
        let Some(selection) = &self.selection else {
            return 0.0;
        };
        selection.probability(emitter)
            * self.emitters[emitter].pdf_solid_angle(reference, direction, point, self.triangle_sampling)
    }
}
