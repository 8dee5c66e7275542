//! Input files are read only when they are regular files: a device such as /dev/zero, a FIFO
//! or a directory would hang or never end.

use std::path::Path;

/// The bytes of a regular file, or a message saying why it cannot be read.
pub fn read_regular_file(path: &Path) -> Result<Vec<u8>, String> {
    check_regular_file(path)?;
    std::fs::read(path).map_err(|e| format!("cannot read: {e}"))
}

pub fn check_regular_file(path: &Path) -> Result<(), String> {
    let metadata = std::fs::metadata(path).map_err(|e| format!("cannot read: {e}"))?;
    if metadata.is_file() {
        Ok(())
    } else {
        Err("is not a regular file".into())
    }
}

/// Text taken from an input file, fit for a one-line message: control characters escaped.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect()
}
