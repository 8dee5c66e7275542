//! The scene's tracer: the only owner of Embree's scenes. Everything above it asks for the
//! closest hit, for occlusion, or for the first emitter along a ray, one ray or many at once,
//! and never names an Embree type.

mod bvh;
mod emitter_triangles;
mod ray_lanes;
mod scene_tracer;
mod spheres;
pub mod throughput;
mod tracer_builder;

pub use bvh::Bvh;
#[cfg(feature = "internals")]
pub use emitter_triangles::MAX_ANALYTIC_TRIANGLES;
#[cfg(feature = "internals")]
pub use scene_tracer::BvhMemory;
pub use scene_tracer::{thread_pool, Tracer, TracerError, BACKEND_MAJOR_VERSION};
#[cfg(feature = "internals")]
pub use spheres::MAX_ANALYTIC_SPHERES;
pub use tracer_builder::TracerBuilder;
