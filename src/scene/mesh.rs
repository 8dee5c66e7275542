//! Triangle meshes and loading them from OBJ files with tobj.

use std::path::{Path, PathBuf};

use glam::Vec3;

/// Positions and counter-clockwise triangles, with optional per-vertex shading normals.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub normals: Option<Vec<Vec3>>,
}

impl TriangleMesh {
    /// Axis-aligned bounds as (min, max); `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }
}

#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct MeshError {
    pub path: PathBuf,
    pub message: String,
}

/// Loads every object of an OBJ file into one mesh (polygons triangulated).
pub fn load_obj(path: &Path) -> Result<TriangleMesh, MeshError> {
    let error = |message: String| MeshError {
        path: path.to_path_buf(),
        message,
    };
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) =
        tobj::load_obj(path, &options).map_err(|e| error(format!("cannot load OBJ: {e}")))?;
    let mut mesh = TriangleMesh::default();
    let has_normals = !models.is_empty() && models.iter().all(|m| !m.mesh.normals.is_empty());
    let mut normals = Vec::new();
    for model in &models {
        let base = mesh.positions.len() as u32;
        mesh.positions
            .extend(model.mesh.positions.chunks_exact(3).map(Vec3::from_slice));
        if has_normals {
            normals.extend(model.mesh.normals.chunks_exact(3).map(Vec3::from_slice));
        }
        mesh.triangles.extend(
            model
                .mesh
                .indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
    if mesh.triangles.is_empty() {
        return Err(error("the OBJ file has no faces".into()));
    }
    mesh.normals = has_normals.then_some(normals);
    Ok(mesh)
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
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| i + 1);
            match mesh.normals {
                Some(_) => writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?,
                None => writeln!(out, "f {a} {b} {c}")?,
            }
        }
        Ok(())
    })
}
