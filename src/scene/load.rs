//! From a scene file to a render-ready `Scene`: materials, meshes, lights, one Embree scene.

use std::path::Path;

use glam::Vec3;
use toml::Spanned;

use super::error::{line_of, SceneError};
use super::file::{EnvironmentSection, LightSection, MaterialSection, MeshSection, RenderSection, SceneFile};
use super::mesh::{load_obj_file, ObjModel};
use super::{Camera, MeshShape, Scene, Shape, SphereShape};
use crate::bsdf::{Diffuse, Ggx, Material, Ward};
use crate::embree::{Device, SceneBuilder, Sphere};
use crate::light::{
    Emitter, EnvironmentLight, EnvironmentMap, LightSet, PointLight, SphereLight, TriangleLight,
};
use crate::output::read_exr;
use crate::settings::RenderSettings;

/// Used by meshes with neither a `material` key nor an MTL material (as pbrt and Mitsuba do).
const DEFAULT_ALBEDO: f32 = 0.5;

/// Collects what the file describes before it goes into Embree.
struct Loader<'a> {
    path: &'a Path,
    text: &'a str,
    materials: Vec<Material>,
    /// Names of the scene file's materials, which come first in `materials`.
    material_names: Vec<String>,
    shapes: Vec<Shape>,
    emitters: Vec<Emitter>,
    environment: Option<Environment>,
    inputs: Vec<std::path::PathBuf>,
}

/// The `[environment]` table, read and checked; it becomes an emitter once the scene's size is known.
struct Environment {
    map: EnvironmentMap,
    scale: f32,
}

impl Scene {
    /// Loads a scene file; set keys of `overrides` replace the file's `[render]` values.
    pub fn load(path: &Path, overrides: &RenderSection) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::new(path, format!("cannot read the scene file: {e}")))?;
        let file: SceneFile = toml::from_str(&text).map_err(|e| {
            let message = e.message().trim().to_string();
            match e.span() {
                Some(span) => SceneError::at_line(path, line_of(&text, span.start), message),
                None => SceneError::new(path, message),
            }
        })?;
        let mut loader = Loader {
            path,
            text: &text,
            materials: Vec::new(),
            material_names: Vec::new(),
            shapes: Vec::new(),
            emitters: Vec::new(),
            environment: None,
            inputs: vec![path.to_path_buf()],
        };
        let camera = loader.camera(&file)?;
        file.material.iter().try_for_each(|m| loader.add_material(m))?;
        file.mesh.iter().try_for_each(|m| loader.add_mesh(m))?;
        loader.add_lights(&file.light)?;
        if let Some(section) = &file.environment {
            loader.environment = Some(loader.environment(section)?);
            let map_file = section.get_ref().file.as_ref();
            loader.inputs.extend(map_file.map(|f| path.parent().unwrap_or(Path::new(".")).join(f)));
        }
        let render = file.render.overridden_by(overrides);
        loader.finish(camera, render)
    }
}

