//! MTL files: a line-by-line check, then tobj's reading of the same text. tobj stops at the
//! first problem without its line, and panics on some (an MTL colour of two numbers).

use std::path::Path;

use super::mesh_file::MeshError;
use crate::files::input::read_regular_file;
use crate::math::limits;

/// The first line that is wrong, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadLine {
    pub line: usize,
    pub message: String,
}

/// The materials of an MTL file, checked first so that a bad value is reported with its line.
pub fn load_mtl_file(path: &Path) -> Result<Vec<tobj::Material>, MeshError> {
    let error = |line: Option<usize>, message: String| MeshError { path: path.to_path_buf(), line, message };
    let bytes = read_regular_file(path).map_err(|e| error(None, e.to_string()))?;
    // Bytes that are not UTF-8 (a Latin-1 comment, say) become U+FFFD.
    let text = String::from_utf8_lossy(&bytes);
    check_mtl(&text).map_err(|bad| error(Some(bad.line), bad.message))?;
    let (materials, _) =
        tobj::load_mtl_buf(&mut text.as_bytes()).map_err(|e| error(None, format!("cannot load MTL: {e}")))?;
    Ok(materials)
}

/// MTL colours (Kd, Ks, Ke) and exponents (Ns, Pr) in the ranges the TOML values must meet.
fn check_mtl(text: &str) -> Result<(), BadLine> {
    for (index, line) in lines(text) {
        let bad = |message: String| BadLine { line: index + 1, message };
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        match key {
            "Kd" | "Ks" | "Ke" => {
                let rgb = numbers(words, 3).map_err(bad)?.values;
                limits::color([rgb[0], rgb[1], rgb[2]], key).map_err(|e| bad(e.0))?;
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
