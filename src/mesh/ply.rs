//! PLY meshes, ASCII and binary of either byte order: `vertex` x, y, z (float or double) with
//! optional nx, ny, nz, and `face` lists of `vertex_indices` (or `vertex_index`), polygons
//! fan-triangulated. Other properties and elements are read past.

use std::path::Path;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::mesh_file::{MeshError, MeshFile, MeshObject};
use super::numbers::parse_f32;
use super::ply_header::{Element, PlyFormat, PlyHeader, PropertyKind, Scalar};
use super::triangle_mesh::TriangleMesh;
use crate::files::read_progress::LoadProgress;
use crate::math::limits::MAX_COORDINATE;
use crate::process::progress::ProgressReporter;

/// What is wrong, with the line for an ASCII body.
type Parsed<T> = Result<T, (Option<usize>, String)>;

/// Reads a PLY file as one object without materials, named after the file.
pub fn read_ply(path: &Path, reporter: &ProgressReporter) -> Result<MeshFile, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let (bytes, progress) = LoadProgress::read(path, reporter).map_err(|e| error(None, e.to_string()))?;
    let mesh = parse_ply(&bytes).map_err(|(line, message)| error(line, message))?;
    progress.parsed(bytes.len());
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    Ok(MeshFile {
        models: vec![MeshObject { name, mesh, material: None }],
        materials: Vec::new(),
        libraries: Vec::new(),
    })
}

/// The mesh a PLY file's bytes hold; an error gives the line of an ASCII body.
pub fn parse_ply(bytes: &[u8]) -> Parsed<TriangleMesh> {
    let header = PlyHeader::parse(bytes)?;
    let mut body = Body::new(&header, &bytes[header.body_offset..]);
    let mut mesh = None;
    let mut triangles = None;
    // From the header, so that faces may come before the vertices they name.
    let vertex_count = header.elements.iter().find(|e| e.name == "vertex").map_or(0, |e| e.count);
    for element in &header.elements {
        match element.name.as_str() {
            "vertex" if mesh.is_none() => mesh = Some(read_vertices(&mut body, element)?),
            "face" if triangles.is_none() => triangles = Some(read_faces(&mut body, element, vertex_count)?),
            _ => skip_element(&mut body, element)?,
        }
    }
    let vertices = mesh.ok_or((None, "the PLY file has no vertex element".to_string()))?;
    let triangles: Vec<[u32; 3]> = triangles.ok_or((None, "the PLY file has no face element".to_string()))?;
    if triangles.is_empty() {
        return Err((None, "the PLY file has no faces".into()));
    }
    Ok(TriangleMesh {
        positions: vertices.positions.into(),
        triangles: triangles.into(),
        normals: vertices.normals,
        uvs: vertices.uvs,
    })
}

struct Vertices {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
}

/// (u, 1 − v): Mitsuba flips a PLY file's v so that v = 0 is an image's top row.
fn texture_coordinate(u: f32, v: f32) -> Vec2 {
    Vec2::new(u, 1.0 - v)
}

fn read_vertices(body: &mut Body, element: &Element) -> Parsed<Vertices> {
    let axis = |name: &str| element.property(name);
    let position = [axis("x"), axis("y"), axis("z")];
    let [Some(x), Some(y), Some(z)] = position else {
        return Err((Some(element.line), "the vertex element needs properties x, y and z".into()));
    };
    let normal = match [axis("nx"), axis("ny"), axis("nz")] {
        [Some(nx), Some(ny), Some(nz)] => Some([nx, ny, nz]),
        _ => None,
    };
    // The names writers give texture coordinates, as Mitsuba reads them.
    let uv = [["u", "v"], ["s", "t"], ["texture_u", "texture_v"]].iter().find_map(|[u, v]| {
        match (axis(u), axis(v)) {
            (Some(u), Some(v)) => Some([u, v]),
            _ => None,
        }
    });
    body.check_room(element)?;
    if let Some(vertices) = body.float_records(element, position.map(|p| p.unwrap_or(0)), normal, uv) {
        return vertices;
    }
    let mut positions = Vec::with_capacity(element.count + 1);
    let mut normals = normal.map(|_| Vec::with_capacity(element.count));
    let mut uvs = uv.map(|_| Vec::with_capacity(element.count));
    let mut values = vec![0.0f64; element.properties.len()];
    for index in 0..element.count {
        let at = |what: &str| format!("vertex {index} of {}: {what}", element.count);
        for (slot, property) in values.iter_mut().zip(&element.properties) {
            match property.kind {
                PropertyKind::Scalar(scalar) => {
                    *slot = body.scalar(scalar).map_err(|e| body.blame(at(&e)))?
                }
                PropertyKind::List { count, item } => {
                    body.skip_list(count, item).map_err(|e| body.blame(at(&e)))?
                }
            }
        }
        let point = Vec3::new(values[x] as f32, values[y] as f32, values[z] as f32);
        if !point.is_finite() || point.abs().max_element() > MAX_COORDINATE {
            return Err(body.blame(at(&format!("position {point} is outside ±{MAX_COORDINATE:e}"))));
        }
        positions.push(point);
        if let (Some(normals), Some([nx, ny, nz])) = (&mut normals, normal) {
            normals.push(Vec3::new(values[nx] as f32, values[ny] as f32, values[nz] as f32));
        }
        if let (Some(uvs), Some([u, v])) = (&mut uvs, uv) {
            uvs.push(texture_coordinate(values[u] as f32, values[v] as f32));
        }
    }
    Ok(Vertices { positions, normals, uvs })
}