impl Loader<'_> {
    fn error_at(&self, span: std::ops::Range<usize>, message: impl Into<String>) -> SceneError {
        SceneError::at_line(self.path, line_of(self.text, span.start), message)
    }

    fn camera(&self, file: &SceneFile) -> Result<Camera, SceneError> {
        let c = file.camera.get_ref();
        let film = file.film.get_ref();
        // The film keeps two f64 RGB sums per pixel: 48 bytes, so 2^26 pixels take 3 GiB.
        if film.width > 1 << 15 || film.height > 1 << 15 || film.width as u64 * film.height as u64 > 1 << 26 {
            return Err(
                self.error_at(file.film.span(), "the film is limited to 32768 pixels a side and 2^26 in all")
            );
        }
        let [eye, target, up] = [c.eye, c.target, c.up].map(Vec3::from_array);
        Camera::new(eye, target, up, c.fov, film.width, film.height).map_err(|e| {
            let span = if matches!(e, super::CameraError::FilmSize(..)) {
                file.film.span()
            } else {
                file.camera.span()
            };
            self.error_at(span, e.to_string())
        })
    }

    fn add_material(&mut self, section: &Spanned<MaterialSection>) -> Result<(), SceneError> {
        let at = |message: String| self.error_at(section.span(), message);
        let material = section.get_ref();
        let name = material.name().to_string();
        if self.material_names.contains(&name) {
            return Err(at(format!("material {name:?} is defined twice")));
        }
        let built = match material {
            MaterialSection::Diffuse { albedo, .. } => {
                Material::Diffuse(Diffuse { albedo: color(albedo, "albedo").map_err(at)? })
            }
            MaterialSection::Ward { diffuse, specular, alpha, .. } => Material::Ward(Ward {
                diffuse: color(diffuse, "diffuse").map_err(at)?,
                specular: color(specular, "specular").map_err(at)?,
                alpha: roughness(*alpha).map_err(at)?,
            }),
            MaterialSection::Ggx { reflectance, alpha, .. } => Material::Ggx(Ggx {
                reflectance: color(reflectance, "reflectance").map_err(at)?,
                alpha: roughness(*alpha).map_err(at)?,
            }),
        };
        self.material_names.push(name);
        self.materials.push(built);
        Ok(())
    }

    fn add_mesh(&mut self, section: &Spanned<MeshSection>) -> Result<(), SceneError> {
        let at = |message: String| self.error_at(section.span(), message);
        let mesh = section.get_ref();
        let override_material = match &mesh.material {
            Some(name) => Some(
                self.material_names
                    .iter()
                    .position(|n| n == name)
                    .ok_or_else(|| at(format!("material {name:?} does not exist")))?,
            ),
            None => None,
        };
        let emission = mesh.emission.as_ref().map(|e| color(e, "emission")).transpose().map_err(at)?;
        let obj_path = self.path.parent().unwrap_or(Path::new(".")).join(&mesh.file);
        self.inputs.push(obj_path.clone());
        let obj = load_obj_file(&obj_path)?;
        let mtl_base = self.materials.len();
        let mtl_materials: Vec<Material> = obj.materials.iter().map(material_from_mtl).collect();
        self.materials.extend(mtl_materials);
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
            self.add_model(model, material, model_emission, &obj_path)?;
        }
        Ok(())
    }

    fn default_material(&mut self) -> usize {
        let default = Material::Diffuse(Diffuse { albedo: Vec3::splat(DEFAULT_ALBEDO) });
        if let Some(index) = self.materials.iter().position(|m| *m == default) {
            return index;
        }
        self.materials.push(default);
        self.materials.len() - 1
    }

    fn add_model(
        &mut self,
        model: ObjModel,
        material: usize,
        emission: Option<Vec3>,
        obj_path: &Path,
    ) -> Result<(), SceneError> {
        let first_emitter = match emission {
            Some(radiance) if radiance.max_element() > 0.0 => {
                let first = self.emitters.len();
                for index in 0..model.mesh.triangles.len() {
                    let light =
                        TriangleLight::new(model.mesh.triangle(index), radiance).ok_or_else(|| {
                            SceneError::new(
                                obj_path,
                                format!("emissive triangle {index} of object {:?} has zero area", model.name),
                            )
                        })?;
                    self.emitters.push(Emitter::Triangle(light));
                }
                Some(first)
            }
            _ => None,
        };
        self.shapes.push(Shape::Mesh(MeshShape { mesh: model.mesh, material, first_emitter }));
        Ok(())
    }

    /// Sphere lights first, so that they are consecutive emitters of one Embree geometry.
    fn add_lights(&mut self, lights: &[Spanned<LightSection>]) -> Result<(), SceneError> {
        let first_emitter = self.emitters.len();
        let mut spheres = Vec::new();
        for section in lights {
            if let LightSection::Sphere { center, radius, radiance } = section.get_ref() {
                let light =
                    sphere_light(center, *radius, radiance).map_err(|m| self.error_at(section.span(), m))?;
                spheres.push(Sphere { center: light.center, radius: light.radius });
                self.emitters.push(Emitter::Sphere(light));
            }
        }
        if !spheres.is_empty() {
            self.shapes.push(Shape::Spheres(SphereShape { spheres, first_emitter }));
        }
        for section in lights {
            if let LightSection::Point { position, intensity } = section.get_ref() {
                let light = point_light(position, intensity).map_err(|m| self.error_at(section.span(), m))?;
                self.emitters.push(Emitter::Point(light));
            }
        }
        Ok(())
    }

    fn environment(&self, section: &Spanned<EnvironmentSection>) -> Result<Environment, SceneError> {
        let at = |message: String| self.error_at(section.span(), message);
        let env = section.get_ref();
        let map = match (&env.file, &env.radiance) {
            (Some(file), None) => {
                let path = self.path.parent().unwrap_or(Path::new(".")).join(file);
                let (width, height, texels) = read_exr(&path).map_err(|m| SceneError::new(&path, m))?;
                EnvironmentMap::from_texels(width as usize, height as usize, texels)
                    .map_err(|m| SceneError::new(&path, m))?
            }
            (None, Some(radiance)) => EnvironmentMap::constant(color(radiance, "radiance").map_err(at)?),
            _ => return Err(at("[environment] needs exactly one of `file` and `radiance`".into())),
        };
        let scale = env.scale.unwrap_or(1.0);
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(at(format!("scale must be finite and non-negative, not {scale}")));
        }
        Ok(Environment { map, scale })
    }

    fn finish(mut self, camera: Camera, render: RenderSection) -> Result<Scene, SceneError> {
        let embree_error = |e: crate::embree::EmbreeError| {
            SceneError::new(self.path, format!("cannot build the Embree scene: {e}"))
        };
        let device = Device::new().map_err(embree_error)?;
        let mut builder = SceneBuilder::new(&device).map_err(embree_error)?;
        let mut bounds = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        let mut triangle_count = 0;
        for shape in &self.shapes {
            match shape {
                Shape::Mesh(m) => {
                    builder.add_triangle_mesh(&m.mesh.positions, &m.mesh.triangles).map_err(embree_error)?;
                    let (lo, hi) = m.mesh.bounds().expect("meshes with triangles have vertices");
                    bounds = (bounds.0.min(lo), bounds.1.max(hi));
                    triangle_count += m.mesh.triangles.len();
                }
                Shape::Spheres(s) => {
                    builder.add_spheres(&s.spheres).map_err(embree_error)?;
                    for sphere in &s.spheres {
                        bounds = (
                            bounds.0.min(sphere.center - sphere.radius),
                            bounds.1.max(sphere.center + sphere.radius),
                        );
                    }
                }
            }
        }
        if self.shapes.is_empty() {
            return Err(SceneError::new(self.path, "the scene has no geometry"));
        }
        let accel = builder.commit().map_err(embree_error)?;
        let settings = RenderSettings::from_section(&render).map_err(|m| SceneError::new(self.path, m))?;
        if let Some(env) = self.environment.take() {
            let scene_radius = 0.5 * (bounds.1 - bounds.0).length();
            let light = EnvironmentLight::new(env.map, env.scale, settings.compensation, scene_radius);
            self.emitters.push(Emitter::Environment(light));
        }
        let lights = LightSet::new(self.emitters, settings.light_selection, settings.triangle_sampling);
        Ok(Scene {
            path: self.path.to_path_buf(),
            camera,
            settings,
            materials: self.materials,
            shapes: self.shapes,
            lights,
            accel,
            extent: (bounds.1 - bounds.0).max_element(),
            triangle_count,
            inputs: self.inputs,
        })
    }
}

