//! What is rendered: meshes, camera (and, with the scene file, materials and lights).

pub mod camera;
pub mod mesh;
pub mod terrain;

pub use camera::{Camera, CameraError};
pub use mesh::{load_obj, MeshError, TriangleMesh};
