//! Random numbers and warps from uniform samples to the distributions the renderer draws from.

pub mod rng;
pub mod warp;

pub use rng::Rng;
