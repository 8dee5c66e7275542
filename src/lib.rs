//! veach: direct illumination with multiple importance sampling over Intel Embree.
#![deny(unsafe_code)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod batch;
pub mod bsdf;
pub mod compare;
pub mod embree;
pub mod files;
pub mod integrator;
pub mod light;
pub mod math;
pub mod measure;
pub mod mesh;
pub mod process;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod session;
pub mod settings;
pub mod simd;
pub mod texture;
pub mod tracer;
