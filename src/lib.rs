//! veach: direct illumination with multiple importance sampling over Intel Embree.

pub mod bench_rays;
pub mod bsdf;
pub mod color;
pub mod compare;
pub mod embree;
pub mod film;
pub mod frame;
pub mod integrator;
pub mod light;
pub mod metrics;
pub mod output;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod settings;
pub mod sky;
pub mod stats;
