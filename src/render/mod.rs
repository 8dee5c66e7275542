//! Rendering a frame: passes of tiles over the thread pool, waves of pixel samples, the MIS
//! pilot, and the film the passes add to.

pub mod accumulation;
pub mod film;
mod passes;
pub mod pilot;
pub mod sample_plan;
pub mod tiles;

pub use passes::{render_plan, RenderControl, RenderError, RenderResult};
pub use sample_plan::SamplePlan;
pub use tiles::record_rays;
