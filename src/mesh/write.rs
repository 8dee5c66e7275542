//! Writing a mesh as OBJ or PLY.

use std::path::Path;

use super::ply_write::{save_ply, PlyFormat};
use super::triangle_mesh::TriangleMesh;
use crate::process::cancel::{cancelled, Cancel};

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

/// Writes `mesh` as `format` says; a failed or cancelled write leaves no partial file.
pub fn save_mesh(
    mesh: &TriangleMesh,
    path: &Path,
    format: MeshFormat,
    cancel: &Cancel,
) -> std::io::Result<()> {
    match format {
        MeshFormat::Obj => save_obj(mesh, path, cancel),
        MeshFormat::Ply(ply_format) => save_ply(mesh, path, ply_format, cancel),
    }
}

/// Writes `mesh` as OBJ; a failed write leaves no partial file.
pub fn save_obj(mesh: &TriangleMesh, path: &Path, cancel: &Cancel) -> std::io::Result<()> {
    use std::io::Write;
    crate::files::outputs::write_atomically(path, |out| {
        for p in &mesh.positions {
            writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
        }
        for n in mesh.normals.iter().flatten() {
            writeln!(out, "vn {} {} {}", n.x, n.y, n.z)?;
        }
        for (index, t) in mesh.triangles.iter().enumerate() {
            if index % 4096 == 0 && cancel.is_cancelled() {
                return Err(cancelled());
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
