//! Mitsuba's `.serialized` meshes: a file of shapes, each a 4-byte header and a zlib stream of
//! its flags, name, positions, optional normals, texture coordinates and colours, and
//! triangles, little-endian; a table of the shapes' offsets and their count end the file.

use std::io::Read;
use std::path::Path;

use glam::Vec3;

use super::mesh_file::{MeshError, MeshFile, MeshObject};
use super::triangle_mesh::TriangleMesh;
use crate::math::limits::MAX_COORDINATE;

const MAGIC: u16 = 0x041C;
const VERTEX_NORMALS: u32 = 0x0001;
const TEXTURE_COORDINATES: u32 = 0x0002;
const VERTEX_COLORS: u32 = 0x0008;
const DOUBLE_PRECISION: u32 = 0x2000;

/// Shape `shape_index` of the file (Mitsuba's `shape_index`, 0 for the first), as one object.
pub fn read_serialized(path: &Path, shape_index: u32) -> Result<MeshFile, MeshError> {
    let error = |message: String| MeshError { path: path.to_path_buf(), line: None, message };
    let bytes = crate::files::input::read_regular_file(path).map_err(|e| error(e.to_string()))?;
    let object = parse_serialized(&bytes, shape_index).map_err(error)?;
    Ok(MeshFile { models: vec![object], materials: Vec::new(), libraries: Vec::new() })
}

/// The shape at `shape_index` of a `.serialized` file's bytes.
pub fn parse_serialized(bytes: &[u8], shape_index: u32) -> Result<MeshObject, String> {
    let version = match bytes {
        [a, b, c, d, ..] if u16::from_le_bytes([*a, *b]) == MAGIC => u16::from_le_bytes([*c, *d]),
        _ => return Err("not a Mitsuba .serialized mesh (no 0x041C header)".into()),
    };
    if !(version == 3 || version == 4) {
        return Err(format!("serialized format version {version}: veach reads versions 3 and 4"));
    }
    let (start, end) = shape_span(bytes, version, shape_index)?;
    if bytes.get(start..start + 4) != Some(&bytes[..4]) {
        return Err(format!("shape {shape_index} does not start with the file's header"));
    }
    let mut stream = flate2::read::ZlibDecoder::new(&bytes[start + 4..end]);
    let shape = read_shape(&mut stream, version).map_err(|e| format!("shape {shape_index}: {e}"))?;
    Ok(shape)
}

/// Where shape `index`'s bytes lie, from the table at the end: one offset per shape (64-bit in
/// version 4, 32-bit in version 3), then the shape count.
fn shape_span(bytes: &[u8], version: u16, index: u32) -> Result<(usize, usize), String> {
    let count_at = bytes.len().checked_sub(4).ok_or("the file ends before its shape count")?;
    let count = u32::from_le_bytes(bytes[count_at..].try_into().expect("4 bytes")) as usize;
    let width = if version == 4 { 8 } else { 4 };
    let table = count.checked_mul(width).and_then(|size| count_at.checked_sub(size));
    let table = table.ok_or(format!("the file is too short for its table of {count} shapes"))?;
    if index as usize >= count {
        return Err(format!("shape_index {index}: the file holds {count} shapes"));
    }
    let offset = |i: usize| -> u64 {
        let at = table + i * width;
        match width {
            8 => u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes")),
            _ => u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes")) as u64,
        }
    };
    let start = offset(index as usize);
    let end = if index as usize + 1 < count { offset(index as usize + 1) } else { table as u64 };
    if !(start.checked_add(4).is_some_and(|header_end| header_end <= end) && end <= table as u64) {
        return Err(format!("shape {index}'s offsets ({start} to {end}) lie outside the file's shapes"));
    }
    Ok((start as usize, end as usize))
}

fn read_shape(stream: &mut impl Read, version: u16) -> Result<MeshObject, String> {
    let flags = u32::from_le_bytes(take(stream, 4)?.try_into().expect("4 bytes"));
    let name = if version == 4 { read_name(stream)? } else { String::new() };
    let vertex_count = u64::from_le_bytes(take(stream, 8)?.try_into().expect("8 bytes"));
    let triangle_count = u64::from_le_bytes(take(stream, 8)?.try_into().expect("8 bytes"));
    if vertex_count > u32::MAX as u64 {
        return Err(format!("{vertex_count} vertices: veach indexes at most 2^32"));
    }
    let scalar = if flags & DOUBLE_PRECISION != 0 { 8 } else { 4 };
    let positions = read_vectors(stream, vertex_count, scalar, 3)?;
    if let Some(index) =
        positions.iter().position(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE)
    {
        return Err(format!("vertex {index}: position {} is outside ±{MAX_COORDINATE:e}", positions[index]));
    }
    let normals = match flags & VERTEX_NORMALS {
        0 => None,
        _ => Some(read_vectors(stream, vertex_count, scalar, 3)?),
    };
    let uvs = match flags & TEXTURE_COORDINATES {
        0 => None,
        _ => Some(read_vectors(stream, vertex_count, scalar, 2)?.iter().map(|uv| uv.truncate()).collect()),
    };
    // Colours are read past: veach does not shade with them.
    if flags & VERTEX_COLORS != 0 {
        skip(stream, vertex_count * 3 * scalar as u64)?;
    }
    let triangles = read_triangles(stream, triangle_count, vertex_count)?;
    let mesh = TriangleMesh { positions: positions.into(), triangles: triangles.into(), normals, uvs };
    Ok(MeshObject { name, mesh, material: None })
}

