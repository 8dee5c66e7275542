//! What a mesh file holds: its objects, their MTL materials, and the error of a bad file.

use std::path::PathBuf;

use super::triangle_mesh::TriangleMesh;

#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct MeshError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

/// One object of an OBJ file with the index of its MTL material, if any.
#[derive(Debug, Clone)]
pub struct MeshObject {
    pub name: String,
    pub mesh: TriangleMesh,
    pub material: Option<usize>,
}

/// The objects of a mesh file and the materials of its MTL libraries.
#[derive(Debug, Clone)]
pub struct MeshFile {
    pub models: Vec<MeshObject>,
    pub materials: Vec<tobj::Material>,
    /// The MTL files it read: inputs of whatever the mesh is loaded for.
    pub libraries: Vec<PathBuf>,
}
