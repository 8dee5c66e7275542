//! A Mitsuba 3 scene's elements as a veach scene file: each element that maps exactly becomes
//! its section, each that does not is refused with its file and line. What maps but renders a
//! little differently (a reconstruction filter, a one-sided BSDF) is said in a note.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec3};

use super::document::{self, Element};
use super::values::Properties;
use super::ImportError;

/// How to import: `-D NAME=VALUE` parameters, and whether a path-traced scene may be rendered
/// as its direct illumination.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    pub defines: Vec<(String, String)>,
    pub direct_only: bool,
}

/// The veach scene file, the Mitsuba files it came from, and what the user should know.
#[derive(Debug, Clone)]
pub struct Imported {
    pub toml: String,
    pub inputs: Vec<PathBuf>,
    pub notes: Vec<String>,
    /// A path-traced scene rendered as its direct illumination (`--direct-only`).
    pub direct_only: bool,
}

/// Imports `path`; file names in the scene file are written relative to `scene_folder`, the
/// folder the scene file will be read from.
pub fn import(path: &Path, options: &ImportOptions, scene_folder: &Path) -> Result<Imported, ImportError> {
    let document = document::read(path, &options.defines)?;
    let folder_of =
        |p: &Path| p.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
    let scene_folder = match scene_folder.as_os_str().is_empty() {
        true => PathBuf::from("."),
        false => scene_folder.to_path_buf(),
    };
    let mut scene = SceneText { folder: folder_of(path), scene_folder, ..Default::default() };
    let objects: HashMap<&str, &Element> =
        document.elements.iter().filter_map(|e| Some((e.attribute("id")?, e))).collect();
    let mut sensors = 0;
    for element in &document.elements {
        match element.tag.as_str() {
            "integrator" => scene.integrator(element, options)?,
            "sensor" if sensors == 0 => {
                sensors += 1;
                scene.sensor(element)?
            }
            "sensor" => return Err(element.error("a second <sensor>: veach renders one camera")),
            "shape" => scene.shape(element, &objects)?,
            "emitter" => scene.emitter(element)?,
            // Defined here, used where a shape refers to them.
            "bsdf" | "texture" if element.attribute("id").is_some() => {}
            _ => {
                return Err(
                    element.error(format!("{}: not imported (veach has no equivalent)", element.describe()))
                )
            }
        }
    }
    if sensors == 0 {
        return Err(ImportError {
            file: path.to_path_buf(),
            line: 1,
            message: "the scene has no <sensor>".into(),
        });
    }
    Ok(Imported {
        toml: scene.text(path),
        inputs: document.files,
        notes: scene.notes,
        direct_only: scene.direct_only,
    })
}

#[derive(Default)]
struct SceneText {
    folder: PathBuf,
    scene_folder: PathBuf,
    camera: String,
    spp: u32,
    /// `[render]` keys after `spp`.
    render: String,
    materials: String,
    material_ids: HashMap<String, String>,
    meshes: String,
    lights: String,
    environment: String,
    notes: Vec<String>,
    direct_only: bool,
}

/// Said of every emissive shape: Mitsuba's reflect light through their BSDF.
const EMITTERS_REFLECT_NOTHING: &str =
    "an emitter reflects nothing in veach; in Mitsuba it also reflects through its BSDF (by default diffuse 0.5)";

/// A BSDF given in place or by reference.
fn is_bsdf(object: &Element) -> bool {
    object.tag == "bsdf" || object.tag == "ref"
}

