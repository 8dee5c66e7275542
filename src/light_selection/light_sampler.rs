//! The light sampler the integrator builds from the render settings over the scene's
//! emitters: it picks a light sample's emitter (by the light BVH, by power or uniformly) and
//! samples it.

use glam::Vec3;

use super::light_tree::LightTree;
use super::LightSelection;
use crate::light::{BoundedLight, Emitter, LightSample, Receiver, SamplingMode};
use crate::math::float_error::ONE_BELOW;
use crate::sampling::{Discrete, LightValues};

/// An emitter chosen for a light sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmitterChoice {
    pub emitter: usize,
    pub probability: f32,
    /// Where the selection value fell within the emitter's share, rescaled to [0, 1).
    pub remapped: f32,
}

/// A light sample with the emitter it came from; its pdf includes the selection probability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectedLight {
    pub emitter: usize,
    pub sample: LightSample,
}

#[derive(Debug, Clone)]
pub struct LightSampler {
    selector: Option<Selector>,
    pub mode: SamplingMode,
    /// How long building the selection took (the light BVH, or the table).
    pub build_seconds: f64,
}

#[derive(Debug, Clone)]
enum Selector {
    /// Fixed probabilities over the emitters' indices.
    Table(Discrete),
    Tree(TreeSelector),
}

/// The light BVH over the emitters with bounds; points and the environment beside it, each
/// with the probability the tree has as a whole (as pbrt-v4 treats infinite lights).
#[derive(Debug, Clone)]
struct TreeSelector {
    tree: Option<LightTree>,
    beside: Vec<usize>,
    /// Per emitter: whether it is chosen beside the tree.
    is_beside: Vec<bool>,
    beside_probability: f32,
}

impl LightSampler {
    pub fn new(emitters: &[Emitter], selection: LightSelection, mode: SamplingMode) -> Self {
        let weight = |e: &Emitter| match selection {
            LightSelection::Power => e.power() as f64,
            _ => 1.0,
        };
        let start = std::time::Instant::now();
        let selector = match selection {
            // One emitter is chosen with probability one: no importance decides anything.
            LightSelection::Bvh if emitters.len() > 1 => {
                TreeSelector::new(emitters).map(Selector::fixed_or_tree)
            }
            _ => Discrete::new(&emitters.iter().map(weight).collect::<Vec<_>>()).map(Selector::Table),
        };
        LightSampler { selector, mode, build_seconds: start.elapsed().as_secs_f64() }
    }

    /// An emitter for a light sample from `receiver`, and the probability of choosing it.
    #[inline(always)]
    pub fn select(&self, receiver: Receiver, u_select: f32) -> Option<EmitterChoice> {
        match self.selector.as_ref()? {
            Selector::Table(table) => {
                let chosen = table.sample(u_select);
                Some(EmitterChoice {
                    emitter: chosen.index,
                    probability: chosen.probability,
                    remapped: chosen.remapped,
                })
            }
            Selector::Tree(tree) => tree.choose(receiver, u_select),
        }
    }

    /// The probability that `select` from `receiver` chooses `emitter`.
    #[inline(always)]
    pub fn selection_probability(&self, receiver: Receiver, emitter: usize) -> f32 {
        match &self.selector {
            None => 0.0,
            Some(Selector::Table(table)) => table.probability(emitter),
            Some(Selector::Tree(tree)) => tree.probability(receiver, emitter),
        }
    }

    /// `emitters` are the ones the sampler was built over.
    #[inline(always)]
    pub fn sample(
        &self,
        emitters: &[Emitter],
        receiver: Receiver,
        values: LightValues,
    ) -> Option<SelectedLight> {
        let choice = self.select(receiver, values.select)?;
        let u = values.point_after(choice.remapped);
        let mut sample = emitters[choice.emitter].sample(receiver.point, u, self.mode)?;
        // For a delta light (pdf 1) this leaves the discrete probability of choosing it.
        sample.pdf_solid_angle *= choice.probability;
        Some(SelectedLight { emitter: choice.emitter, sample })
    }

