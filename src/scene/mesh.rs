//! Triangle meshes, and the objects and materials an OBJ file holds.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::ply_write::{save_ply, PlyFormat};
use crate::embree::SharedBuffer;

/// Positions and counter-clockwise triangles, with optional per-vertex shading normals. Embree
/// reads the positions and triangles in place: the renderer and Embree share one copy.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: SharedBuffer<Vec3>,
    pub triangles: SharedBuffer<[u32; 3]>,
    pub normals: Option<Vec<Vec3>>,
}

impl TriangleMesh {
    /// Axis-aligned bounds as (min, max); `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))))
    }

    /// One mesh holding all of `meshes`; normals are kept only if every mesh has them.
    pub fn merged<'a>(meshes: impl IntoIterator<Item = &'a TriangleMesh>) -> TriangleMesh {
        let (mut positions, mut triangles) = (Vec::new(), Vec::new());
        let mut normals = Some(Vec::new());
        for mesh in meshes {
            let base = positions.len() as u32;
            positions.extend_from_slice(&mesh.positions);
            triangles.extend(mesh.triangles.iter().map(|t| t.map(|v| v + base)));
            normals = normals.zip(mesh.normals.as_ref()).map(|(mut all, n)| {
                all.extend(n);
                all
            });
        }
        TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals }
    }

    pub fn triangle(&self, index: usize) -> [Vec3; 3] {
        self.triangles[index].map(|v| self.positions[v as usize])
    }
}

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
}

/// Loads a mesh file by its extension: every object of an OBJ file with its MTL materials, or
/// a PLY file as one object (polygons fan-triangulated in both).
pub fn load_mesh_file(path: &Path) -> Result<MeshFile, MeshError> {
    let is_ply = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    if is_ply {
        super::ply::read_ply(path)
    } else {
        super::obj::read_obj(path)
    }
}

/// Loads every object of a mesh file into one mesh, without materials.
pub fn load_mesh(path: &Path) -> Result<TriangleMesh, MeshError> {
    let file = load_mesh_file(path)?;
    Ok(TriangleMesh::merged(file.models.iter().map(|m| &m.mesh)))
}

/// How a mesh is written: chosen by the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    Obj,
    Ply(PlyFormat),
}

impl MeshFormat {
    /// PLY (in `ply_format`) for a name ending in `.ply`, else OBJ (`/dev/stdout`, say).
    pub fn for_path(path: &Path, ply_format: PlyFormat) -> Self {
        match path.extension() {
            Some(e) if e.eq_ignore_ascii_case("ply") => MeshFormat::Ply(ply_format),
            _ => MeshFormat::Obj,
        }
    }
}

/// Writes `mesh` as `format` says; a failed write leaves no partial file.
pub fn save_mesh(mesh: &TriangleMesh, path: &Path, format: MeshFormat) -> std::io::Result<()> {
    match format {
        MeshFormat::Obj => save_obj(mesh, path),
        MeshFormat::Ply(ply_format) => save_ply(mesh, path, ply_format),
    }
}

/// Writes `mesh` as OBJ; a failed write leaves no partial file.
pub fn save_obj(mesh: &TriangleMesh, path: &Path) -> std::io::Result<()> {
    use std::io::Write;
    crate::output::write_atomically(path, |out| {
        for p in &mesh.positions {
            writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
        }
        for n in mesh.normals.iter().flatten() {
            writeln!(out, "vn {} {} {}", n.x, n.y, n.z)?;
        }
        for (index, t) in mesh.triangles.iter().enumerate() {
            if index % 4096 == 0 && crate::interrupt::requested() {
                return Err(crate::interrupt::interrupted());
            }
            let [a, b, c] = t.map(|i| i + 1);
            match mesh.normals {
                Some(_) => writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?,
                None => writeln!(out, "f {a} {b} {c}")?,
            }
        }
        Ok(())
    })
}
