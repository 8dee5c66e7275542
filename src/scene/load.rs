//! From a scene file to a render-ready `Scene`: materials, meshes, lights, and the tracer.

use std::path::Path;

use glam::{Affine3A, Vec3};
use toml::Spanned;

use instances::PrototypeMeshes;
use materials::{material_from_mtl, DEFAULT_ALBEDO};

use super::error::{line_of, SceneError};
use super::file::{
    BuiltInShape, CameraSection, EnvironmentSection, FilmSection, FilterName, InterpolationName, MeshSection,
    SceneFile, Triple,
};
use super::{
    Camera, Clip, Crop, FileSettings, GaussianFilter, LoadReport, LoadedScene, MeshShape, PixelFilter, Scene,
    Shape, SurfaceMaterial, TentFilter,
};
use crate::bsdf::{Diffuse, Material};
use crate::files::texture_image::read_float_image;
use crate::light::{
    DirectionalLight, Emitter, EnvironmentLight, EnvironmentMap, Interpolation, TriangleLight,
};
use crate::math::limits::{self, OutOfRange, MIN_SCENE_EXTENT};
use crate::mesh::{angle_weighted_normals, load_mesh_file, read_serialized, MeshFile, MeshObject};
use crate::tracer::{Bvh, TracerBuilder, TracerError};

