//! What is rendered: camera, materials, shapes and emitters, and the tracer over the shapes.

pub mod camera;
mod error;
pub mod file;
mod file_settings;
mod load;
pub use load::LoadOptions;
pub mod mitsuba;
mod opacity;
pub mod pixel_filter;
mod surface;
pub(crate) mod transform;
mod triangle_hits;

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Affine3A, Mat3A};

pub use camera::{Camera, CameraError, Clip, Crop};
pub use error::{line_of, SceneError};
pub use file_settings::{FileSettings, Origin, SettingsError};
pub use opacity::{Opacity, MAX_SEE_THROUGH};
#[cfg(feature = "internals")]
pub use pixel_filter::FilmSample;
pub use pixel_filter::{GaussianFilter, PixelFilter, TentFilter};
#[cfg(feature = "internals")]
pub use surface::EmitterHit;
pub use surface::SurfacePoint;
pub use triangle_hits::TriangleHits;

use crate::bsdf::{ColorSlot, Material};
use crate::light::Emitter;
use crate::math::sphere::Sphere;
use crate::mesh::TriangleMesh;
use crate::texture::PlacedTexture;
use crate::tracer::Tracer;

/// A triangle mesh with one material; emissive meshes know their first emitter index.
#[derive(Debug, Clone)]
pub struct MeshShape {
    pub mesh: TriangleMesh,
    pub material: usize,
    /// Emitter of triangle i is `first_emitter + i`.
    pub first_emitter: Option<usize>,
}

/// Spheres of one traced geometry: lights, where sphere i is emitter `first_emitter + i`, or
/// surfaces, where sphere i wears material `materials[i]`.
#[derive(Debug, Clone)]
pub struct SphereShape {
    pub spheres: Vec<Sphere>,
    pub first_emitter: Option<usize>,
    pub materials: Vec<usize>,
}

/// A copy of a prototype placed in the scene by an Embree instance.
#[derive(Debug, Clone)]
pub struct InstanceShape {
    pub prototype: usize,
    pub object_to_world: Affine3A,
    pub normal_to_world: Mat3A,
}

/// A named `[[mesh]]` that instances place: its objects, traced as a prototype of their own and
/// indexed by the `GeometryId` of a hit inside an instance.
pub struct Prototype {
    pub shapes: Vec<MeshShape>,
}

/// One shape per traced geometry, indexed by `GeometryId`.
#[derive(Debug, Clone)]
pub enum Shape {
    Mesh(MeshShape),
    Spheres(SphereShape),
    Instance(InstanceShape),
}

/// A material as surfaces wear it: its BSDF, whether its back reflects nothing (Mitsuba's
/// BSDFs outside a `twosided` wrapper; veach's own materials are alike on both sides), and
/// the textures that vary its colours.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceMaterial {
    pub bsdf: Material,
    pub one_sided: bool,
    pub textures: Vec<MaterialTexture>,
    /// Below 1, the surface is partly cut out (Mitsuba's `mask`).
    pub opacity: Option<Opacity>,
}

/// A texture standing for one colour of a material.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialTexture {
    pub slot: ColorSlot,
    pub texture: Arc<PlacedTexture>,
}

impl SurfaceMaterial {
    /// Sets `bsdf` (a copy of this material's) to the BSDF at texture coordinates `uv`: the
    /// textures' values in their slots.
    #[inline(always)]
    pub fn write_at(&self, uv: glam::Vec2, bsdf: &mut Material) {
        bsdf.clone_from(&self.bsdf);
        for texture in &self.textures {
            let set = bsdf.set_color(texture.slot, texture.texture.eval(uv));
            debug_assert!(set, "slots checked at load");
        }
    }
}

/// What is rendered: geometry, materials, emitters and camera. How it is rendered is the
/// integrator's, built from the render settings.
pub struct Scene {
    pub path: PathBuf,
    pub camera: Camera,
    pub materials: Vec<SurfaceMaterial>,
    pub shapes: Vec<Shape>,
    pub prototypes: Vec<Prototype>,
    pub emitters: Vec<Emitter>,
    /// Index of the environment among `emitters`, if the scene has one.
    pub environment: Option<usize>,
    /// Traces rays through the shapes; its hits name them by index.
    pub tracer: Tracer,
    /// Triangles held in memory (an instanced mesh counts once).
    pub triangle_count: usize,
    /// Whether any material has an opacity: only then do rays test for cut-out surfaces.
    pub masked: bool,
    /// The files the scene was made from: the scene file, its OBJ files and its map.
    pub inputs: Vec<PathBuf>,
    /// The `-D NAME=VALUE` a Mitsuba scene was imported with: with `inputs`, what it was made from.
    pub parameters: std::collections::BTreeMap<String, String>,
    pub load: LoadReport,
}

/// What loading the scene took: reading and checking its files, then building its BVHs.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct LoadReport {
    pub read_seconds: f64,
    pub build_seconds: f64,
    /// What Embree holds after the build (BVHs and geometry buffers), and its peak during it.
    pub bvh_bytes: u64,
    pub bvh_peak_bytes: u64,
}

/// A scene file's contents: the scene, and its `[render]` table for the integrator.
pub struct LoadedScene {
    pub scene: Scene,
    pub settings: FileSettings,
}

impl Scene {
    /// The triangle meshes placed directly, without the sphere lights and instances.
    pub fn triangle_meshes(&self) -> impl Iterator<Item = &TriangleMesh> {
        self.shapes.iter().filter_map(|shape| match shape {
            Shape::Mesh(m) => Some(&m.mesh),
            Shape::Spheres(_) | Shape::Instance(_) => None,
        })
    }
}
