//! A line-by-line check of OBJ and MTL files before tobj reads the same text: tobj stops at
//! the first problem without its line, lets some through (faces of two corners, normal indices
//! out of range, NaN values) and panics on others (an MTL colour of two numbers).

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

pub fn check_obj(text: &str) -> Result<(), BadLine> {
    let mut counts = Counts::default();
    for (index, line) in lines(text) {
        let bad = |message: String| BadLine { line: index + 1, message };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                check_vertex(words).map_err(bad)?;
                counts.positions += 1;
            }
            Some("vt") => {
                numbers(words, 1).map_err(bad)?;
                counts.texture_coordinates += 1;
            }
            Some("vn") => {
                numbers(words, 3).map_err(bad)?;
                counts.normals += 1;
            }
            Some("f") => check_face(words, &counts).map_err(bad)?,
            _ => {}
        }
    }
    Ok(())
}

/// `v x y z [w]` (or `v x y z r g b`): the position, divided by w when there is one, in range.
fn check_vertex<'a>(words: impl Iterator<Item = &'a str>) -> Result<(), String> {
    let numbers = numbers(words, 3)?;
    let w = if numbers.count == 4 { numbers.values[3] } else { 1.0 };
    if w == 0.0 {
        return Err("vertex weight w is 0".into());
    }
    let position = [0, 1, 2].map(|i| numbers.values[i] / w);
    match position.iter().find(|c| !c.is_finite() || c.abs() > MAX_COORDINATE) {
        Some(c) => Err(format!("vertex coordinate {c:?} is outside ±{MAX_COORDINATE:e}")),
        None => Ok(()),
    }
}

fn check_face<'a>(corners: impl Iterator<Item = &'a str>, counts: &Counts) -> Result<(), String> {
    let mut corner_count = 0;
    for corner in corners {
        corner_count += 1;
        let mut parts = corner.split('/');
        let named = [("vertex", counts.positions), ("texture coordinate", counts.texture_coordinates)];
        let named = named.into_iter().chain([("normal", counts.normals)]);
        for (position, (what, count)) in named.enumerate() {
            match parts.next() {
                Some("") if position > 0 => {}
                Some(text) => check_index(text, what, count)?,
                None => {}
            }
        }
        if parts.next().is_some() {
            return Err(format!("{corner:?} is not a face corner"));
        }
    }
    if corner_count < 3 {
        return Err(format!("bad face: {corner_count} corners, a face needs 3"));
    }
    Ok(())
}

fn check_index(word: &str, what: &str, count: usize) -> Result<(), String> {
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
pub fn check_mtl(text: &str) -> Result<(), BadLine> {
    for (index, line) in lines(text) {
        let bad = |message: String| BadLine { line: index + 1, message };
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        match key {
            "Kd" | "Ks" | "Ke" => {
                let rgb = numbers(words, 3).map_err(bad)?.values;
                limits::color([rgb[0], rgb[1], rgb[2]], key).map_err(bad)?;
            }
            // Unused, but tobj needs its three numbers.
            "Ka" => {
                numbers(words, 3).map_err(bad)?;
            }
            "Ns" => {
                let ns = numbers(words, 1).map_err(bad)?.values[0];
                if !(0.0..=1e6).contains(&ns) {
                    return Err(bad(format!("Ns must be in [0, 1e6], not {ns}")));
                }
            }
            "Pr" => {
                let pr = numbers(words, 1).map_err(bad)?.values[0];
                if !(0.0..=1.0).contains(&pr) {
                    return Err(bad(format!("Pr must be in [0, 1], not {pr}")));
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Lines with their 0-based numbers, as tobj reads them (without `\r\n` or `\n`), with
/// comments cut off.
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n').enumerate().map(|(index, line)| {
        let line = line.split('#').next().unwrap_or_default();
        (index, line.strip_suffix('\r').unwrap_or(line))
    })
}

/// The first four numbers of a line and how many there were.
struct Numbers {
    values: [f32; 4],
    count: usize,
}

/// At least `needed` finite numbers; more are allowed (w, vertex colours), and all must parse.
fn numbers<'a>(words: impl Iterator<Item = &'a str>, needed: usize) -> Result<Numbers, String> {
    let mut numbers = Numbers { values: [0.0; 4], count: 0 };
    for text in words {
        match text.parse::<f32>() {
            Ok(value) if value.is_finite() => {
                if let Some(slot) = numbers.values.get_mut(numbers.count) {
                    *slot = value;
                }
            }
            _ => return Err(format!("{text:?} is not a finite number")),
        }
        numbers.count += 1;
    }
    if numbers.count < needed {
        return Err(format!("{} numbers, {needed} expected", numbers.count));
    }
    Ok(numbers)
}