mod instances;
mod lights;
mod materials;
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
        Self::load_with_bvh(path, None)
    }

    /// As `load`, with the BVH built as `bvh` says, or else as the file's `[render]` table does.
    pub fn load_with_bvh(path: &Path, bvh: Option<Bvh>) -> Result<LoadedScene, SceneError> {
        let start = std::time::Instant::now();
        let text = read_scene_text(path)?;
        Self::load_text(path, &text, vec![path.to_path_buf()], bvh, start)
    }

    /// A scene file's text that has no file of its own (an imported Mitsuba scene): `path`
    /// names it in messages and its folder holds the files it names; `inputs` are the files
    /// it was made from.
    pub fn load_text(
        path: &Path,
        text: &str,
        inputs: Vec<std::path::PathBuf>,
        bvh: Option<Bvh>,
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
        let bvh = bvh.or(settings.section.bvh).unwrap_or_default();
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

    fn camera(&self, file: &SceneFile) -> Result<Camera, SceneError> {
        let film = file.film.get_ref();
        let (width, height) = (*film.width.get_ref(), *film.height.get_ref());
        // The film keeps two f64 RGB sums per pixel: 48 bytes, so 2^26 pixels take 3 GiB.
        if width > 1 << 15 || height > 1 << 15 || width as u64 * height as u64 > 1 << 26 {
            let span =
                if width > 1 << 15 || height <= 1 << 15 { film.width.span() } else { film.height.span() };
            return Err(self.error_at(span, "the film is limited to 32768 pixels a side and 2^26 in all"));
        }
        let c: &CameraSection = file.camera.get_ref();
        let point = |value: &Spanned<Triple>, what: &str| {
            limits::point(value.get_ref().0, what).map_err(self.line_error(value.span()))
        };
        let (eye, target) = (point(&c.eye, "eye")?, point(&c.target, "target")?);
        // A direction: any finite length will do, the camera normalises it.
        let up = match &c.up {
            Some(up) if up.get_ref().0.iter().all(|c| c.is_finite()) => Vec3::from_array(up.get_ref().0),
            Some(up) => {
                return Err(self.error_at(up.span(), format!("up must be finite, not {:?}", up.get_ref().0)))
            }
            None => Vec3::Y,
        };
        let camera = Camera::new(eye, target, up, *c.fov.get_ref(), width, height).map_err(|e| {
            let span = match e {
                super::CameraError::EyeAtTarget => c.target.span(),
                super::CameraError::UpParallelToView | super::CameraError::UpIsZero => {
                    c.up.as_ref().map_or(file.camera.span(), |up| up.span())
                }
                super::CameraError::FieldOfView(_) => c.fov.span(),
                super::CameraError::FilmSize(..) => {
                    if width == 0 {
                        film.width.span()
                    } else {
                        film.height.span()
                    }
                }
                super::CameraError::Crop(..) | super::CameraError::Clip(..) => file.film.span(),
            };
            self.error_at(span, e.to_string())
        })?;
        let camera = match (&c.near_clip, &c.far_clip) {
            (None, None) => camera,
            (near, far) => {
                let value = |v: &Option<Spanned<f32>>, default| v.as_ref().map_or(default, |v| *v.get_ref());
                let clip = Clip { near: value(near, 0.0), far: value(far, f32::INFINITY) };
                let span = near.as_ref().or(far.as_ref()).map_or(file.camera.span(), |v| v.span());
                camera.clipped(clip).map_err(self.line_error(span))?
            }
        };
        let camera = camera.filtered(self.pixel_filter(film)?);
        match &film.crop {
            Some(crop) => {
                let [x, y, width, height] = *crop.get_ref();
                camera.cropped(Crop { x, y, width, height }).map_err(self.line_error(crop.span()))
            }
            None => Ok(camera),
        }
    }

    fn pixel_filter(&self, film: &FilmSection) -> Result<PixelFilter, SceneError> {
        let name = film.filter.as_ref().map_or(FilterName::Box, |f| *f.get_ref());
        let foreign = [
            ("filter_stddev", &film.filter_stddev, FilterName::Gaussian, "gaussian"),
            ("filter_radius", &film.filter_radius, FilterName::Tent, "tent"),
        ];
        for (key, value, owner, owner_name) in foreign {
            if let (Some(value), true) = (value, name != owner) {
                let message = format!("{key} is the {owner_name} filter's (filter = \"{owner_name}\")");
                return Err(self.error_at(value.span(), message));
            }
        }
        // A filter's width in pixels, checked within (0, 16].
        let width = |key: &str, value: &Option<Spanned<f32>>, default: f32| match value {
            Some(value) if !(*value.get_ref() > 0.0 && *value.get_ref() <= 16.0) => Err(self
                .error_at(value.span(), format!("{key} must be in (0, 16] pixels, not {}", value.get_ref()))),
            Some(value) => Ok(*value.get_ref()),
            None => Ok(default),
        };
        Ok(match name {
            FilterName::Box => PixelFilter::Box,
            FilterName::Tent => {
                let radius = width("filter_radius", &film.filter_radius, 1.0)?;
                PixelFilter::Tent(TentFilter::new(radius).expect("in range"))
            }
            FilterName::Gaussian => {
                let stddev = width("filter_stddev", &film.filter_stddev, 0.5)?;
                PixelFilter::Gaussian(GaussianFilter::new(stddev).expect("in range"))
            }
        })
    }

    fn add_mesh(&mut self, section: &Spanned<MeshSection>, instanced: &[String]) -> Result<(), SceneError> {
        let mesh = section.get_ref();
        let override_material = match &mesh.material {
            Some(name) => {
                Some(self.material_names.iter().position(|n| n == name.get_ref()).ok_or_else(|| {
                    self.error_at(name.span(), format!("material {:?} does not exist", name.get_ref()))
                })?)
            }
            None => None,
        };
        let emission = match &mesh.emission {
            Some(e) => Some(limits::color(e.get_ref().0, "emission").map_err(self.line_error(e.span()))?),
            None => None,
        };
        if let (Some(e), Some(material)) = (&mesh.emission, override_material) {
            if self.materials[material].opacity.is_some() {
                return Err(
                    self.error_at(e.span(), "an emitter cannot have an opacity: veach's lights are solid")
                );
            }
        }
        let (obj_path, obj) = self.mesh_file(section)?;
        let mtl_base = self.materials.len();
        let mtl_materials = obj.materials.iter().map(|m| SurfaceMaterial {
            bsdf: material_from_mtl(m),
            one_sided: false,
            textures: Vec::new(),
            opacity: None,
        });
        self.materials.extend(mtl_materials);
        let mut shapes = Vec::new();
        for model in obj.models.into_iter().filter(|m| !m.mesh.triangles.is_empty()) {
            let mtl = model.material.and_then(|i| obj.materials.get(i));
            let material = match (override_material, model.material) {
                (Some(index), _) => index,
                (None, Some(index)) if index < obj.materials.len() => mtl_base + index,
                _ => self.default_material(),
            };
            let mtl_emission =
                mtl.and_then(|m| m.emissive).map(Vec3::from_array).filter(|e| e.max_element() > 0.0);
            let model_emission = emission.or(mtl_emission);
            shapes.push(self.add_model(model, material, model_emission, &obj_path)?);
        }
        match mesh.name.as_ref().filter(|name| instanced.contains(name.get_ref())) {
            Some(name) => self.add_prototype(name, shapes),
            None => {
                self.shapes.extend(shapes.into_iter().map(Shape::Mesh));
                Ok(())
            }
        }
    }

    /// The section's mesh file, or its built-in shape (named as the scene file), moved by its
    /// transform.
    fn mesh_file(
        &mut self,
        section: &Spanned<MeshSection>,
    ) -> Result<(std::path::PathBuf, MeshFile), SceneError> {
        let mesh = section.get_ref();
        let (path, mut file) = match (&mesh.file, &mesh.shape) {
            (Some(file), None) => {
                let path = self.relative(file.get_ref());
                self.inputs.push(path.clone());
                let loaded = match &mesh.shape_index {
                    None => load_mesh_file(&path)?,
                    Some(index) if path.extension().is_some_and(|e| e == "serialized") => {
                        read_serialized(&path, *index.get_ref())?
                    }
                    Some(index) => {
                        return Err(
                            self.error_at(index.span(), "shape_index picks a shape of a .serialized file")
                        )
                    }
                };
                self.inputs.extend(loaded.libraries.iter().cloned());
                (path, loaded)
            }
            (None, Some(shape)) => (self.path.to_path_buf(), built_in_shape(*shape.get_ref())),
            _ => {
                return Err(
                    self.error_at(section.span(), "a [[mesh]] needs exactly one of `file` and `shape`")
                )
            }
        };
        for model in &mut file.models {
            if mesh.face_normals {
                model.mesh.normals = None;
            }
            if mesh.flip_normals {
                model.mesh = flipped(&model.mesh);
            }
        }
        if let Some(transform) = &mesh.transform {
            let object_to_world = super::transform::object_to_world(transform.get_ref())
                .map_err(self.line_error(transform.span()))?;
            file.models.iter_mut().for_each(|model| model.mesh = transformed(&model.mesh, &object_to_world));
        }
        match &mesh.compute_normals {
            Some(compute) if *compute.get_ref() && mesh.face_normals => {
                return Err(
                    self.error_at(compute.span(), "compute_normals and face_normals exclude each other")
                );
            }
            // In world space, after the transform, as Mitsuba computes them.
            Some(compute) if *compute.get_ref() => {
                for model in file.models.iter_mut().filter(|model| model.mesh.normals.is_none()) {
                    let normals = angle_weighted_normals(&model.mesh.positions, &model.mesh.triangles);
                    model.mesh.normals = Some(normals);
                }
            }
            _ => {}
        }
        Ok((path, file))
    }

    fn default_material(&mut self) -> usize {
        let bsdf = Material::Diffuse(Diffuse { albedo: Vec3::splat(DEFAULT_ALBEDO) });
        let default = SurfaceMaterial { bsdf, one_sided: false, textures: Vec::new(), opacity: None };
        if let Some(index) = self.materials.iter().position(|m| *m == default) {
            return index;
        }
        self.materials.push(default);
        self.materials.len() - 1
    }

    fn add_model(
        &mut self,
        model: MeshObject,
        material: usize,
        emission: Option<Vec3>,
        obj_path: &Path,
    ) -> Result<MeshShape, SceneError> {
        let first_emitter = match emission {
            Some(radiance) if radiance.max_element() > 0.0 => {
                let first = self.emitters.len();
                for index in 0..model.mesh.triangles.len() {
                    let vertices = model.mesh.triangle(index);
                    let light = TriangleLight::new(vertices, radiance).ok_or_else(|| {
                        SceneError::new(obj_path, zero_area_message(index, &model.name, vertices))
                    })?;
                    self.emitters.push(Emitter::Triangle(light));
                }
                Some(first)
            }
            _ => None,
        };
        Ok(MeshShape { mesh: model.mesh, material, first_emitter })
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

    fn environment(&mut self, section: &Spanned<EnvironmentSection>) -> Result<Environment, SceneError> {
        let env = section.get_ref();
        let map = match (&env.file, &env.radiance) {
            (Some(file), None) => {
                let path = self.relative(file.get_ref());
                self.inputs.push(path.clone());
                let (width, height, texels) =
                    read_float_image(&path).map_err(|e| SceneError::new(&path, e.to_string()))?;
                EnvironmentMap::from_texels(width as usize, height as usize, texels)
                    .map_err(|e| SceneError::new(&path, e.to_string()))?
            }
            (None, Some(radiance)) => EnvironmentMap::constant(
                limits::color(radiance.get_ref().0, "radiance").map_err(self.line_error(radiance.span()))?,
            ),
            _ => {
                let message = "[environment] needs exactly one of `file` and `radiance`";
                return Err(self.error_at(section.span(), message));
            }
        };
        let scale = match &env.scale {
            Some(scale) if !(0.0..=limits::MAX_RADIANCE).contains(scale.get_ref()) => {
                let message =
                    format!("scale must be in [0, {:e}], not {}", limits::MAX_RADIANCE, scale.get_ref());
                return Err(self.error_at(scale.span(), message));
            }
            Some(scale) => {
                map.check_scaled(*scale.get_ref()).map_err(self.line_error(scale.span()))?;
                *scale.get_ref()
            }
            None => 1.0,
        };
        let map = match env.interpolation.as_ref().map(|i| (*i.get_ref(), i.span())) {
            Some((InterpolationName::Bilinear, span)) => {
                map.interpolated(Interpolation::Bilinear).map_err(self.line_error(span))?
            }
            _ => map,
        };
        let rotation = match &env.transform {
            Some(transform) => Some(
                super::transform::rotation(transform.get_ref()).map_err(self.line_error(transform.span()))?,
            ),
            None => None,
        };
        Ok(Environment { map, scale, rotation })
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

/// Zero area, or an area too small for f32 (a scene scaled far down).
fn zero_area_message(index: usize, object: &str, [a, b, c]: [Vec3; 3]) -> String {
    let [a, b, c] = [a, b, c].map(|p| p.as_dvec3());
    let size = (b - a).abs().max((c - a).abs()).max_element();
    if (b - a).cross(c - a).length() > 0.0 {
        format!("emissive triangle {index} of object {object:?} is {size:e} across, too small for its area to be represented")
    } else {
        format!("emissive triangle {index} of object {object:?} has zero area")
    }
}

/// A built-in shape as one object without materials.
fn built_in_shape(shape: BuiltInShape) -> MeshFile {
    let (name, mesh) = match shape {
        BuiltInShape::Rectangle => ("rectangle", crate::mesh::generate::shapes::rectangle()),
        BuiltInShape::Cube => ("cube", crate::mesh::generate::shapes::cube()),
        BuiltInShape::Disk => ("disk", crate::mesh::generate::shapes::disk()),
    };
    MeshFile {
        models: vec![MeshObject { name: name.into(), mesh, material: None }],
        materials: Vec::new(),
        libraries: Vec::new(),
    }
}

/// `mesh` moved by `object_to_world`: positions transformed, normals by its inverse transpose
/// and normalised, triangles shared.
fn transformed(mesh: &crate::mesh::TriangleMesh, object_to_world: &Affine3A) -> crate::mesh::TriangleMesh {
    let positions: Vec<Vec3> = mesh.positions.iter().map(|&p| object_to_world.transform_point3(p)).collect();
    let normal_to_world = super::transform::normal_to_world(object_to_world);
    let normals = mesh
        .normals
        .as_ref()
        .map(|normals| normals.iter().map(|&n| (normal_to_world * n).normalize_or_zero()).collect());
    crate::mesh::TriangleMesh {
        positions: positions.into(),
        triangles: mesh.triangles.clone(),
        normals,
        uvs: mesh.uvs.clone(),
    }
}

/// `mesh` facing the other way: each triangle's winding reversed, its normals negated.
fn flipped(mesh: &crate::mesh::TriangleMesh) -> crate::mesh::TriangleMesh {
    let triangles: Vec<[u32; 3]> = mesh.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let normals = mesh.normals.as_ref().map(|normals| normals.iter().map(|&n| -n).collect());
    crate::mesh::TriangleMesh {
        positions: mesh.positions.clone(),
        triangles: triangles.into(),
        normals,
        uvs: mesh.uvs.clone(),
    }
}
