//! A parallel OBJ reader: the file is cut into chunks at line ends, the chunks are parsed on
//! every thread, then joined in order with their index offsets and split into objects the way
//! tobj splits them (at `o`/`g`, and at `usemtl` with another material).

use std::collections::HashMap;
use std::path::Path;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::mesh_file::{MeshError, MeshFile, MeshObject};
use super::mtl::load_mtl_file;
use super::obj_chunk::{line_boundary, Attribute, CornerIndices, ObjChunk, StatementKind, NO_INDEX};
use super::triangle_mesh::TriangleMesh;
use crate::files::read_progress::LoadProgress;
use crate::process::progress::ProgressReporter;

/// Bytes per chunk: enough to keep a thread busy for a few milliseconds, small enough that
/// every thread gets several.
const CHUNK_BYTES: usize = 4 << 20;

/// Vertices and triangles of a whole file, before it is split into objects.
#[derive(Debug, PartialEq)]
struct JoinedFile {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    /// Per triangle corner; empty when no corner names a normal (a texture coordinate).
    normal_corners: Vec<[u32; 3]>,
    uv_corners: Vec<[u32; 3]>,
    statements: Vec<(StatementKind, usize)>,
}

/// Loads every object of an OBJ file (polygons fan-triangulated) with its MTL materials.
pub fn read_obj(path: &Path, reporter: &ProgressReporter) -> Result<MeshFile, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let (text, progress) = LoadProgress::read(path, reporter).map_err(|e| error(None, e.to_string()))?;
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
        offsets.texture_coordinates += chunk.uvs.len();
        offsets.normals += chunk.normals.len();
        offsets.lines += chunk.lines;
    }
    let largest = offsets.positions.max(offsets.normals).max(offsets.texture_coordinates);
    if largest >= NO_INDEX as usize {
        return Err((
            offsets.lines,
            format!("{} vertices: more than an OBJ file may hold here", offsets.positions),
        ));
    }
    let triangle_count = chunks.iter().map(|c| c.triangles.len()).sum();
    let with_normals = chunks.iter().any(|c| !c.normal_corners.triangles.is_empty());
    let with_uvs = chunks.iter().any(|c| !c.uv_corners.triangles.is_empty());
    let mut joined = JoinedFile {
        // One more vertex of room: Embree reads positions 16 bytes at a time.
        positions: Vec::with_capacity(offsets.positions + 1),
        normals: Vec::with_capacity(offsets.normals),
        uvs: Vec::with_capacity(offsets.texture_coordinates),
        triangles: Vec::with_capacity(triangle_count),
        normal_corners: Vec::with_capacity(if with_normals { triangle_count } else { 0 }),
        uv_corners: Vec::with_capacity(if with_uvs { triangle_count } else { 0 }),
        statements: Vec::new(),
    };
    for chunk in chunks {
        append(&mut joined, chunk, with_normals, with_uvs);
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

fn append(joined: &mut JoinedFile, chunk: ObjChunk, with_normals: bool, with_uvs: bool) {
    let offsets = [joined.positions.len(), joined.normals.len(), joined.uvs.len()].map(|n| n as u32);
    let first_triangle = joined.triangles.len();
    joined.positions.extend_from_slice(&chunk.positions);
    joined.normals.extend_from_slice(&chunk.normals);
    joined.uvs.extend_from_slice(&chunk.uvs);
    joined.triangles.extend_from_slice(&chunk.triangles);
    for &corner in &chunk.relative_positions {
        let index = &mut joined.triangles[first_triangle + corner / 3][corner % 3];
        *index = index.wrapping_add(offsets[0]);
    }
    let count = joined.triangles.len();
    if with_normals {
        append_corners(&mut joined.normal_corners, &chunk.normal_corners, first_triangle, count, offsets[1]);
    }
    if with_uvs {
        append_corners(&mut joined.uv_corners, &chunk.uv_corners, first_triangle, count, offsets[2]);
    }
    let statements = chunk.statements.into_iter().map(|s| (s.kind, first_triangle + s.triangle));
    joined.statements.extend(statements);
}

/// A chunk's corner indices after the file's first `first_triangle` triangles, padded to `count`.
fn append_corners(
    joined: &mut Vec<[u32; 3]>,
    chunk: &CornerIndices,
    first_triangle: usize,
    count: usize,
    offset: u32,
) {
    joined.extend_from_slice(&chunk.triangles);
    joined.resize(count, [NO_INDEX; 3]);
    for &corner in &chunk.relative {
        let index = &mut joined[first_triangle + corner / 3][corner % 3];
        *index = index.wrapping_add(offset);
    }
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
    if let [range] = &ranges[..] {
        if is_one_mesh(&joined) {
            let (name, material) = (range.name.clone(), range.material);
            return vec![MeshObject { name, mesh: whole_file_mesh(joined), material }];
        }
    }
    ranges
        .into_iter()
        .map(|range| MeshObject {
            mesh: object_mesh(&joined, range.triangles),
            name: range.name,
            material: range.material,
        })
        .collect()
}

/// Whether the file's arrays already are one mesh: every vertex used; normals and texture
/// coordinates, if any, one per vertex with the vertex's index.
fn is_one_mesh(joined: &JoinedFile) -> bool {
    let mut used = vec![false; joined.positions.len()];
    joined.triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
    let aligned = |corners: &Vec<[u32; 3]>, count: usize| {
        corners.is_empty() || (count == joined.positions.len() && *corners == joined.triangles)
    };
    aligned(&joined.normal_corners, joined.normals.len())
        && aligned(&joined.uv_corners, joined.uvs.len())
        && used.iter().all(|&u| u)
}

/// The file's arrays taken as one mesh without a copy (`is_one_mesh`).
fn whole_file_mesh(joined: JoinedFile) -> TriangleMesh {
    TriangleMesh {
        positions: joined.positions.into(),
        triangles: joined.triangles.into(),
        normals: (!joined.normal_corners.is_empty()).then_some(joined.normals),
        uvs: (!joined.uv_corners.is_empty()).then_some(joined.uvs),
    }
}

/// The corner indices of `range`'s triangles when every corner has one.
fn complete<'a>(corners: &'a [[u32; 3]], range: &std::ops::Range<usize>) -> Option<&'a [[u32; 3]]> {
    let corners = corners.get(range.clone())?;
    (!corners.is_empty() && corners.iter().flatten().all(|&i| i != NO_INDEX)).then_some(corners)
}

