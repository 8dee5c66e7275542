//! A parallel OBJ reader: the file is cut into chunks at line ends, the chunks are parsed on
//! every thread, then joined in order with their index offsets and split into objects the way
//! tobj splits them (at `o`/`g`, and at `usemtl` with another material).

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;
use rayon::prelude::*;

use super::mesh_file::{MeshError, MeshFile, MeshObject};
use super::mtl::load_mtl_file;
use super::obj_chunk::{line_boundary, Attribute, ObjChunk, StatementKind, NO_INDEX};
use super::triangle_mesh::TriangleMesh;
use crate::files::read_progress::LoadProgress;

/// Bytes per chunk: enough to keep a thread busy for a few milliseconds, small enough that
/// every thread gets several.
const CHUNK_BYTES: usize = 4 << 20;

/// Vertices and triangles of a whole file, before it is split into objects.
#[derive(Debug, PartialEq)]
struct JoinedFile {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    /// Empty when no corner names a normal.
    triangle_normals: Vec<[u32; 3]>,
    statements: Vec<(StatementKind, usize)>,
}

/// Loads every object of an OBJ file (polygons fan-triangulated) with its MTL materials.
pub fn read_obj(path: &Path) -> Result<MeshFile, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let (text, progress) = LoadProgress::read(path).map_err(|e| error(None, e.to_string()))?;
    let chunks = parse_chunks(&text, CHUNK_BYTES, &progress);
    drop(text);
    let joined = join(chunks).map_err(|(line, message)| error(Some(line), message))?;
    if joined.triangles.is_empty() {
        return Err(error(None, "the OBJ file has no faces".into()));
    }
    split_objects(path, joined)
}

/// The text in chunks of about `chunk_bytes`, each parsed on its own.
fn parse_chunks(text: &[u8], chunk_bytes: usize, progress: &LoadProgress) -> Vec<ObjChunk> {
    let mut starts = vec![0];
    while let Some(&last) = starts.last() {
        let next = line_boundary(text, (last + chunk_bytes).min(text.len()));
        if next >= text.len() {
            break;
        }
        starts.push(next);
    }
    starts.push(text.len());
    let parse = |range: &[usize]| {
        let chunk = ObjChunk::parse(&text[range[0]..range[1]]);
        progress.parsed(range[1] - range[0]);
        chunk
    };
    starts.par_windows(2).map(parse).collect()
}

/// Counts of what the chunks before one hold.
#[derive(Default, Clone, Copy)]
struct Offsets {
    positions: usize,
    texture_coordinates: usize,
    normals: usize,
    lines: usize,
}

impl Offsets {
    fn of(&self, attribute: Attribute) -> usize {
        match attribute {
            Attribute::Position => self.positions,
            Attribute::TextureCoordinate => self.texture_coordinates,
            Attribute::Normal => self.normals,
        }
    }
}

/// The chunks in order, their indices made global; the first bad line (1-based) if any.
fn join(chunks: Vec<ObjChunk>) -> Result<JoinedFile, (usize, String)> {
    let mut offsets = Offsets::default();
    for chunk in &chunks {
        check_chunk(chunk, &offsets)?;
        offsets.positions += chunk.positions.len();
        offsets.texture_coordinates += chunk.texture_coordinates;
        offsets.normals += chunk.normals.len();
        offsets.lines += chunk.lines;
    }
    if offsets.positions >= NO_INDEX as usize || offsets.normals >= NO_INDEX as usize {
        return Err((
            offsets.lines,
            format!("{} vertices: more than an OBJ file may hold here", offsets.positions),
        ));
    }
    let triangle_count = chunks.iter().map(|c| c.triangles.len()).sum();
    let with_normals = chunks.iter().any(|c| !c.triangle_normals.is_empty());
    let mut joined = JoinedFile {
        // One more vertex of room: Embree reads positions 16 bytes at a time.
        positions: Vec::with_capacity(offsets.positions + 1),
        normals: Vec::with_capacity(offsets.normals),
        triangles: Vec::with_capacity(triangle_count),
        triangle_normals: Vec::with_capacity(if with_normals { triangle_count } else { 0 }),
        statements: Vec::new(),
    };
    for chunk in chunks {
        append(&mut joined, chunk, with_normals);
    }
    Ok(joined)
}

/// The chunk's own first bad line, or an index that reaches beyond what came before it.
fn check_chunk(chunk: &ObjChunk, before: &Offsets) -> Result<(), (usize, String)> {
    let mut first_bad = chunk.error.clone();
    for attribute in Attribute::ALL {
        let Some(pending) = chunk.pending[attribute as usize] else { continue };
        let available = before.of(attribute);
        if pending.needs > available as u64 && first_bad.as_ref().is_none_or(|(line, _)| pending.line < *line)
        {
            let so_far = available + pending.local_count;
            let message =
                format!("bad face: {} {} does not exist ({so_far} so far)", attribute.name(), pending.index);
            first_bad = Some((pending.line, message));
        }
    }
    match first_bad {
        Some((line, message)) => Err((before.lines + line + 1, message)),
        None => Ok(()),
    }
}

