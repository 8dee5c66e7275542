//! A render session: from a loaded scene and settings to a film, with checkpoints, parts of a
//! frame and their merge, the identity they carry, and the stats of the render.

pub mod checkpoint;
pub mod identity;
pub mod merge;
pub mod output_files;
mod render_session;
pub mod saved_render;
mod session_error;
pub mod stats;

pub use output_files::OutputFiles;
pub use render_session::{CheckpointOptions, Rendered, Session, SessionOptions, Start};
pub use session_error::{CheckpointState, SessionError, Stopped};
