//! What is rendered: the scene file, meshes, camera, materials and lights in one Embree scene.

pub mod camera;
mod error;
pub mod file;
mod load;
pub mod mesh;
pub mod sphere_mesh;
mod surface;
pub mod terrain;

use std::path::PathBuf;

pub use camera::{Camera, CameraError};
pub use error::SceneError;
pub use mesh::{load_obj, MeshError, TriangleMesh};
pub use surface::{EmitterHit, SurfacePoint};

use crate::bsdf::Material;
use crate::embree::{self, Sphere};
use crate::light::LightSet;
use crate::settings::RenderSettings;

/// A triangle mesh with one material; emissive meshes know their first emitter index.
#[derive(Debug, Clone)]
pub struct MeshShape {
    pub mesh: TriangleMesh,
    pub material: usize,
    /// Emitter of triangle i is `first_emitter + i`.
    pub first_emitter: Option<usize>,
}

/// The sphere lights, one Embree geometry; sphere i is emitter `first_emitter + i`.
#[derive(Debug, Clone)]
pub struct SphereShape {
    pub spheres: Vec<Sphere>,
    pub first_emitter: usize,
}

/// One shape per Embree geometry, indexed by `GeometryId`.
#[derive(Debug, Clone)]
pub enum Shape {
    Mesh(MeshShape),
    Spheres(SphereShape),
}

pub struct Scene {
    pub path: PathBuf,
    pub camera: Camera,
    /// The file's `[render]` values, overridden by the command line, with defaults filled in.
    pub settings: RenderSettings,
    pub materials: Vec<Material>,
    pub shapes: Vec<Shape>,
    pub lights: LightSet,
    pub accel: embree::Scene,
    /// Largest side of the scene's bounding box.
    pub extent: f32,
    pub triangle_count: usize,
    /// The files the scene was made from: the scene file, its OBJ files and its map.
    pub inputs: Vec<PathBuf>,
}

impl Scene {
    /// The triangle meshes, without the sphere lights.
    pub fn triangle_meshes(&self) -> impl Iterator<Item = &TriangleMesh> {
        self.shapes.iter().filter_map(|shape| match shape {
            Shape::Mesh(m) => Some(&m.mesh),
            Shape::Spheres(_) => None,
        })
    }
}
