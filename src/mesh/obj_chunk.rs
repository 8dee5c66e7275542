//! One chunk of an OBJ file, parsed on its own: a run of whole lines, cut where no line
//! continues. Indices that depend on what earlier chunks hold (relative ones, and absolute
//! ones beyond what this chunk has seen) are settled when the chunks are joined.

use glam::{Vec2, Vec3};

use super::numbers::{parse_f32, parse_index};
use crate::math::limits::MAX_COORDINATE;

/// A triangle corner's vertex attribute that has none.
pub const NO_INDEX: u32 = u32::MAX;

/// A statement that splits the file into objects, with the triangle it comes before.
#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    pub kind: StatementKind,
    /// The number of triangles before it in the chunk.
    pub triangle: usize,
    /// Its line in the chunk, from 0.
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub enum StatementKind {
    /// `o` or `g`: a new object, named.
    Object(String),
    /// `usemtl`: a material name.
    UseMaterial(String),
    /// `mtllib`: a material library's file name.
    Library(String),
}

/// An index into an attribute that this chunk cannot check alone: it reaches `reach` items
/// before the chunk's first (relative indices) or after what the chunk has defined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PendingIndex {
    /// How many items of earlier chunks the index needs.
    pub needs: u64,
    pub line: usize,
    pub index: i64,
    /// Items of this attribute the chunk had defined before the line.
    pub local_count: usize,
}

/// What a face corner's three indices refer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attribute {
    Position,
    TextureCoordinate,
    Normal,
}

impl Attribute {
    pub const ALL: [Attribute; 3] = [Attribute::Position, Attribute::TextureCoordinate, Attribute::Normal];

    pub fn name(self) -> &'static str {
        match self {
            Attribute::Position => "vertex",
            Attribute::TextureCoordinate => "texture coordinate",
            Attribute::Normal => "normal",
        }
    }
}

/// The indices of an attribute a corner may lack (normals, texture coordinates) per triangle
/// corner (`NO_INDEX` for none); empty while no corner has one.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct CornerIndices {
    pub triangles: Vec<[u32; 3]>,
    /// Flat corner indices (3 × triangle + corner) holding chunk-relative indices.
    pub relative: Vec<usize>,
}

/// Everything a chunk defines, with its triangles' indices as far as the chunk knows them.
#[derive(Debug, Default)]
pub struct ObjChunk {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    /// Texture coordinates with v flipped, as Mitsuba reads them (v = 0 at an image's top row).
    pub uvs: Vec<Vec2>,
    /// Position indices of fan-triangulated faces, global where absolute; relative ones are
    /// counted from the chunk's first position (wrapping) and listed in `relative_positions`.
    pub triangles: Vec<[u32; 3]>,
    /// Flat corner indices (3 × triangle + corner) holding chunk-relative position indices.
    pub relative_positions: Vec<usize>,
    pub normal_corners: CornerIndices,
    pub uv_corners: CornerIndices,
    pub statements: Vec<Statement>,
    /// The index of each attribute that needs the most of earlier chunks.
    pub pending: [Option<PendingIndex>; 3],
    pub lines: usize,
    /// The first bad line in the chunk and what is wrong with it.
    pub error: Option<(usize, String)>,
}

/// One face corner's indices by `Attribute`, as the chunk resolves them.
#[derive(Clone, Copy)]
struct Corner {
    indices: [u32; 3],
    relative: [bool; 3],
}

impl ObjChunk {
    /// Parses whole lines; stops at the first bad one.
    pub fn parse(text: &[u8]) -> ObjChunk {
        let mut chunk = ObjChunk::default();
        let mut joined = Vec::new();
        let mut corners = Vec::new();
        let mut rest = text;
        while !rest.is_empty() {
            let line_start = chunk.lines;
            let line = match next_logical_line(&mut rest, &mut joined, &mut chunk.lines) {
                Some(line) => line,
                None => &joined,
            };
            if let Err(message) = chunk.parse_line(line, line_start, &mut corners) {
                chunk.error = Some((line_start, message));
                break;
            }
        }
        chunk
    }

