//! From a scene file to a render-ready `Scene`: each section read by its file in `load/`, then
//! the tracer built over what they made.

use std::path::Path;

use glam::{Affine3A, Vec3};
use toml::Spanned;

use instances::PrototypeMeshes;

use super::error::{line_of, SceneError};
use super::file::SceneFile;
use super::{Camera, FileSettings, LoadReport, LoadedScene, Scene, Shape, SurfaceMaterial};
use crate::light::{DirectionalLight, Emitter, EnvironmentLight, EnvironmentMap};
use crate::math::limits::{OutOfRange, MIN_SCENE_EXTENT};
use crate::process::progress::ProgressReporter;
use crate::tracer::{Bvh, TracerBuilder, TracerError};

mod camera;
mod environment;
mod instances;
mod lights;
mod materials;
mod meshes;
mod spheres;
mod textures;

/// Collects what the file describes before the tracer is built.
struct Loader<'a> {
    path: &'a Path,
    text: &'a str,
    materials: Vec<SurfaceMaterial>,
    /// Names of the scene file's materials, which come first in `materials`.
    material_names: Vec<String>,
    /// The `[[texture]]` sections by name, for materials to refer to.
    textures: Vec<(String, std::sync::Arc<crate::texture::PlacedTexture>)>,
    shapes: Vec<Shape>,
    /// The named meshes that `[[instance]]` sections place, and where they place them.
    prototypes: Vec<PrototypeMeshes>,
    instances: Vec<(usize, Affine3A)>,
    emitters: Vec<Emitter>,
    /// Directional lights, which become emitters once the scene's size is known.
    directional: Vec<lights::PendingDirectional>,
    environment: Option<Environment>,
    inputs: Vec<std::path::PathBuf>,
    progress: &'a ProgressReporter,
}

/// How a scene is loaded, besides its file.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// The BVH build; else the file's `[render]` table says.
    pub bvh: Option<Bvh>,
    /// Where reading and parsing large mesh files is reported.
    pub progress: ProgressReporter,
}

/// The `[environment]` table, read and checked; it becomes an emitter once the scene's size is known.
struct Environment {
    map: EnvironmentMap,
    scale: f32,
    rotation: Option<glam::Mat3>,
}

impl Scene {
    /// Loads a scene file: what it renders, and its `[render]` table (checked, not yet applied).
    pub fn load(path: &Path) -> Result<LoadedScene, SceneError> {
        Self::load_with(path, &LoadOptions::default())
    }

    /// As `load`, with the BVH and progress reports as `options` say.
    pub fn load_with(path: &Path, options: &LoadOptions) -> Result<LoadedScene, SceneError> {
        let start = std::time::Instant::now();
        let text = read_scene_text(path)?;
        Self::load_text(path, &text, vec![path.to_path_buf()], options, start)
    }

    /// A scene file's text that has no file of its own (an imported Mitsuba scene): `path`
    /// names it in messages and its folder holds the files it names; `inputs` are the files
    /// it was made from.
    pub fn load_text(
        path: &Path,
        text: &str,
        inputs: Vec<std::path::PathBuf>,
        options: &LoadOptions,
        start: std::time::Instant,
    ) -> Result<LoadedScene, SceneError> {
        let file = parse_scene_text(path, text)?;
        let settings = FileSettings::new(path, text, file.render.as_ref())?;
        let mut loader = Loader {
            path,
            text,
            materials: Vec::new(),
            material_names: Vec::new(),
            textures: Vec::new(),
            shapes: Vec::new(),
            prototypes: Vec::new(),
            instances: Vec::new(),
            emitters: Vec::new(),
            directional: Vec::new(),
            environment: None,
            inputs,
            progress: &options.progress,
        };
        let camera = loader.camera(&file)?;
        file.texture.iter().try_for_each(|t| loader.add_texture(t))?;
        file.material.iter().try_for_each(|m| loader.add_material(m))?;
        let instanced = instances::instanced_names(&file);
        file.mesh.iter().try_for_each(|m| loader.add_mesh(m, &instanced))?;
        file.instance.iter().try_for_each(|i| loader.add_instances(i))?;
        loader.add_lights(&file.light)?;
        loader.add_spheres(&file.sphere)?;
        if let Some(section) = &file.environment {
            loader.environment = Some(loader.environment(section)?);
        }
        let bvh = options.bvh.or(settings.section.bvh).unwrap_or_default();
        let scene = loader.finish(camera, bvh, start)?;
        Ok(LoadedScene { scene, settings })
    }
}

fn read_scene_text(path: &Path) -> Result<String, SceneError> {
    let bytes = crate::files::input::read_regular_file(path)
        .map_err(|m| SceneError::new(path, format!("the scene file {m}")))?;
    String::from_utf8(bytes).map_err(|_| SceneError::new(path, "the scene file is not UTF-8"))
}

fn parse_scene_text(path: &Path, text: &str) -> Result<SceneFile, SceneError> {
    toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_string();
        match e.span() {
            Some(span) => SceneError::at_line(path, line_of(text, span.start), message),
            None => SceneError::new(path, message),
        }
    })
}

