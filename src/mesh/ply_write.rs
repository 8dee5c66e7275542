//! Writing a mesh as PLY: float positions (and normals), faces as uchar counts of int indices.

use std::io::{self, Write};
use std::path::Path;

pub use super::ply_header::PlyFormat;
use super::triangle_mesh::TriangleMesh;
use crate::process::cancel::{cancelled, Cancel};

/// Writes `mesh` as PLY in `format`; a failed or interrupted write leaves no partial file.
pub fn save_ply(mesh: &TriangleMesh, path: &Path, format: PlyFormat, cancel: &Cancel) -> io::Result<()> {
    crate::files::outputs::write_atomically(path, |out| {
        write_header(out, mesh, format)?;
        match format {
            PlyFormat::Ascii => write_ascii(out, mesh, cancel),
            PlyFormat::BinaryLittleEndian => {
                write_binary(out, mesh, f32::to_le_bytes, u32::to_le_bytes, cancel)
            }
            PlyFormat::BinaryBigEndian => write_binary(out, mesh, f32::to_be_bytes, u32::to_be_bytes, cancel),
        }
    })
}

fn write_header(out: &mut impl Write, mesh: &TriangleMesh, format: PlyFormat) -> io::Result<()> {
    let format = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::BinaryLittleEndian => "binary_little_endian",
        PlyFormat::BinaryBigEndian => "binary_big_endian",
    };
    writeln!(out, "ply\nformat {format} 1.0\ncomment written by veach")?;
    writeln!(out, "element vertex {}", mesh.positions.len())?;
    writeln!(out, "property float x\nproperty float y\nproperty float z")?;
    if mesh.normals.is_some() {
        writeln!(out, "property float nx\nproperty float ny\nproperty float nz")?;
    }
    writeln!(out, "element face {}", mesh.triangles.len())?;
    writeln!(out, "property list uchar int vertex_indices\nend_header")
}

/// Checks for a stop request every this many items.
const CANCEL_CHECK: usize = 1 << 16;

fn check_cancel(index: usize, cancel: &Cancel) -> io::Result<()> {
    if index.is_multiple_of(CANCEL_CHECK) && cancel.is_cancelled() {
        return Err(cancelled());
    }
    Ok(())
}

/// Shortest decimals that read back as the same f32.
fn write_ascii(out: &mut impl Write, mesh: &TriangleMesh, cancel: &Cancel) -> io::Result<()> {
    for (index, p) in mesh.positions.iter().enumerate() {
        check_cancel(index, cancel)?;
        write!(out, "{} {} {}", p.x, p.y, p.z)?;
        if let Some(n) = mesh.normals.as_ref().map(|normals| normals[index]) {
            write!(out, " {} {} {}", n.x, n.y, n.z)?;
        }
        writeln!(out)?;
    }
    for (index, [a, b, c]) in mesh.triangles.iter().enumerate() {
        check_cancel(index, cancel)?;
        writeln!(out, "3 {a} {b} {c}")?;
    }
    Ok(())
}

fn write_binary(
    out: &mut impl Write,
    mesh: &TriangleMesh,
    float: fn(f32) -> [u8; 4],
    index: fn(u32) -> [u8; 4],
    cancel: &Cancel,
) -> io::Result<()> {
    for (vertex, p) in mesh.positions.iter().enumerate() {
        check_cancel(vertex, cancel)?;
        for value in p.to_array() {
            out.write_all(&float(value))?;
        }
        if let Some(n) = mesh.normals.as_ref().map(|normals| normals[vertex]) {
            for value in n.to_array() {
                out.write_all(&float(value))?;
            }
        }
    }
    for (face, triangle) in mesh.triangles.iter().enumerate() {
        check_cancel(face, cancel)?;
        out.write_all(&[3])?;
        for &corner in triangle {
            out.write_all(&index(corner))?;
        }
    }
    Ok(())
}
