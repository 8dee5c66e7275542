//! Scratch folders, small copies of the bundled scenes and the `veach` command, for the batch
//! tests and the Slurm tests.

use std::path::{Path, PathBuf};

/// A bundled scene written to `dir/NAME.toml` at `width` × `height`, its files named absolutely.
pub fn small_scene(name: &str, dir: &Path, width: u32, height: u32) -> PathBuf {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    let text = std::fs::read_to_string(folder.join("scene.toml")).unwrap();
    let lines: Vec<String> = text
        .lines()
        .map(|line| match line {
            _ if line.starts_with("file = \"") => {
                format!("file = \"{}\"", folder.join(line[8..].trim_end_matches('"')).display())
            }
            _ if line.starts_with("width = ") => format!("width = {width}"),
            _ if line.starts_with("height = ") => format!("height = {height}"),
            _ => line.to_string(),
        })
        .collect();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, lines.join("\n")).unwrap();
    path
}

/// The `results.jsonl` lines of a folder, parsed.
pub fn results(out: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(out.join("results.jsonl")).unwrap_or_default();
    text.lines().map(|line| serde_json::from_str(line).unwrap()).collect()
}

/// Every job folder's image, by job name, as bytes.
pub fn images(out: &Path, names: &[String]) -> Vec<Vec<u8>> {
    names.iter().map(|name| std::fs::read(out.join(name).join("image.exr")).unwrap()).collect()
}
