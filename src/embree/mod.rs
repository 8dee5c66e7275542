//! Safe wrappers over Embree; the only module of veach with `unsafe`.
#![allow(unsafe_code)]

mod build;
mod device;
mod error;
mod geometry;
mod query;
mod ray;
mod scene;
pub(crate) mod sys;
mod thread;

pub use build::{BuildOptions, BuildQuality};
pub use device::{Device, MemoryUse};
pub use error::EmbreeError;
pub use query::Coherence;
pub use ray::RAY_MASK;
pub use scene::{Scene, SceneBuilder};
pub use sys::EMBREE_MAJOR;
pub use thread::{enable_flush_to_zero, tracing_thread_pool};