    /// p_light of a direction from the receiver that reached `emitters[emitter]` at `point`.
    #[inline(always)]
    pub fn pdf_solid_angle(
        &self,
        emitters: &[Emitter],
        emitter: usize,
        receiver: Receiver,
        direction: Vec3,
        point: Vec3,
    ) -> f32 {
        let probability = self.selection_probability(receiver, emitter);
        if probability == 0.0 {
            return 0.0;
        }
        probability * emitters[emitter].pdf_solid_angle(receiver.point, direction, point, self.mode)
    }
}

impl Selector {
    /// A table where the tree's choice is the same from every receiver, so that a scene with
    /// one quad light pays for no tree walk per sample; else the tree.
    fn fixed_or_tree(tree: TreeSelector) -> Selector {
        let fixed =
            tree.tree.as_ref().filter(|_| tree.beside.is_empty()).and_then(LightTree::fixed_probabilities);
        let Some(fixed) = fixed else { return Selector::Tree(tree) };
        let mut weights = vec![0.0; tree.is_beside.len()];
        fixed.iter().for_each(|&(emitter, probability)| weights[emitter] = probability as f64);
        Discrete::new(&weights).map_or(Selector::Tree(tree), Selector::Table)
    }
}

impl TreeSelector {
    fn new(emitters: &[Emitter]) -> Option<Self> {
        if emitters.is_empty() {
            return None;
        }
        let bounded: Vec<BoundedLight> = emitters
            .iter()
            .enumerate()
            .filter_map(|(emitter, e)| e.light_bounds().map(|bounds| BoundedLight { emitter, bounds }))
            .collect();
        let is_beside: Vec<bool> = emitters.iter().map(|e| e.light_bounds().is_none()).collect();
        let beside: Vec<usize> = (0..emitters.len()).filter(|&i| is_beside[i]).collect();
        let tree = LightTree::build(bounded, emitters.len());
        let shares = beside.len() + tree.is_some() as usize;
        let beside_probability = 1.0 / shares as f32;
        Some(TreeSelector { tree, beside, is_beside, beside_probability })
    }

    #[inline(always)]
    fn tree_probability(&self) -> f32 {
        1.0 - self.beside.len() as f32 * self.beside_probability
    }

    #[inline(always)]
    fn choose(&self, receiver: Receiver, u: f32) -> Option<EmitterChoice> {
        let beside_total = self.beside.len() as f32 * self.beside_probability;
        if u < beside_total || self.tree.is_none() {
            let scaled = u / self.beside_probability;
            let index = (scaled as usize).min(self.beside.len() - 1);
            let remapped = (scaled - index as f32).clamp(0.0, ONE_BELOW);
            return Some(EmitterChoice {
                emitter: self.beside[index],
                probability: self.beside_probability,
                remapped,
            });
        }
        let tree_probability = self.tree_probability();
        let remapped = ((u - beside_total) / tree_probability).min(ONE_BELOW);
        let choice = self.tree.as_ref()?.sample(receiver, remapped)?;
        Some(EmitterChoice {
            emitter: choice.emitter,
            probability: choice.probability * tree_probability,
            remapped: choice.remapped,
        })
    }

    #[inline(always)]
    fn probability(&self, receiver: Receiver, emitter: usize) -> f32 {
        match (self.is_beside.get(emitter), &self.tree) {
            (Some(true), _) => self.beside_probability,
            (Some(false), Some(tree)) => tree.probability(receiver, emitter) * self.tree_probability(),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::TriangleLight;

    fn triangle(vertices: [Vec3; 3]) -> Emitter {
        Emitter::Triangle(TriangleLight::new(vertices, Vec3::ONE).unwrap())
    }

    #[test]
    fn a_quad_light_is_chosen_from_a_table_and_lights_apart_from_the_tree() {
        let corners = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::Z];
        let quad = [[corners[0], corners[2], corners[1]], [corners[0], corners[3], corners[2]]].map(triangle);
        let sampler = LightSampler::new(&quad, LightSelection::Bvh, SamplingMode::default());
        assert!(matches!(sampler.selector, Some(Selector::Table(_))));
        let facing_apart = [[Vec3::ZERO, Vec3::X, Vec3::Y], [Vec3::Z, Vec3::Z + Vec3::Y, Vec3::Z + Vec3::X]];
        let apart = facing_apart.map(triangle);
        let sampler = LightSampler::new(&apart, LightSelection::Bvh, SamplingMode::default());
        assert!(matches!(sampler.selector, Some(Selector::Tree(_))), "their importances differ by receiver");
    }
}
