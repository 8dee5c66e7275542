//! The scene's tracer: the only owner of Embree's scenes. Everything above it asks for the
//! closest hit, for occlusion, or for the first emitter along a ray, one ray or many at once,
//! and never names an Embree type.

mod build;
mod bvh;
mod scene_tracer;
mod spheres;
pub mod throughput;

pub use build::TracerBuilder;
pub use bvh::Bvh;
pub use scene_tracer::{thread_pool, BvhMemory, Tracer, TracerError, BACKEND_MAJOR_VERSION};
pub use spheres::MAX_ANALYTIC_SPHERES;