/// A TOML basic string.
fn toml_string(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

fn triple(v: Vec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

fn at(element: &Element) -> String {
    format!("# from {}:{}\n", element.file.display(), element.line)
}

impl SceneText {
    fn text(&self, path: &Path) -> String {
        let mut text = format!("# Imported from the Mitsuba 3 scene {}.\n", path.display());
        let _ = write!(text, "{}\n[render]\nspp = {}\n{}", self.camera, self.spp, self.render);
        for part in [&self.materials, &self.meshes, &self.lights, &self.environment] {
            text.push_str(part);
        }
        text
    }

    fn note(&mut self, element: &Element, message: String) {
        self.notes.push(format!("{}:{}: {message}", element.file.display(), element.line));
    }

    fn integrator(&mut self, element: &Element, options: &ImportOptions) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        let (light, bsdf) = match element.attribute("type") {
            Some("direct") => {
                let shading = properties.number("shading_samples", 1.0)?;
                (properties.number("emitter_samples", shading)?, properties.number("bsdf_samples", shading)?)
            }
            Some("path") => {
                let depth = properties.number("max_depth", -1.0)?;
                properties.number("rr_depth", 5.0)?;
                match depth {
                    2.0 => {}
                    _ if options.direct_only && !(0.0..=2.0).contains(&depth) => {
                        self.note(element, format!("path tracing with max_depth {depth} rendered as its direct illumination (--direct-only)"));
                        self.direct_only = true;
                    }
                    _ if !(0.0..=2.0).contains(&depth) => {
                        return Err(element.error(format!("<integrator type=\"path\"> with max_depth {depth}: veach renders direct illumination (max_depth 2); --direct-only renders this scene's direct illumination")))
                    }
                    _ => return Err(element.error(format!("<integrator type=\"path\"> with max_depth {depth} shows emitters alone; veach always adds their direct illumination"))),
                }
                (1.0, 1.0)
            }
            _ => {
                return Err(element.error(format!(
                    "{}: not imported (veach renders direct illumination: direct, or path with max_depth 2)",
                    element.describe()
                )))
            }
        };
        if properties.boolean("hide_emitters", false)? {
            return Err(element.error("hide_emitters: veach always shows emitters the camera sees"));
        }
        properties.all_taken()?;
        let count = |n: f64, what: &str| match n {
            n if (0.0..=1024.0).contains(&n) && n.fract() == 0.0 => Ok(n as u32),
            _ => Err(element.error(format!("{what} must be a whole number from 0 to 1024, not {n}"))),
        };
        let (light, bsdf) = (count(light, "emitter_samples")?, count(bsdf, "bsdf_samples")?);
        let method = match (light, bsdf) {
            (0, 0) => return Err(element.error("emitter_samples and bsdf_samples are both 0")),
            (_, 0) => "light",
            (0, _) => "bsdf",
            _ => "mis",
        };
        let (light, bsdf) = (light.max(1), bsdf.max(1));
        let _ = write!(self.render, "{}method = \"{method}\"\nheuristic = \"power\"\nlight_samples = {light}\nbsdf_samples = {bsdf}\n", at(element));
        Ok(())
    }

    fn sensor(&mut self, element: &Element) -> Result<(), ImportError> {
        if element.attribute("type") != Some("perspective") {
            return Err(element.error(format!(
                "{}: not imported (veach's camera is a pinhole: perspective)",
                element.describe()
            )));
        }
        let properties = Properties::of(element)?;
        let fov = properties.number("fov", f64::NAN)?;
        if !(fov > 0.0 && fov < 180.0) {
            return Err(element.error("<sensor type=\"perspective\"> needs a fov between 0 and 180 degrees (focal_length is not imported)"));
        }
        let axis = properties.text("fov_axis")?.unwrap_or_else(|| "x".into());
        for clip in ["near_clip", "far_clip"] {
            if properties.number(clip, f64::NAN)?.is_finite() {
                self.note(element, format!("{clip} is not modelled: veach's camera sees every distance"));
            }
        }
        let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
        let (width, height) = self.film(&properties)?;
        let sample_count = self.sampler(&properties)?;
        properties.all_taken()?;
        let vertical = vertical_fov(fov, &axis, width, height).ok_or_else(|| {
            element.error(format!("fov_axis {axis:?} is not x, y, diagonal, smaller or larger"))
        })?;
        let (eye, target, up) = camera_frame(&to_world).ok_or_else(|| {
            element.error("the sensor's to_world must be a rotation and translation (no mirror, no shear)")
        })?;
        let _ = write!(
            self.camera,
            "{}[camera]\neye = {}\ntarget = {}\nup = {}\nfov = {:?}\n\n[film]\nwidth = {width}\nheight = {height}\n",
            at(element),
            triple(eye),
            triple(target),
            triple(up),
            vertical as f32
        );
        self.spp = sample_count;
        Ok(())
    }

    fn film(&mut self, sensor: &Properties) -> Result<(u32, u32), ImportError> {
        let Some(film) = sensor.object(|o| o.tag == "film") else { return Ok((768, 576)) };
        let properties = Properties::of(film)?;
        let size = |name: &str, default: f64| match properties.number(name, default)? {
            n if (1.0..=32768.0).contains(&n) && n.fract() == 0.0 => Ok(n as u32),
            n => Err(film.error(format!("{name} must be a whole number from 1 to 32768, not {n}"))),
        };
        let (width, height) = (size("width", 768.0)?, size("height", 576.0)?);
        // Output formats only: veach writes linear RGB EXR.
        for name in ["pixel_format", "component_format", "file_format"] {
            properties.text(name)?;
        }
        properties.boolean("banner", false)?;
        match properties.object(|o| o.tag == "rfilter").and_then(|f| f.attribute("type")) {
            Some("box") => {}
            other => self.note(
                film,
                format!(
                    "reconstruction filter {} rendered as veach's box filter",
                    other.unwrap_or("gaussian (Mitsuba's default)")
                ),
            ),
        }
        properties.all_taken()?;
        Ok((width, height))
    }

    fn sampler(&mut self, sensor: &Properties) -> Result<u32, ImportError> {
        let Some(sampler) = sensor.object(|o| o.tag == "sampler") else { return Ok(4) };
        let properties = Properties::of(sampler)?;
        let count = properties.number("sample_count", 4.0)?;
        let seed = properties.number("seed", 0.0)?;
        let kind = sampler.attribute("type").unwrap_or("independent");
        properties.boolean("jitter", true)?;
        properties.number("scramble_seed", 0.0)?;
        properties.all_taken()?;
        match kind {
            "independent" => {
                let _ = writeln!(self.render, "sampler = \"independent\"");
            }
            other => self.note(
                sampler,
                format!("sampler {other} has no veach equivalent: veach's default sampler is used"),
            ),
        }
        if !(count >= 1.0 && count <= crate::settings::MAX_SPP as f64 && count.fract() == 0.0) {
            return Err(sampler.error(format!(
                "sample_count must be a whole number from 1 to {}, not {count}",
                crate::settings::MAX_SPP
            )));
        }
        if !(seed >= 0.0 && seed <= u32::MAX as f64 && seed.fract() == 0.0) {
            return Err(
                sampler.error(format!("seed must be a whole number from 0 to {}, not {seed}", u32::MAX))
            );
        }
        let _ = writeln!(self.render, "seed = {}", seed as u32);
        Ok(count as u32)
    }

    fn shape(&mut self, element: &Element, objects: &HashMap<&str, &Element>) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        let emitter = properties.object(|o| o.tag == "emitter");
        let radiance = match emitter {
            Some(emitter) if emitter.attribute("type") == Some("area") => {
                let emitted = Properties::of(emitter)?;
                let radiance = emitted.color("radiance", Vec3::ONE)?;
                emitted.all_taken()?;
                Some(radiance)
            }
            Some(emitter) => {
                return Err(emitter.error(format!(
                    "{} on a shape: not imported (only area emitters are)",
                    emitter.describe()
                )))
            }
            None => None,
        };
        let to_world = properties.transform("to_world")?;
        let kind = element.attribute("type").unwrap_or_default();
        if kind == "sphere" {
            return self.sphere(element, &properties, radiance, to_world);
        }
        let source = match kind {
            "obj" | "ply" => {
                let file = properties
                    .text("filename")?
                    .ok_or_else(|| element.error(format!("{} needs a filename", element.describe())))?;
                format!("file = {}", toml_string(&self.relative(&file)))
            }
            "rectangle" | "cube" => format!("shape = \"{kind}\""),
            _ => {
                return Err(
                    element.error(format!("{}: not imported (veach has no such shape)", element.describe()))
                )
            }
        };
        let face_normals = properties.boolean("face_normals", false)?;
        let flip = properties.boolean("flip_normals", false)?;
        let material = match radiance {
            Some(_) => {
                // Dropped: veach's emitters reflect nothing.
                properties.object(is_bsdf);
                self.note(element, EMITTERS_REFLECT_NOTHING.into());
                None
            }
            None => Some(self.material(element, &properties, objects)?),
        };
        properties.all_taken()?;
        let _ = write!(self.meshes, "\n{}[[mesh]]\n{source}\n", at(element));
        if let Some(matrix) = to_world {
            let rows = matrix.transpose().to_cols_array().map(|v| format!("{v:?}")).join(", ");
            let _ = writeln!(self.meshes, "transform = {{ matrix = [{rows}] }}");
        }
        if face_normals {
            let _ = writeln!(self.meshes, "face_normals = true");
        }
        if flip {
            let _ = writeln!(self.meshes, "flip_normals = true");
        }
        match (material, radiance) {
            (_, Some(radiance)) => {
                let _ = writeln!(self.meshes, "emission = {}", triple(radiance));
            }
            (Some(name), None) => {
                let _ = writeln!(self.meshes, "material = \"{name}\"");
            }
            (None, None) => {}
        }
        Ok(())
    }

    fn sphere(
        &mut self,
        element: &Element,
        properties: &Properties,
        radiance: Option<Vec3>,
        to_world: Option<Mat4>,
    ) -> Result<(), ImportError> {
        let Some(radiance) = radiance else {
            return Err(
                element.error("<shape type=\"sphere\"> without an area emitter: veach's spheres are lights")
            );
        };
        let center = properties.triple("center")?.unwrap_or(Vec3::ZERO);
        let radius = properties.number("radius", 1.0)? as f32;
        if properties.boolean("flip_normals", false)? {
            return Err(element.error("flip_normals on a sphere light: veach's spheres emit outward"));
        }
        let matrix = to_world.unwrap_or(Mat4::IDENTITY);
        let scale = matrix.transform_vector3(Vec3::X).length();
        let round = [Vec3::Y, Vec3::Z]
            .iter()
            .all(|&axis| (matrix.transform_vector3(axis).length() - scale).abs() <= 1e-5 * scale);
        if !round || matrix.determinant().abs() <= 0.0 {
            return Err(
                element.error("a sphere's to_world must scale every axis alike: veach's spheres are round")
            );
        }
        let center = matrix.transform_point3(center);
        properties.object(is_bsdf);
        self.note(element, EMITTERS_REFLECT_NOTHING.into());
        properties.all_taken()?;
        let _ = write!(
            self.lights,
            "\n{}[[light]]\ntype = \"sphere\"\ncenter = {}\nradius = {:?}\nradiance = {}\n",
            at(element),
            triple(center),
            radius * scale,
            triple(radiance)
        );
        Ok(())
    }

    /// The shape's BSDF (its own, a reference, or Mitsuba's default diffuse 0.5) as a material.
    fn material(
        &mut self,
        shape: &Element,
        properties: &Properties,
        objects: &HashMap<&str, &Element>,
    ) -> Result<String, ImportError> {
        let given = properties.object(is_bsdf);
        let bsdf = match given {
            Some(reference) if reference.tag == "ref" => {
                let id = reference.attribute("id").unwrap_or_default();
                *objects.get(id).filter(|o| o.tag == "bsdf").ok_or_else(|| {
                    reference.error(format!("<ref id=\"{id}\"> names no <bsdf> of the scene"))
                })?
            }
            Some(bsdf) => bsdf,
            None => return Ok(self.diffuse_default(shape)),
        };
        let key = format!("{}:{}", bsdf.file.display(), bsdf.line);
        if let Some(name) = self.material_ids.get(&key) {
            return Ok(name.clone());
        }
        let (inner, two_sided) = match bsdf.attribute("type") {
            Some("twosided") => {
                match bsdf.children.iter().filter(|c| c.tag == "bsdf").collect::<Vec<_>>()[..] {
                    [inner] => (inner, true),
                    _ => {
                        let message = "<bsdf type=\"twosided\"> must hold one <bsdf>: veach's materials are alike on both sides";
                        return Err(bsdf.error(message));
                    }
                }
            }
            _ => (bsdf, false),
        };
        if !two_sided {
            self.note(
                bsdf,
                format!(
                    "{} is one-sided in Mitsuba (black from behind); veach's materials are two-sided",
                    bsdf.describe()
                ),
            );
        }
        let name = format!("m{}", self.material_ids.len());
        let section = material_section(inner, &name)?;
        let _ = write!(self.materials, "\n{}{section}", at(bsdf));
        self.material_ids.insert(key, name.clone());
        Ok(name)
    }

    fn diffuse_default(&mut self, shape: &Element) -> String {
        let key = "default".to_string();
        if let Some(name) = self.material_ids.get(&key) {
            return name.clone();
        }
        let name = format!("m{}", self.material_ids.len());
        let _ = write!(
            self.materials,
            "\n{}[[material]]\nname = \"{name}\"\ntype = \"diffuse\"\nalbedo = [0.5, 0.5, 0.5]\n",
            at(shape)
        );
        self.material_ids.insert(key, name.clone());
        self.note(
            shape,
            "a shape without a BSDF: Mitsuba's default, one-sided diffuse 0.5, imported two-sided".into(),
        );
        name
    }

    fn emitter(&mut self, element: &Element) -> Result<(), ImportError> {
        let properties = Properties::of(element)?;
        match element.attribute("type") {
            Some("point") => {
                let to_world = properties.transform("to_world")?.unwrap_or(Mat4::IDENTITY);
                let position = properties.triple("position")?.unwrap_or(Vec3::ZERO);
                let intensity = properties.color("intensity", Vec3::ONE)?;
                properties.all_taken()?;
                let position = to_world.transform_point3(position);
                let _ = write!(
                    self.lights,
                    "\n{}[[light]]\ntype = \"point\"\nposition = {}\nintensity = {}\n",
                    at(element),
                    triple(position),
                    triple(intensity)
                );
            }
            Some("constant") => {
                let radiance = properties.color("radiance", Vec3::ONE)?;
                properties.all_taken()?;
                if !self.environment.is_empty() {
                    return Err(element.error("a second environment emitter: veach has one environment"));
                }
                let _ = write!(
                    self.environment,
                    "\n{}[environment]\nradiance = {}\n",
                    at(element),
                    triple(radiance)
                );
            }
            _ => {
                return Err(element.error(format!(
                    "{}: not imported (veach's emitters: area on shapes, point, constant)",
                    element.describe()
                )))
            }
        }
        Ok(())
    }

    /// A file named in the Mitsuba scene, as the veach scene file names it.
    fn relative(&self, file: &str) -> String {
        let full = self.folder.join(file);
        if crate::files::outputs::same_file(&self.folder, &self.scene_folder)
            || self.folder == self.scene_folder
        {
            return file.to_string();
        }
        std::path::absolute(&full).unwrap_or(full).display().to_string()
    }
}