impl Loader<'_> {
    fn error_at(&self, span: std::ops::Range<usize>, message: impl Into<String>) -> SceneError {
        SceneError::at_line(self.path, line_of(self.text, span.start), message)
    }

    fn line_error<E: std::fmt::Display>(
        &self,
        span: std::ops::Range<usize>,
    ) -> impl Fn(E) -> SceneError + '_ {
        move |error| self.error_at(span.clone(), error.to_string())
    }

    /// Every key of `needed` is set and no other key of `keys` is; `what` names the table
    /// ("a ward material"). Afterwards the table's needed values can be read as present.
    fn check_keys(
        &self,
        table: std::ops::Range<usize>,
        what: &str,
        keys: &[(&str, Option<std::ops::Range<usize>>)],
        needed: &[&str],
    ) -> Result<(), SceneError> {
        for (key, span) in keys {
            match (needed.contains(key), span) {
                (true, None) => return Err(self.error_at(table, format!("{what} needs `{key}`"))),
                (false, Some(span)) => {
                    return Err(self.error_at(span.clone(), format!("`{key}` is not a key of {what}")))
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// A key's value through its range check, an error at the key's own line. A needed key
    /// is present once `check_keys` passed; `absent` only keeps this free of unwraps.
    fn checked<T: Copy, U>(
        &self,
        value: &Option<Spanned<T>>,
        absent: T,
        check: impl FnOnce(T) -> Result<U, OutOfRange>,
    ) -> Result<U, SceneError> {
        match value {
            Some(v) => check(*v.get_ref()).map_err(self.line_error(v.span())),
            None => check(absent).map_err(self.line_error(0..0)),
        }
    }

    /// A path of the scene file, relative to its folder.
    fn relative(&self, file: &str) -> std::path::PathBuf {
        self.path.parent().unwrap_or(Path::new(".")).join(file)
    }

    fn finish(mut self, camera: Camera, bvh: Bvh, start: std::time::Instant) -> Result<Scene, SceneError> {
        let tracer_error = |e: TracerError| SceneError::new(self.path, e.to_string());
        if self.shapes.is_empty() && self.instances.is_empty() {
            return Err(SceneError::new(self.path, "the scene has no geometry"));
        }
        let read_seconds = start.elapsed().as_secs_f64();
        let mut builder = TracerBuilder::new(bvh).map_err(tracer_error)?;
        let prototypes = instances::build_prototypes(&mut builder, std::mem::take(&mut self.prototypes))
            .map_err(tracer_error)?;
        let mut bounds = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let mut triangle_count: usize =
            prototypes.iter().flat_map(|p| &p.shapes).map(|s| s.mesh.triangles.len()).sum();
        for shape in &self.shapes {
            match shape {
                Shape::Mesh(m) => {
                    builder.add_mesh(&m.mesh, m.first_emitter.is_some()).map_err(tracer_error)?;
                    if let Some((lo, hi)) = m.mesh.bounds() {
                        bounds = (bounds.0.min(lo), bounds.1.max(hi));
                    }
                    triangle_count += m.mesh.triangles.len();
                }
                Shape::Spheres(s) => {
                    builder.add_spheres(&s.spheres, s.first_emitter.is_some()).map_err(tracer_error)?;
                    for sphere in &s.spheres {
                        bounds = (
                            bounds.0.min(sphere.center - sphere.radius),
                            bounds.1.max(sphere.center + sphere.radius),
                        );
                    }
                }
                Shape::Instance(_) => {}
            }
        }
        let (instance_shapes, instance_bounds) =
            instances::place(&mut builder, &prototypes, &self.instances).map_err(tracer_error)?;
        self.shapes.extend(instance_shapes);
        bounds = (bounds.0.min(instance_bounds.0), bounds.1.max(instance_bounds.1));
        let extent = (bounds.1 - bounds.0).max_element();
        if extent.is_nan() || extent < MIN_SCENE_EXTENT {
            let message = format!("the scene is {extent:e} across, below {MIN_SCENE_EXTENT:e}: scale it up");
            return Err(SceneError::new(self.path, message));
        }
        let tracer = builder.commit().map_err(tracer_error)?;
        let memory = tracer.memory();
        let load = LoadReport {
            read_seconds,
            build_seconds: start.elapsed().as_secs_f64() - read_seconds,
            bvh_bytes: memory.bytes,
            bvh_peak_bytes: memory.peak_bytes,
        };
        let scene_radius = 0.5 * (bounds.1 - bounds.0).length();
        for light in std::mem::take(&mut self.directional) {
            let (direction, irradiance) = (light.direction, light.irradiance);
            self.emitters.push(Emitter::Directional(DirectionalLight {
                direction,
                irradiance,
                scene_radius,
            }));
        }
        if let Some(env) = self.environment.take() {
            let light = EnvironmentLight::new(env.map, env.scale, scene_radius);
            let light = match env.rotation {
                Some(rotation) => light.rotated(rotation),
                None => light,
            };
            self.emitters.push(Emitter::Environment(light));
        }
        Ok(Scene {
            path: self.path.to_path_buf(),
            camera,
            masked: self.materials.iter().any(|m| m.opacity.is_some()),
            materials: self.materials,
            shapes: self.shapes,
            prototypes,
            environment: self.emitters.iter().position(|e| matches!(e, Emitter::Environment(_))),
            emitters: self.emitters,
            tracer,
            triangle_count,
            inputs: self.inputs,
            parameters: Default::default(),
            load,
        })
    }
}

fn span_of<T>(value: &Option<Spanned<T>>) -> Option<std::ops::Range<usize>> {
    value.as_ref().map(Spanned::span)
}
