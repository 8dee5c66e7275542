//! Rendering a frame: tiles and waves over the thread pool, the MIS pilot, and the film the
//! passes add to.

pub mod accumulation;
pub mod film;
mod passes;
pub mod pilot;

pub use passes::*;
