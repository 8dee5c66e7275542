//! Random numbers and warps from uniform samples to the distributions the renderer draws from.

pub mod discrete;
pub mod distribution2d;
pub mod lane_samplers;
pub mod pixel_sampler;
pub mod rng;
mod sampler;
pub mod sobol;
mod technique_values;
pub mod warp;

pub use discrete::Discrete;
#[cfg(feature = "internals")]
pub use discrete::DiscreteSample;
pub use distribution2d::Distribution2D;
#[cfg(feature = "internals")]
pub use distribution2d::PlanarSample;
pub use lane_samplers::LaneSamplers;
pub use pixel_sampler::PixelSampler;
pub use rng::Rng;
pub use sampler::{SampleSource, Sampler};
#[cfg(feature = "internals")]
pub use technique_values::PointValues;
pub use technique_values::{BsdfValues, LightValues, LobeValue, TechniqueValues};
