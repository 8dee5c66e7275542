//! The one render flow of every command: from a loaded scene and resolved settings to a film,
//! starting fresh or from a checkpoint, saving checkpoints after passes, stopping when its
//! token is cancelled, and writing its image, part and stats together.

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::checkpoint::{continue_from, resume, CheckpointWriter};
use super::identity::RenderIdentity;
use super::output_files::OutputFiles;
use super::saved_render::{SavedKind, SavedRender};
use super::session_error::{CheckpointState, SessionError, Stopped};
use super::stats::RenderStats;
use crate::integrator::Integrator;
use crate::render::accumulation::Accumulation;
use crate::render::{render_plan, RenderControl, RenderError, RenderResult, SamplePlan};
use crate::scene::Scene;
use crate::settings::RenderSettings;

/// Where a session's samples start.
#[derive(Debug, Default)]
pub enum Start {
    #[default]
    Fresh,
    /// From a checkpoint read beforehand (from `path`); one of another render is refused.
    Resume { path: PathBuf, saved: Box<SavedRender> },
    /// From the checkpoint at `path` if one of this render is there, else fresh.
    ResumeIfThere(PathBuf),
}

/// Saving the render's sums after its passes.
#[derive(Debug, Clone)]
pub struct CheckpointOptions {
    pub path: PathBuf,
    /// At most this often; after every pass when `None`.
    pub every: Option<Duration>,
}

/// How a session renders, besides the scene and the settings.
#[derive(Debug, Default)]
pub struct SessionOptions {
    pub plan: Option<SamplePlan>,
    pub control: RenderControl,
    pub start: Start,
    pub checkpoint: Option<CheckpointOptions>,
    /// Keep the finished render as a part of its frame (for a merge).
    pub part: bool,
    /// The hash of the scene's files, when the caller already knows it.
    pub scene_hash: Option<u64>,
}

/// A render ready to run: the integrator built from the settings, the sums it starts from,
/// and who saves its checkpoints.
pub struct Session<'a> {
    scene: &'a Scene,
    integrator: Integrator,
    plan: SamplePlan,
    control: RenderControl,
    start: Accumulation,
    identity: Option<RenderIdentity>,
    writer: Option<CheckpointWriter>,
    part: bool,
}

/// A finished render: its film and stats, and its part of the frame when one was asked for.
pub struct Rendered {
    pub result: RenderResult,
    pub stats: RenderStats,
    pub part: Option<SavedRender>,
    writer: Option<CheckpointWriter>,
}

impl<'a> Session<'a> {
    pub fn new(
        scene: &'a Scene,
        settings: RenderSettings,
        options: SessionOptions,
    ) -> Result<Self, SessionError> {
        let plan =
            options.plan.unwrap_or(SamplePlan::whole(&settings, options.control.time_budget.is_some()));
        let identity = identity(scene, &settings, &options)?;
        let start = starting_sums(options.start, identity.as_ref(), &plan)?;
        let writer = match (options.checkpoint, &identity) {
            (Some(checkpoint), Some(identity)) => {
                Some(CheckpointWriter::new(&checkpoint.path, identity.clone(), checkpoint.every))
            }
            _ => None,
        };
        let integrator = Integrator::new(scene, settings);
        let control = options.control;
        Ok(Session { scene, integrator, plan, control, start, identity, writer, part: options.part })
    }

    /// Renders what the plan lacks; a cancelled render first saves its checkpoint.
    pub fn run(self) -> Result<Rendered, SessionError> {
        let Session { scene, integrator, plan, control, start, identity, mut writer, part } = self;
        let after_pass = |a: &Accumulation| writer.as_mut().map_or(Ok(()), |w| w.after_pass(a));
        let accumulation = match render_plan(scene, &integrator, &control, plan, start, after_pass) {
            Err(RenderError::Interrupted(saved)) => return Err(stopped(writer.as_mut(), &saved)),
            other => other?,
        };
        let result = RenderResult::new(&accumulation, scene.camera.width(), scene.camera.height());
        let stats = RenderStats::new(scene, &integrator, &control, &result);
        let part = match (part, identity) {
            (true, Some(identity)) => Some(SavedRender { kind: SavedKind::Partial, identity, accumulation }),
            _ => None,
        };
        Ok(Rendered { result, stats, part, writer })
    }
}

/// What checkpoints and parts carry: needed only when the session saves or reads one.
fn identity(
    scene: &Scene,
    settings: &RenderSettings,
    options: &SessionOptions,
) -> Result<Option<RenderIdentity>, SessionError> {
    let needed = options.checkpoint.is_some() || options.part || !matches!(options.start, Start::Fresh);
    Ok(match (needed, options.scene_hash) {
        (false, _) => None,
        (true, Some(hash)) => Some(RenderIdentity::with_scene_hash(scene, settings, hash)?),
        (true, None) => Some(RenderIdentity::new(scene, settings)?),
    })
}

/// The sums the session starts from: a checkpoint's, or none.
fn starting_sums(
    start: Start,
    identity: Option<&RenderIdentity>,
    plan: &SamplePlan,
) -> Result<Accumulation, SessionError> {
    Ok(match (start, identity) {
        (Start::Resume { path, saved }, Some(identity)) => continue_from(*saved, &path, identity, plan)?,
        (Start::ResumeIfThere(path), Some(identity)) if path.exists() => {
            // A checkpoint of another version of the render is started over.
            resume(&path, identity, plan).unwrap_or_else(|_| Accumulation::new(plan.start))
        }
        _ => Accumulation::new(plan.start),
    })
}

fn cannot_write(path: &Path, cause: std::io::Error) -> SessionError {
    SessionError::Write { path: path.to_path_buf(), cause }
}

/// The passes finished before a stop go to the checkpoint, if there is one.
fn stopped(writer: Option<&mut CheckpointWriter>, saved: &Accumulation) -> SessionError {
    let checkpoint = match writer {
        None => CheckpointState::None,
        Some(writer) => match writer.write(saved) {
            Ok(()) => CheckpointState::Saved(writer.path.clone()),
            Err(error) => CheckpointState::Failed(error),
        },
    };
    let Accumulation { start, end, passes, seconds, .. } = *saved;
    SessionError::Stopped(Box::new(Stopped { start, end, passes, seconds, checkpoint }))
}

impl Rendered {
    /// Writes the part (when there is one, else the image) and the stats all at once, then
    /// removes the checkpoint the finished render no longer needs.
    pub fn write(&self, files: &OutputFiles) -> Result<(), SessionError> {
        let mut outputs = crate::files::outputs::Outputs::new();
        match (&files.part, &self.part) {
            (Some(path), Some(part)) => {
                let bytes = part.to_bytes().map_err(|cause| cannot_write(path, cause))?;
                outputs.write(path, &bytes).map_err(|cause| cannot_write(path, cause))?;
            }
            _ => files.stage_image(&mut outputs, &self.result.film)?,
        }
        if let Some(path) = &files.stats {
            let json = serde_json::to_string_pretty(&self.stats).map_err(|e| cannot_write(path, e.into()))?;
            outputs.write(path, json.as_bytes()).map_err(|cause| cannot_write(path, cause))?;
        }
        outputs.commit().map_err(SessionError::Commit)?;
        if let Some(writer) = &self.writer {
            writer.remove()?;
        }
        Ok(())
    }
}
