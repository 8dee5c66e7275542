//! Random numbers and warps from uniform samples to the distributions the renderer draws from.

pub mod discrete;
pub mod rng;
pub mod warp;

pub use discrete::{Discrete, DiscreteSample};
pub use rng::Rng;
