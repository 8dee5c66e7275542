//! The job file of `veach batch`: `[defaults]` (render settings for every job), `[[job]]`
//! (a name, a scene, its `render` overrides, optionally `parts`) and `[[grid]]` (scenes by name
//! times lists of values of render settings, expanded into one job per combination).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::scene::line_of;
use crate::settings::RenderSection;

#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Also the job's folder under the output folder.
    pub name: String,
    /// As the job file gives it, resolved against the job file's folder.
    pub scene: PathBuf,
    /// `[defaults]`, then the job's own settings over them.
    pub overrides: RenderSection,
    pub kind: JobKind,
    /// The job file's line where the job (or its grid) begins.
    pub line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum JobKind {
    /// A whole image.
    Frame,
    /// Part `index` of `of` of a frame's samples, cut on pass boundaries.
    Part { index: u32, of: u32 },
    /// The frame made of its `parts` parts, once all are rendered.
    Merge { parts: u32 },
}

/// Most parts a frame can be split into; more would be parts of a few samples each.
pub const MAX_PARTS: u32 = 4096;

/// Most jobs (frames, parts and merges) a job file may list, checked before a grid is expanded.
pub const MAX_JOBS: usize = 100_000;

/// Files of the output folder itself, which no job's folder may be named as.
const RESERVED_NAMES: [&str; 1] = [super::results_log::RESULTS_FILE];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JobFileText {
    #[serde(default)]
    defaults: RenderSection,
    #[serde(default)]
    job: Vec<Spanned<JobSection>>,
    #[serde(default)]
    grid: Vec<Spanned<GridSection>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JobSection {
    name: String,
    scene: PathBuf,
    #[serde(default)]
    render: RenderSection,
    parts: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridSection {
    /// `{scene}` and `{KEY}` stand for the scene's name and a setting's value.
    name: Option<String>,
    scenes: BTreeMap<String, PathBuf>,
    #[serde(default)]
    render: toml::Table,
    parts: Option<u32>,
}

/// One line naming the job file and, where known, its line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct JobFileError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

pub fn read_job_file(path: &Path) -> Result<Vec<Job>, JobFileError> {
    let error =
        |line: Option<usize>, message: String| JobFileError { path: path.to_path_buf(), line, message };
    let bytes =
        crate::files::input::read_regular_file(path).map_err(|m| error(None, format!("the job file {m}")))?;
    let text = String::from_utf8(bytes).map_err(|_| error(None, "the job file is not UTF-8".into()))?;
    let file: JobFileText = toml::from_str(&text)
        .map_err(|e| error(e.span().map(|s| line_of(&text, s.start)), e.message().trim().to_string()))?;
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut jobs = Vec::new();
    for section in &file.job {
        let line = line_of(&text, section.span().start);
        let job = section.get_ref();
        let overrides = file.defaults.overridden_by(&job.render);
        let frame = Job {
            name: job.name.clone(),
            scene: folder.join(&job.scene),
            overrides,
            kind: JobKind::Frame,
            line,
        };
        jobs.extend(split(frame, job.parts).map_err(|m| error(Some(line), m))?);
        if jobs.len() > MAX_JOBS {
            return Err(error(
                Some(line),
                format!("the file lists more than {MAX_JOBS} jobs (parts and merges included)"),
            ));
        }
    }
    for section in &file.grid {
        let line = line_of(&text, section.span().start);
        let expands_to = grid_jobs(section.get_ref())
            .filter(|count| jobs.len().checked_add(*count).is_some_and(|total| total <= MAX_JOBS));
        if expands_to.is_none() {
            return Err(error(
                Some(line),
                format!("the grid expands beyond {MAX_JOBS} jobs (parts and merges included)"),
            ));
        }
        for frame in
            expand_grid(section.get_ref(), &file.defaults, folder, line).map_err(|m| error(Some(line), m))?
        {
            jobs.extend(split(frame, section.get_ref().parts).map_err(|m| error(Some(line), m))?);
        }
    }
    check_names(&jobs).map_err(|(line, m)| error(Some(line), m))?;
    if jobs.is_empty() {
        return Err(error(None, "lists no jobs: add [[job]] or [[grid]] tables".into()));
    }
    Ok(jobs)
}

/// How many jobs a grid expands to, counted without expanding it; `None` beyond `usize`.
fn grid_jobs(grid: &GridSection) -> Option<usize> {
    let per_frame = match grid.parts {
        Some(of) if of > 1 => of as usize + 1,
        _ => 1,
    };
    let values = |value: &toml::Value| match value {
        toml::Value::Array(values) => values.len().max(1),
        _ => 1,
    };
    grid.render.values().map(values).try_fold(grid.scenes.len().checked_mul(per_frame)?, usize::checked_mul)
}

/// A frame as it is, or as its parts and the merge that joins them.
fn split(frame: Job, parts: Option<u32>) -> Result<Vec<Job>, String> {
    match parts {
        None | Some(1) => Ok(vec![frame]),
        Some(of) if (2..=MAX_PARTS).contains(&of) => {
            let part = |index| Job {
                name: format!("{}/part-{index}", frame.name),
                kind: JobKind::Part { index, of },
                ..frame.clone()
            };
            let mut jobs: Vec<Job> = (0..of).map(part).collect();
            jobs.push(Job { kind: JobKind::Merge { parts: of }, ..frame });
            Ok(jobs)
        }
        Some(of) => Err(format!("job {}: parts must be between 1 and {MAX_PARTS}, not {of}", frame.name)),
    }
}

/// Every combination of the grid's scenes and values, scenes first, then keys in order.
fn expand_grid(
    grid: &GridSection,
    defaults: &RenderSection,
    folder: &Path,
    line: usize,
) -> Result<Vec<Job>, String> {
    if grid.scenes.is_empty() {
        return Err("a grid needs at least one scene in scenes = { name = \"file.toml\" }".into());
    }
    let axes: Vec<(&String, Vec<toml::Value>)> = grid
        .render
        .iter()
        .map(|(key, value)| match value {
            toml::Value::Array(values) if values.is_empty() => {
                Err(format!("grid render.{key} lists no values"))
            }
            toml::Value::Array(values) => Ok((key, values.clone())),
            single => Ok((key, vec![single.clone()])),
        })
        .collect::<Result<_, _>>()?;
    let template = grid.name.clone().unwrap_or_else(|| {
        let keys: String =
            axes.iter().filter(|(_, v)| v.len() > 1).map(|(k, _)| format!("-{{{k}}}")).collect();
        format!("{{scene}}{keys}")
    });
    let mut combinations: Vec<Vec<(&String, &toml::Value)>> = vec![Vec::new()];
    for (key, values) in &axes {
        combinations = combinations
            .iter()
            .flat_map(|c| values.iter().map(move |v| [c.clone(), vec![(*key, v)]].concat()))
            .collect();
    }
    let mut jobs = Vec::new();
    for (scene_name, scene) in &grid.scenes {
        for combination in &combinations {
            let table: toml::Table = combination.iter().map(|(k, v)| ((*k).clone(), (*v).clone())).collect();
            let section: RenderSection = toml::Value::Table(table)
                .try_into()
                .map_err(|e: toml::de::Error| format!("grid render: {}", e.message().trim()))?;
            let mut name = template.replace("{scene}", scene_name);
            for (key, value) in combination {
                name = name.replace(&format!("{{{key}}}"), &typed(value));
            }
            let overrides = defaults.overridden_by(&section);
            jobs.push(Job { name, scene: folder.join(scene), overrides, kind: JobKind::Frame, line });
        }
    }
    Ok(jobs)
}

/// A value as a name shows it: `mis`, `0.5`, `true`.
fn typed(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Names are folder names: letters, digits, `.`, `_`, `-`, not starting with `.`, each once.
fn check_names(jobs: &[Job]) -> Result<(), (usize, String)> {
    let mut seen = std::collections::HashMap::new();
    for job in jobs.iter().filter(|j| !matches!(j.kind, JobKind::Part { .. })) {
        let valid = job.name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
        if job.name.is_empty() || job.name.starts_with('.') || !valid {
            let why = "a job name is a folder name: letters, digits, '.', '_' and '-', not starting with '.'";
            return Err((job.line, format!("job {:?}: {why}", job.name)));
        }
        if RESERVED_NAMES.contains(&job.name.as_str()) {
            return Err((
                job.line,
                format!("job {:?}: the output folder's own file has this name", job.name),
            ));
        }
        if let Some(first) = seen.insert(job.name.as_str(), job.line) {
            return Err((job.line, format!("job {:?}: named twice (first at line {first})", job.name)));
        }
    }
    Ok(())
}