fn read_faces(body: &mut Body, element: &Element, vertex_count: usize) -> Parsed<Vec<[u32; 3]>> {
    let list = element.property("vertex_indices").or_else(|| element.property("vertex_index"));
    let Some(list) = list else {
        return Err((Some(element.line), "the face element has no vertex_indices list".into()));
    };
    let PropertyKind::List { count: count_type, item } = element.properties[list].kind else {
        return Err((Some(element.line), "vertex_indices is not a list".into()));
    };
    if !item.is_integer() {
        return Err((Some(element.line), "vertex_indices must be integers".into()));
    }
    body.check_room(element)?;
    if let Some(triangles) = body.triangle_records(element, item, vertex_count) {
        return triangles;
    }
    let mut triangles = Vec::with_capacity(element.count + 1);
    let mut corners = Vec::new();
    for index in 0..element.count {
        let at = |what: &str| format!("face {index} of {}: {what}", element.count);
        for (position, property) in element.properties.iter().enumerate() {
            match property.kind {
                _ if position == list => {
                    corners.clear();
                    let count = body.count(count_type).map_err(|e| body.blame(at(&e)))?;
                    for _ in 0..count {
                        let corner = body.scalar(item).map_err(|e| body.blame(at(&e)))?;
                        if !(corner >= 0.0 && corner < vertex_count as f64) {
                            let message = format!("vertex {corner} does not exist ({vertex_count} vertices)");
                            return Err(body.blame(at(&message)));
                        }
                        corners.push(corner as u32);
                    }
                    if count < 3 {
                        return Err(body.blame(at(&format!("{count} corners, a face needs 3"))));
                    }
                }
                PropertyKind::Scalar(scalar) => {
                    body.scalar(scalar).map(drop).map_err(|e| body.blame(at(&e)))?
                }
                PropertyKind::List { count, item } => {
                    body.skip_list(count, item).map_err(|e| body.blame(at(&e)))?
                }
            }
        }
        triangles.extend((1..corners.len() - 1).map(|i| [corners[0], corners[i], corners[i + 1]]));
    }
    Ok(triangles)
}

fn skip_element(body: &mut Body, element: &Element) -> Parsed<()> {
    body.check_room(element)?;
    if let (Some(size), false) = (element.fixed_size(), body.is_ascii()) {
        let bytes = size.checked_mul(element.count);
        return body.skip_bytes(bytes).map_err(|e| body.blame(format!("element {}: {e}", element.name)));
    }
    for index in 0..element.count {
        for property in &element.properties {
            let skipped = match property.kind {
                PropertyKind::Scalar(scalar) => body.scalar(scalar).map(drop),
                PropertyKind::List { count, item } => body.skip_list(count, item),
            };
            skipped.map_err(|e| body.blame(format!("{} {index} of {}: {e}", element.name, element.count)))?;
        }
    }
    Ok(())
}

/// Items read straight from a binary body's fixed-size records, on every thread.
const RECORDS_PER_TASK: usize = 1 << 16;

