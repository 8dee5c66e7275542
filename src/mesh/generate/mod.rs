//! Meshes made from parameters: spheres, blobs and terrains for tests and benchmarks.

pub mod blob;
pub mod shapes;
pub mod sphere_mesh;
pub mod terrain;
