//! The library's surface: the binary, the fuzz targets and the README's example use only what
//! `lib.rs` exports on purpose (the binary is compiled here with `internals` on, so the compiler
//! alone would not notice), and progress reaches the caller's reporter.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use veach::{LoadOptions, Origin, ProgressReporter, RenderControl, RenderSection, Scene};
use veach::{Session, SessionOptions};

use crate::support::common::{bundled_scene, scratch, write};

/// The layers `lib.rs` keeps below the surface (public only under `internals`, for these tests).
const HIDDEN: [&str; 16] = [
    "bsdf",
    "embree",
    "files",
    "integrator",
    "light",
    "light_selection",
    "math",
    "process",
    "render",
    "sampling",
    "scene",
    "session",
    "settings",
    "simd",
    "texture",
    "tracer",
];

fn rust_files(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder).unwrap().map(|e| e.unwrap().path()).collect();
    files.retain(|path| path.extension().is_some_and(|e| e == "rs"));
    files
}

/// `veach::LAYER::` paths in `text`, each with its line.
fn hidden_paths(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (number, line) in text.lines().enumerate() {
        for layer in HIDDEN {
            if line.contains(&format!("veach::{layer}::")) || line.contains(&format!("veach::{layer};")) {
                found.push(format!("line {}: {}", number + 1, line.trim()));
            }
        }
    }
    found
}

#[test]
fn the_binary_and_the_fuzz_targets_use_only_the_surface() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = rust_files(&root.join("src/commands"));
    files.extend(rust_files(&root.join("fuzz/fuzz_targets")));
    files.push(root.join("src/main.rs"));
    files.push(root.join("tests/it/support/fuzz_harness.rs"));
    assert!(files.len() > 20, "the files were found: {files:?}");
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let found = hidden_paths(&text);
        assert!(found.is_empty(), "{} reaches below the surface: {found:?}", file.display());
    }
}

#[test]
fn the_readme_library_example_uses_only_the_surface_and_is_the_example_program() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example = readme.split("```rust").nth(1).and_then(|rest| rest.split("```").next());
    let example = example.expect("the README has a Rust example");
    assert!(example.contains("Session::new"), "the example renders: {example}");
    assert!(hidden_paths(example).is_empty(), "{:?}", hidden_paths(example));
    // The program is compiled with the tests, so the README's lines compile as they are.
    let program = std::fs::read_to_string(root.join("examples/render_scene.rs")).unwrap();
    for line in example.lines().map(str::trim).filter(|line| !line.is_empty()) {
        assert!(program.lines().any(|l| l.trim() == line), "not in examples/render_scene.rs: {line}");
    }
}

#[test]
fn hidden_paths_are_found() {
    assert_eq!(hidden_paths("use veach::Scene;\nuse veach::render::RenderControl;").len(), 1);
}

/// A reporter that keeps every report as text.
fn recording() -> (ProgressReporter, Arc<Mutex<Vec<String>>>) {
    let seen = Arc::new(Mutex::new(Vec::new()));
    let sink = seen.clone();
    let reporter = ProgressReporter::new(move |progress| sink.lock().unwrap().push(format!("{progress:?}")));
    (reporter, seen)
}

#[test]
fn a_session_reports_every_tile_of_every_pass_then_finished() {
    let dir = scratch("surface-progress");
    let scene = bundled_scene("cornell-box", &dir, 40, 20);
    let loaded = Scene::load(&scene).unwrap();
    let overrides = RenderSection { spp: Some(4), samples_per_pass: Some(2), ..Default::default() };
    let settings = loaded.settings.resolve(&overrides, &Origin::CommandLine).unwrap();
    let (progress, seen) = recording();
    let control = RenderControl { threads: 2, progress, ..Default::default() };
    let options = SessionOptions { control, ..Default::default() };
    Session::new(&loaded.scene, settings, options).unwrap().run().unwrap();
    let seen = seen.lock().unwrap();
    // 40 × 20 pixels are 3 × 2 tiles of 16; each pass starts at 0 and ends at 6.
    for pass in [1, 2] {
        let of_pass: Vec<_> =
            seen.iter().filter(|s| s.starts_with(&format!("Pass {{ pass: {pass},"))).collect();
        assert_eq!(of_pass.len(), 7, "{seen:?}");
        assert!(of_pass.iter().any(|s| s.contains("done: 6, tiles: 6")), "{seen:?}");
    }
    assert_eq!(seen.last().map(String::as_str), Some("Finished"), "{seen:?}");
    assert_eq!(seen.iter().filter(|s| *s == "Finished").count(), 1);
}

#[test]
fn loading_a_mesh_reports_its_bytes_read_and_parsed() {
    let dir = scratch("surface-loading");
    let mesh = write(&dir, "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    let scene = write(
        &dir,
        "scene.toml",
        "[camera]\neye = [0.5, 0.5, 2.0]\ntarget = [0.5, 0.5, 0.0]\nfov = 40.0\n\n[film]\nwidth = 4\nheight = 4\n\n\
         [[mesh]]\nfile = \"quad.obj\"\nemission = [1.0, 1.0, 1.0]\n",
    );
    let bytes = std::fs::metadata(&mesh).unwrap().len();
    let (progress, seen) = recording();
    Scene::load_with(&scene, &LoadOptions { progress, ..Default::default() }).unwrap();
    let seen = seen.lock().unwrap();
    let last_loading = seen.iter().rev().find(|s| s.starts_with("Loading")).expect("loading was reported");
    assert!(last_loading.ends_with(&format!("done: {}, total: {} }}", 2 * bytes, 2 * bytes)), "{seen:?}");
    assert_eq!(seen.last().map(String::as_str), Some("Finished"), "{seen:?}");
}