fn append(joined: &mut JoinedFile, chunk: ObjChunk, with_normals: bool) {
    let (position_offset, normal_offset) = (joined.positions.len() as u32, joined.normals.len() as u32);
    let first_triangle = joined.triangles.len();
    joined.positions.extend_from_slice(&chunk.positions);
    joined.normals.extend_from_slice(&chunk.normals);
    joined.triangles.extend_from_slice(&chunk.triangles);
    for &corner in &chunk.relative_positions {
        let index = &mut joined.triangles[first_triangle + corner / 3][corner % 3];
        *index = index.wrapping_add(position_offset);
    }
    if with_normals {
        joined.triangle_normals.extend_from_slice(&chunk.triangle_normals);
        joined.triangle_normals.resize(joined.triangles.len(), [NO_INDEX; 3]);
        for &corner in &chunk.relative_normals {
            let index = &mut joined.triangle_normals[first_triangle + corner / 3][corner % 3];
            *index = index.wrapping_add(normal_offset);
        }
    }
    let statements = chunk.statements.into_iter().map(|s| (s.kind, first_triangle + s.triangle));
    joined.statements.extend(statements);
}

/// A run of triangles that tobj would make one model.
struct ObjectRange {
    name: String,
    material: Option<usize>,
    triangles: std::ops::Range<usize>,
}

/// The file's objects and the materials of its MTL libraries, loaded in the order the file
/// names them; `usemtl` picks among those loaded so far, the last of a name winning.
fn split_objects(path: &Path, joined: JoinedFile) -> Result<MeshFile, MeshError> {
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut materials = Vec::new();
    let mut libraries = Vec::new();
    let mut material_names = HashMap::new();
    let mut ranges = Vec::new();
    let mut current = ObjectRange { name: "unnamed_object".into(), material: None, triangles: 0..0 };
    let mut close = |current: &mut ObjectRange, at: usize| {
        current.triangles.end = at;
        if !current.triangles.is_empty() {
            let next =
                ObjectRange { name: current.name.clone(), material: current.material, triangles: at..at };
            ranges.push(std::mem::replace(current, next));
        }
        current.triangles = at..at;
    };
    for (kind, at) in &joined.statements {
        match kind {
            StatementKind::Object(name) => {
                close(&mut current, *at);
                current.name = if name.is_empty() { "unnamed_object".into() } else { name.clone() };
            }
            StatementKind::UseMaterial(name) => {
                let material = material_names.get(name).copied();
                if material != current.material {
                    close(&mut current, *at);
                }
                current.material = material;
            }
            StatementKind::Library(name) => {
                let library = folder.join(name);
                for material in load_mtl_file(&library)? {
                    material_names.insert(material.name.clone(), materials.len());
                    materials.push(material);
                }
                libraries.push(library);
            }
        }
    }
    close(&mut current, joined.triangles.len());
    let models = build_models(joined, ranges);
    Ok(MeshFile { models, materials, libraries })
}

/// One mesh per object; a file that is one object using every vertex keeps its arrays.
fn build_models(joined: JoinedFile, ranges: Vec<ObjectRange>) -> Vec<MeshObject> {
    let joined = match &ranges[..] {
        [range] => match whole_file_mesh(joined) {
            Ok(mesh) => return vec![MeshObject { name: range.name.clone(), mesh, material: range.material }],
            Err(joined) => joined,
        },
        _ => joined,
    };
    ranges
        .into_iter()
        .map(|range| MeshObject {
            mesh: object_mesh(&joined, range.triangles),
            name: range.name,
            material: range.material,
        })
        .collect()
}

/// The file's arrays taken as one mesh without a copy, when they already are one (every vertex
/// used; normals, if any, one per vertex with the vertex's index); else the file back.
fn whole_file_mesh(joined: JoinedFile) -> Result<TriangleMesh, JoinedFile> {
    let mut used = vec![false; joined.positions.len()];
    joined.triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
    let has_normals = !joined.triangle_normals.is_empty();
    let aligned = !has_normals
        || (joined.normals.len() == joined.positions.len() && joined.triangle_normals == joined.triangles);
    if !aligned || !used.iter().all(|&u| u) {
        return Err(joined);
    }
    Ok(TriangleMesh {
        positions: joined.positions.into(),
        triangles: joined.triangles.into(),
        normals: has_normals.then_some(joined.normals),
        uvs: None,
    })
}

