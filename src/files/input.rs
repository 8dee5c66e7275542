//! Input files are read only when they are regular files: a device such as /dev/zero, a FIFO
//! or a directory would hang or never end.

use std::path::Path;

/// Why an input cannot be read; callers name the file.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("cannot read: {0}")]
    Read(std::io::Error),
    #[error("is not a regular file")]
    NotRegular,
}

// The message includes the cause: it is not also a `source`, or chains would print it twice.
impl From<std::io::Error> for InputError {
    fn from(error: std::io::Error) -> Self {
        InputError::Read(error)
    }
}

/// The bytes of a regular file.
pub fn read_regular_file(path: &Path) -> Result<Vec<u8>, InputError> {
    check_regular_file(path)?;
    Ok(std::fs::read(path)?)
}

pub fn check_regular_file(path: &Path) -> Result<(), InputError> {
    match std::fs::metadata(path)?.is_file() {
        true => Ok(()),
        false => Err(InputError::NotRegular),
    }
}

/// Quoted values in a message longer than this many characters are cut.
const MAX_QUOTED_CHARS: usize = 48;
/// A message longer than this many characters is cut at its end.
const MAX_MESSAGE_CHARS: usize = 600;

/// Text taken from an input file, fit for a one-line message: control characters escaped,
/// long quoted values cut (a 50 MB attribute must not make a 50 MB line), and the whole bounded.
pub fn one_line(text: &str) -> String {
    let escaped: String = text
        .chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect();
    let mut line = String::new();
    let mut cut_bytes = None;
    for (index, part) in escaped.split('"').enumerate() {
        if index > 0 {
            line.push('"');
        }
        if let Some(bytes) = cut_bytes.take() {
            line.push_str(&format!(" ({bytes} bytes)"));
        }
        // Odd parts lie between quotes; a cut one keeps MAX_QUOTED_CHARS, its ellipsis included,
        // so that cutting again leaves it as it is.
        match index % 2 == 1 && part.chars().count() > MAX_QUOTED_CHARS {
            true => {
                line.extend(part.chars().take(MAX_QUOTED_CHARS - 1));
                line.push('…');
                cut_bytes = Some(part.len());
            }
            false => line.push_str(part),
        }
    }
    match line.char_indices().nth(MAX_MESSAGE_CHARS) {
        Some((end, _)) => format!("{}…", &line[..end]),
        None => line,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_escapes_controls_and_cuts_long_quotes_and_long_lines() {
        assert_eq!(one_line("a\nb \"short\""), "a\\nb \"short\"");
        let long = format!("fov \"{}x\" is not a finite number", "9".repeat(50_000_000));
        let cut = one_line(&long);
        assert_eq!(cut, format!("fov \"{}…\" (50000001 bytes) is not a finite number", "9".repeat(47)));
        assert_eq!(one_line(&cut), cut, "cut once only");
        let unquoted = one_line(&"word ".repeat(1000));
        assert_eq!(unquoted.chars().count(), 601, "cut at 600 characters and an ellipsis");
    }
}