/// The triangles of one object with just the vertices they use, in file order; with normals
/// (texture coordinates) when every corner has one: one vertex per distinct combination.
fn object_mesh(joined: &JoinedFile, range: std::ops::Range<usize>) -> TriangleMesh {
    let triangles = &joined.triangles[range.clone()];
    let normal_corners = complete(&joined.normal_corners, &range);
    let uv_corners = complete(&joined.uv_corners, &range);
    let aligned = |corners: Option<&[[u32; 3]]>| corners.is_none_or(|c| c == triangles);
    if aligned(normal_corners) && aligned(uv_corners) {
        let normals = normal_corners.map(|_| &joined.normals[..]);
        return compacted(&joined.positions, normals, uv_corners.map(|_| &joined.uvs[..]), triangles);
    }
    let mut vertex_of = HashMap::new();
    let (mut positions, mut normals, mut uvs) = (Vec::new(), Vec::new(), Vec::new());
    let mut vertex = |t: usize, c: usize| {
        let position = triangles[t][c];
        let normal = normal_corners.map_or(NO_INDEX, |n| n[t][c]);
        let uv = uv_corners.map_or(NO_INDEX, |n| n[t][c]);
        *vertex_of.entry((position, normal, uv)).or_insert_with(|| {
            positions.push(joined.positions[position as usize]);
            if normal != NO_INDEX {
                normals.push(joined.normals[normal as usize]);
            }
            if uv != NO_INDEX {
                uvs.push(joined.uvs[uv as usize]);
            }
            (positions.len() - 1) as u32
        })
    };
    let triangles: Vec<[u32; 3]> = (0..triangles.len()).map(|t| [0, 1, 2].map(|c| vertex(t, c))).collect();
    TriangleMesh {
        positions: positions.into(),
        triangles: triangles.into(),
        normals: normal_corners.is_some().then_some(normals),
        uvs: uv_corners.is_some().then_some(uvs),
    }
}

/// The used vertices (and their normals and texture coordinates, indexed alike) in file order,
/// the triangles renumbered.
fn compacted(
    positions: &[Vec3],
    normals: Option<&[Vec3]>,
    uvs: Option<&[Vec2]>,
    triangles: &[[u32; 3]],
) -> TriangleMesh {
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
        uvs: uvs.map(|uvs| kept.iter().map(|&v| uvs[v]).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &[u8], chunk_bytes: usize) -> Result<JoinedFile, (usize, String)> {
        join(parse_chunks(
            text,
            chunk_bytes,
            &LoadProgress::new(&ProgressReporter::default(), Path::new("test"), 0),
        ))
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

    #[test]
    fn texture_coordinates_are_read_with_v_flipped_and_split_vertices_they_differ_at() {
        let dir = std::env::temp_dir().join(format!("veach-obj-uv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("quad.obj");
        // Two triangles share vertices 1 and 3 but give vertex 3 two texture coordinates.
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.25\nvt 0.5 0.5\n\
                    f 1/1 2/2 3/3\nf 1/1 3/5 4/4\n";
        std::fs::write(&path, text).unwrap();
        let mesh = read_obj(&path, &ProgressReporter::default()).unwrap().models.remove(0).mesh;
        let uvs = mesh.uvs.as_ref().unwrap();
        assert_eq!(mesh.positions.len(), 5, "vertex 3 once per texture coordinate");
        let corner_uv = |t: usize, c: usize| uvs[mesh.triangles[t][c] as usize];
        assert_eq!(corner_uv(0, 2), Vec2::new(1.0, 0.0), "v flipped: 1 − 1");
        assert_eq!(corner_uv(1, 1), Vec2::new(0.5, 0.5));
        assert_eq!(corner_uv(1, 2), Vec2::new(0.25, 1.0), "a missing v is 0");
        // A face without texture coordinates leaves the object without any.
        std::fs::write(&path, text.replace("f 1/1 3/5 4/4", "f 1 3 4")).unwrap();
        assert!(read_obj(&path, &ProgressReporter::default()).unwrap().models[0].mesh.uvs.is_none());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
