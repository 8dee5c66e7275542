//! Why a job failed: the one line `results.jsonl` and the batch's report give it.

use std::path::PathBuf;

use super::results_log::LogError;
use crate::files::input::InputError;
use crate::render::sample_plan::PlanError;
use crate::scene::SettingsError;
use crate::session::merge::MergeError;
use crate::session::SessionError;

#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error("{}: cannot create: {cause}", path.display())]
    CreateDir { path: PathBuf, cause: std::io::Error },
    #[error("{}: cannot lock the job there: {cause}", path.display())]
    Lock { path: PathBuf, cause: std::io::Error },
    /// The scene of the job's group did not load, or its files could not be hashed.
    #[error("{0}")]
    SceneUnavailable(String),
    #[error(transparent)]
    Settings(#[from] SettingsError),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    Session(#[from] SessionError),
    #[error(transparent)]
    Merge(#[from] MergeError),
    #[error("{}: {cause}", path.display())]
    Input { path: PathBuf, cause: InputError },
    #[error("{}: cannot write: {cause}", path.display())]
    Write { path: PathBuf, cause: std::io::Error },
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    OutputIsInput(#[from] crate::files::outputs::OutputIsInput),
    /// Stopped, and its checkpoint could not be saved.
    #[error("{0}")]
    Stopped(String),
}
