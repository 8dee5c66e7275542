//! Triangle meshes and loading them from OBJ/MTL files with tobj.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::obj_check::{check_mtl, check_obj};
use crate::input::read_regular_file;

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
        Some(self.positions.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))))
    }

    /// One mesh holding all of `meshes`; normals are kept only if every mesh has them.
    pub fn merged<'a>(meshes: impl IntoIterator<Item = &'a TriangleMesh>) -> TriangleMesh {
        let mut merged = TriangleMesh::default();
        let mut normals = Some(Vec::new());
        for mesh in meshes {
            let base = merged.positions.len() as u32;
            merged.positions.extend(&mesh.positions);
            merged.triangles.extend(mesh.triangles.iter().map(|t| t.map(|v| v + base)));
            normals = normals.zip(mesh.normals.as_ref()).map(|(mut all, n)| {
                all.extend(n);
                all
            });
        }
        merged.normals = normals;
        merged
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
pub struct ObjModel {
    pub name: String,
    pub mesh: TriangleMesh,
    pub material: Option<usize>,
}

/// The objects of an OBJ file and the materials of its MTL library.
#[derive(Debug, Clone)]
pub struct ObjFile {
    pub models: Vec<ObjModel>,
    pub materials: Vec<tobj::Material>,
}

/// Loads every object of an OBJ file (polygons triangulated) with its MTL materials. Both
/// are checked line by line first, so that a bad value is reported with its file and line.
pub fn load_obj_file(path: &Path) -> Result<ObjFile, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let bytes = read_regular_file(path).map_err(|m| error(None, m))?;
    // Bytes that are not UTF-8 (a Latin-1 comment, say) become U+FFFD.
    let text = String::from_utf8_lossy(&bytes);
    check_obj(&text).map_err(|bad| error(Some(bad.line), bad.message))?;
    let options =
        tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let mtl_error = std::cell::RefCell::new(None);
    let folder = path.parent().unwrap_or(Path::new("."));
    let load_mtl = |name: &Path| {
        load_mtl_file(&folder.join(name)).unwrap_or_else(|e| {
            mtl_error.borrow_mut().get_or_insert(e);
            Err(tobj::LoadError::OpenFileFailed)
        })
    };
    let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, load_mtl)
        .map_err(|e| error(None, format!("cannot load OBJ: {e}")))?;
    if let Some(e) = mtl_error.into_inner() {
        return Err(e);
    }
    let materials = materials.map_err(|e| error(None, format!("cannot load its MTL: {e}")))?;
    let models: Vec<ObjModel> = models.into_iter().map(obj_model).collect();
    if models.iter().all(|m| m.mesh.triangles.is_empty()) {
        return Err(error(None, "the OBJ file has no faces".into()));
    }
    Ok(ObjFile { models, materials })
}

/// The MTL file checked, then tobj's reading of it.
fn load_mtl_file(path: &Path) -> Result<tobj::MTLLoadResult, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let bytes = read_regular_file(path).map_err(|m| error(None, m))?;
    let text = String::from_utf8_lossy(&bytes);
    check_mtl(&text).map_err(|bad| error(Some(bad.line), bad.message))?;
    Ok(tobj::load_mtl_buf(&mut text.as_bytes()))
}

fn obj_model(model: tobj::Model) -> ObjModel {
    let mesh = &model.mesh;
    let normals = (!mesh.normals.is_empty() && mesh.normals.len() == mesh.positions.len())
        .then(|| mesh.normals.chunks_exact(3).map(Vec3::from_slice).collect());
    ObjModel {
        name: model.name,
        material: mesh.material_id,
        mesh: TriangleMesh {
            positions: mesh.positions.chunks_exact(3).map(Vec3::from_slice).collect(),
            triangles: mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
            normals,
        },
    }
}

/// Loads every object of an OBJ file into one mesh, without materials (for benchmarks).
pub fn load_obj(path: &Path) -> Result<TriangleMesh, MeshError> {
    let file = load_obj_file(path)?;
    Ok(TriangleMesh::merged(file.models.iter().map(|m| &m.mesh)))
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
