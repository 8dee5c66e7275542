//! Safe wrappers over Embree; the only module of veach with `unsafe`.
#![allow(unsafe_code)]

mod device;
mod error;
mod geometry;
mod query;
mod ray;
mod scene;
pub(crate) mod sys;
mod thread;

pub use device::Device;
pub use error::EmbreeError;
pub use geometry::Sphere;
pub use query::Coherence;
pub use ray::{GeometryId, Hit, Ray, RAY_MASK};
pub use scene::{Scene, SceneBuilder};
pub use sys::EMBREE_MAJOR;
pub use thread::{enable_flush_to_zero, tracing_thread_pool};
