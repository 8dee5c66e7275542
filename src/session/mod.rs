//! A render session: from a loaded scene and settings to a film, with checkpoints, parts,
//! merges, the identity they carry, and the stats of the render.

pub mod checkpoint;
pub mod identity;
pub mod merge;
pub mod saved_render;
pub mod stats;