impl<'a> Body<'a> {
    /// Vertices whose properties are all floats, as fixed-size records; `None` for other
    /// layouts and ASCII.
    fn float_records(
        &mut self,
        element: &Element,
        position: [usize; 3],
        normal: Option<[usize; 3]>,
        uv: Option<[usize; 2]>,
    ) -> Option<Parsed<Vertices>> {
        let all_float = element.properties.iter().all(|p| p.kind == PropertyKind::Scalar(Scalar::F32));
        if self.is_ascii() || !all_float {
            return None;
        }
        let record = 4 * element.properties.len();
        let Some(bytes) = self.take(record * element.count) else {
            return Some(Err((
                None,
                format!("truncated: the file ends inside the {} vertices", element.count),
            )));
        };
        let little = self.format == PlyFormat::BinaryLittleEndian;
        let float = |item: &[u8], index: usize| {
            let raw = [item[4 * index], item[4 * index + 1], item[4 * index + 2], item[4 * index + 3]];
            if little {
                f32::from_le_bytes(raw)
            } else {
                f32::from_be_bytes(raw)
            }
        };
        let point =
            |item: &[u8], [x, y, z]: [usize; 3]| Vec3::new(float(item, x), float(item, y), float(item, z));
        let mut positions = Vec::with_capacity(element.count + 1);
        positions.par_extend(
            bytes.par_chunks_exact(record).with_min_len(RECORDS_PER_TASK).map(|item| point(item, position)),
        );
        if let Some(index) =
            positions.iter().position(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE)
        {
            let message = format!(
                "vertex {index} of {}: position {} is outside ±{MAX_COORDINATE:e}",
                element.count, positions[index]
            );
            return Some(Err((None, message)));
        }
        let normals = normal.map(|axes| {
            bytes
                .par_chunks_exact(record)
                .with_min_len(RECORDS_PER_TASK)
                .map(|item| point(item, axes))
                .collect()
        });
        let uvs = uv.map(|[u, v]| {
            bytes
                .par_chunks_exact(record)
                .with_min_len(RECORDS_PER_TASK)
                .map(|item| texture_coordinate(float(item, u), float(item, v)))
                .collect()
        });
        Some(Ok(Vertices { positions, normals, uvs }))
    }

    /// Faces that are all triangles in records of a `uchar` 3 and three 4-byte indices, the
    /// layout most writers use; `None` (nothing read) for any other.
    fn triangle_records(
        &mut self,
        element: &Element,
        item: Scalar,
        vertex_count: usize,
    ) -> Option<Parsed<Vec<[u32; 3]>>> {
        const RECORD: usize = 13;
        let only_list = matches!(
            element.properties[..],
            [super::ply_header::Property { kind: PropertyKind::List { count: Scalar::U8, .. }, .. }]
        );
        if self.is_ascii() || !only_list || !matches!(item, Scalar::I32 | Scalar::U32) {
            return None;
        }
        let whole: &'a [u8] = self.bytes;
        let bytes =
            whole.get(self.position..self.position.checked_add(RECORD.checked_mul(element.count)?)?)?;
        if !bytes.par_chunks_exact(RECORD).with_min_len(RECORDS_PER_TASK).all(|record| record[0] == 3) {
            return None;
        }
        self.position += bytes.len();
        let little = self.format == PlyFormat::BinaryLittleEndian;
        let index = |raw: &[u8]| {
            let raw = [raw[0], raw[1], raw[2], raw[3]];
            if little {
                u32::from_le_bytes(raw)
            } else {
                u32::from_be_bytes(raw)
            }
        };
        let mut triangles = Vec::with_capacity(element.count + 1);
        let corners = |record: &[u8]| [index(&record[1..5]), index(&record[5..9]), index(&record[9..13])];
        triangles.par_extend(bytes.par_chunks_exact(RECORD).with_min_len(RECORDS_PER_TASK).map(corners));
        // As i32, an index of 2^31 or more is negative: out of range either way.
        let limit = vertex_count.min(i32::MAX as usize + 1);
        if let Some(face) = triangles.iter().position(|t| t.iter().any(|&v| v as usize >= limit)) {
            let corner = triangles[face].iter().find(|&&v| v as usize >= limit).copied().unwrap_or_default();
            let shown = if item == Scalar::I32 { i64::from(corner as i32) } else { i64::from(corner) };
            let message = format!(
                "face {face} of {}: vertex {shown} does not exist ({vertex_count} vertices)",
                element.count
            );
            return Some(Err((None, message)));
        }
        Some(Ok(triangles))
    }

    fn take(&mut self, length: usize) -> Option<&'a [u8]> {
        let bytes = self.bytes.get(self.position..self.position.checked_add(length)?)?;
        self.position += length;
        Some(bytes)
    }
}

