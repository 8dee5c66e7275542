//! The build script's Embree discovery, run on folders made for the test.

#[path = "../../ffi/discover.rs"]
mod discover;

use discover::{discover, EmbreeInstall};
use std::path::{Path, PathBuf};

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("veach-discovery-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn add_headers(root: &Path, major: u32) {
    let dir = root.join("include").join(format!("embree{major}"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("rtcore.h"), "/* stand-in */").unwrap();
}

#[test]
fn missing_embree_fails_with_one_line_naming_the_package() {
    let empty = folder("empty");
    for forced in [Some("3"), Some("4"), None] {
        let message = discover(Some(&empty), forced, &[]).unwrap_err();
        assert!(!message.contains('\n'), "one line: {message}");
        assert!(message.contains("libembree-dev"), "{message}");
        assert!(message.contains(&empty.display().to_string()), "{message}");
    }
}

#[test]
fn embree_dir_is_used_and_embree_4_preferred() {
    let root = folder("both");
    add_headers(&root, 3);
    add_headers(&root, 4);
    let found = discover(Some(&root), None, &[]).unwrap();
    assert_eq!(
        found,
        EmbreeInstall { major: 4, include_dir: root.join("include"), lib_dir: Some(root.join("lib")) }
    );
    assert_eq!(found.library_name(), "embree4");
    assert_eq!(discover(Some(&root), Some("3"), &[]).unwrap().major, 3);
}

#[test]
fn forcing_a_version_that_is_absent_fails() {
    let root = folder("only3");
    add_headers(&root, 3);
    assert_eq!(discover(Some(&root), None, &[]).unwrap().major, 3);
    let message = discover(Some(&root), Some("4"), &[]).unwrap_err();
    assert!(message.contains("embree4/rtcore.h"), "{message}");
    assert!(discover(Some(&root), Some("5"), &[]).unwrap_err().contains("must be 3 or 4"));
}

#[test]
fn system_include_path_is_searched_in_order() {
    let first = folder("sys-first");
    let second = folder("sys-second");
    add_headers(&second, 3);
    let dirs = [first.join("include"), second.join("include")];
    let found = discover(None, None, &dirs).unwrap();
    assert_eq!(found.include_dir, second.join("include"));
    assert_eq!(found.lib_dir, None);
    add_headers(&first, 3);
    assert_eq!(discover(None, None, &dirs).unwrap().include_dir, first.join("include"));
}

#[test]
fn this_machines_embree_is_found_on_the_system_include_path() {
    let dirs: Vec<PathBuf> = discover::SYSTEM_INCLUDE_DIRS.iter().map(PathBuf::from).collect();
    let found = discover(None, None, &dirs).expect("scripts/bootstrap installs libembree-dev");
    assert!(found.header().is_file());
}
