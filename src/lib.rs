//! veach: direct illumination with multiple importance sampling over Intel Embree.

pub mod bench_rays;
pub mod bsdf;
pub mod color;
pub mod embree;
pub mod frame;
pub mod light;
pub mod output;
pub mod sampling;
pub mod scene;