fn material_section(bsdf: &Element, name: &str) -> Result<String, ImportError> {
    let properties = Properties::of(bsdf)?;
    let section = match bsdf.attribute("type") {
        Some("diffuse") => {
            let albedo = properties.color("reflectance", Vec3::splat(0.5))?;
            format!("[[material]]\nname = \"{name}\"\ntype = \"diffuse\"\nalbedo = {}\n", triple(albedo))
        }
        Some("roughconductor") => {
            let distribution = properties.text("distribution")?.unwrap_or_else(|| "beckmann".into());
            if distribution != "ggx" {
                return Err(bsdf.error(format!(
                    "roughconductor with the {distribution} distribution: veach's rough conductor is GGX"
                )));
            }
            if properties.text("material")?.is_some_and(|m| m != "none") {
                return Err(bsdf.error(
                    "roughconductor with a Fresnel material: veach's is material=\"none\" (no Fresnel)",
                ));
            }
            let alpha = properties.number("alpha", f64::NAN)?;
            let (u, v) = (properties.number("alpha_u", alpha)?, properties.number("alpha_v", alpha)?);
            let alpha = if alpha.is_nan() { u } else { alpha };
            if u != v || alpha.is_nan() && u.is_nan() {
                return Err(bsdf.error("roughconductor with alpha_u ≠ alpha_v: veach's GGX is isotropic"));
            }
            let alpha = if alpha.is_nan() { 0.1 } else { alpha };
            properties.boolean("sample_visible", true)?;
            let reflectance = properties.color("specular_reflectance", Vec3::ONE)?;
            format!(
                "[[material]]\nname = \"{name}\"\ntype = \"ggx\"\nreflectance = {}\nalpha = {:?}\n",
                triple(reflectance),
                alpha as f32
            )
        }
        _ => {
            return Err(bsdf.error(format!(
                "{}: not imported (veach's materials: diffuse, roughconductor with GGX)",
                bsdf.describe()
            )))
        }
    };
    properties.all_taken()?;
    Ok(section)
}