    fn parse_line(
        &mut self,
        line: &[u8],
        line_number: usize,
        corners: &mut Vec<Corner>,
    ) -> Result<(), String> {
        let line = match memchr::memchr(b'#', line) {
            Some(comment) => &line[..comment],
            None => line,
        };
        let mut words = line.split(|b| b.is_ascii_whitespace()).filter(|w| !w.is_empty());
        let Some(keyword) = words.next() else { return Ok(()) };
        match keyword {
            b"v" => {
                let position = vertex(words)?;
                self.positions.push(position);
            }
            b"vn" => {
                let numbers = numbers(words, 3)?;
                self.normals.push(Vec3::from_slice(&numbers.values[..3]));
            }
            b"vt" => {
                let numbers = numbers(words, 1)?;
                let v = if numbers.count > 1 { numbers.values[1] } else { 0.0 };
                self.uvs.push(Vec2::new(numbers.values[0], 1.0 - v));
            }
            b"f" => {
                corners.clear();
                for word in words {
                    corners.push(self.corner(word, line_number)?);
                }
                if corners.len() < 3 {
                    return Err(format!("bad face: {} corners, a face needs 3", corners.len()));
                }
                self.add_fan(corners);
            }
            b"o" | b"g" => self.statement(StatementKind::Object(name(line, keyword.len())), line_number),
            b"usemtl" => self.statement(StatementKind::UseMaterial(name(line, keyword.len())), line_number),
            b"mtllib" => self.statement(StatementKind::Library(name(line, keyword.len())), line_number),
            _ => {}
        }
        Ok(())
    }

    fn statement(&mut self, kind: StatementKind, line: usize) {
        self.statements.push(Statement { kind, triangle: self.triangles.len(), line });
    }

    /// `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    fn corner(&mut self, word: &[u8], line: usize) -> Result<Corner, String> {
        let mut parts = word.split(|&b| b == b'/');
        let mut corner = Corner { indices: [NO_INDEX; 3], relative: [false; 3] };
        for attribute in Attribute::ALL {
            let part = match parts.next() {
                Some(b"") if attribute != Attribute::Position => continue,
                Some(part) => part,
                None => break,
            };
            let (index, relative) = self.index(part, attribute, line)?;
            (corner.indices[attribute as usize], corner.relative[attribute as usize]) = (index, relative);
        }
        if parts.next().is_some() {
            return Err(format!("{:?} is not a face corner", String::from_utf8_lossy(word)));
        }
        Ok(corner)
    }

    /// The 0-based index, global for absolute indices and from the chunk's first item
    /// (wrapping) for relative ones, with whether it is relative.
    fn index(&mut self, text: &[u8], attribute: Attribute, line: usize) -> Result<(u32, bool), String> {
        let index = parse_index(text).ok_or_else(|| {
            format!("bad face: {:?} is not a {} index", String::from_utf8_lossy(text), attribute.name())
        })?;
        let local_count = self.count(attribute);
        let needs = match index {
            0 => return Err(format!("bad face: {} 0 does not exist", attribute.name())),
            i if i > 0 => (i as u64).saturating_sub(local_count as u64),
            i => i.unsigned_abs().saturating_sub(local_count as u64),
        };
        if needs > u64::from(u32::MAX - 1) {
            let what = attribute.name();
            return Err(format!("bad face: {what} {index} does not exist ({local_count} so far)"));
        }
        if needs > 0 {
            let pending = &mut self.pending[attribute as usize];
            if pending.is_none_or(|p| needs > p.needs) {
                *pending = Some(PendingIndex { needs, line, index, local_count });
            }
        }
        Ok(if index > 0 {
            ((index - 1) as u32, false)
        } else {
            ((local_count as u32).wrapping_sub(index.unsigned_abs() as u32), true)
        })
    }

    fn count(&self, attribute: Attribute) -> usize {
        match attribute {
            Attribute::Position => self.positions.len(),
            Attribute::TextureCoordinate => self.uvs.len(),
            Attribute::Normal => self.normals.len(),
        }
    }

    /// Triangles (0, i, i + 1) of a polygon's corners.
    fn add_fan(&mut self, corners: &[Corner]) {
        let position = Attribute::Position as usize;
        for i in 1..corners.len() - 1 {
            let triangle = [corners[0], corners[i], corners[i + 1]];
            let first_corner = 3 * self.triangles.len();
            for (offset, corner) in triangle.iter().enumerate() {
                if corner.relative[position] {
                    self.relative_positions.push(first_corner + offset);
                }
            }
            let count = self.triangles.len();
            self.normal_corners.add(count, &triangle, Attribute::Normal);
            self.uv_corners.add(count, &triangle, Attribute::TextureCoordinate);
            self.triangles.push(triangle.map(|c| c.indices[position]));
        }
    }
}

