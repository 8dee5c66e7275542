//! Triangle meshes and loading them from OBJ/MTL files with tobj.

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

/// Loads every object of an OBJ file (polygons triangulated) with its MTL materials.
pub fn load_obj_file(path: &Path) -> Result<ObjFile, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let options =
        tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        match first_bad_face(&text) {
            Some(bad) => error(Some(bad.line), format!("bad face: {}", bad.reason)),
            None => error(None, format!("cannot load OBJ: {e}")),
        }
    })?;
    let materials = materials.map_err(|e| error(None, format!("cannot load its MTL: {e}")))?;
    let models: Vec<ObjModel> = models.into_iter().map(obj_model).collect();
    if models.iter().all(|m| m.mesh.triangles.is_empty()) {
        return Err(error(None, "the OBJ file has no faces".into()));
    }
    Ok(ObjFile { models, materials })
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

/// A face line that tobj cannot use, found again to name its line.
struct BadFace {
    line: usize,
    reason: String,
}

fn first_bad_face(text: &str) -> Option<BadFace> {
    let mut vertices = 0i64;
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertices += 1,
            Some("f") => {
                let corners: Vec<&str> = words.collect();
                let bad = |reason: String| Some(BadFace { line: number + 1, reason });
                if corners.len() < 3 {
                    return bad(format!("{} corners, a face needs 3", corners.len()));
                }
                for corner in corners {
                    let index = corner.split('/').next().unwrap_or("");
                    match index.parse::<i64>() {
                        Ok(i) if i > 0 && i <= vertices => {}
                        Ok(i) if i < 0 && -i <= vertices => {}
                        Ok(i) => return bad(format!("vertex {i} does not exist ({vertices} so far)")),
                        Err(_) => return bad(format!("{corner:?} is not a vertex index")),
                    }
                }
            }
            _ => {}
        }
    }
    None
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
