//! A line-by-line check of OBJ and MTL files before tobj reads them: tobj stops at the first
//! problem without its line, and lets some through (faces of two corners, normal indices out
//! of range, NaN values).

use super::limits::{self, MAX_COORDINATE};

/// The first line that is wrong, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadLine {
    pub line: usize,
    pub message: String,
}

/// Vertices, texture coordinates and normals seen so far, for relative and absolute indices.
#[derive(Default)]
struct Counts {
    positions: usize,
    texture_coordinates: usize,
    normals: usize,
}

pub fn check_obj(bytes: &[u8]) -> Result<(), BadLine> {
    let mut counts = Counts::default();
    for (index, line) in lines(bytes) {
        let bad = |message: String| BadLine { line: index + 1, message };
        let mut words = words(line);
        match words.next() {
            Some(b"v") => {
                let numbers = numbers(words, 3).map_err(bad)?;
                if let Some(c) = numbers.iter().find(|c| c.abs() > MAX_COORDINATE) {
                    return Err(bad(format!("vertex coordinate {c} is outside ±{MAX_COORDINATE:e}")));
                }
                counts.positions += 1;
            }
            Some(b"vt") => {
                numbers(words, 1).map_err(bad)?;
                counts.texture_coordinates += 1;
            }
            Some(b"vn") => {
                numbers(words, 3).map_err(bad)?;
                counts.normals += 1;
            }
            Some(b"f") => check_face(words, &counts).map_err(bad)?,
            _ => {}
        }
    }
    Ok(())
}

fn check_face<'a>(corners: impl Iterator<Item = &'a [u8]>, counts: &Counts) -> Result<(), String> {
    let mut corner_count = 0;
    for corner in corners {
        corner_count += 1;
        let mut parts = corner.split(|&b| b == b'/');
        let named = [("vertex", counts.positions), ("texture coordinate", counts.texture_coordinates)];
        let named = named.into_iter().chain([("normal", counts.normals)]);
        for (position, (what, count)) in named.enumerate() {
            match parts.next() {
                Some(b"") if position > 0 => {}
                Some(text) => check_index(text, what, count)?,
                None => {}
            }
        }
        if parts.next().is_some() {
            return Err(format!("{:?} is not a face corner", String::from_utf8_lossy(corner)));
        }
    }
    if corner_count < 3 {
        return Err(format!("bad face: {corner_count} corners, a face needs 3"));
    }
    Ok(())
}

fn check_index(text: &[u8], what: &str, count: usize) -> Result<(), String> {
    let word = String::from_utf8_lossy(text);
    let index: i64 = word.parse().map_err(|_| format!("bad face: {word:?} is not a {what} index"))?;
    let in_range =
        (index > 0 && index as u64 <= count as u64) || (index < 0 && index.unsigned_abs() <= count as u64);
    if in_range {
        Ok(())
    } else {
        Err(format!("bad face: {what} {index} does not exist ({count} so far)"))
    }
}

/// MTL colours (Kd, Ks, Ke) and exponents (Ns, Pr) in the ranges the TOML values must meet.
pub fn check_mtl(bytes: &[u8]) -> Result<(), BadLine> {
    for (index, line) in lines(bytes) {
        let bad = |message: String| BadLine { line: index + 1, message };
        let mut words = words(line);
        let Some(key) = words.next() else { continue };
        let name = String::from_utf8_lossy(key);
        match key {
            b"Kd" | b"Ks" | b"Ke" => {
                limits::color(numbers(words, 3).map_err(bad)?, &name).map_err(bad)?;
            }
            b"Ns" => {
                let ns = numbers(words, 1).map_err(bad)?[0];
                if !(0.0..=1e6).contains(&ns) {
                    return Err(bad(format!("Ns must be in [0, 1e6], not {ns}")));
                }
            }
            b"Pr" => {
                let pr = numbers(words, 1).map_err(bad)?[0];
                if !(0.0..=1.0).contains(&pr) {
                    return Err(bad(format!("Pr must be in [0, 1], not {pr}")));
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace()).filter(|word| !word.is_empty())
}

/// Lines with their 0-based numbers, without `\r\n` or `\n`, comments cut off.
fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    bytes.split(|&b| b == b'\n').enumerate().map(|(index, line)| {
        let line = line.split(|&b| b == b'#').next().unwrap_or_default();
        (index, line.strip_suffix(b"\r").unwrap_or(line))
    })
}

/// At least `needed` (at most 3) finite numbers, the first three returned; more are allowed
/// (w, vertex colours), and all of them must parse.
fn numbers<'a>(words: impl Iterator<Item = &'a [u8]>, needed: usize) -> Result<[f32; 3], String> {
    let (mut values, mut count) = ([0.0; 3], 0);
    for word in words {
        let text = String::from_utf8_lossy(word);
        match text.parse::<f32>() {
            Ok(value) if value.is_finite() => {
                if let Some(slot) = values.get_mut(count) {
                    *slot = value;
                }
            }
            _ => return Err(format!("{text:?} is not a finite number")),
        }
        count += 1;
    }
    if count < needed {
        return Err(format!("{count} numbers, {needed} expected"));
    }
    Ok(values)
}
