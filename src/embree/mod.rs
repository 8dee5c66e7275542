//! Safe wrappers over Embree; the only module of veach with `unsafe`.
#![allow(unsafe_code)]

mod build_options;
mod device;
mod error;
mod geometry;
mod query;
mod ray;
mod scene;
pub(crate) mod sys;
mod thread;

pub use build_options::{BuildOptions, BuildQuality};
pub use device::Device;
#[cfg(feature = "internals")]
pub use device::MemoryUse;
pub use error::EmbreeError;
pub use query::Coherence;
#[cfg(feature = "internals")]
pub use ray::RAY_MASK;
pub use scene::{Scene, SceneBuilder};
pub use sys::EMBREE_MAJOR;
#[cfg(feature = "internals")]
pub use thread::enable_flush_to_zero;
pub use thread::tracing_thread_pool;