impl CornerIndices {
    /// The `attribute` indices of the triangle after the first `count`, kept once any corner has one.
    fn add(&mut self, count: usize, triangle: &[Corner; 3], attribute: Attribute) {
        let slot = attribute as usize;
        if self.triangles.is_empty() && triangle.iter().all(|c| c.indices[slot] == NO_INDEX) {
            return;
        }
        self.triangles.resize(count, [NO_INDEX; 3]);
        for (offset, corner) in triangle.iter().enumerate() {
            if corner.relative[slot] {
                self.relative.push(3 * count + offset);
            }
        }
        self.triangles.push(triangle.map(|c| c.indices[slot]));
    }
}

/// The next line without its line ending, or `None` when it ends in `\` and was joined in
/// `joined` with the lines that continue it; `lines` counts the physical lines taken.
fn next_logical_line<'a>(rest: &mut &'a [u8], joined: &mut Vec<u8>, lines: &mut usize) -> Option<&'a [u8]> {
    let mut line = take_line(rest);
    *lines += 1;
    if !line.ends_with(b"\\") {
        return Some(line);
    }
    joined.clear();
    loop {
        match line.strip_suffix(b"\\") {
            Some(continued) if !rest.is_empty() => {
                joined.extend_from_slice(continued);
                joined.push(b' ');
                line = take_line(rest);
                *lines += 1;
            }
            _ => {
                joined.extend_from_slice(line);
                return None;
            }
        }
    }
}

/// One physical line without `\n` or `\r\n`.
fn take_line<'a>(rest: &mut &'a [u8]) -> &'a [u8] {
    let (line, after) = match memchr::memchr(b'\n', rest) {
        Some(end) => (&rest[..end], &rest[end + 1..]),
        None => (*rest, &[][..]),
    };
    *rest = after;
    line.strip_suffix(b"\r").unwrap_or(line)
}

/// Where a chunk starting near `at` should start: after a line end that no `\` continues.
pub fn line_boundary(text: &[u8], at: usize) -> usize {
    let mut search = at;
    while let Some(offset) = memchr::memchr(b'\n', &text[search..]) {
        let end = search + offset;
        let line = text[..end].strip_suffix(b"\r").unwrap_or(&text[..end]);
        if !line.ends_with(b"\\") {
            return end + 1;
        }
        search = end + 1;
    }
    text.len()
}

/// The rest of the line after the keyword, trimmed: names may hold spaces and bytes that are
/// not UTF-8.
fn name(line: &[u8], keyword_length: usize) -> String {
    let start = line.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(0) + keyword_length;
    String::from_utf8_lossy(line[start..].trim_ascii()).into_owned()
}

/// `v x y z [w]` (or `v x y z r g b`): the position, divided by w when there is one, in range.
fn vertex<'a>(words: impl Iterator<Item = &'a [u8]>) -> Result<Vec3, String> {
    let numbers = numbers(words, 3)?;
    let w = if numbers.count == 4 { numbers.values[3] } else { 1.0 };
    if w == 0.0 {
        return Err("vertex weight w is 0".into());
    }
    let position = [0, 1, 2].map(|i| numbers.values[i] / w);
    match position.iter().find(|c| !c.is_finite() || c.abs() > MAX_COORDINATE) {
        Some(c) => Err(format!("vertex coordinate {c:?} is outside ±{MAX_COORDINATE:e}")),
        None => Ok(Vec3::from_array(position)),
    }
}

/// The first four numbers of a line and how many there were.
struct Numbers {
    values: [f32; 4],
    count: usize,
}

/// At least `needed` finite numbers; more are allowed (w, vertex colours), and all must parse.
fn numbers<'a>(words: impl Iterator<Item = &'a [u8]>, needed: usize) -> Result<Numbers, String> {
    let mut numbers = Numbers { values: [0.0; 4], count: 0 };
    for text in words {
        match parse_f32(text) {
            Some(value) if value.is_finite() => {
                if let Some(slot) = numbers.values.get_mut(numbers.count) {
                    *slot = value;
                }
            }
            _ => return Err(format!("{:?} is not a finite number", String::from_utf8_lossy(text))),
        }
        numbers.count += 1;
    }
    if numbers.count < needed {
        return Err(format!("{} numbers, {needed} expected", numbers.count));
    }
    Ok(numbers)
}