/// The triangles of one object with just the vertices they use, in file order; with normals
/// when every corner has one (one vertex per distinct position and normal pair).
fn object_mesh(joined: &JoinedFile, range: std::ops::Range<usize>) -> TriangleMesh {
    let triangles = &joined.triangles[range.clone()];
    let corner_normals = joined.triangle_normals.get(range).unwrap_or_default();
    let all_have_normals =
        !corner_normals.is_empty() && corner_normals.iter().flatten().all(|&n| n != NO_INDEX);
    if !all_have_normals {
        return compacted(&joined.positions, None, triangles);
    }
    if corner_normals == triangles {
        return compacted(&joined.positions, Some(&joined.normals), triangles);
    }
    let mut vertex_of = HashMap::new();
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    let mut split = |position: u32, normal: u32| {
        *vertex_of.entry((position, normal)).or_insert_with(|| {
            positions.push(joined.positions[position as usize]);
            normals.push(joined.normals[normal as usize]);
            (positions.len() - 1) as u32
        })
    };
    let triangles =
        triangles.iter().zip(corner_normals).map(|(t, n)| [0, 1, 2].map(|c| split(t[c], n[c]))).collect();
    TriangleMesh { positions: positions.into(), triangles, normals: Some(normals), uvs: None }
}

/// The used vertices (and their normals, indexed alike) in file order, the triangles renumbered.
fn compacted(positions: &[Vec3], normals: Option<&[Vec3]>, triangles: &[[u32; 3]]) -> TriangleMesh {
    let mut new_index = vec![NO_INDEX; positions.len()];
    triangles.iter().flatten().for_each(|&v| new_index[v as usize] = 0);
    let mut kept = Vec::new();
    for (old, slot) in new_index.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = kept.len() as u32;
            kept.push(old);
        }
    }
    TriangleMesh {
        positions: kept.iter().map(|&v| positions[v]).collect(),
        triangles: triangles.iter().map(|t| t.map(|v| new_index[v as usize])).collect(),
        normals: normals.map(|normals| kept.iter().map(|&v| normals[v]).collect()),
        uvs: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &[u8], chunk_bytes: usize) -> Result<JoinedFile, (usize, String)> {
        join(parse_chunks(text, chunk_bytes, &LoadProgress::new(Path::new("test"), 0)))
    }

    /// Every feature at once: relative and absolute indices of each kind, polygons, objects,
    /// materials, comments, CRLF, continuations and bytes that are not UTF-8.
    const FEATURES: &[u8] =
        b"# a comment \xe9\xff\r\nmtllib lib.mtl\no first\nv 0 0 0\nv 1 0 0\r\nv 1 1 0\nv 0 1 0 2\n\
vt 0 0\nvt 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1 2 3\nf -4/-2 -3/-1 -2/-2 -1/-1\nusemtl red\ns 1\n\
f 1//1 2//2 3//1\ng second \xe9\nv 2 0 \\\n 0\nv 3 0 0\nv 2 1 0\nf 5/1/2 6/2/1 \\\r\n 7/1/1\n\n\
f -3 -2 -1 4\n\tf\t-1 -2 -3 # trailing comment\nl 1 2\n";

    #[test]
    fn any_chunk_size_gives_the_same_file() {
        let whole = parse(FEATURES, usize::MAX).unwrap();
        assert_eq!(whole.positions.len(), 7);
        assert_eq!(whole.triangles.len(), 1 + 2 + 1 + 1 + 2 + 1);
        assert_eq!(whole.statements.len(), 4);
        for chunk_bytes in 1..FEATURES.len() {
            assert_eq!(parse(FEATURES, chunk_bytes).unwrap(), whole, "chunks of {chunk_bytes} bytes");
        }
    }

    #[test]
    fn bad_lines_are_found_with_their_number_at_any_chunk_size() {
        let cases: [(&[u8], usize, &str); 6] = [
            (b"v 0 0 0\nv 1 0 0\n\nf 1 2 3\n", 4, "bad face: vertex 3 does not exist (2 so far)"),
            (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", 4, "bad face: vertex -4 does not exist (3 so far)"),
            (b"v 0 0 0\r\nv 1 0 \\\n0\nv x 1 0\n", 4, "\"x\" is not a finite number"),
            (
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n",
                5,
                "bad face: normal 2 does not exist (1 so far)",
            ),
            (b"v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "bad face: 2 corners, a face needs 3"),
            (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1e39 0 0\n", 5, "\"1e39\" is not a finite number"),
        ];
        for (text, line, message) in cases {
            for chunk_bytes in 1..=text.len() {
                let error = parse(text, chunk_bytes).unwrap_err();
                assert_eq!(
                    error,
                    (line, message.to_string()),
                    "{:?} in chunks of {chunk_bytes}",
                    String::from_utf8_lossy(text)
                );
            }
        }
    }

    #[test]
    fn relative_indices_reach_into_earlier_chunks() {
        let mut text = Vec::new();
        for i in 0..100 {
            text.extend_from_slice(format!("v {i} 0 0\nv {i} 1 0\nv {i} 0 1\nf -3 -2 -1\n").as_bytes());
        }
        text.extend_from_slice(b"f -300 -1 1\n");
        let joined = parse(&text, 7).unwrap();
        assert_eq!(joined.triangles.len(), 101);
        assert_eq!(joined.triangles[57], [171, 172, 173]);
        assert_eq!(joined.triangles[100], [0, 299, 0]);
    }
}
