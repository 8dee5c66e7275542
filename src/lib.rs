//! veach: direct illumination with multiple importance sampling over Intel Embree.
//!
//! A program that renders uses the items below: load a scene, resolve its settings, run a
//! `Session`, write what it rendered. The command line's other tools are the public modules
//! `batch`, `compare`, `measure` and `mesh`. ARCHITECTURE.md, "The public surface", lists it all.
#![deny(unsafe_code)]
#![warn(clippy::undocumented_unsafe_blocks)]

// The layers below the surface: private, but public under the `internals` feature, which only
// veach's own tests turn on (they are a crate of their own and test the layers directly).
#[cfg(feature = "internals")]
pub mod bsdf;
#[cfg(not(feature = "internals"))]
mod bsdf;
#[cfg(feature = "internals")]
pub mod embree;
#[cfg(not(feature = "internals"))]
mod embree;
#[cfg(feature = "internals")]
pub mod files;
#[cfg(not(feature = "internals"))]
mod files;
#[cfg(feature = "internals")]
pub mod integrator;
#[cfg(not(feature = "internals"))]
mod integrator;
#[cfg(feature = "internals")]
pub mod light;
#[cfg(not(feature = "internals"))]
mod light;
#[cfg(feature = "internals")]
pub mod light_selection;
#[cfg(not(feature = "internals"))]
mod light_selection;
#[cfg(feature = "internals")]
pub mod math;
#[cfg(not(feature = "internals"))]
mod math;
#[cfg(feature = "internals")]
pub mod process;
#[cfg(not(feature = "internals"))]
mod process;
#[cfg(feature = "internals")]
pub mod render;
#[cfg(not(feature = "internals"))]
mod render;
#[cfg(feature = "internals")]
pub mod sampling;
#[cfg(not(feature = "internals"))]
mod sampling;
#[cfg(feature = "internals")]
pub mod scene;
#[cfg(not(feature = "internals"))]
mod scene;
#[cfg(feature = "internals")]
pub mod session;
#[cfg(not(feature = "internals"))]
mod session;
#[cfg(feature = "internals")]
pub mod settings;
#[cfg(not(feature = "internals"))]
mod settings;
#[cfg(feature = "internals")]
pub mod simd;
#[cfg(not(feature = "internals"))]
mod simd;
#[cfg(feature = "internals")]
pub mod texture;
#[cfg(not(feature = "internals"))]
mod texture;
#[cfg(feature = "internals")]
pub mod tracer;
#[cfg(not(feature = "internals"))]
mod tracer;

pub mod batch;
pub mod compare;
pub mod measure;
pub mod mesh;

// The surface, by what a program does with it.
// Loading scenes: veach scene files and Mitsuba 3 XML.
pub use crate::scene::mitsuba::{
    import_scene, is_mitsuba, load_scene_file, ImportError, ImportOptions, Imported,
};
pub use crate::scene::{FileSettings, LoadOptions, LoadedScene, Origin, Scene, SceneError, SettingsError};
// The settings of a render, each declared once, and the kernels' instruction set.
pub use crate::light::TriangleSampling;
pub use crate::light_selection::LightSelection;
pub use crate::sampling::Sampler;
pub use crate::settings::{HeuristicName, InvalidSetting, Method, RenderSection, RenderSettings, MAX_SPP};
pub use crate::simd::Isa;
pub use crate::tracer::{Bvh, BACKEND_MAJOR_VERSION};
// Lighting a program may build itself.
pub use crate::light::sky::SkyOptions;
pub use crate::light::{EnvironmentLight, EnvironmentMap, Interpolation, MapError};
// Running a render, stopping it and hearing how it goes.
pub use crate::integrator::WAVE_RUN;
pub use crate::process::cancel::Cancel;
pub use crate::process::progress::{Progress, ProgressReporter};
pub use crate::render::film::Film;
pub use crate::render::{record_rays, RenderControl, RenderResult, SamplePlan};
pub use crate::session::stats::RenderStats;
pub use crate::session::{
    CheckpointOptions, CheckpointState, OutputFiles, Rendered, Session, SessionError, SessionOptions, Start,
    Stopped,
};
// Checkpoints and parts of a frame.
pub use crate::files::content_hash::hash_bytes;
pub use crate::session::checkpoint::{read_checkpoint, CheckpointError};
pub use crate::session::merge::{merge_parts, read_parts, MergeError, Part};
pub use crate::session::saved_render::{SavedKind, SavedRender};
// The image, and the files and limits around it.
pub use crate::files::image_file::{read_exr, write_exr};
pub use crate::files::input::one_line;
pub use crate::files::outputs::{
    check_folder_holds_no_inputs, check_not_inputs, check_writable, is_special_file,
    remove_stale_temporaries, same_file, write_atomically,
};
pub use crate::math::limits;
pub use crate::process::memory::check_fits;
pub use crate::process::temporaries::remove_all_temporaries;
