//! Random numbers and warps from uniform samples to the distributions the renderer draws from.

pub mod discrete;
pub mod distribution2d;
pub mod lane_samplers;
pub mod pixel_sampler;
pub mod rng;
pub mod sobol;
pub mod warp;

pub use discrete::{Discrete, DiscreteSample};
pub use distribution2d::{Distribution2D, PlanarSample};
pub use lane_samplers::LaneSamplers;
pub use pixel_sampler::{
    BsdfValues, LightValues, LobeValue, PixelSampler, PointValues, SampleSource, Sampler, TechniqueValues,
};
pub use rng::Rng;