/// The body after the header, read value by value.
struct Body<'a> {
    format: PlyFormat,
    bytes: &'a [u8],
    position: usize,
    /// The line of the next ASCII value (1-based, counting the header's lines).
    line: usize,
}

impl<'a> Body<'a> {
    fn new(header: &PlyHeader, bytes: &'a [u8]) -> Self {
        Body { format: header.format, bytes, position: 0, line: header.lines + 1 }
    }

    fn is_ascii(&self) -> bool {
        self.format == PlyFormat::Ascii
    }

    /// An element that claims more items than the rest of the file could hold is refused
    /// before anything is allocated for it.
    fn check_room(&self, element: &Element) -> Parsed<()> {
        let smallest_item = if self.is_ascii() { 2 } else { element.properties.len().min(1) };
        let rest = self.bytes.len() - self.position;
        if element.count.saturating_mul(smallest_item) > rest {
            let message = format!(
                "truncated: {} {} elements announced, {rest} bytes left",
                element.count, element.name
            );
            return Err((Some(element.line), message));
        }
        Ok(())
    }

    /// A message about the value just read, with its line for an ASCII body.
    fn blame(&self, message: String) -> (Option<usize>, String) {
        (self.is_ascii().then_some(self.line), message)
    }

    fn count(&mut self, kind: Scalar) -> Result<usize, String> {
        let count = self.scalar(kind)?;
        if count < 0.0 {
            return Err(format!("a list of {count} items"));
        }
        Ok(count as usize)
    }

    fn skip_list(&mut self, count: Scalar, item: Scalar) -> Result<(), String> {
        let count = self.count(count)?;
        if self.is_ascii() {
            return (0..count).try_for_each(|_| self.scalar(item).map(drop));
        }
        self.skip_bytes(count.checked_mul(item.size()))
    }

    fn skip_bytes(&mut self, bytes: Option<usize>) -> Result<(), String> {
        match bytes.and_then(|b| self.position.checked_add(b)) {
            Some(end) if end <= self.bytes.len() => {
                self.position = end;
                Ok(())
            }
            _ => Err("truncated: the file ends inside it".into()),
        }
    }

    fn scalar(&mut self, kind: Scalar) -> Result<f64, String> {
        match self.format {
            PlyFormat::Ascii => self.ascii_scalar(kind),
            PlyFormat::BinaryLittleEndian => self.binary_scalar(kind, true),
            PlyFormat::BinaryBigEndian => self.binary_scalar(kind, false),
        }
    }

    fn binary_scalar(&mut self, kind: Scalar, little: bool) -> Result<f64, String> {
        let size = kind.size();
        let Some(bytes) = self.bytes.get(self.position..self.position + size) else {
            return Err("truncated: the file ends inside it".into());
        };
        self.position += size;
        let mut raw = [0u8; 8];
        raw[..size].copy_from_slice(bytes);
        if !little {
            raw[..size].reverse();
        }
        let [a, b, c, d, ..] = raw;
        Ok(match kind {
            Scalar::I8 => f64::from(a as i8),
            Scalar::U8 => f64::from(a),
            Scalar::I16 => f64::from(i16::from_le_bytes([a, b])),
            Scalar::U16 => f64::from(u16::from_le_bytes([a, b])),
            Scalar::I32 => f64::from(i32::from_le_bytes([a, b, c, d])),
            Scalar::U32 => f64::from(u32::from_le_bytes([a, b, c, d])),
            Scalar::F32 => f64::from(f32::from_le_bytes([a, b, c, d])),
            Scalar::F64 => f64::from_le_bytes(raw),
        })
    }

    fn ascii_scalar(&mut self, kind: Scalar) -> Result<f64, String> {
        while let Some(&byte) = self.bytes.get(self.position) {
            if !byte.is_ascii_whitespace() {
                break;
            }
            self.line += usize::from(byte == b'\n');
            self.position += 1;
        }
        let start = self.position;
        while self.bytes.get(self.position).is_some_and(|b| !b.is_ascii_whitespace()) {
            self.position += 1;
        }
        let word = &self.bytes[start..self.position];
        if word.is_empty() {
            return Err("truncated: the file ends inside it".into());
        }
        let value = if kind.is_integer() {
            super::numbers::parse_index(word).map(|v| v as f64)
        } else {
            parse_f32(word).map(f64::from).or_else(|| std::str::from_utf8(word).ok()?.parse().ok())
        };
        value.ok_or_else(|| format!("{:?} is not a number", String::from_utf8_lossy(word)))
    }
}
