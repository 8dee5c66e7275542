//! Reading a mesh file, OBJ, PLY or Mitsuba's serialized format by its extension.

use std::path::Path;

use super::mesh_file::{MeshError, MeshFile};
use super::triangle_mesh::TriangleMesh;
use crate::process::progress::ProgressReporter;

/// Loads a mesh file by its extension: every object of an OBJ file with its MTL materials, a
/// PLY file as one object (polygons fan-triangulated in both), or the first shape of a
/// `.serialized` file. Reading and parsing an OBJ or PLY file is reported to `progress`.
pub fn load_mesh_file(path: &Path, progress: &ProgressReporter) -> Result<MeshFile, MeshError> {
    let extension = |name: &str| path.extension().is_some_and(|e| e.eq_ignore_ascii_case(name));
    if extension("ply") {
        super::ply::read_ply(path, progress)
    } else if extension("serialized") {
        super::serialized::read_serialized(path, 0)
    } else {
        super::obj::read_obj(path, progress)
    }
}

/// Loads every object of a mesh file into one mesh, without materials.
pub fn load_mesh(path: &Path, progress: &ProgressReporter) -> Result<TriangleMesh, MeshError> {
    let file = load_mesh_file(path, progress)?;
    Ok(TriangleMesh::merged(file.models.iter().map(|m| &m.mesh)))
}