/// A NUL-terminated UTF-8 name, at most 64 KiB.
fn read_name(stream: &mut impl Read) -> Result<String, String> {
    let mut name = Vec::new();
    loop {
        match take(stream, 1)?[0] {
            0 => break,
            byte if name.len() < 1 << 16 => name.push(byte),
            _ => return Err("the shape's name runs past 64 KiB".into()),
        }
    }
    String::from_utf8(name).map_err(|_| "the shape's name is not UTF-8".into())
}

/// `count` vectors of `width` scalars of `scalar` bytes (f32 or f64), the rest of a `Vec3` zero.
fn read_vectors(
    stream: &mut impl Read,
    count: u64,
    scalar: usize,
    width: usize,
) -> Result<Vec<Vec3>, String> {
    let size = count.checked_mul((scalar * width) as u64).ok_or("the vertex count overflows")?;
    let bytes = take_all(stream, size)?;
    let value = |item: &[u8]| match scalar {
        8 => f64::from_le_bytes(item.try_into().expect("8 bytes")) as f32,
        _ => f32::from_le_bytes(item.try_into().expect("4 bytes")),
    };
    let vector = |record: &[u8]| {
        let mut coordinates = [0.0; 3];
        for (slot, item) in coordinates.iter_mut().zip(record.chunks_exact(scalar)) {
            *slot = value(item);
        }
        Vec3::from_array(coordinates)
    };
    Ok(bytes.chunks_exact(scalar * width).map(vector).collect())
}

fn read_triangles(stream: &mut impl Read, count: u64, vertex_count: u64) -> Result<Vec<[u32; 3]>, String> {
    let bytes = take_all(stream, count.checked_mul(12).ok_or(format!("{count} triangles overflow"))?)?;
    let index = |item: &[u8]| u32::from_le_bytes(item.try_into().expect("4 bytes"));
    let triangles: Vec<[u32; 3]> =
        bytes.chunks_exact(12).map(|t| [index(&t[0..4]), index(&t[4..8]), index(&t[8..12])]).collect();
    if let Some(face) = triangles.iter().position(|t| t.iter().any(|&v| v as u64 >= vertex_count)) {
        return Err(format!("triangle {face} names vertex {:?} of {vertex_count}", triangles[face]));
    }
    Ok(triangles)
}

fn take(stream: &mut impl Read, length: usize) -> Result<Vec<u8>, String> {
    take_all(stream, length as u64)
}

/// Exactly `length` bytes of the stream. The buffer grows as the bytes arrive, so that a count
/// the stream does not hold costs no memory before it is found out.
fn take_all(stream: &mut impl Read, length: u64) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let read = stream
        .take(length)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("the zlib stream is damaged: {e}"))?;
    if (read as u64) < length {
        return Err(format!("the shape's data ends after {read} of {length} bytes"));
    }
    Ok(bytes)
}