fn sphere_light(center: &[f32; 3], radius: f32, radiance: &[f32; 3]) -> Result<SphereLight, String> {
    let center = Vec3::from_array(*center);
    if !(radius.is_finite() && radius > 0.0 && center.is_finite()) {
        return Err(format!("sphere light radius must be positive and finite, not {radius}"));
    }
    let radiance = color(radiance, "radiance")?;
    Ok(SphereLight { center, radius, radiance })
}

fn point_light(position: &[f32; 3], intensity: &[f32; 3]) -> Result<PointLight, String> {
    let position = Vec3::from_array(*position);
    if !position.is_finite() {
        return Err("point light position must be finite".into());
    }
    let intensity = color(intensity, "intensity")?;
    Ok(PointLight { position, intensity })
}

/// A non-negative, finite RGB triple.
fn color(value: &[f32; 3], what: &str) -> Result<Vec3, String> {
    let v = Vec3::from_array(*value);
    if v.is_finite() && v.min_element() >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{what} must be finite and non-negative, not {value:?}"))
    }
}

fn roughness(alpha: f32) -> Result<f32, String> {
    if alpha.is_finite() && alpha > 0.0 && alpha <= 1.0 {
        Ok(alpha)
    } else {
        Err(format!("alpha must be in (0, 1], not {alpha}"))
    }
}

/// MTL: `Pr` → GGX (α = Pr²); `Ks` with `Ns` → Ward (α = √(2 / (Ns + 2))); else `Kd` → diffuse.
fn material_from_mtl(mtl: &tobj::Material) -> Material {
    let diffuse = mtl.diffuse.map(Vec3::from_array).unwrap_or(Vec3::splat(DEFAULT_ALBEDO));
    let specular = mtl.specular.map(Vec3::from_array).filter(|s| s.max_element() > 0.0);
    let pr = mtl.unknown_param.get("Pr").and_then(|v| v.trim().parse::<f32>().ok());
    if let Some(pr) = pr.filter(|p| *p > 0.0) {
        let alpha = (pr * pr).clamp(1e-4, 1.0);
        return Material::Ggx(Ggx { reflectance: specular.unwrap_or(diffuse), alpha });
    }
    match (specular, mtl.shininess) {
        (Some(specular), Some(ns)) if ns >= 0.0 => {
            Material::Ward(Ward { diffuse, specular, alpha: (2.0 / (ns + 2.0)).sqrt() })
        }
        _ => Material::Diffuse(Diffuse { albedo: diffuse }),
    }
}