/// The vertical field of view of a `fov` along `axis`, in degrees.
fn vertical_fov(fov: f64, axis: &str, width: u32, height: u32) -> Option<f64> {
    let (w, h) = (width as f64, height as f64);
    let tangent = (fov.to_radians() / 2.0).tan();
    let along = match axis {
        "x" => w,
        "y" => h,
        "diagonal" => (w * w + h * h).sqrt(),
        "smaller" => w.min(h),
        "larger" => w.max(h),
        _ => return None,
    };
    Some(2.0 * (tangent * h / along).atan().to_degrees())
}

/// Eye, target and up of a rigid camera transform (camera looks down +z, +y up, +x left).
fn camera_frame(to_world: &Mat4) -> Option<(Vec3, Vec3, Vec3)> {
    let (scale, _, eye) = to_world.to_scale_rotation_translation();
    let rigid = (scale - Vec3::ONE).abs().max_element() < 1e-4 && to_world.determinant() > 0.0;
    let forward = to_world.transform_vector3(Vec3::Z);
    let up = to_world.transform_vector3(Vec3::Y);
    let orthogonal = forward.dot(up).abs() < 1e-4;
    (rigid && orthogonal).then(|| (eye, eye + forward.normalize(), up.normalize()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fov_axis_becomes_the_vertical_fov() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(close(vertical_fov(40.0, "y", 300, 200).unwrap(), 40.0));
        // tan(v/2) = tan(x/2) · h / w.
        let from_x = vertical_fov(60.0, "x", 300, 200).unwrap();
        assert!(close((from_x.to_radians() / 2.0).tan(), (30f64).to_radians().tan() * 200.0 / 300.0));
        assert!(close(vertical_fov(60.0, "smaller", 300, 200).unwrap(), 60.0));
        assert!(close(vertical_fov(60.0, "larger", 300, 200).unwrap(), from_x));
        let diagonal = vertical_fov(60.0, "diagonal", 300, 400).unwrap();
        assert!(close((diagonal.to_radians() / 2.0).tan(), (30f64).to_radians().tan() * 400.0 / 500.0));
        assert!(vertical_fov(60.0, "z", 1, 1).is_none());
    }
}