fn skip(stream: &mut impl Read, length: u64) -> Result<(), String> {
    let skipped = std::io::copy(&mut stream.take(length), &mut std::io::sink())
        .map_err(|e| format!("the zlib stream is damaged: {e}"))?;
    match skipped < length {
        true => Err(format!("the shape's data ends after {skipped} of {length} bytes")),
        false => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// One shape as Mitsuba writes it: header, then the zlib stream.
    fn shape(
        version: u16,
        flags: u32,
        name: &str,
        positions: &[[f64; 3]],
        extra: &[u8],
        triangles: &[[u32; 3]],
    ) -> Vec<u8> {
        let mut body = flags.to_le_bytes().to_vec();
        if version == 4 {
            body.extend(name.as_bytes());
            body.push(0);
        }
        body.extend((positions.len() as u64).to_le_bytes());
        body.extend((triangles.len() as u64).to_le_bytes());
        for p in positions.iter().flatten() {
            match flags & DOUBLE_PRECISION {
                0 => body.extend((*p as f32).to_le_bytes()),
                _ => body.extend(p.to_le_bytes()),
            }
        }
        body.extend(extra);
        body.extend(triangles.iter().flatten().flat_map(|v| v.to_le_bytes()));
        let mut encoder = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        encoder.write_all(&body).unwrap();
        [MAGIC.to_le_bytes(), version.to_le_bytes()]
            .concat()
            .into_iter()
            .chain(encoder.finish().unwrap())
            .collect()
    }

    /// The shapes one after another, then their offsets and count.
    fn file(version: u16, shapes: &[Vec<u8>]) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut offsets = Vec::new();
        for shape in shapes {
            offsets.push(bytes.len() as u64);
            bytes.extend(shape);
        }
        for offset in offsets {
            match version {
                4 => bytes.extend(offset.to_le_bytes()),
                _ => bytes.extend((offset as u32).to_le_bytes()),
            }
        }
        bytes.extend((shapes.len() as u32).to_le_bytes());
        bytes
    }

    const TRIANGLE: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    fn floats(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    #[test]
    fn each_shape_of_a_file_is_found_by_its_index() {
        let normals = floats(&[0.0, 0.0, 1.0, 0.6, 0.0, 0.8, 0.0, 0.6, 0.8]);
        let uv_and_colors = [floats(&[0.5, 0.75, 0.1, 0.2, 1.0, 0.0]), floats(&[0.25; 9])].concat();
        let wide = TRIANGLE.map(|p| p.map(|c| 2.0 * c));
        let shapes = [
            shape(4, 0x1000 | VERTEX_NORMALS, "tri", &TRIANGLE, &normals, &[[0, 1, 2]]),
            shape(4, DOUBLE_PRECISION, "second", &wide, &[], &[[0, 1, 2]]),
            shape(
                4,
                0x1000 | TEXTURE_COORDINATES | VERTEX_COLORS,
                "third",
                &TRIANGLE,
                &uv_and_colors,
                &[[2, 1, 0]],
            ),
        ];
        let bytes = file(4, &shapes);
        let first = parse_serialized(&bytes, 0).unwrap();
        assert_eq!((first.name.as_str(), first.mesh.positions[1]), ("tri", Vec3::X));
        assert_eq!(first.mesh.normals.as_ref().unwrap()[1], Vec3::new(0.6, 0.0, 0.8));
        let second = parse_serialized(&bytes, 1).unwrap();
        assert_eq!(
            (second.mesh.positions[1], second.mesh.normals.is_none()),
            (Vec3::new(2.0, 0.0, 0.0), true)
        );
        let third = parse_serialized(&bytes, 2).unwrap().mesh;
        assert_eq!(third.triangles[0], [2, 1, 0], "colours read past");
        assert_eq!(third.uvs.unwrap()[1], glam::Vec2::new(0.1, 0.2), "texture coordinates as stored");
        assert!(first.mesh.uvs.is_none());
        let old = file(3, &[shape(3, 0x1000, "", &TRIANGLE, &[], &[[0, 1, 2]])]);
        assert_eq!(parse_serialized(&old, 0).unwrap().mesh.positions[2], Vec3::Y, "version 3");
    }

    #[test]
    fn damaged_files_are_refused_without_allocating_what_they_claim() {
        let good = file(4, &[shape(4, 0x1000, "a", &TRIANGLE, &[], &[[0, 1, 2]])]);
        let refused = |bytes: &[u8], index: u32, expected: &str| {
            let message = parse_serialized(bytes, index).unwrap_err();
            assert!(message.contains(expected), "{message:?} lacks {expected:?}");
        };
        refused(&good, 1, "shape_index 1: the file holds 1 shapes");
        refused(b"PLY", 0, "no 0x041C header");
        refused(&[0x1C, 0x04, 9, 0], 0, "version 9");
        refused(&good[..good.len() - 9], 0, "too short");
        let mut torn = good.clone();
        torn[10] ^= 0xFF;
        refused(&torn, 0, "shape 0:");
        refused(
            &file(4, &[shape(4, 0x1000, "a", &TRIANGLE, &[], &[[0, 1, 3]])]),
            0,
            "names vertex [0, 1, 3] of 3",
        );
        refused(&file(4, &[shape(4, 0x1000, "a", &[[f64::NAN; 3]], &[], &[])]), 0, "outside");
        // A header that claims 2^40 triangles over a stream that holds one.
        let mut claim = 0x1000u32.to_le_bytes().to_vec();
        claim.extend(b"a\0");
        claim.extend(3u64.to_le_bytes());
        claim.extend((1u64 << 40).to_le_bytes());
        claim.extend(floats(&[0.0; 9]));
        claim.extend([0u8; 12]);
        let mut encoder = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        encoder.write_all(&claim).unwrap();
        let header = [MAGIC.to_le_bytes(), 4u16.to_le_bytes()].concat();
        let bytes = file(4, &[[header, encoder.finish().unwrap()].concat()]);
        refused(&bytes, 0, "ends after 12 of 13194139533312 bytes");
    }
}
