//! Finds an Embree installation for the build script (and its tests).
//!
//! Order: `EMBREE_DIR` (its `include/` and `lib/`), then the system include path.
//! Embree 4 is preferred when both are present unless `EMBREE_VERSION` forces one.

use std::path::{Path, PathBuf};

/// The Embree headers and library that the build binds and links.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EmbreeInstall {
    pub major: u32,
    /// Folder that holds `embree3/` or `embree4/`.
    pub include_dir: PathBuf,
    /// Folder with `libembreeN.so`; `None` means the linker's default search path.
    pub lib_dir: Option<PathBuf>,
}

impl EmbreeInstall {
    pub fn header(&self) -> PathBuf {
        self.include_dir.join(format!("embree{}", self.major)).join("rtcore.h")
    }

    pub fn library_name(&self) -> String {
        format!("embree{}", self.major)
    }
}

/// Include folders searched when `EMBREE_DIR` is not set.
pub const SYSTEM_INCLUDE_DIRS: &[&str] = &["/usr/local/include", "/usr/include"];

/// Looks for Embree; the error is one line naming what to install.
pub fn discover(
    embree_dir: Option<&Path>,
    forced_version: Option<&str>,
    system_include_dirs: &[PathBuf],
) -> Result<EmbreeInstall, String> {
    let majors: Vec<u32> = match forced_version.map(str::trim) {
        None | Some("") => vec![4, 3],
        Some("3") => vec![3],
        Some("4") => vec![4],
        Some(other) => return Err(format!("veach: EMBREE_VERSION must be 3 or 4, not {other:?}")),
    };
    let (candidates, lib_dir, place) = match embree_dir {
        Some(dir) => {
            (vec![dir.join("include")], Some(dir.join("lib")), format!("EMBREE_DIR={}", dir.display()))
        }
        None => (system_include_dirs.to_vec(), None, "the system include path".to_string()),
    };
    for &major in &majors {
        for include_dir in &candidates {
            let install = EmbreeInstall { major, include_dir: include_dir.clone(), lib_dir: lib_dir.clone() };
            if install.header().is_file() {
                return Ok(install);
            }
        }
    }
    let wanted: Vec<String> = majors.iter().map(|m| format!("embree{m}/rtcore.h")).collect();
    Err(format!(
        "veach: Embree not found ({} in {place}); install Debian's libembree-dev (apt-get install libembree-dev) or set EMBREE_DIR",
        wanted.join(" or ")
    ))
}
