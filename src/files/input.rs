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

/// Text taken from an input file, fit for a one-line message: control characters escaped.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() })
        .collect()
}
