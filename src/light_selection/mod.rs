//! Light selection, beside the emitters it chooses among: which emitter a light sample comes
//! from (by a BVH over the emitters' bounds, by power or uniformly), and the light sampler that
//! picks it and samples it.

mod importance;
mod light_sampler;
mod light_split;
mod light_tree;

pub use light_sampler::LightSampler;
#[cfg(feature = "internals")]
pub use light_sampler::{EmitterChoice, SelectedLight};
#[cfg(feature = "internals")]
pub use light_tree::{LightTree, TreeChoice};

/// How a light sample picks its emitter, as the `light_selection` setting names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightSelection {
    /// By a BVH over the emitters, by their importance as seen from the shading point.
    #[default]
    Bvh,
    /// In proportion to each emitter's power.
    Power,
    Uniform,
}
